#include "saco/planners/plan_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "saco/core/stop_condition.hpp"

namespace saco {
namespace {

/// A run whose endpoint cannot leave the margin: no path, with why, and the endpoint's escape
/// without a route.
void no_way_out(const PlanContext& context, bool goal, PlanReport& report) {
    PlanResult& r = report.result;
    r = PlanResult{};
    r.status = PlanStatus::NoPath;
    r.stop_reason = StopReason::Completed;
    r.seed = context.seed;
    r.diagnosis = std::string(goal ? "the goal " : "the start ") + std::string(kNoWayOut);
    report.escapes = {EndpointEscape{goal, EscapeRoute{}, false}};
}

/// Plans between the exits of the endpoints inside the margin and joins the routes to the
/// planned path (see run_planner). False when neither endpoint is inside the margin, or one is
/// invalid anyway (outside the map, on an obstacle): the planner then runs as always.
bool plan_with_escapes(Planner& planner, const Problem& problem, const PlanContext& context,
                       const RunOptions& options, PlanReport& report) {
    const Grid& read = *options.escape_through;
    const Grid& grid = problem.grid;
    const CostLayer* costs = problem.costs;
    // A lethal cell of a cost layer is an obstacle even where the map as read is free there
    // (a costmap beside the map): it is never escaped from nor through.
    const auto lethal = [costs](Cell c) {
        return costs != nullptr && costs->in_bounds(c) && costs->at(c) == kLethalCost;
    };
    const auto in_margin = [&](Cell c) {
        return grid.in_bounds(c) && read.in_bounds(c) && !grid.is_free(c) && read.is_free(c) &&
               !lethal(c);
    };
    // With a weighed cost layer the way out is the cheapest by the planners' own objective
    // (Smac 2D's length x (1 + W cost / 252)), so the inscribed cells are left soonest.
    const bool weighed = weighs_costs(problem);
    EscapeMoveCost move_cost = options.escape_cost;
    if (!move_cost && weighed) {
        move_cost = [costs, w = problem.cost_travel_multiplier](Cell, Cell to, double length) {
            const std::uint8_t c = costs->at(to);
            return c == kLethalCost ? std::numeric_limits<double>::infinity()
                                    : length * cost_travel_factor(c, w);
        };
    } else if (!move_cost && costs != nullptr) {
        move_cost = [costs](Cell, Cell to, double length) {
            return costs->at(to) == kLethalCost ? std::numeric_limits<double>::infinity() : length;
        };
    }
    // The planners' cost of a route: its objective when costs are weighed, else its length.
    const auto route_cost = [weighed](const EscapeRoute& e) { return weighed ? e.cost : e.length; };
    const bool start_in = in_margin(problem.start), goal_in = in_margin(problem.goal);
    if (!start_in && !goal_in) return false;
    if ((!start_in && !grid.is_free(problem.start)) || (!goal_in && !grid.is_free(problem.goal)))
        return false;
    EscapeRoute out, in;
    if (start_in) {
        out = escape_route(read, grid, problem.start, problem.motion, move_cost,
                           goal_in ? std::optional<Cell>(problem.goal) : std::nullopt, false);
        if (!out.found()) {
            no_way_out(context, false, report);
            return true;
        }
        if (out.exit(false) == problem.goal) {
            // Both in one part of the margin, the goal nearer than its edge: the route is the
            // path.
            PlanResult& r = report.result;
            r.status = PlanStatus::Solved;
            r.stop_reason = StopReason::Completed;
            r.seed = context.seed;
            r.path = out.cells;
            r.cost = route_cost(out);
            report.escapes.push_back({false, std::move(out), true});
            return true;
        }
        report.escapes.push_back({false, out, false});
    }
    if (goal_in) {
        in = escape_route(read, grid, problem.goal, problem.motion, move_cost, std::nullopt, true);
        if (!in.found()) {
            no_way_out(context, true, report);
            return true;
        }
        report.escapes.push_back({true, in, false});
    }
    Constraints limits = problem.constraints;
    if (std::isfinite(limits.max_length))
        limits.max_length = std::max(0.0, limits.max_length - out.length - in.length);
    Problem part{grid, start_in ? out.exit(false) : problem.start,
                 goal_in ? in.exit(true) : problem.goal, problem.motion, limits};
    part.costs = problem.costs;
    part.cost_travel_multiplier = problem.cost_travel_multiplier;
    report.result = planner.plan(part, context);
    PlanResult& r = report.result;
    if (!r.solved()) return true;
    std::vector<Cell> path;
    path.reserve(out.cells.size() + r.path.size() + in.cells.size());
    if (start_in) path.insert(path.end(), out.cells.begin(), out.cells.end() - 1);
    path.insert(path.end(), r.path.begin(), r.path.end());
    if (goal_in) path.insert(path.end(), in.cells.begin() + 1, in.cells.end());
    r.path = std::move(path);
    r.cost += route_cost(out) + route_cost(in);
    return true;
}

}  // namespace

PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       SmoothMode smoothing, const DistanceField* clearance) {
    RunOptions options;
    options.smoothing = smoothing;
    options.clearance = clearance;
    return run_planner(planner, problem, context, options);
}

PlanReport run_planner(Planner& planner, const Problem& problem, const PlanContext& context,
                       const RunOptions& options) {
    PlanReport report;
    report.smoothing = options.smoothing;
    if (options.escape_through == nullptr ||
        !plan_with_escapes(planner, problem, context, options, report))
        report.result = planner.plan(problem, context);
    if (!report.result.solved()) return report;
    SearchStats& stats = report.result.stats;
    // One memo for both paths: the smoothed path runs through many of the raw path's cells.
    std::optional<LocalClearance> local;
    ClearanceSource clearance = options.clearance;
    if (options.clearance == nullptr && options.clearance_from != nullptr)
        clearance = &local.emplace(*options.clearance_from);
    double t0 = steady_seconds();
    report.metrics = compute_metrics(std::span<const Cell>(report.result.path), clearance,
                                     options.near_distance);
    if (problem.costs != nullptr)
        report.metrics->path_cost = path_cost(std::span<const Cell>(report.result.path),
                                              *problem.costs, problem.cost_travel_multiplier);
    double t1 = steady_seconds();
    stats.metrics_ms = (t1 - t0) * 1e3;
    if (options.smoothing != SmoothMode::None) {
        report.waypoints = smooth(problem, report.result.path, options.smoothing, {}, options.keep);
        t0 = steady_seconds();
        stats.smooth_ms = (t0 - t1) * 1e3;
        report.smoothed_metrics = compute_metrics(std::span<const Point>(report.waypoints),
                                                  clearance, options.near_distance);
        stats.metrics_ms += (steady_seconds() - t0) * 1e3;
    }
    return report;
}

}  // namespace saco
