// The colony loop shared by every colony planner (aco, iaco, saco, saco-paper: register.cpp),
// written as the paper's procedure, one method per step (below, "The procedure"): construct
// every ant (construct.cpp), fitness (Eqs. 18-19, 22-23) and the best, evaporate and deposit
// (pheromone.cpp), stop on T, stagnation K, a time budget or cancellation. Preparation is in
// guidance.cpp and moves.cpp.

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
#include "saco/planners/registry.hpp"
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

double Colony::cell_pheromone(Cell at) const {
    return engine_ ? engine_->cell_pheromone(engine_->pg.index(at)) : 0.0;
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
            length += e.costed ? e.move_cost(e.pg.index(p[i + 1]), d) : step_length(d);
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
    // Only what was measured to help (docs/planners/saco-paper.md, "When it finds nothing"):
    // on the maps where the paper's procedure finds nothing, the features together solved every
    // run near the optimum; one at a time they mostly still failed (goal=field, prune=1) or took
    // minutes for paths several times the optimum (backtrack=1).
    const bool engine_on = c.backtrack && c.prune_dead_ends &&
                           c.goal_distance == GoalDistance::Field && c.lambda > 0 &&
                           c.goal_form == GoalForm::Detour && c.corridor >= 0;
    if (r.stats.dead_end_ants > 0 && !engine_on)
        add("engine=1 (backtracking, pruning, the exact cost-to-go in the detour form and the "
            "corridor together) solved every map measured where the ants dead-ended");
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

// --- The procedure: run() and one method per step ---------------------------------------------
//
// The paper's procedure (Section 4) as run() calls it, and the method of each step:
//   (1) initialisation: the tables (Engine::prepare); with ColonyConfig::initial_path, a random
//       initial path: initial_path
//   then for k = 1..T:
//   (2) ant movement (Eqs. 12 / 28 with Eqs. 4-5; with ColonyConfig::local_xi > 0, step (3)'s
//       local update after each ant): move_ants
//   (4) best solution selection: each ant's fitness (Eqs. 18-19, 22-23), evaluate_ants; the
//       iteration best against the best so far, select_best
//   (5) smoothness optimisation of the iteration best: smooth_iteration_best
//   (3) pheromone update, global: evaporate and deposit (Eqs. 15-17 / 20-21), after (4) since
//       the depositors may be the best: update_pheromone_globally
//   the iteration's trace point (Figs. 7, 9, 11) and the viewer's look: record_iteration
//   (6) termination: T, stagnation K, time budget or cancellation: termination_reached
//   (6) after the loop, the best so far as the result (its further smoothing is the caller's):
//       finish_run

namespace detail {

// Step (4)'s figures of the iteration under way.
struct IterationOutcome {
    std::uint32_t successes = 0;
    int best = -1;  // the iteration best's ant; -1 = no ant reached the goal
    double fitness_sum = 0.0;
    double best_so_far_fitness = 0.0;
    // The iteration best as a candidate for the best so far: the ant's own path, or step (5)'s
    // straightened copy of it.
    const std::uint8_t* dirs = nullptr;
    std::int64_t steps = 0;
    double length = 0.0;
    int turn_units = 0;
    double fitness = 0.0;
};

// What the steps of one run() share; lives for that call.
struct RunState {
    RunState(const ColonyConfig& cfg, const PlanContext& context, PlanResult r, double start_time,
             int thread_count, double fixed)
        : result(std::move(r)),
          t0(start_time),
          stop(context.stop),
          seed(context.seed),
          threads(thread_count),
          pool(thread_count),
          fixed_bytes(fixed),
          growth_budget(static_cast<double>(context.limits.max_memory_bytes) - fixed),
          normalised(cfg.fitness == FitnessRule::Normalised),
          weights{cfg.w_length, cfg.w_turn, cfg.penalty},
          q0(cfg.q0),
          observer(context.observer != nullptr && context.observer->on_iteration ? context.observer
                                                                                 : nullptr),
          observe_every(observer != nullptr ? std::max<std::uint64_t>(1, observer->every) : 0) {}

    PlanResult result;
    double t0;  // steady_seconds() at the call
    const StopCondition* stop;
    std::uint64_t seed;
    int threads;
    WorkerPool pool;
    double fixed_bytes;    // the tables before the first ant (colony_memory_bytes)
    double growth_budget;  // what the search may grow besides: the memory limit - fixed_bytes

    // Eqs. 22-23: the fitness of a path, normalised with the bounds of every successful path
    // so far (or its length alone, FitnessRule::Length).
    bool normalised;
    FitnessWeights weights;
    FitnessBounds bounds;
    void add_bounds(double length, int turn_units) {
        if (normalised) bounds.add(length, 45.0 * turn_units);
    }
    double fitness_of(double length, int turn_units) const {
        return normalised ? paper_fitness(true, length, 45.0 * turn_units, bounds, weights)
                          : length;
    }

    // Step (4): the best so far.
    BestPath best;
    bool have_best = false;
    std::uint64_t best_at = 0;  // the iteration that found it
    void take_best(const std::uint8_t* d, std::int64_t steps, double length, int turn_units,
                   std::uint64_t at) {
        best.dirs.assign(d, d + steps);
        best.steps = steps;
        best.length = length;
        best.turn_units = turn_units;
        have_best = true;
        best_at = at;
    }

    // The iteration under way.
    std::uint64_t k = 0;
    double q0;                       // ACS's q0, per iteration on IACO's schedule
    std::atomic<bool> abort{false};  // the stop condition was reached among the ants
    IterationOutcome now;
    std::vector<std::uint8_t> straight;  // step (5)'s copy of the iteration best

    // Why ants missed the goal, for diagnose().
    std::uint64_t over_length = 0;   // ants stopped by Eq. 4's range limit
    std::uint64_t step_limited = 0;  // ants stopped by max_steps

    // The viewer's trace (PlanContext::observer): reads the best and the pheromone, changes
    // nothing.
    const IterationObserver* observer;
    std::uint64_t observe_every;  // 0 = no observer
    std::uint64_t observed = ~std::uint64_t{0};

    bool stopped() const { return stop != nullptr && stop->reached(); }
    StopReason stop_reason() const {
        return stop->cancelled() ? StopReason::Cancelled : StopReason::TimeBudget;
    }
};

}  // namespace detail

using detail::IterationOutcome;
using detail::RunState;

namespace {

PlanResult finished(PlanResult r, double t0) {
    r.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    r.stats.expansions = r.stats.ant_steps;
    return r;
}

int turn_units_of(const Engine& e, const std::uint8_t* d, std::int64_t steps) {
    int units = 0;
    for (std::int64_t i = 1; i < steps; ++i) units += e.turn_table[d[i - 1]][d[i]];
    return units;
}

// The sweep (evaporation + deposit + cache refresh) of the live edges, in contiguous blocks.
// A row swept by one core is a cache miss for the ants of the other, so short lists (the
// tables of a small map fit one core's L2) are swept by the calling thread alone: on 40x40
// that measured faster with two threads (0.41-0.46 s against 0.47-0.49 s, M 100, T 4000).
constexpr std::size_t kMinSweepBlock = 8192;  // live rows (8 edges each)
constexpr std::size_t kSweepBlocksPerThread = 8;

}  // namespace

PlanResult Colony::run(const Problem& problem, const PlanContext& context) {
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return finished(std::move(result), t0);
    if (problem.start == problem.goal) {
        result.path = {problem.start};
        return finished(std::move(result), t0);
    }

    // Step (1), initialisation: the tables of the run (moves, guidance, eta, tau0).
    const ColonyConfig& cfg = config_;
    // The local update makes each ant depend on the one before: one thread walks them all.
    const int threads =
        cfg.local_xi > 0.0 ? 1 : std::clamp(context.threads, 1, std::min(kMaxThreads, cfg.ants));
    if (!engine_) engine_ = std::make_unique<Engine>(config_);
    Engine& e = *engine_;
    if (!e.prepare(problem, threads, context.stop))
        return finished(stopped_in_setup(std::move(result), context, t0), t0);
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    result.stats.region_cells = e.row_cell.size();
    if (!e.reachable) {
        result.status = PlanStatus::NoPath;
        return finished(std::move(result), t0);
    }
    result.status = PlanStatus::NotFound;
    if (context.stop != nullptr && context.stop->reached()) {
        result.stop_reason =
            context.stop->cancelled() ? StopReason::Cancelled : StopReason::TimeBudget;
        return finished(std::move(result), t0);
    }

    RunState run(cfg, context, std::move(result), t0, threads,
                 colony_memory_bytes(cfg, problem.grid, threads, e.costed));
    // Grows with the run: a stagnation stop usually ends it long before T.
    run.result.trace.reserve(static_cast<std::size_t>(std::min(cfg.iterations, 4096)));
    run.result.stop_reason = StopReason::IterationLimit;
    if (cfg.initial_path && !initial_path(run)) return finish_run(run);
    for (run.k = 1; run.k <= static_cast<std::uint64_t>(cfg.iterations); ++run.k) {
        if (!move_ants(run)) break;  // the unfinished iteration is discarded
        evaluate_ants(run);
        select_best(run);
        update_pheromone_globally(run);
        record_iteration(run);
        if (termination_reached(run)) break;
    }
    return finish_run(run);
}

// Step (1): a random initial path, drawn by the transition rule on the initial pheromone
// (iteration 0 of the ants' streams), is the first best and adds Eq. 17's Q / L to its edges at
// once, so the first iteration's ants are drawn to it. False when the stop condition was
// reached meanwhile.
bool Colony::initial_path(RunState& run) {
    const ColonyConfig& cfg = config_;
    Engine& e = *engine_;
    if (cfg.q0_schedule == Q0Schedule::Iaco)
        run.q0 = q0_iaco(1.0, cfg.iterations, cfg.q0_base, cfg.q0_amp, cfg.q0_centre);
    for (int t = 0; t < cfg.ants && !run.have_best; ++t) {
        Ant& a = e.ants[0];
        e.construct(run.seed, 0, t, 0, a, run.q0);
        run.result.stats.ant_steps += static_cast<std::uint64_t>(a.walked);
        if (!a.reached) continue;
        run.add_bounds(a.length, a.turn_units);
        run.take_best(e.dirs_of(a), a.steps, a.length, a.turn_units, 0);
        const double amount = deposit(e.q_eff, a.length);
        std::int32_t cell = e.start;
        for (std::int64_t i = 0; i < run.best.steps; ++i) {
            const int d = run.best.dirs[static_cast<std::size_t>(i)];
            e.set_pheromone_at(cell, d, std::min(cfg.tau_max, e.pheromone_at(cell, d) + amount));
            cell += e.off[static_cast<std::size_t>(d)];
        }
    }
    if (run.stopped()) {
        run.result.stop_reason = run.stop_reason();
        return false;
    }
    return true;
}

// Step (2): every ant of iteration k walks by the transition rule (Eqs. 12 / 28, construct.cpp)
// on the pheromone of the iteration before. Ants are claimed in shrinking ranges (WorkerPool):
// an ant's result depends only on (seed, k, ant) and the read-only pheromone, never on the
// thread that runs it or on the split. With step (3)'s local update each ant walks on the
// pheromone its predecessors of the iteration left, so the ants go one after another on this
// thread. False when the stop condition was reached among the ants.
bool Colony::move_ants(RunState& run) {
    const ColonyConfig& cfg = config_;
    Engine& e = *engine_;
    if (cfg.q0_schedule == Q0Schedule::Iaco)
        run.q0 = q0_iaco(static_cast<double>(run.k), cfg.iterations, cfg.q0_base, cfg.q0_amp,
                         cfg.q0_centre);
    const auto ants = static_cast<std::uint32_t>(cfg.ants);
    if (cfg.local_xi > 0.0) {
        for (std::uint32_t a = 0; a < ants; ++a) {
            Ant& ant = e.ants[a];
            e.construct(run.seed, run.k, static_cast<int>(a), 0, ant, run.q0);
            e.local_update(e.dirs_of(ant), ant.steps);
            if (run.stopped()) {
                run.abort.store(true, std::memory_order_relaxed);
                break;
            }
        }
    } else {
        auto construct_job = [&e, &run](std::uint32_t begin, std::uint32_t end, int t) {
            for (std::uint32_t a = begin; a < end; ++a) {
                if (run.abort.load(std::memory_order_relaxed)) return;
                e.construct(run.seed, run.k, static_cast<int>(a), t, e.ants[a], run.q0);
                // Only the calling thread polls: a user clock need not be thread-safe.
                if (t == 0 && run.stopped()) run.abort.store(true, std::memory_order_relaxed);
            }
        };
        run.pool.run(ants, construct_job);
    }
    if (run.abort.load(std::memory_order_relaxed)) {
        run.result.stop_reason = run.stop_reason();
        return false;
    }
    return true;
}

// Step (4), evaluation: each ant's fitness (Eqs. 22-23; Eqs. 18-19: an ant that missed the goal
// gets the penalty) and the iteration best, reduced in ant order: identical for any thread
// count.
void Colony::evaluate_ants(RunState& run) {
    Engine& e = *engine_;
    IterationOutcome& now = run.now;
    now = IterationOutcome{};
    for (const Ant& a : e.ants) {
        run.result.stats.ant_steps += static_cast<std::uint64_t>(a.walked);
        if (a.dead_end) ++run.result.stats.dead_end_ants;
        if (!a.reached && !a.dead_end) {
            if (a.length > e.max_length) {
                ++run.over_length;
            } else {
                ++run.step_limited;
            }
        }
        if (a.reached) {
            ++now.successes;
            run.add_bounds(a.length, a.turn_units);
        }
    }
    for (std::size_t i = 0; i < e.ants.size(); ++i) {
        const Ant& a = e.ants[i];
        const double f = a.reached ? run.fitness_of(a.length, a.turn_units) : config_.penalty;
        e.fitness[i] = f;
        if (!a.reached) continue;
        now.fitness_sum += f;
        if (now.best < 0 || f < e.fitness[static_cast<std::size_t>(now.best)])
            now.best = static_cast<int>(i);
    }
}

// Step (4), selection: the iteration best (after step (5)) replaces the best so far when its
// fitness is better. The normalisation moves with the bounds: the best so far is re-evaluated
// before the comparison.
void Colony::select_best(RunState& run) {
    Engine& e = *engine_;
    IterationOutcome& now = run.now;
    now.best_so_far_fitness =
        run.have_best ? run.fitness_of(run.best.length, run.best.turn_units) : config_.penalty;
    if (now.best < 0) return;
    const Ant& ib = e.ants[static_cast<std::size_t>(now.best)];
    now.dirs = e.dirs_of(ib);
    now.steps = ib.steps;
    now.length = ib.length;
    now.turn_units = ib.turn_units;
    now.fitness = e.fitness[static_cast<std::size_t>(now.best)];
    if (config_.iteration_smoothing) smooth_iteration_best(run);
    if (!run.have_best || now.fitness < now.best_so_far_fitness) {
        run.take_best(now.dirs, now.steps, now.length, now.turn_units, run.k);
        now.best_so_far_fitness = now.fitness;
    }
}

// Step (5): the iteration best straightened on the grid (straighten.cpp) is the candidate when
// its fitness is better; the ants' own paths still deposit.
void Colony::smooth_iteration_best(RunState& run) {
    const Engine& e = *engine_;
    IterationOutcome& now = run.now;
    run.straight.assign(now.dirs, now.dirs + now.steps);
    if (!e.straighten(run.straight)) return;
    const auto steps = static_cast<std::int64_t>(run.straight.size());
    const double length = e.objective_of(run.straight.data(), steps);  // the cost under costs
    const int units = turn_units_of(e, run.straight.data(), steps);
    // Both paths and the best so far on the bounds that now include the straightened one.
    run.add_bounds(length, units);
    now.fitness = run.fitness_of(now.length, now.turn_units);
    const double fit = run.fitness_of(length, units);
    if (fit < now.fitness) {
        now.dirs = run.straight.data();
        now.steps = steps;
        now.length = length;
        now.turn_units = units;
        now.fitness = fit;
    }
    if (run.have_best)
        now.best_so_far_fitness = run.fitness_of(run.best.length, run.best.turn_units);
}

// Step (3), the global update: the depositors' Q / L on their edges (Eqs. 16-17), then every
// edge evaporates and takes its deposit (Eq. 15, or Eqs. 20-21: pheromone.cpp). What the search
// grew (pheromone rows, paths) counts against the memory limit: a run over it ends with a
// LimitError, at most one iteration's growth past the limit.
void Colony::update_pheromone_globally(RunState& run) {
    Engine& e = *engine_;
    switch (config_.depositors) {
        case Depositors::AllSuccessful:
            for (const Ant& a : e.ants) {
                if (a.reached) e.deposit_path(e.start, e.dirs_of(a), a.steps, a.length);
            }
            break;
        case Depositors::IterationBest:
            if (run.now.best >= 0) {
                const Ant& a = e.ants[static_cast<std::size_t>(run.now.best)];
                e.deposit_path(e.start, e.dirs_of(a), a.steps, a.length);
            }
            break;
        case Depositors::BestSoFar:
            if (run.have_best)
                e.deposit_path(e.start, run.best.dirs.data(), run.best.steps, run.best.length);
            break;
    }
    const auto blocks = static_cast<std::uint32_t>(
        run.threads == 1 ? 1
                         : std::clamp<std::size_t>(
                               e.live.size() / kMinSweepBlock, 1,
                               kSweepBlocksPerThread * static_cast<std::size_t>(run.threads)));
    auto sweep_job = [&e, blocks](std::uint32_t begin, std::uint32_t end, int) {
        const std::size_t size = e.live.size();
        for (std::uint32_t b = begin; b < end; ++b)
            e.live_kept[b] = e.sweep(size * b / blocks, size * (b + 1) / blocks);
    };
    e.live_kept.resize(blocks);
    run.pool.run(blocks, sweep_job);
    e.finish_sweep(blocks);
    if (const double grown = e.growth_bytes(); grown > run.growth_budget) {
        char text[300];
        saco::format_c(text, sizeof text,
                       ": the search grew past the memory limit in iteration %llu (%.1f MiB "
                       "of pheromone rows and ant paths on %.1f MiB of tables; raise the "
                       "max_memory limit, or bound the ants with max_steps)",
                       static_cast<unsigned long long>(run.k), grown / 1048576.0,
                       run.fixed_bytes / 1048576.0);
        throw LimitError(name_ + text);
    }
}

// The iteration's point of the convergence curve (the paper's Figs. 7, 9, 11), and the viewer's
// look every observer->every iterations.
void Colony::record_iteration(RunState& run) {
    const IterationOutcome& now = run.now;
    TracePoint tp;
    tp.iteration = run.k;
    tp.successful_ants = now.successes;
    tp.best_fitness =
        now.best >= 0 ? engine_->fitness[static_cast<std::size_t>(now.best)] : config_.penalty;
    tp.mean_fitness = now.successes > 0 ? now.fitness_sum / now.successes : config_.penalty;
    tp.best_so_far_fitness = now.best_so_far_fitness;
    if (now.best >= 0) tp.best_length = engine_->ants[static_cast<std::size_t>(now.best)].length;
    run.result.trace.push_back(tp);
    run.result.stats.iterations = run.k;
    if (run.observe_every > 0 && run.k % run.observe_every == 0) observe(run, run.k);
}

// Step (6): stop when the best has not changed for K iterations (stagnation), or on the stop
// condition (time budget, cancellation); the loop of run() stops after T.
bool Colony::termination_reached(RunState& run) const {
    if (config_.stagnation > 0 && run.have_best &&
        run.k - run.best_at >= static_cast<std::uint64_t>(config_.stagnation)) {
        run.result.stop_reason = StopReason::Stagnation;
        return true;
    }
    if (run.stopped()) {
        run.result.stop_reason = run.stop_reason();
        return true;
    }
    return false;
}

// Step (6), the end: the best so far is the result, with its Eq. 23 fitness as the cost (the
// further smoothing is the caller's: PlanReport); without one, why no ant reached the goal.
// Under costs the result's cost is the path's cost, as GridSearch reports it (path_cost()).
PlanResult Colony::finish_run(RunState& run) const {
    PlanResult& result = run.result;
    if (run.observe_every > 0 && run.observed != result.stats.iterations)
        observe(run, result.stats.iterations);
    if (run.have_best) {
        result.status = PlanStatus::Solved;
        result.path = engine_->path_cells(run.best.dirs.data(), run.best.steps);
        result.cost = engine_->costed ? run.best.length
                                      : run.fitness_of(run.best.length, run.best.turn_units);
        result.stats.best_found_at_iteration = run.best_at;
    } else {
        result.diagnosis = diagnose(result, run.over_length, run.step_limited);
    }
    return finished(std::move(result), run.t0);
}

void Colony::observe(RunState& run, std::uint64_t iteration) const {
    const Engine& e = *engine_;
    std::vector<Cell> path;
    if (run.have_best) path = e.path_cells(run.best.dirs.data(), run.best.steps);
    IterationView view;
    view.iteration = iteration;
    view.best_path = &path;
    view.best_length = run.have_best ? run.best.length : std::numeric_limits<double>::infinity();
    view.pheromone = [&e](Cell c) { return e.cell_pheromone(e.pg.index(c)); };
    run.observer->on_iteration(view);
    run.observed = iteration;
}

ColonyPlanner::ColonyPlanner(std::string name, ColonyConfig config, bool cost_aware)
    : name_(name), cost_aware_(cost_aware), colony_(config, std::move(name)) {}

// The memory one run takes before its first ant, from the tables as engine.hpp lays them out
// (docs/performance.md lists them per cell). Per padded cell: the free byte, the move mask, the
// row index, one taboo stamp per thread, and the preparation's temporaries (a BFS, or the two
// Dijkstra fields and their buckets; pruning; pocket refusals). Per free cell at most one row:
// 8 float weights, its cell, its explicit index (a corridor holds fewer). Per thread the arena's
// room for one longest path (1 byte a move); per ant its record and fitness; the trace.
// What grows with the search (explicit rows, the ants' paths) is checked as it grows
// (growth_bytes, Colony::run).
double colony_memory_bytes(const ColonyConfig& config, const Grid& grid, int threads, bool costed) {
    return colony_memory_bytes(config, grid.width(), grid.height(),
                               grid.size() - grid.blocked_count(), threads, costed);
}

double colony_memory_bytes(const ColonyConfig& config, std::int64_t width, std::int64_t height,
                           std::int64_t free_count, int threads, bool costed) {
    const double cells = static_cast<double>(width) * static_cast<double>(height);
    const double free_cells = static_cast<double>(free_count);
    const double padded = (static_cast<double>(width) + 2.0) * (static_cast<double>(height) + 2.0);
    const bool field = config.corridor >= 0.0 ||
                       (config.goal_distance == GoalDistance::Field && config.lambda > 0.0);
    // Under costs the fields come from Engine::costed_field: a double label, a heap place and a
    // heap entry per cell, and the cost byte.
    const double dijkstra = 4.0 + (config.corridor >= 0.0 ? 4.0 : 0.0)  // the fields
                            + (costed ? 8.0 + 4.0 + 4.0 + 1.0
                                      : saco::detail::BucketDijkstra<float>::kBytesPerCell * 2.0);
    const double bfs = 1.0 + 4.0 + (costed ? 1.0 : 0.0);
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
                     int threads, const ResourceLimits& limits, bool costed) {
    check_shape_resources(planner, config, grid.width(), grid.height(), limits);
    const int t = std::clamp(threads, 1, std::min(kMaxThreads, config.ants));
    const double bytes = colony_memory_bytes(config, grid, t, costed);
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
    check_resources(name_, colony_.config(), problem.grid, context.threads, context.limits,
                    weighs_costs(problem));
}

std::vector<double> ColonyPlanner::cell_pheromone(const Grid& grid) const {
    std::vector<double> out(static_cast<std::size_t>(grid.size()),
                            std::numeric_limits<double>::quiet_NaN());
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        for (std::int32_t x = 0; x < grid.width(); ++x) {
            const Cell c{x, y};
            if (!grid.is_free(c)) continue;
            out[static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width()) +
                static_cast<std::size_t>(x)] = colony_.cell_pheromone(c);
        }
    }
    return out;
}

PlanResult ColonyPlanner::plan(const Problem& problem, const PlanContext& context) {
    check_cost_support(name(), cost_aware_, problem.cost_travel_multiplier);
    check_limits(problem, context);
    return colony_.run(problem, context);
}

}  // namespace saco::aco
