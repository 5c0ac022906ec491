// jps on a warm map: when its table of jump distances is built, reused, rebuilt and counted.

#include <gtest/gtest.h>

#include <atomic>

#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

PlanContext warm_context() {
    PlanContext c;
    c.warm = true;
    return c;
}

Grid open_grid(int w, int h) { return Grid(w, h); }

TEST(JpsWarm, OneShotPlansBuildNoTable) {
    auto jps = make_planner("jps");
    const Grid g = test::random_grid(40, 30, 0.2, 7);
    for (int i = 0; i < 3; ++i) {
        const Problem p{g, {0, 0}, {39, 29}, MotionModel{}};
        const PlanResult r = jps->plan(p, {});
        EXPECT_EQ(r.stats.precompute_bytes, 0u);
        EXPECT_EQ(r.stats.precompute_ms, 0.0);
    }
}

TEST(JpsWarm, TableBuiltOnceAndRebuiltWhenTheGridChanges) {
    auto jps = make_planner("jps");
    Grid g = open_grid(30, 20);
    const Problem p{g, {0, 10}, {29, 10}, MotionModel{}};
    const PlanResult first = jps->plan(p, warm_context());
    ASSERT_TRUE(first.solved());
    EXPECT_EQ(first.stats.precompute_bytes, 32u * 22u * 8u * 2u);  // padded cells x 8 x 2 bytes
    EXPECT_GE(first.stats.precompute_ms, 0.0);
    EXPECT_NEAR(first.cost, 29.0, 1e-9);
    const PlanResult again = jps->plan(p, warm_context());
    EXPECT_EQ(again.stats.precompute_bytes, 0u);
    EXPECT_EQ(again.path, first.path);

    // A wall across the straight line: a stale table would still jump along it.
    for (int y = 0; y < 19; ++y) g.set_blocked({15, y});
    const Problem changed{g, {0, 10}, {29, 10}, MotionModel{}};
    const PlanResult after = jps->plan(changed, warm_context());
    ASSERT_TRUE(after.solved());
    EXPECT_GT(after.stats.precompute_bytes, 0u);
    EXPECT_TRUE(check_path(changed, after.path).ok);
    const PlanResult ref = make_planner("dijkstra")->plan(changed, {});
    EXPECT_NEAR(after.cost, ref.cost, 1e-9);
    EXPECT_GT(after.cost, 29.0 + 1.0);
}

TEST(JpsWarm, TableRebuiltForAnotherCornerRule) {
    auto jps = make_planner("jps");
    const Grid g = test::random_grid(25, 25, 0.3, 11);
    const Problem a{g, {0, 0}, {24, 24}, MotionModel{Connectivity::Eight}};
    Problem b = a;
    b.motion.corner = CornerRule::Allow;
    EXPECT_GT(jps->plan(a, warm_context()).stats.precompute_bytes, 0u);
    EXPECT_GT(jps->plan(b, warm_context()).stats.precompute_bytes, 0u);
    EXPECT_EQ(jps->plan(b, warm_context()).stats.precompute_bytes, 0u);
}

TEST(JpsWarm, FallbacksBuildNoTable) {
    auto jps = make_planner("jps");
    const Grid g = open_grid(20, 20);
    const Problem four{g, {0, 0}, {19, 19}, MotionModel{Connectivity::Four}};
    EXPECT_EQ(jps->plan(four, warm_context()).stats.precompute_bytes, 0u);
    Problem turns{g, {0, 0}, {19, 19}, MotionModel{}};
    turns.constraints.max_turn_deg = 90.0;
    EXPECT_EQ(jps->plan(turns, warm_context()).stats.precompute_bytes, 0u);
}

TEST(JpsWarm, MemoryEstimateCountsTheTableOnlyWhenWarm) {
    auto jps = make_planner("jps");
    PlanShape shape;
    shape.width = 100;
    shape.height = 50;
    const double cold = jps->memory_estimate(shape, {});
    const double warm = jps->memory_estimate(shape, warm_context());
    EXPECT_DOUBLE_EQ(warm - cold, 102.0 * 52.0 * 8.0 * 2.0);
    shape.motion.connectivity = Connectivity::Four;  // astar's estimate: no table
    EXPECT_DOUBLE_EQ(jps->memory_estimate(shape, warm_context()), jps->memory_estimate(shape, {}));
}

TEST(JpsWarm, AStopInTheSetUpLeavesNoIncompleteTable) {
    auto jps = make_planner("jps");
    const Grid g = open_grid(300, 300);
    const Problem p{g, {0, 0}, {299, 299}, MotionModel{}};
    const std::atomic<bool> cancel{true};
    StopCondition stop;
    stop.set_cancel_flag(&cancel);
    PlanContext ctx = warm_context();
    ctx.stop = &stop;
    const PlanResult cut = jps->plan(p, ctx);
    EXPECT_FALSE(cut.solved());
    const PlanResult r = jps->plan(p, warm_context());
    ASSERT_TRUE(r.solved());
    EXPECT_GT(r.stats.precompute_bytes, 0u);
}

}  // namespace
}  // namespace saco
