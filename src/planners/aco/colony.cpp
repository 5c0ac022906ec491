// The colony loop shared by aco, iaco and saco: construct every ant (construct.cpp), reduce in
// ant order, fitness (Eqs. 18-19, 22-23), evaporate and deposit (pheromone.cpp), stop on T,
// stagnation K, a time budget or cancellation. Preparation is in guidance.cpp and moves.cpp.

#include "saco/planners/aco/colony.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "engine.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "search/bucket_dijkstra.hpp"
#include "worker_pool.hpp"

namespace saco::aco {

using detail::Ant;
using detail::BestPath;
using detail::Engine;
using detail::WorkerPool;

namespace {
constexpr int kMaxThreads = 64;
}  // namespace

// --- Colony -----------------------------------------------------------------------------------

Colony::Colony(ColonyConfig config, std::string name) : config_(config), name_(std::move(name)) {
    validate(config_);
}
Colony::~Colony() = default;
Colony::Colony(Colony&&) noexcept = default;
Colony& Colony::operator=(Colony&&) noexcept = default;

void Colony::prepare(const Problem& problem) {
    if (!engine_) engine_ = std::make_unique<Engine>(config_);
    engine_->prepare(problem, 1);
}

std::array<double, 8> Colony::transition_weights(Cell at, int prev_dir) const {
    std::array<double, 8> w{};
    if (!engine_) return w;
    const Engine& e = *engine_;
    const std::int32_t u = e.pg.index(at);
    if (e.row_of[static_cast<std::size_t>(u)] < 0) return w;
    int n = 0;
    for (int d = 0; d < 8; ++d) {
        if (((e.mask[u] >> d) & 1u) &&
            (prev_dir < 0 || turn_units(prev_dir, d) <= e.max_turn_units))
            ++n;
    }
    for (int d = 0; d < 8; ++d) {
        if (!((e.mask[u] >> d) & 1u)) continue;
        const int t = prev_dir < 0 ? 0 : turn_units(prev_dir, d);
        if (t > e.max_turn_units) continue;
        w[d] = e.tau_pow(e.pheromone_at(u, d)) * e.eta_pow(u, d) *
               e.factor[prev_dir < 0 ? 0 : 1][t][n];
    }
    return w;
}

double Colony::pheromone(Cell at, int dir) const {
    return engine_->pheromone_at(engine_->pg.index(at), dir);
}

void Colony::set_pheromone(Cell at, int dir, double value) {
    engine_->set_pheromone_at(engine_->pg.index(at), dir, value);
}

std::int64_t Colony::construct_one(std::uint64_t seed, std::uint64_t iteration, int ant,
                                   std::vector<Cell>* path) {
    Engine& e = *engine_;
    double q0 = config_.q0;
    if (config_.q0_schedule == Q0Schedule::Iaco)
        q0 = q0_iaco(static_cast<double>(iteration), config_.iterations, config_.q0_base,
                     config_.q0_amp, config_.q0_centre);
    Ant& a = e.ants[0];
    e.scratch[0].iteration = ~std::uint64_t{0};  // a fresh arena for each call
    e.construct(seed, iteration, ant, 0, a, q0);
    if (path != nullptr) {
        path->clear();
        *path = e.path_cells(e.dirs_of(a), a.steps);
    }
    return a.walked;
}

namespace {
std::vector<std::uint8_t> moves_of(const std::vector<Cell>& p, double* length = nullptr) {
    std::vector<std::uint8_t> dirs;
    double total = 0.0;
    for (std::size_t i = 0; i + 1 < p.size(); ++i) {
        const int d = direction_between(p[i], p[i + 1]);
        if (d < 0) throw ConfigError("colony: the path is not an 8-connected walk");
        dirs.push_back(static_cast<std::uint8_t>(d));
        total += step_length(d);
    }
    if (length != nullptr) *length = total;
    return dirs;
}
}  // namespace

std::vector<Cell> Colony::straighten(const std::vector<Cell>& path) const {
    if (path.empty() || !(path.front() == engine_->pg.cell(engine_->start))) return path;
    std::vector<std::uint8_t> dirs = moves_of(path);
    if (!engine_->straighten(dirs)) return path;
    return engine_->path_cells(dirs.data(), static_cast<std::int64_t>(dirs.size()));
}

void Colony::local_update(const std::vector<Cell>& path) {
    if (path.empty() || !(path.front() == engine_->pg.cell(engine_->start))) return;
    const std::vector<std::uint8_t> dirs = moves_of(path);
    engine_->local_update(dirs.data(), static_cast<std::int64_t>(dirs.size()));
}

void Colony::update_pheromone(const std::vector<std::vector<Cell>>& paths) {
    Engine& e = *engine_;
    std::vector<std::uint8_t> dirs;
    for (const auto& p : paths) {
        if (p.empty()) continue;
        dirs.clear();
        double length = 0.0;
        for (std::size_t i = 0; i + 1 < p.size(); ++i) {
            const int d = direction_between(p[i], p[i + 1]);
            if (d < 0) throw ConfigError("update_pheromone: path is not an 8-connected walk");
            dirs.push_back(static_cast<std::uint8_t>(d));
            length += step_length(d);
        }
        e.deposit_path(e.pg.index(p.front()), dirs.data(), static_cast<std::int64_t>(dirs.size()),
                       length);
    }
    e.sweep_all();
}

// Why no ant reached the goal, and which parameter would help: a colony cannot prove that no
// path exists (the BFS or the field did that before the ants), so a failure is a search result.
std::string Colony::diagnose(const PlanResult& r, std::uint64_t over_length,
                             std::uint64_t step_limited) const {
    const ColonyConfig& c = config_;
    const std::uint64_t ants = r.stats.iterations * static_cast<std::uint64_t>(c.ants);
    char text[512];
    if (r.stop_reason == StopReason::TimeBudget || r.stop_reason == StopReason::Cancelled) {
        saco::format_c(
            text, sizeof text,
            "%s after %llu iterations before any ant reached the goal (%llu of %llu "
            "ants dead-ended); a longer time budget would help",
            r.stop_reason == StopReason::TimeBudget ? "the time budget ended" : "cancelled",
            static_cast<unsigned long long>(r.stats.iterations),
            static_cast<unsigned long long>(r.stats.dead_end_ants),
            static_cast<unsigned long long>(ants));
        return text;
    }
    std::string help;
    const auto add = [&](const char* what) {
        help += help.empty() ? what : std::string("; ") + what;
    };
    if (r.stats.dead_end_ants > 0 && !c.backtrack)
        add("backtrack=1 lets an ant step back out of a dead end");
    if (r.stats.dead_end_ants > 0 && !(c.goal_distance == GoalDistance::Field && c.lambda > 0))
        add("goal=field with lambda>0 steers the ants along the exact cost-to-go");
    if (r.stats.dead_end_ants > 0 && !c.prune_dead_ends)
        add("prune=1 removes dead-end cells before the search");
    if (over_length > 0) add("a larger --max-length (Eq. 4)");
    if (step_limited > 0) add("a larger max_steps (0 = none)");
    if (help.empty()) add("more iterations");
    saco::format_c(text, sizeof text,
                   "no ant reached the goal in %llu iterations: %llu of %llu ants dead-ended "
                   "(every move taboo or refused), %llu over the range limit, %llu at the step "
                   "limit; ",
                   static_cast<unsigned long long>(r.stats.iterations),
                   static_cast<unsigned long long>(r.stats.dead_end_ants),
                   static_cast<unsigned long long>(ants),
                   static_cast<unsigned long long>(over_length),
                   static_cast<unsigned long long>(step_limited));
    return text + help;
}

PlanResult Colony::run(const Problem& problem, const PlanContext& context) {
    const double t0 = steady_seconds();
    PlanResult result;
    const auto finish = [&](PlanResult& r) -> PlanResult {
        r.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
        r.stats.expansions = r.stats.ant_steps;
        return std::move(r);
    };
    if (!open_plan(problem, context, result)) return finish(result);
    if (problem.start == problem.goal) {
        result.path = {problem.start};
        return finish(result);
    }

    const ColonyConfig& cfg = config_;
    // The local update makes each ant depend on the one before: one thread walks them all.
    const int threads =
        cfg.local_xi > 0.0 ? 1 : std::clamp(context.threads, 1, std::min(kMaxThreads, cfg.ants));
    if (!engine_) engine_ = std::make_unique<Engine>(config_);
    Engine& e = *engine_;
    if (!e.prepare(problem, threads, context.stop)) {
        result = stopped_in_setup(std::move(result), context, t0);
        return finish(result);
    }
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    result.stats.region_cells = e.row_cell.size();
    if (!e.reachable) {
        result.status = PlanStatus::NoPath;
        return finish(result);
    }
    result.status = PlanStatus::NotFound;

    const StopCondition* stop = context.stop;
    const auto stopped = [&]() -> bool { return stop != nullptr && stop->reached(); };
    const auto stop_reason = [&]() {
        return stop->cancelled() ? StopReason::Cancelled : StopReason::TimeBudget;
    };
    if (stopped()) {
        result.stop_reason = stop_reason();
        return finish(result);
    }

    WorkerPool pool(threads);
    const double fixed_bytes = colony_memory_bytes(cfg, problem.grid, threads);
    const double growth_budget = static_cast<double>(context.limits.max_memory_bytes) - fixed_bytes;
    const bool normalised = cfg.fitness == FitnessRule::Normalised;
    const FitnessWeights fw{cfg.w_length, cfg.w_turn, cfg.penalty};
    FitnessBounds bounds;
    const auto fitness_of = [&](double length, double turn_deg) {
        return normalised ? paper_fitness(true, length, turn_deg, bounds, fw) : length;
    };

    BestPath best;
    bool have_best = false;
    std::uint64_t over_length = 0;   // ants stopped by Eq. 4's range limit
    std::uint64_t step_limited = 0;  // ants stopped by max_steps
    std::uint64_t best_at = 0;
    // Grows with the run: a stagnation stop usually ends it long before T.
    result.trace.reserve(static_cast<std::size_t>(std::min(cfg.iterations, 4096)));

    std::atomic<bool> abort{false};
    double q0 = cfg.q0;
    std::uint64_t k = 0;
    const std::uint64_t seed = context.seed;

    // Ants are claimed in shrinking ranges (WorkerPool). An ant's result depends only on
    // (seed, k, ant) and the read-only pheromone, never on the thread that runs it or on the split.
    const auto ants = static_cast<std::uint32_t>(cfg.ants);
    auto construct_job = [&](std::uint32_t begin, std::uint32_t end, int t) {
        for (std::uint32_t a = begin; a < end; ++a) {
            if (abort.load(std::memory_order_relaxed)) return;
            e.construct(seed, k, static_cast<int>(a), t, e.ants[a], q0);
            // Only the calling thread polls: a user clock need not be thread-safe.
            if (t == 0 && stopped()) abort.store(true, std::memory_order_relaxed);
        }
    };
    // The sweep (evaporation + deposit + cache refresh) of the live edges, in contiguous blocks.
    // A row swept by one core is a cache miss for the ants of the other, so short lists (the
    // tables of a small map fit one core's L2) are swept by the calling thread alone: on 40x40
    // that measured faster with two threads (0.41-0.46 s against 0.47-0.49 s, M 100, T 4000).
    constexpr std::size_t kMinSweepBlock = 8192;  // live rows (8 edges each)
    constexpr std::size_t kSweepBlocksPerThread = 8;
    std::uint32_t sweep_blocks = 1;
    auto sweep_job = [&](std::uint32_t begin, std::uint32_t end, int) {
        const std::size_t size = e.live.size();
        for (std::uint32_t b = begin; b < end; ++b)
            e.live_kept[b] = e.sweep(size * b / sweep_blocks, size * (b + 1) / sweep_blocks);
    };

    const auto turn_units_of = [&](const std::uint8_t* d, std::int64_t steps) {
        int units = 0;
        for (std::int64_t i = 1; i < steps; ++i) units += e.turn_table[d[i - 1]][d[i]];
        return units;
    };
    const auto take_best = [&](const std::uint8_t* d, std::int64_t steps, double length,
                               int turn_units, std::uint64_t at) {
        best.dirs.assign(d, d + steps);
        best.steps = steps;
        best.length = length;
        best.turn_units = turn_units;
        have_best = true;
        best_at = at;
    };

    // The viewer's trace (PlanContext::observer): reads the best and the pheromone, changes
    // nothing.
    const IterationObserver* observer =
        context.observer != nullptr && context.observer->on_iteration ? context.observer : nullptr;
    const std::uint64_t observe_every =
        observer != nullptr ? std::max<std::uint64_t>(1, observer->every) : 0;
    std::uint64_t observed = ~std::uint64_t{0};
    const auto observe = [&](std::uint64_t iteration) {
        std::vector<Cell> path;
        if (have_best) path = e.path_cells(best.dirs.data(), best.steps);
        IterationView view;
        view.iteration = iteration;
        view.best_path = &path;
        view.best_length = have_best ? best.length : std::numeric_limits<double>::infinity();
        view.pheromone = [&e](Cell c) {
            const std::int32_t u = e.pg.index(c);
            if (e.row_of[static_cast<std::size_t>(u)] < 0) return 0.0;
            double m = 0.0;
            for (int d = 0; d < 8; ++d)
                if ((e.mask[static_cast<std::size_t>(u)] >> d) & 1u)
                    m = std::max(m, e.pheromone_at(u, d));
            return m;
        };
        observer->on_iteration(view);
        observed = iteration;
    };

    // Procedure step (1): a random initial path, drawn by the transition rule on the initial
    // pheromone (iteration 0 of the ants' streams), is the first best and adds Eq. 17's Q / L
    // to its edges at once, so the first iteration's ants are drawn to it.
    result.stop_reason = StopReason::IterationLimit;
    bool skip_loop = false;
    if (cfg.initial_path) {
        if (cfg.q0_schedule == Q0Schedule::Iaco)
            q0 = q0_iaco(1.0, cfg.iterations, cfg.q0_base, cfg.q0_amp, cfg.q0_centre);
        for (int t = 0; t < cfg.ants && !have_best; ++t) {
            Ant& a = e.ants[0];
            e.construct(seed, 0, t, 0, a, q0);
            result.stats.ant_steps += static_cast<std::uint64_t>(a.walked);
            if (!a.reached) continue;
            if (normalised) bounds.add(a.length, 45.0 * a.turn_units);
            take_best(e.dirs_of(a), a.steps, a.length, a.turn_units, 0);
            const double amount = deposit(e.q_eff, a.length);
            std::int32_t cell = e.start;
            for (std::int64_t i = 0; i < best.steps; ++i) {
                const int d = best.dirs[static_cast<std::size_t>(i)];
                e.set_pheromone_at(cell, d,
                                   std::min(cfg.tau_max, e.pheromone_at(cell, d) + amount));
                cell += e.off[static_cast<std::size_t>(d)];
            }
        }
        if (stopped()) {
            result.stop_reason = stop_reason();
            skip_loop = true;
        }
    }
    // Procedure steps (2)-(3) with the local update: each ant walks on the pheromone its
    // predecessors of the iteration left, so the ants go one after another on this thread.
    const bool local = cfg.local_xi > 0.0;
    std::vector<std::uint8_t> straight;  // step (5)'s copy of the iteration best

    for (k = 1; !skip_loop && k <= static_cast<std::uint64_t>(cfg.iterations); ++k) {
        if (cfg.q0_schedule == Q0Schedule::Iaco)
            q0 = q0_iaco(static_cast<double>(k), cfg.iterations, cfg.q0_base, cfg.q0_amp,
                         cfg.q0_centre);
        if (local) {
            for (std::uint32_t a = 0; a < ants; ++a) {
                Ant& ant = e.ants[a];
                e.construct(seed, k, static_cast<int>(a), 0, ant, q0);
                e.local_update(e.dirs_of(ant), ant.steps);
                if (stopped()) {
                    abort.store(true, std::memory_order_relaxed);
                    break;
                }
            }
        } else {
            pool.run(ants, construct_job);
        }
        if (abort.load(std::memory_order_relaxed)) {  // the unfinished iteration is discarded
            result.stop_reason = stop_reason();
            break;
        }

        // Reduce in ant order: identical for any thread count.
        std::uint32_t successes = 0;
        for (const Ant& a : e.ants) {
            result.stats.ant_steps += static_cast<std::uint64_t>(a.walked);
            if (a.dead_end) ++result.stats.dead_end_ants;
            if (!a.reached && !a.dead_end) {
                if (a.length > e.max_length) {
                    ++over_length;
                } else {
                    ++step_limited;
                }
            }
            if (a.reached) {
                ++successes;
                if (normalised) bounds.add(a.length, 45.0 * a.turn_units);
            }
        }
        int iter_best = -1;
        double fit_sum = 0.0;
        for (std::size_t i = 0; i < e.ants.size(); ++i) {
            const Ant& a = e.ants[i];
            // Eqs. 18-19: an ant that missed the goal gets the penalty.
            const double f = a.reached ? fitness_of(a.length, 45.0 * a.turn_units) : cfg.penalty;
            e.fitness[i] = f;
            if (!a.reached) continue;
            fit_sum += f;
            if (iter_best < 0 || f < e.fitness[static_cast<std::size_t>(iter_best)])
                iter_best = static_cast<int>(i);
        }
        // The normalisation moves with the bounds: re-evaluate the best so far before comparing.
        double best_fit = have_best ? fitness_of(best.length, 45.0 * best.turn_units) : cfg.penalty;
        if (iter_best >= 0) {
            const Ant& ib = e.ants[static_cast<std::size_t>(iter_best)];
            const double ib_fit = e.fitness[static_cast<std::size_t>(iter_best)];
            const std::uint8_t* ib_dirs = e.dirs_of(ib);
            std::int64_t ib_steps = ib.steps;
            double ib_length = ib.length;
            int ib_turns = ib.turn_units;
            double cand_fit = ib_fit;
            // Procedure step (5): the iteration best straightened on the grid, kept when its
            // fitness is better (the ants' own paths still deposit).
            if (cfg.iteration_smoothing) {
                straight.assign(ib_dirs, ib_dirs + ib.steps);
                if (e.straighten(straight)) {
                    const auto steps = static_cast<std::int64_t>(straight.size());
                    double length = 0.0;
                    for (const std::uint8_t d : straight) length += step_length(d);
                    const int units = turn_units_of(straight.data(), steps);
                    if (normalised) bounds.add(length, 45.0 * units);
                    cand_fit = fitness_of(ib_length, 45.0 * ib_turns);
                    const double fit = fitness_of(length, 45.0 * units);
                    if (fit < cand_fit) {
                        ib_dirs = straight.data();
                        ib_steps = steps;
                        ib_length = length;
                        ib_turns = units;
                        cand_fit = fit;
                    }
                    if (have_best) best_fit = fitness_of(best.length, 45.0 * best.turn_units);
                }
            }
            if (!have_best || cand_fit < best_fit) {
                take_best(ib_dirs, ib_steps, ib_length, ib_turns, k);
                best_fit = cand_fit;
            }
        }

        // Evaporate and deposit.
        switch (cfg.depositors) {
            case Depositors::AllSuccessful:
                for (const Ant& a : e.ants) {
                    if (a.reached) e.deposit_path(e.start, e.dirs_of(a), a.steps, a.length);
                }
                break;
            case Depositors::IterationBest:
                if (iter_best >= 0) {
                    const Ant& a = e.ants[static_cast<std::size_t>(iter_best)];
                    e.deposit_path(e.start, e.dirs_of(a), a.steps, a.length);
                }
                break;
            case Depositors::BestSoFar:
                if (have_best) e.deposit_path(e.start, best.dirs.data(), best.steps, best.length);
                break;
        }
        sweep_blocks = static_cast<std::uint32_t>(
            threads == 1 ? 1
                         : std::clamp<std::size_t>(
                               e.live.size() / kMinSweepBlock, 1,
                               kSweepBlocksPerThread * static_cast<std::size_t>(threads)));
        e.live_kept.resize(sweep_blocks);
        pool.run(sweep_blocks, sweep_job);
        e.finish_sweep(sweep_blocks);
        // What the search grew (pheromone rows, paths) counts against the memory limit too: a
        // run over it ends with a LimitError, at most one iteration's growth past the limit.
        if (const double grown = e.growth_bytes(); grown > growth_budget) {
            char text[300];
            saco::format_c(text, sizeof text,
                           ": the search grew past the memory limit in iteration %llu (%.1f MiB "
                           "of pheromone rows and ant paths on %.1f MiB of tables; raise the "
                           "max_memory limit, or bound the ants with max_steps)",
                           static_cast<unsigned long long>(k), grown / 1048576.0,
                           fixed_bytes / 1048576.0);
            throw LimitError(name_ + text);
        }

        TracePoint tp;
        tp.iteration = k;
        tp.successful_ants = successes;
        tp.best_fitness =
            iter_best >= 0 ? e.fitness[static_cast<std::size_t>(iter_best)] : cfg.penalty;
        tp.mean_fitness = successes > 0 ? fit_sum / successes : cfg.penalty;
        tp.best_so_far_fitness = best_fit;
        if (iter_best >= 0) tp.best_length = e.ants[static_cast<std::size_t>(iter_best)].length;
        result.trace.push_back(tp);
        result.stats.iterations = k;
        if (observe_every > 0 && k % observe_every == 0) observe(k);

        if (cfg.stagnation > 0 && have_best &&
            k - best_at >= static_cast<std::uint64_t>(cfg.stagnation)) {
            result.stop_reason = StopReason::Stagnation;
            break;
        }
        if (stopped()) {
            result.stop_reason = stop_reason();
            break;
        }
    }

    if (observe_every > 0 && observed != result.stats.iterations) observe(result.stats.iterations);
    if (have_best) {
        result.status = PlanStatus::Solved;
        result.path = e.path_cells(best.dirs.data(), best.steps);
        result.cost = fitness_of(best.length, 45.0 * best.turn_units);
        result.stats.best_found_at_iteration = best_at;
    } else {
        result.diagnosis = diagnose(result, over_length, step_limited);
    }
    return finish(result);
}

ColonyPlanner::ColonyPlanner(std::string name, ColonyConfig config)
    : name_(name), colony_(config, std::move(name)) {}

// The memory one run takes before its first ant, from the tables as engine.hpp lays them out
// (docs/performance.md lists them per cell). Per padded cell: the free byte, the move mask, the
// row index, one taboo stamp per thread, and the preparation's temporaries (a BFS, or the two
// Dijkstra fields and their buckets; pruning; pocket refusals). Per free cell at most one row:
// 8 float weights, its cell, its explicit index (a corridor holds fewer). Per thread the arena's
// room for one longest path (1 byte a move); per ant its record and fitness; the trace.
// What grows with the search (explicit rows, the ants' paths) is checked as it grows
// (growth_bytes, Colony::run).
double colony_memory_bytes(const ColonyConfig& config, const Grid& grid, int threads) {
    return colony_memory_bytes(config, grid.width(), grid.height(),
                               grid.size() - grid.blocked_count(), threads);
}

double colony_memory_bytes(const ColonyConfig& config, std::int64_t width, std::int64_t height,
                           std::int64_t free_count, int threads) {
    const double cells = static_cast<double>(width) * static_cast<double>(height);
    const double free_cells = static_cast<double>(free_count);
    const double padded = (static_cast<double>(width) + 2.0) * (static_cast<double>(height) + 2.0);
    const bool field = config.corridor >= 0.0 ||
                       (config.goal_distance == GoalDistance::Field && config.lambda > 0.0);
    const double dijkstra = 4.0 + (config.corridor >= 0.0 ? 4.0 : 0.0)  // the fields
                            + saco::detail::BucketDijkstra<float>::kBytesPerCell * 2.0;
    const double bfs = 1.0 + 4.0;
    const double prune = config.prune_dead_ends ? 1.0 + 1.0 + 4.0 : 0.0;
    const double per_padded = 1.0 + 1.0 + 4.0 + 4.0 * threads + (field ? dijkstra : bfs) +
                              (config.pocket_rule ? 1.0 : 0.0) + prune;
    const double path_cells =
        std::min(free_cells + 2.0,
                 config.max_steps > 0 ? static_cast<double>(config.max_steps) + 2.0 : cells + 2.0);
    return padded * per_padded + free_cells * detail::kRowBytes + threads * path_cells +
           config.ants * (sizeof(Ant) + sizeof(double)) +
           static_cast<double>(std::min(config.iterations, 4096)) * sizeof(TracePoint);
}

void check_shape_resources(std::string_view planner, const ColonyConfig& config, std::int64_t width,
                           std::int64_t height, const ResourceLimits& limits) {
    const double cells = static_cast<double>(width) * static_cast<double>(height);
    const double work = static_cast<double>(config.ants) * config.iterations * cells;
    if (work > limits.max_work) {
        char text[200];
        saco::format_c(text, sizeof text,
                       ": ants x iterations x cells = %d x %d x %.0f = %.3g exceeds the work limit "
                       "%.3g (raise the max_work limit)",
                       config.ants, config.iterations, cells, work, limits.max_work);
        throw LimitError(std::string(planner) + text);
    }
    const double padded = (static_cast<double>(width) + 2.0) * (static_cast<double>(height) + 2.0);
    if (padded * 8 > static_cast<double>(std::numeric_limits<std::uint32_t>::max()))
        throw LimitError(std::string(planner) +
                         ": the map has more than 2^29 cells, over what the colony engine indexes");
}

void check_resources(std::string_view planner, const ColonyConfig& config, const Grid& grid,
                     int threads, const ResourceLimits& limits) {
    check_shape_resources(planner, config, grid.width(), grid.height(), limits);
    const int t = std::clamp(threads, 1, std::min(kMaxThreads, config.ants));
    const double bytes = colony_memory_bytes(config, grid, t);
    check_memory(planner, bytes, limits);
}

double ColonyPlanner::memory_estimate(const PlanShape& shape, const PlanContext& context) const {
    const ColonyConfig& config = colony_.config();
    const int t = std::clamp(context.threads, 1, std::min(kMaxThreads, config.ants));
    return colony_memory_bytes(config, shape.width, shape.height, shape.free_cells, t);
}

void ColonyPlanner::check_shape(const PlanShape& shape, const PlanContext& context) const {
    check_shape_resources(name_, colony_.config(), shape.width, shape.height, context.limits);
}

void ColonyPlanner::check_limits(const Problem& problem, const PlanContext& context) const {
    check_resources(name_, colony_.config(), problem.grid, context.threads, context.limits);
}

std::vector<double> ColonyPlanner::cell_pheromone(const Grid& grid,
                                                  const MotionModel& motion) const {
    std::vector<double> out(static_cast<std::size_t>(grid.size()),
                            std::numeric_limits<double>::quiet_NaN());
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        for (std::int32_t x = 0; x < grid.width(); ++x) {
            const Cell c{x, y};
            if (!grid.is_free(c)) continue;
            double sum = 0.0;
            for (int d = 0; d < kNumDirections; ++d)
                if (motion.can_step(grid, c, d)) sum += colony_.pheromone(c, d);
            out[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width()) +
                static_cast<std::size_t>(x)] = sum;
        }
    }
    return out;
}

PlanResult ColonyPlanner::plan(const Problem& problem, const PlanContext& context) {
    check_limits(problem, context);
    return colony_.run(problem, context);
}

}  // namespace saco::aco
