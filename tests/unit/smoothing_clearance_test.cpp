// The robot radius kept after smoothing: with a `centre` inflation a shortcut through free cells
// can pass closer to an obstacle than the margin at the cells' corners; the smoothing keeps the
// margin in exact distance (KeepClearance), in map units against the radius.

#include <gtest/gtest.h>

#include <cstdio>

#include "saco/map/segment_clearance.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/planning_map.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

/// The exact distance of `points` to the obstacles of the map as read, in map units.
double clearance_m(const PlanningMap& map, const std::vector<Point>& points) {
    return polyline_obstacle_distance(map.original, points, 1e9) * map.frame.resolution;
}

// The office floor with nav2_bringup's robot_radius 0.22 m (4.4 cells at 0.05 m) and the
// costmap convention (`centre`): astar's pruned and curved paths came within 0.2096 m of a wall.
TEST(SmoothingClearance, TheOfficeKeepsTheRobotRadius) {
    PlanningMapOptions options;
    options.robot_radius = 0.22;
    options.rule = InflationRule::Centre;
    const PlanningMap map = load_planning_map(test::map_path("synthetic/office.yaml"), options);
    const double radius = 0.22;
    auto astar = make_planner("astar");
    struct Query {
        Cell start, goal;
    };
    // Queries across the office's main corridor network.
    const Query queries[] = {
        {{481, 938}, {1062, 166}}, {{821, 216}, {841, 721}}, {{904, 643}, {461, 935}},
        {{228, 967}, {617, 269}},  {{200, 554}, {812, 761}},
    };
    double worst_before = 1e9;
    for (const Query& q : queries) {
        const Problem p{map.grid, q.start, q.goal};
        for (const SmoothMode mode : {SmoothMode::Prune, SmoothMode::Curve}) {
            RunOptions before;
            before.smoothing = mode;
            before.clearance_from = &map.original;
            RunOptions now = before;
            now.keep = {&map.original, map.inflate};
            const PlanReport old_report = run_planner(*astar, p, {}, before);
            const PlanReport report = run_planner(*astar, p, {}, now);
            ASSERT_TRUE(report.result.solved()) << to_string(q.start);
            const double raw = clearance_m(map, to_points(report.result.path));
            const double smoothed = clearance_m(map, report.waypoints);
            worst_before = std::min(worst_before, clearance_m(map, old_report.waypoints));
            // The raw path's cells are free: their centres are more than the radius away, and
            // its steps keep it (no corner cutting).
            EXPECT_GE(raw, radius - 1e-9);
            EXPECT_GE(smoothed, radius - 1e-9)
                << to_string(q.start) << " -> " << to_string(q.goal) << " " << to_string(mode);
            // The cell-centre figure of the metrics stays at least the radius too.
            ASSERT_TRUE(report.smoothed_metrics && report.smoothed_metrics->min_clearance);
            EXPECT_GE(*report.smoothed_metrics->min_clearance * map.frame.resolution, radius);
            // Still a smoothing: never longer than the raw path.
            EXPECT_LE(report.smoothed_metrics->length, report.metrics->length + 1e-9);
        }
    }
    // Without the check the same paths come closer than the radius (what the issue saw).
    std::printf("  closest approach without the exact check: %.4f m\n", worst_before);
    EXPECT_LT(worst_before, radius - 0.005);
}

}  // namespace
}  // namespace saco
