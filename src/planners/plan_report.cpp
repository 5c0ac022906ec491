#include "saco/planners/plan_report.hpp"

namespace saco {

PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       SmoothMode smoothing, const DistanceField* clearance) {
    PlanReport report;
    report.result = planner.plan(problem, context);
    report.smoothing = smoothing;
    if (!report.result.solved()) return report;
    report.metrics = compute_metrics(std::span<const Cell>(report.result.path), clearance);
    if (problem.costs != nullptr)
        report.metrics->path_cost = path_cost(std::span<const Cell>(report.result.path),
                                              *problem.costs, problem.cost_travel_multiplier);
    if (smoothing != SmoothMode::None) {
        report.waypoints = smooth(problem, report.result.path, smoothing);
        report.smoothed_metrics =
            compute_metrics(std::span<const Point>(report.waypoints), clearance);
    }
    return report;
}

}  // namespace saco
