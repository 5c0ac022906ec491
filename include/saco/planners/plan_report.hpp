#pragma once
// A planner run with everything measured outside the planner: metrics of the raw grid path and
// of the smoothed waypoints, computed the same way for every planner so comparisons are fair.

#include <optional>
#include <vector>

#include "saco/map/distance_field.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/planner.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {

struct PlanReport {
    PlanResult result;
    std::optional<PathMetrics> metrics;  ///< of the raw grid path, when solved
    SmoothMode smoothing = SmoothMode::None;
    std::vector<Point> waypoints;                 ///< smoothed path (empty for SmoothMode::None)
    std::optional<PathMetrics> smoothed_metrics;  ///< of `waypoints`
};

/// Runs `planner` on `problem`, then smooths (steps 5-6 of the paper's procedure, for every
/// planner alike) and measures. `clearance` is the field min_clearance is read from; it may be
/// null (no clearance figure).
PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       SmoothMode smoothing, const DistanceField* clearance);

}  // namespace saco
