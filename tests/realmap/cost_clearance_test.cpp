// Graded safety on the Navigation2 sample maps (label `realmap`): with nav2_bringup's inflation
// (robot_radius 0.22, inflation_radius 0.70, cost_scaling_factor 3.0), cost-aware astar keeps at
// least the binary path's minimum clearance on every query and a larger mean clearance over
// the queries, for a few per cent of length. The binary path is W = 0 on the same map: bit for
// bit saco's binary planning. Queries: far-apart problems of seed 4 (no tuning used them).

#include <gtest/gtest.h>

#include <cstdio>

#include "saco/map/far_apart.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/planning_map.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

struct Figures {
    int queries = 0;
    int min_kept = 0;   ///< queries whose min clearance is at least the binary path's
    int mean_kept = 0;  ///< the same for the mean clearance
    double binary_mean = 0.0, costed_mean = 0.0;  ///< mean clearances, summed over queries
    double length_ratio = 0.0;                    ///< costed / binary length, summed
};

Figures measure(const std::string& file, double w, int count) {
    PlanningMapOptions options;
    options.robot_radius = 0.22;
    options.cost_inflation = CostInflation{0.70, 3.0, 0.0, 0.0};
    const PlanningMap map = load_planning_map(test::map_path(file), options);
    EXPECT_FALSE(map.costs.empty());
    RunOptions run;
    run.clearance_from = &map.original;
    run.near_distance = near_distance_cells(map);
    Figures f;
    auto astar = make_planner("astar");
    for (const SampledProblem& q : far_apart_problems(map.grid, {}, count, 4)) {
        Problem binary{map.grid, q.start, q.goal};
        binary.costs = &map.costs;
        Problem costed = binary;
        costed.cost_travel_multiplier = w;
        const PlanReport b = run_planner(*astar, binary, {}, run);
        const PlanReport c = run_planner(*astar, costed, {}, run);
        EXPECT_TRUE(b.result.solved() && c.result.solved()) << file;
        if (!b.metrics || !c.metrics) continue;
        ++f.queries;
        f.min_kept += *c.metrics->min_clearance >= *b.metrics->min_clearance ? 1 : 0;
        f.mean_kept += *c.metrics->mean_clearance >= *b.metrics->mean_clearance ? 1 : 0;
        f.binary_mean += *b.metrics->mean_clearance;
        f.costed_mean += *c.metrics->mean_clearance;
        f.length_ratio += c.metrics->length / b.metrics->length;
    }
    std::printf(
        "%s W %g: %d queries, min clearance kept %d, mean kept %d, mean clearance %.3f -> "
        "%.3f cells, length x %.4f\n",
        file.c_str(), w, f.queries, f.min_kept, f.mean_kept, f.binary_mean / f.queries,
        f.costed_mean / f.queries, f.length_ratio / f.queries);
    return f;
}

class CostClearance : public ::testing::TestWithParam<std::string> {};

TEST_P(CostClearance, CostAwareAstarKeepsTheBinaryPathsClearance) {
    for (const double w : {1.0, 2.0}) {  // Smac 2D's code default and its README's trade-off
        const Figures f = measure(GetParam(), w, 12);
        ASSERT_EQ(f.queries, 12);
        EXPECT_EQ(f.min_kept, f.queries) << "W " << w;
        EXPECT_GE(f.mean_kept, f.queries * 3 / 4) << "W " << w;
        EXPECT_GT(f.costed_mean, f.binary_mean) << "W " << w;
        EXPECT_LE(f.length_ratio / f.queries, 1.10) << "W " << w;
    }
}

std::string map_name(const ::testing::TestParamInfo<std::string>& p) {
    return p.param == "ros/depot.yaml" ? "depot" : "tb3_sandbox";
}

INSTANTIATE_TEST_SUITE_P(Nav2, CostClearance,
                         ::testing::Values("ros/depot.yaml", "ros/tb3_sandbox.yaml"), map_name);

}  // namespace
}  // namespace saco
