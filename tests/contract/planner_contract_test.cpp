// The planner contract: every registered planner, deterministic or stochastic, honours it.

#include <gtest/gtest.h>

#include <atomic>

#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

class PlannerContract : public ::testing::TestWithParam<std::string> {
  protected:
    std::unique_ptr<Planner> make() const { return make_planner(GetParam()); }
    const PlannerInfo& info() const { return find_planner(GetParam()); }
};

const Grid& room() {
    static const Grid g = test::grid_from_rows({
        "..........",
        "..........",
        "...####...",
        "......#...",
        "......#...",
        "..#...#...",
        "..#.......",
        "..#####...",
        "..........",
        "..........",
    });
    return g;
}

TEST_P(PlannerContract, FindsAValidPath) {
    const Problem p{room(), {0, 0}, {9, 9}};
    const auto r = make()->plan(p, {});
    ASSERT_EQ(r.status, PlanStatus::Solved);
    const auto check = check_path(p, r.path);
    EXPECT_TRUE(check.ok) << check.problem;
}

TEST_P(PlannerContract, HonoursFourConnectivityAndCornerRule) {
    for (auto conn : {Connectivity::Four, Connectivity::Eight}) {
        for (auto corner :
             {CornerRule::NoCornerCutting, CornerRule::AllowIfOneSideFree, CornerRule::Allow}) {
            const Grid g = test::random_grid(16, 16, 0.25, 7);
            const Problem p{g, {0, 0}, {15, 15}, MotionModel{conn, corner}};
            const auto r = make()->plan(p, {});
            if (!r.solved()) continue;
            const auto check = check_path(p, r.path);
            EXPECT_TRUE(check.ok) << check.problem;
        }
    }
}

TEST_P(PlannerContract, HonoursMaxTurn) {
    Problem p{room(), {0, 0}, {9, 9}};
    p.constraints.max_turn_deg = 45.0;
    const auto r = make()->plan(p, {});
    if (r.solved()) {
        const auto check = check_path(p, r.path);
        EXPECT_TRUE(check.ok) << check.problem;
    }
}

TEST_P(PlannerContract, StartEqualsGoal) {
    const Problem p{room(), {4, 4}, {4, 4}};
    const auto r = make()->plan(p, {});
    ASSERT_EQ(r.status, PlanStatus::Solved);
    EXPECT_EQ(r.path.size(), 1u);
    EXPECT_EQ(compute_metrics(std::span<const Cell>(r.path)).length, 0.0);
}

TEST_P(PlannerContract, RejectsBlockedOrOutsideEndpoints) {
    EXPECT_EQ(make()->plan(Problem{room(), {3, 2}, {9, 9}}, {}).status, PlanStatus::InvalidStart);
    EXPECT_EQ(make()->plan(Problem{room(), {0, 0}, {6, 4}}, {}).status, PlanStatus::InvalidGoal);
    EXPECT_EQ(make()->plan(Problem{room(), {-1, 0}, {9, 9}}, {}).status, PlanStatus::InvalidStart);
    EXPECT_EQ(make()->plan(Problem{room(), {0, 0}, {10, 9}}, {}).status, PlanStatus::InvalidGoal);
}

TEST_P(PlannerContract, DisconnectedMapIsAResultNotACrash) {
    const Grid g = test::grid_from_rows({"...#...", "...#...", "...#..."});
    const auto r = make()->plan(Problem{g, {0, 0}, {6, 2}}, {});
    EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::NotFound);
    EXPECT_TRUE(r.path.empty());
    if (!info().stochastic) {
        EXPECT_EQ(r.status, PlanStatus::NoPath);
    }
}

TEST_P(PlannerContract, ExpiredBudgetStopsAtOnce) {
    double now = 100.0;
    StopCondition stop;
    stop.set_clock([&now] { return now; }).set_time_budget(0.0);
    PlanContext ctx;
    ctx.stop = &stop;
    const auto r = make()->plan(Problem{room(), {0, 0}, {9, 9}}, ctx);
    EXPECT_EQ(r.stop_reason, StopReason::TimeBudget);
    EXPECT_NE(r.status, PlanStatus::Solved);
}

TEST_P(PlannerContract, CancelFlagStops) {
    std::atomic<bool> cancel{true};
    StopCondition stop;
    stop.set_cancel_flag(&cancel);
    PlanContext ctx;
    ctx.stop = &stop;
    const auto r = make()->plan(Problem{room(), {0, 0}, {9, 9}}, ctx);
    EXPECT_EQ(r.stop_reason, StopReason::Cancelled);
    EXPECT_NE(r.status, PlanStatus::Solved);
}

TEST_P(PlannerContract, SameSeedSameResult) {
    const Grid g = test::random_grid(20, 20, 0.2, 3);
    const Problem p{g, {0, 0}, {19, 19}};
    PlanContext ctx;
    ctx.seed = 42;
    const auto a = make()->plan(p, ctx);
    auto planner = make();
    planner->plan(Problem{room(), {0, 0}, {9, 9}}, ctx);  // a reused planner object too
    const auto b = planner->plan(p, ctx);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.seed, 42u);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerContract, ::testing::ValuesIn(test::planner_names()),
                         test::PlannerTestName{});

}  // namespace
}  // namespace saco
