// plan_on_map measures the phases around the planner (stats.load_ms, smooth_ms, metrics_ms) and
// computes the clearance of the path's cells alone, with the figures of a whole-map field.

#include <gtest/gtest.h>

#include "saco/map/far_apart.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"
#include "saco/setup/planning_map.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

void expect_same_clearance(const std::optional<PathMetrics>& got,
                           const std::optional<PathMetrics>& want) {
    ASSERT_TRUE(got && want);
    // Bit for bit: both read the same exact squared distances.
    EXPECT_EQ(got->min_clearance, want->min_clearance);
    EXPECT_EQ(got->mean_clearance, want->mean_clearance);
    EXPECT_EQ(got->near_length, want->near_length);
    EXPECT_EQ(got->near_distance, want->near_distance);
}

TEST(PlanPhases, TheMetricsOfThePathsCellsEqualTheWholeFields) {
    for (const char* file : {"synthetic/office.yaml", "ros/depot.yaml", "movingai/arena2.map"}) {
        PlanningMapOptions options;
        options.inflate = 2.0;
        const PlanningMap map = load_planning_map(test::map_path(file), options);
        EXPECT_GE(map.load_ms, 0.0);
        const DistanceField field(map.original);
        auto astar = make_planner("astar");
        for (const SampledProblem& q : far_apart_problems(map.grid, {}, 4, 3)) {
            const Problem problem{map.grid, q.start, q.goal};
            for (const SmoothMode mode : {SmoothMode::None, SmoothMode::Prune, SmoothMode::Curve}) {
                const PlanReport report = plan_on_map(map, *astar, problem, {}, mode);
                ASSERT_TRUE(report.result.solved()) << file;
                RunOptions whole;
                whole.smoothing = mode;
                whole.clearance = &field;
                whole.keep = {&map.original, map.inflate};
                whole.near_distance = near_distance_cells(map);
                const PlanReport oracle = run_planner(*astar, problem, {}, whole);
                expect_same_clearance(report.metrics, oracle.metrics);
                if (mode != SmoothMode::None)
                    expect_same_clearance(report.smoothed_metrics, oracle.smoothed_metrics);
                const SearchStats& s = report.result.stats;
                EXPECT_EQ(s.load_ms, map.load_ms);
                EXPECT_GE(s.metrics_ms, 0.0);
                EXPECT_GE(s.smooth_ms, 0.0);
                if (mode == SmoothMode::None) {
                    EXPECT_EQ(s.smooth_ms, 0.0);
                }
            }
        }
    }
}

TEST(PlanPhases, AMapWithoutObstaclesHasNoClearance) {
    PlanningMap map;
    map.original = map.grid = Grid(30, 20);
    auto astar = make_planner("astar");
    const Problem problem{map.grid, {0, 0}, {29, 19}};
    const PlanReport report = plan_on_map(map, *astar, problem, {}, SmoothMode::Prune);
    ASSERT_TRUE(report.result.solved());
    EXPECT_FALSE(report.metrics->min_clearance);
    EXPECT_FALSE(report.metrics->mean_clearance);
    EXPECT_FALSE(report.smoothed_metrics->min_clearance);
}

}  // namespace
}  // namespace saco
