#pragma once
// A planner run with everything measured outside the planner: metrics of the raw grid path and
// of the smoothed waypoints, computed the same way for every planner so comparisons are fair.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/map/distance_field.hpp"
#include "saco/map/escape.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/planner.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {

/// The end of run_planner's no_path diagnosis for an endpoint inside the margin that cannot
/// leave it ("the start " + this).
inline constexpr std::string_view kNoWayOut =
    "is inside the inflation margin of an obstacle and no route through cells free in the map "
    "as read leaves the margin";

/// How an endpoint inside the inflation margin left it (run_planner with escape_through).
struct EndpointEscape {
    bool goal = false;  ///< false: the start's way out; true: the goal's way in
    /// In the direction of travel (EscapeRoute); empty: there is no way out (no_path).
    EscapeRoute route;
    /// The route runs from the start to the goal within the margin: the planner did not run.
    bool direct = false;
};

struct PlanReport {
    PlanResult result;
    std::optional<PathMetrics> metrics;  ///< of the raw grid path, when solved
    SmoothMode smoothing = SmoothMode::None;
    std::vector<Point> waypoints;                 ///< smoothed path (empty for SmoothMode::None)
    std::optional<PathMetrics> smoothed_metrics;  ///< of `waypoints`
    /// The endpoints that left the margin, start first (empty: none did).
    std::vector<EndpointEscape> escapes;
    /// What the caller should tell the user about this run (e.g. an escape), in its own words.
    std::vector<std::string> warnings;
};

/// What run_planner does around the planner.
struct RunOptions {
    SmoothMode smoothing = SmoothMode::None;
    /// The field min_clearance is read from; null: `clearance_from`'s, else no clearance figure.
    const DistanceField* clearance = nullptr;
    /// The obstacles (the map as read) whose clearance the metrics compute for the path's cells
    /// only (LocalClearance, the same values as a DistanceField of them), when `clearance` is
    /// null; null: no clearance figure.
    const Grid* clearance_from = nullptr;
    /// The clearance the smoothing keeps (the map as read and the margin; KeepClearance).
    KeepClearance keep;
    /// The map as read (before inflation). Given: a start or goal that is free in it but
    /// blocked in problem.grid (inside the margin) leaves the margin by escape_route (the
    /// cheapest way out through its free cells), the planner plans between the routes' exits,
    /// and the path is the routes and the planned path joined. Null: such an endpoint is
    /// invalid (invalid_start / invalid_goal), as it always was.
    const Grid* escape_through = nullptr;
    /// The cost of an escape's moves (empty: their length, or the cost layer's objective).
    EscapeMoveCost escape_cost;
    /// The metrics' near_distance, cells (0: no near_length).
    double near_distance = 0.0;
};

/// Runs `planner` on `problem`, then smooths (steps 5-6 of the paper's procedure, for every
/// planner alike) and measures. `clearance` is the field min_clearance is read from; it may be
/// null (no clearance figure).
PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       SmoothMode smoothing, const DistanceField* clearance);

/// The same with `options`. With an escape (options.escape_through), the result's path begins
/// at problem.start and ends at problem.goal; its cost is the planner's cost of its part plus
/// the routes' lengths; the metrics and the smoothing are of the whole path (the routes' steps
/// are kept as they are: their cells are blocked in problem.grid); max_length applies to the
/// whole path (the planner gets what the routes leave of it); the turn limit applies within the
/// planner's part. When the start's route reaches the goal inside the margin, that route is
/// the path and the planner does not run. An endpoint whose margin has no way out gives
/// no_path with a diagnosis saying so.
PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       const RunOptions& options);

}  // namespace saco
