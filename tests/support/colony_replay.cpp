#include "support/colony_replay.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "saco/core/motion.hpp"
#include "saco/planners/aco/heuristics.hpp"

namespace saco::test {

namespace {

// One candidate path with its shape (Eqs. 7 and 9).
struct Walk {
    std::vector<Cell> cells;
    aco::WalkShape shape;
};

Walk walk_of(std::vector<Cell> cells) {
    Walk w;
    w.shape = aco::walk_shape(std::span<const Cell>(cells));
    w.cells = std::move(cells);
    return w;
}

}  // namespace

ColonyReplay replay_colony(aco::Colony& colony, const Problem& problem, std::uint64_t seed) {
    const aco::ColonyConfig& c = colony.config();
    ColonyReplay out;
    EXPECT_EQ(c.max_steps, 0) << "the replay has no step limit";
    EXPECT_FALSE(std::isfinite(problem.constraints.max_length)) << "the replay has no range limit";
    EXPECT_EQ(c.deposit_scale, aco::DepositScale::Unit) << "the replay deposits Q / L";
    // construct_one draws iteration k's ants with IACO's q0(k); step (1)'s draws take q0(1)
    // in the run, which construct_one's iteration 0 would not.
    EXPECT_TRUE(c.q0_schedule == aco::Q0Schedule::Constant || !c.initial_path)
        << "the replay has no initial path under IACO's q0 schedule";
    colony.prepare(problem);

    // Eqs. 22-23: the bounds run over every successful path so far (the ants', step (1)'s and
    // step (5)'s), and a path's fitness is taken under the bounds of the moment.
    const bool normalised = c.fitness == aco::FitnessRule::Normalised;
    const aco::FitnessWeights weights{c.w_length, c.w_turn, c.penalty};
    aco::FitnessBounds bounds;
    const auto add_bounds = [&](const Walk& w) {
        if (normalised) bounds.add(w.shape.length, w.shape.turn_deg);
    };
    const auto fitness = [&](const Walk& w) {
        return normalised
                   ? aco::paper_fitness(true, w.shape.length, w.shape.turn_deg, bounds, weights)
                   : w.shape.length;
    };

    Walk best;
    bool have_best = false;
    std::uint64_t best_at = 0;

    // Step (1): up to M draws on the initial pheromone (iteration 0 of the ants' streams); the
    // first to reach the goal is the first best and adds Q / L to each of its edges.
    if (c.initial_path) {
        for (int t = 0; t < c.ants && !have_best; ++t) {
            std::vector<Cell> cells;
            out.ant_steps += static_cast<std::uint64_t>(colony.construct_one(seed, 0, t, &cells));
            if (cells.back() != problem.goal) continue;
            best = walk_of(cells);
            have_best = true;
            add_bounds(best);
            out.initial_path = cells;
            const double amount = c.q / best.shape.length;
            for (std::size_t i = 0; i + 1 < cells.size(); ++i) {
                const int d = direction_between(cells[i], cells[i + 1]);
                colony.set_pheromone(cells[i], d,
                                     std::min(c.tau_max, colony.pheromone(cells[i], d) + amount));
            }
        }
    }

    std::vector<Walk> ants(static_cast<std::size_t>(c.ants));
    for (std::uint64_t k = 1; k <= static_cast<std::uint64_t>(c.iterations); ++k) {
        // Step (2): the ants in order, each on the pheromone its predecessors' local updates left.
        for (int a = 0; a < c.ants; ++a) {
            std::vector<Cell> cells;
            out.ant_steps += static_cast<std::uint64_t>(colony.construct_one(seed, k, a, &cells));
            if (c.local_xi > 0.0) colony.local_update(cells);
            ants[static_cast<std::size_t>(a)] = walk_of(std::move(cells));
        }
        // Step (4): every successful ant widens the bounds first, then each is scored.
        TracePoint tp;
        tp.iteration = k;
        std::vector<const Walk*> reached;
        for (const Walk& w : ants) {
            if (w.cells.back() == problem.goal) {
                reached.push_back(&w);
                add_bounds(w);
            } else {
                ++out.dead_end_ants;
            }
        }
        const Walk* iteration_best = nullptr;
        double best_fit = c.penalty;
        double sum = 0.0;
        for (const Walk* w : reached) {
            const double f = fitness(*w);
            sum += f;
            if (iteration_best == nullptr || f < best_fit) {
                iteration_best = w;
                best_fit = f;
            }
        }
        tp.successful_ants = static_cast<std::uint32_t>(reached.size());
        tp.best_fitness = best_fit;
        tp.mean_fitness = reached.empty() ? c.penalty : sum / static_cast<double>(reached.size());
        if (iteration_best != nullptr) tp.best_length = iteration_best->shape.length;
        double best_so_far = have_best ? fitness(best) : c.penalty;
        if (iteration_best != nullptr) {
            Walk candidate = *iteration_best;
            double candidate_fit = best_fit;
            // Step (5): the straightened copy joins the bounds; it is the candidate when its
            // fitness is better; everything is re-scored on the widened bounds.
            if (c.iteration_smoothing) {
                std::vector<Cell> s = colony.straighten(candidate.cells);
                if (s != candidate.cells) {
                    const Walk straight = walk_of(std::move(s));
                    add_bounds(straight);
                    candidate_fit = fitness(candidate);
                    if (const double f = fitness(straight); f < candidate_fit) {
                        candidate = straight;
                        candidate_fit = f;
                    }
                    if (have_best) best_so_far = fitness(best);
                }
            }
            if (!have_best || candidate_fit < best_so_far) {
                best = candidate;
                have_best = true;
                best_at = k;
                best_so_far = candidate_fit;
            }
        }
        tp.best_so_far_fitness = best_so_far;
        out.trace.push_back(tp);
        out.iterations = k;
        // Step (3), the global update: the depositors' Q / L, then Eq. 15 or Eqs. 20-21 on every
        // edge.
        std::vector<std::vector<Cell>> deposits;
        switch (c.depositors) {
            case aco::Depositors::AllSuccessful:
                for (const Walk* w : reached) deposits.push_back(w->cells);
                break;
            case aco::Depositors::IterationBest:
                if (iteration_best != nullptr) deposits.push_back(iteration_best->cells);
                break;
            case aco::Depositors::BestSoFar:
                if (have_best) deposits.push_back(best.cells);
                break;
        }
        colony.update_pheromone(deposits);
        // Step (6).
        if (c.stagnation > 0 && have_best &&
            k - best_at >= static_cast<std::uint64_t>(c.stagnation)) {
            out.stop_reason = StopReason::Stagnation;
            break;
        }
    }
    if (have_best) {
        out.path = best.cells;
        out.cost = fitness(best);
        out.best_found_at = best_at;
    }
    return out;
}

void expect_run_matches_replay(const PlanResult& run, const ColonyReplay& replay,
                               const std::string& what) {
    EXPECT_EQ(run.solved(), !replay.path.empty()) << what;
    // Cells print as bytes: the lengths say more.
    EXPECT_TRUE(run.path == replay.path)
        << what << ": the paths differ (" << run.path.size() << " cells, length "
        << aco::walk_shape(std::span<const Cell>(run.path)).length << ", against "
        << replay.path.size() << ", " << aco::walk_shape(std::span<const Cell>(replay.path)).length
        << ")";
    EXPECT_EQ(run.cost, replay.cost) << what;
    EXPECT_EQ(run.stop_reason, replay.stop_reason) << what;
    EXPECT_EQ(run.stats.iterations, replay.iterations) << what;
    EXPECT_EQ(run.stats.ant_steps, replay.ant_steps) << what;
    EXPECT_EQ(run.stats.dead_end_ants, replay.dead_end_ants) << what;
    EXPECT_EQ(run.stats.best_found_at_iteration, replay.best_found_at) << what;
    ASSERT_EQ(run.trace.size(), replay.trace.size()) << what;
    for (std::size_t i = 0; i < run.trace.size(); ++i) {
        const TracePoint& a = run.trace[i];
        const TracePoint& b = replay.trace[i];
        EXPECT_EQ(a.iteration, b.iteration) << what;
        EXPECT_EQ(a.successful_ants, b.successful_ants) << what << ", iteration " << b.iteration;
        EXPECT_EQ(a.best_fitness, b.best_fitness) << what << ", iteration " << b.iteration;
        EXPECT_EQ(a.mean_fitness, b.mean_fitness) << what << ", iteration " << b.iteration;
        EXPECT_EQ(a.best_so_far_fitness, b.best_so_far_fitness)
            << what << ", iteration " << b.iteration;
        EXPECT_EQ(a.best_length, b.best_length) << what << ", iteration " << b.iteration;
    }
}

}  // namespace saco::test
