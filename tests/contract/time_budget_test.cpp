// Time budgets and resource limits, checked on a fake clock and on iteration counts, never on
// wall time. A fake clock that advances one tick per read turns "time" into "number of polls",
// and each planner polls after a fixed amount of work (4096 expansions for the A* family, one
// ant for the colony planners). A planner that stops at the first poll past the budget, and
// reads the clock no more after that, overruns it by at most one poll's work: with the
// benchmarked cost of that work (docs/performance.md) that is under 5% of any budget above a
// few milliseconds.

#include <gtest/gtest.h>

#include <cstdint>

#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

constexpr std::uint64_t kSearchPollEvery = 4096;  // expansions (astar.cpp, turn_astar.cpp)
constexpr std::uint64_t kJumpPollEvery = 256;     // jump points (jps.cpp)

const Grid& maze() {
    static const Grid g = read_map(test::map_path("movingai/maze512-1-0.map")).grid;
    return g;
}

struct CountingClock {
    std::uint64_t reads = 0;
    StopCondition make(double budget_ticks) {
        StopCondition stop;
        stop.set_clock([this] { return static_cast<double>(reads++); });
        stop.set_time_budget(budget_ticks);
        return stop;
    }
};

class TimeBudget : public ::testing::TestWithParam<std::string> {};

TEST_P(TimeBudget, StopsAtTheFirstPollPastTheBudgetAndReadsTheClockNoMore) {
    const PlannerInfo& info = find_planner(GetParam());
    ParamOverrides overrides;
    std::uint64_t budget = 10;
    if (info.stochastic) {
        // Ten ants an iteration, no stagnation stop: the budget ends the run in iteration 4.
        overrides = {{"ants", "10"}, {"iterations", "100000"}, {"stagnation", "0"}};
        budget = 35;
    }
    auto planner = info.make(resolve_params(info.name, info.params, overrides));
    CountingClock clock;
    const StopCondition stop = clock.make(static_cast<double>(budget));
    ASSERT_EQ(clock.reads, 1u);  // arm()
    PlanContext ctx;
    ctx.stop = &stop;
    const Problem p{maze(), {1, 1}, {501, 501}};
    const PlanResult r = planner->plan(p, ctx);

    EXPECT_EQ(r.stop_reason, StopReason::TimeBudget);
    // A search cut short has no path; a colony returns the best it found so far, if any.
    if (!info.stochastic) {
        EXPECT_EQ(r.status, PlanStatus::NotFound);
    }
    // Polls 1..budget, the last one sees the budget spent; no read (and no work) after it.
    EXPECT_EQ(clock.reads, 1 + budget);
    if (info.stochastic) {
        // One poll per ant, the first before any: 34 ants ran, 3 iterations completed, the
        // unfinished fourth was discarded.
        EXPECT_EQ(r.stats.iterations, 3u);
        EXPECT_EQ(r.trace.size(), 3u);
    } else {
        // The first poll comes with the first expansion, the next every 4096 (256 jump points).
        const std::uint64_t every = info.name == "jps" ? kJumpPollEvery : kSearchPollEvery;
        EXPECT_EQ(r.stats.expansions, (budget - 1) * every + 1);
    }
}

TEST_P(TimeBudget, AGenerousBudgetChangesNothing) {
    const PlannerInfo& info = find_planner(GetParam());
    ParamOverrides overrides;
    if (info.stochastic) overrides = {{"ants", "10"}, {"iterations", "5"}};
    const auto params = resolve_params(info.name, info.params, overrides);
    const Grid g = test::random_grid(24, 24, 0.2, 5);
    const Problem p{g, {0, 0}, {23, 23}};
    PlanContext plain;
    const PlanResult a = info.make(params)->plan(p, plain);
    CountingClock clock;
    const StopCondition stop = clock.make(1e12);
    PlanContext budgeted;
    budgeted.stop = &stop;
    const PlanResult b = info.make(params)->plan(p, budgeted);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, TimeBudget, ::testing::ValuesIn(test::planner_names()),
                         test::PlannerTestName{});

// --- resource limits --------------------------------------------------------------------------

TEST(ResourceLimits, ColonyWorkBoundIsAntsTimesIterationsTimesCells) {
    const PlannerInfo& info = find_planner("saco");
    const auto params =
        resolve_params("saco", info.params, {{"ants", "1000"}, {"iterations", "100000"}});
    auto planner = info.make(params);
    const Problem p{maze(), {1, 1}, {501, 501}};
    try {
        planner->plan(p, {});
        FAIL() << "expected a LimitError";
    } catch (const LimitError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("1000 x 100000 x 262144"), std::string::npos) << what;
        EXPECT_NE(what.find("max_work"), std::string::npos) << what;
    }
    // Raising the limit lets the same request through the check (a zero budget then ends it).
    PlanContext ctx;
    ctx.limits.max_work = 1e14;
    StopCondition stop;
    stop.set_time_budget(0.0);
    ctx.stop = &stop;
    EXPECT_EQ(planner->plan(p, ctx).stop_reason, StopReason::TimeBudget);
}

TEST(ResourceLimits, MemoryEstimateIsCheckedBeforeAllocating) {
    // The colony's tables on a 512 x 512 maze (a few bytes per cell) are over 1 MiB: refused
    // before anything is allocated.
    const Problem p{maze(), {1, 1}, {501, 501}};
    PlanContext one_mib;
    one_mib.limits.max_memory_bytes = 1 << 20;
    EXPECT_THROW(make_planner("saco")->plan(p, one_mib), LimitError);

    // The search planners' tables are checked the same way.
    PlanContext tight;
    tight.limits.max_memory_bytes = 1 << 20;
    for (const char* name : {"astar", "dijkstra", "turn-astar"}) {
        EXPECT_THROW(make_planner(name)->plan(p, tight), LimitError) << name;
        EXPECT_EQ(make_planner(name)->plan(p, {}).status, PlanStatus::Solved) << name;
    }
}

TEST(ResourceLimits, WhatTheSearchGrowsIsCheckedAsItGrows) {
    // The paper's ACO with backtracking wanders on an open map: 500 ants a walk of thousands of
    // moves each, far more than the 1 MiB left above the tables. The run ends with a LimitError
    // that says so.
    const Grid g(200, 200);
    const Problem p{g, {0, 0}, {199, 199}};
    const PlannerInfo& info = find_planner("aco");
    const auto params = resolve_params("aco", info.params,
                                       {{"ants", "500"}, {"iterations", "2"}, {"backtrack", "1"}});
    const aco::ColonyConfig cfg = aco::aco_config(params);
    PlanContext c;
    c.limits.max_memory_bytes =
        static_cast<std::int64_t>(aco::colony_memory_bytes(cfg, g, 1)) + (1 << 20);
    try {
        info.make(params)->plan(p, c);
        ADD_FAILURE() << "no LimitError";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("grew past the memory limit"), std::string::npos)
            << e.what();
    }
    // The same run within the default limit completes.
    EXPECT_EQ(info.make(params)->plan(p, {}).stop_reason, StopReason::IterationLimit);
}

TEST(ResourceLimits, PaperConfigurationsPassTheDefaults) {
    // Table 2's largest run (40 x 40, M = 100, T = 4000) and saco's defaults on 512 x 512.
    const Grid g40 = test::random_grid(40, 40, 0.0, 1);
    const aco::ColonyConfig big{.ants = 100, .iterations = 4000};
    EXPECT_NO_THROW(aco::check_resources("saco", big, g40, 2, {}));
    const aco::ColonyConfig defaults{.ants = 40, .iterations = 400};
    EXPECT_NO_THROW(aco::check_resources("saco", defaults, maze(), 2, {}));
}

}  // namespace
}  // namespace saco
