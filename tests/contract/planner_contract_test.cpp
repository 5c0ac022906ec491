// The planner contract: every registered planner, deterministic or stochastic, honours it.

#include <gtest/gtest.h>

#include <atomic>

#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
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

// Every connectivity and corner rule: a planner must solve every problem that the exact
// reference (dijkstra) solves under the same motion model, with a path that obeys it, and must
// not claim a path where there is none.
TEST_P(PlannerContract, HonoursFourConnectivityAndCornerRule) {
    auto reference = make_planner("dijkstra");
    int solvable = 0, unsolvable = 0;
    for (const std::uint64_t seed : {7u, 8u, 9u}) {
        const Grid g = test::random_grid(16, 16, 0.25, seed);
        for (auto conn : {Connectivity::Four, Connectivity::Eight}) {
            for (auto corner :
                 {CornerRule::NoCornerCutting, CornerRule::AllowIfOneSideFree, CornerRule::Allow}) {
                const Problem p{g, {0, 0}, {15, 15}, MotionModel{conn, corner}};
                const std::string what = "map seed " + std::to_string(seed) + ", " +
                                         std::to_string(static_cast<int>(conn)) + "-connected, " +
                                         std::string(to_string(corner));
                const auto ref = reference->plan(p, {});
                const auto r = make()->plan(p, {});
                if (!ref.solved()) {
                    ++unsolvable;
                    EXPECT_FALSE(r.solved()) << what << ": a path where dijkstra finds none";
                    EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::NotFound)
                        << what << ": " << to_string(r.status);
                    continue;
                }
                ++solvable;
                ASSERT_EQ(r.status, PlanStatus::Solved)
                    << what << ": dijkstra finds a path of length " << ref.cost << ", "
                    << GetParam() << " returns " << to_string(r.status) << " " << r.diagnosis;
                const auto check = check_path(p, r.path);
                EXPECT_TRUE(check.ok) << what << ": " << check.problem;
            }
        }
    }
    // The maps are chosen so that most problems have a path: the check above is exercised.
    EXPECT_GE(solvable, 12) << "unsolvable: " << unsolvable;
}

// Eq. 5: with a turn limit the planner must still find a path where one exists (turn-astar is
// exact under a turn limit), and every turn of it must be within the limit.
TEST_P(PlannerContract, HonoursMaxTurn) {
    TurnAStar exact({0.0, 0.0});
    for (const double max_turn : {45.0, 90.0}) {
        Problem p{room(), {0, 0}, {9, 9}};
        p.constraints.max_turn_deg = max_turn;
        const auto ref = exact.plan(p, {});
        ASSERT_TRUE(ref.solved()) << "the room has a path with turns of at most " << max_turn;
        const auto r = make()->plan(p, {});
        ASSERT_EQ(r.status, PlanStatus::Solved)
            << "max_turn " << max_turn << ": turn-astar finds a path of length " << ref.cost << ", "
            << GetParam() << " returns " << to_string(r.status) << " " << r.diagnosis;
        const auto check = check_path(p, r.path);
        EXPECT_TRUE(check.ok) << check.problem;
        EXPECT_LE(compute_metrics(std::span<const Cell>(r.path)).max_turn_deg, max_turn + 1e-9);
    }
}

// Eq. 4: a range limit just below the optimum leaves no feasible path, whatever the planner; just
// above it, an optimal planner still returns its optimum.
TEST_P(PlannerContract, RangeLimitJustBelowTheOptimumLeavesNoPath) {
    Problem p{room(), {0, 0}, {9, 9}};
    const double optimum = make_planner("dijkstra")->plan(p, {}).cost;
    ASSERT_GT(optimum, 12.8);  // longer than the octile distance 9 sqrt 2 = 12.73: walls in the way
    p.constraints.max_length = optimum - 1e-6;
    const auto r = make()->plan(p, {});
    EXPECT_TRUE(r.status == PlanStatus::NoPath || r.status == PlanStatus::NotFound)
        << to_string(r.status);
    EXPECT_TRUE(r.path.empty());
    if (info().traits.optimal) {
        p.constraints.max_length = optimum + 1e-6;
        const auto ok = make()->plan(p, {});
        ASSERT_EQ(ok.status, PlanStatus::Solved) << to_string(ok.status);
        EXPECT_NEAR(compute_metrics(std::span<const Cell>(ok.path)).length, optimum, 1e-9);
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
    if (!info().traits.stochastic) {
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
