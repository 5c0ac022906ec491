#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/enum_names.hpp"

namespace saco {

enum class PlanStatus {
    Solved,        ///< a path from start to goal
    NoPath,        ///< proven: the goal is unreachable (complete planners only)
    NotFound,      ///< no path found within the limits (stochastic planners, expired budgets)
    InvalidStart,  ///< start outside the map or blocked
    InvalidGoal,   ///< goal outside the map or blocked
};

enum class StopReason {
    Completed,       ///< the search ran to its natural end
    IterationLimit,  ///< T iterations done
    Stagnation,      ///< best unchanged for K iterations
    TimeBudget,
    Cancelled,
};

inline constexpr EnumNames<PlanStatus, 5> kPlanStatusNames = {{
    {PlanStatus::Solved, "solved"},
    {PlanStatus::NoPath, "no_path"},
    {PlanStatus::NotFound, "not_found"},
    {PlanStatus::InvalidStart, "invalid_start"},
    {PlanStatus::InvalidGoal, "invalid_goal"},
}};

inline constexpr EnumNames<StopReason, 5> kStopReasonNames = {{
    {StopReason::Completed, "completed"},
    {StopReason::IterationLimit, "iteration_limit"},
    {StopReason::Stagnation, "stagnation"},
    {StopReason::TimeBudget, "time_budget"},
    {StopReason::Cancelled, "cancelled"},
}};

std::string_view to_string(PlanStatus status);
std::string_view to_string(StopReason reason);

struct SearchStats {
    double runtime_ms = 0.0;
    double setup_ms = 0.0;  ///< part of runtime_ms spent on per-query tables before the search
                            ///< (0 for a query that built none: jps on a warm map)
    /// Outside runtime_ms, the phases around the planner (docs/performance.md, "Where a query's
    /// time goes"): reading and preparing the map (load_planning_map: the read, the inflation,
    /// the cost layer; for a map loaded once and reused, that one load's time), ...
    double load_ms = 0.0;
    /// ... smoothing the path (prune or curve; 0 without smoothing) ...
    double smooth_ms = 0.0;
    /// ... and the metrics of the raw and the smoothed path (their clearance included).
    double metrics_ms = 0.0;
    /// Time spent building per-map tables that later queries on the map reuse (a warm map,
    /// PlanContext::warm: jps's jump distances), NOT part of runtime_ms; 0 when none was built.
    double precompute_ms = 0.0;
    std::uint64_t precompute_bytes = 0;  ///< the size of those tables, 0 when none was built
    std::uint64_t region_cells = 0;  ///< cells the search may use (colony: the corridor), 0 = n/a
    std::uint64_t expansions = 0;    ///< nodes expanded (graph search) or cells entered (ants)
    std::uint64_t generated = 0;     ///< successors pushed to the open list
    std::uint64_t iterations = 0;    ///< colony iterations (0 for graph search)
    std::uint64_t ant_steps = 0;     ///< moves made by all ants
    std::uint64_t dead_end_ants = 0;
    std::optional<std::uint64_t> best_found_at_iteration;
};

/// One point of the convergence trace of an iterative planner.
struct TracePoint {
    std::uint64_t iteration = 0;
    double best_fitness = 0.0;  ///< best of this iteration
    double mean_fitness = 0.0;
    double best_so_far_fitness = 0.0;
    std::optional<double>
        best_length;  ///< best path length of this iteration, if any ant succeeded
    std::uint32_t successful_ants = 0;
};

/// What every planner returns. Metrics are not here: they are computed outside the planners,
/// the same way for all of them (saco/metrics/path_metrics.hpp).
struct PlanResult {
    PlanStatus status = PlanStatus::NotFound;
    StopReason stop_reason = StopReason::Completed;
    std::vector<Cell> path;  ///< grid path start..goal, empty unless Solved
    double cost = 0.0;       ///< the planner's own objective value for `path`
    SearchStats stats;
    std::vector<TracePoint> trace;
    std::uint64_t seed = 0;
    /// When no path was found: why, and what would help (empty otherwise).
    std::string diagnosis;

    bool solved() const { return status == PlanStatus::Solved; }
};

}  // namespace saco
