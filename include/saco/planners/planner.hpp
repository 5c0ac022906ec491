#pragma once

#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/planners/plan_result.hpp"

namespace saco {

/// Working memory a planner may take for one plan() call, estimated before it allocates.
inline constexpr std::int64_t kDefaultMaxPlannerMemory = std::int64_t{4} << 30;  // 4 GiB
/// Colony planners: the cap on ants x iterations x map cells (an upper bound on their work).
inline constexpr double kDefaultMaxWork = 1e12;

/// Caps every planner checks before it allocates or starts; exceeding one is a LimitError that
/// names the figures, never an exhausted machine.
struct ResourceLimits {
    std::int64_t max_memory_bytes = kDefaultMaxPlannerMemory;
    double max_work = kDefaultMaxWork;
};

/// A look at a colony run between two iterations (the viewer's trace); valid during the call.
struct IterationView {
    std::uint64_t iteration = 0;                   ///< iterations done (0: the initial path only)
    const std::vector<Cell>* best_path = nullptr;  ///< best so far; empty when none yet
    double best_length = 0.0;                      ///< its length in cells; infinity when none
    /// The pheromone at a cell of the grid: the largest on its legal outgoing edges, 0 for a
    /// cell without a legal move (aco::Colony::cell_pheromone, as Planner::cell_pheromone).
    std::function<double(Cell)> pheromone;
};

/// Called by the colony planners after every `every`-th iteration and after the last one (not
/// when the run ends before its first iteration: endpoints, start = goal, no path, set-up cut
/// short). It only reads: a run gives the same result with or without it. Other planners
/// ignore it.
struct IterationObserver {
    std::uint64_t every = 1;
    std::function<void(const IterationView&)> on_iteration;
};

/// Run settings that vary from run to run of one configured planner.
struct PlanContext {
    std::uint64_t seed = 1;
    int threads = 1;  ///< worker threads for planners that parallelise; results never depend on it
    const StopCondition* stop = nullptr;  ///< null = no time budget, no cancellation
    ResourceLimits limits;
    const IterationObserver* observer = nullptr;  ///< null = none
    /// The caller plans many queries on one map with one planner object (`saco scen`, bench, a
    /// Python Map, the server's cached maps): a planner may build per-map tables on the first
    /// query and reuse them while the grid is unchanged (jps: its jump distances), reported in
    /// SearchStats::precompute_ms apart from runtime_ms and counted in memory_estimate. Off for a
    /// one-shot plan, which would not repay them. Paths never depend on it.
    bool warm = false;
};

/// What a planner's working-memory estimate depends on besides its configuration and the
/// context: the map's size and the query's motion model and constraints.
struct PlanShape {
    std::int64_t width = 0;
    std::int64_t height = 0;
    /// A lower bound on the free cells (colony planners' rows grow with them): the map's count
    /// once it is read, 0 before (checking a map's size from its header).
    std::int64_t free_cells = 0;
    MotionModel motion{};
    Constraints constraints{};
};

/// The shape of `problem`: its grid's size, its motion and constraints; with count_free, its
/// free cells (counting takes a pass over the grid), else 0.
PlanShape plan_shape(const Problem& problem, bool count_free = false);

/// The one interface of every planner. A planner object may keep scratch memory between calls
/// (so repeated queries on one map allocate nothing), hence plan() is not const and one object
/// must not be used from two threads at once.
class Planner {
  public:
    virtual ~Planner() = default;
    virtual std::string_view name() const = 0;
    virtual PlanResult plan(const Problem& problem, const PlanContext& context) = 0;
    /// LimitError when plan(problem, context) would exceed context.limits (its working-memory
    /// estimate, and for colony planners their work), so a caller can refuse a batch of runs
    /// before the first one starts. plan() makes the same check before it allocates.
    virtual void check_limits(const Problem& problem, const PlanContext& context) const = 0;
    /// The working-memory estimate check_limits compares with the limit, in bytes, for a map of
    /// `shape` (so a caller can check it from a map's header, before the map is read). Grows
    /// with the width, the height and the free cells.
    virtual double memory_estimate(const PlanShape& shape, const PlanContext& context) const = 0;
    /// LimitError when a map of `shape` alone exceeds context.limits in what the planner bounds
    /// besides memory (colony planners: their work, the engine's index range), so the map
    /// readers can refuse it from the header, before decoding. None by default.
    virtual void check_shape(const PlanShape& shape, const PlanContext& context) const {
        (void)shape;
        (void)context;
    }
    /// After plan() on `grid`, for a planner whose traits declare a pheromone field: the
    /// pheromone at each cell (row-major; as IterationView::pheromone: the largest on the cell's
    /// legal outgoing edges, 0 for a free cell without one), NaN at blocked cells. Empty for
    /// every other planner.
    virtual std::vector<double> cell_pheromone(const Grid& grid) const {
        (void)grid;
        return {};
    }
};

/// A memory limit given in MiB (the CLI's --max-memory, a request's max_memory) in bytes; from
/// 2^42 MiB on, no limit.
std::int64_t memory_limit_bytes(double mib);

/// InvalidStart / InvalidGoal when the endpoint is outside the map, blocked or (with a cost layer)
/// of cost 253 or 254; Solved otherwise.
PlanStatus check_endpoints(const Problem& problem);

/// The opening of every plan(): `result` gets the run's seed and the endpoints' status
/// (check_endpoints). False when an endpoint is outside the map or blocked: plan() then returns
/// `result` as it is.
bool open_plan(const Problem& problem, const PlanContext& context, PlanResult& result);

/// The result of a run whose stop condition was reached in its set-up, before the search:
/// not_found, stop_reason time_budget or cancelled, runtime since `t0` (steady_seconds()).
PlanResult stopped_in_setup(PlanResult result, const PlanContext& context, double t0);

/// LimitError when `bytes` (a planner's estimate of its working memory) exceeds the limit.
void check_memory(std::string_view planner, double bytes, const ResourceLimits& limits);

}  // namespace saco
