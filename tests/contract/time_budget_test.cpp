// Time budgets and resource limits, checked on a fake clock and on iteration counts, never on
// wall time. A fake clock that advances one tick per read turns "time" into "number of polls",
// and each planner polls after a fixed amount of work (4096 expansions for the A* family, one
// ant for the colony planners; in the set-up before them, 16 Ki cells of table work). A planner
// that stops at the first poll past the budget, and reads the clock no more after that,
// overruns it by at most one poll's work: with the benchmarked cost of that work
// (docs/performance.md) that is under 5% of any budget above a few milliseconds.

#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/distance_field.hpp"
#include "saco/map/inflation.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/planning_map.hpp"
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

ParamOverrides long_run(const PlannerInfo& info) {
    // Ten ants an iteration, no stagnation stop: only the budget ends the run.
    if (info.traits.iterative)
        return {{"ants", "10"}, {"iterations", "100000"}, {"stagnation", "0"}};
    return {};
}

bool did_search_work(const PlanResult& r) {
    return r.stats.expansions > 0 || r.stats.iterations > 0 || r.stats.ant_steps > 0;
}

// A search's first poll comes with its first expansion; a colony's set-up ends with its region
// (the corridor's cells) known, before its first poll.
bool set_up_done(const PlanResult& r) { return r.stats.expansions > 0 || r.stats.region_cells > 0; }

// Budgets of 1, 2, ... ticks on the maze, until the set-up completes: every one of them ends in
// the set-up at the B-th poll (one clock read each, none after it), with no search work.
// Returns how many polls the set-up takes.
std::uint64_t set_up_polls(const PlannerInfo& info) {
    const Problem p{maze(), {1, 1}, {501, 501}};
    const auto params = resolve_params(info.name, info.params, long_run(info));
    for (std::uint64_t budget = 1; budget < 10000; ++budget) {
        auto planner = info.make(params);  // fresh: no tables cached by the run before
        CountingClock clock;
        const StopCondition stop = clock.make(static_cast<double>(budget));
        PlanContext ctx;
        ctx.stop = &stop;
        const PlanResult r = planner->plan(p, ctx);
        EXPECT_EQ(r.stop_reason, StopReason::TimeBudget) << "budget " << budget;
        EXPECT_EQ(clock.reads, 1 + budget) << "budget " << budget;
        if (set_up_done(r)) return budget - 1;
        EXPECT_FALSE(did_search_work(r)) << "budget " << budget;
        EXPECT_EQ(r.status, PlanStatus::NotFound) << "budget " << budget;
        EXPECT_TRUE(r.path.empty());
        EXPECT_TRUE(r.trace.empty());
    }
    ADD_FAILURE() << "the set-up never ended";
    return 0;
}

TEST_P(TimeBudget, TheSetUpIsPolledThroughout) {
    const PlannerInfo& info = find_planner(GetParam());
    // A budget of one tick ends at the first set-up poll, before any search work (also when the
    // planner object already holds the tables of an earlier run on another map).
    auto planner = info.make(resolve_params(info.name, info.params, long_run(info)));
    planner->plan(Problem{test::random_grid(30, 30, 0.2, 4), {0, 0}, {29, 29}}, {});
    CountingClock clock;
    const StopCondition stop = clock.make(1.0);
    PlanContext ctx;
    ctx.stop = &stop;
    const PlanResult r = planner->plan(Problem{maze(), {1, 1}, {501, 501}}, ctx);
    EXPECT_EQ(r.stop_reason, StopReason::TimeBudget);
    EXPECT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_FALSE(did_search_work(r));
    EXPECT_EQ(clock.reads, 2u);
    // The tables of 264 196 padded cells are built between many polls, not before the first one.
    EXPECT_GE(set_up_polls(info), 8u);
}

TEST_P(TimeBudget, StopsAtTheFirstPollPastTheBudgetAndReadsTheClockNoMore) {
    const PlannerInfo& info = find_planner(GetParam());
    const std::uint64_t set_up = set_up_polls(info);
    // Nine search polls past the set-up's; for a colony its poll before the first ant, then one
    // after each ant and each iteration: the fourth iteration's first ant is the last.
    const std::uint64_t budget = set_up + (info.traits.iterative ? 35 : 10);
    auto planner = info.make(resolve_params(info.name, info.params, long_run(info)));
    CountingClock clock;
    const StopCondition stop = clock.make(static_cast<double>(budget));
    ASSERT_EQ(clock.reads, 1u);  // arm()
    PlanContext ctx;
    ctx.stop = &stop;
    const Problem p{maze(), {1, 1}, {501, 501}};
    const PlanResult r = planner->plan(p, ctx);

    EXPECT_EQ(r.stop_reason, StopReason::TimeBudget);
    // A search cut short has no path; a colony returns the best it found so far, if any.
    if (!info.traits.iterative) {
        EXPECT_EQ(r.status, PlanStatus::NotFound);
    }
    // Polls 1..budget, the last one sees the budget spent; no read (and no work) after it.
    EXPECT_EQ(clock.reads, 1 + budget);
    if (info.traits.iterative) {
        // 3 iterations completed, the unfinished fourth was discarded.
        EXPECT_EQ(r.stats.iterations, 3u);
        EXPECT_EQ(r.trace.size(), 3u);
    } else {
        // The first search poll comes with the first expansion, the next every 4096 (256 jump
        // points).
        const std::uint64_t every = info.name == "jps" ? kJumpPollEvery : kSearchPollEvery;
        EXPECT_EQ(r.stats.expansions, 9 * every + 1);
    }
}

TEST_P(TimeBudget, AGenerousBudgetChangesNothing) {
    const PlannerInfo& info = find_planner(GetParam());
    ParamOverrides overrides;
    if (info.traits.iterative) overrides = {{"ants", "10"}, {"iterations", "5"}};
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
    EXPECT_GT(clock.reads, 2u);  // the set-up and the search polled
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.stop_reason, b.stop_reason);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
    EXPECT_EQ(a.stats.expansions, b.stats.expansions);
    EXPECT_EQ(a.stats.generated, b.stats.generated);
    EXPECT_EQ(a.stats.ant_steps, b.stats.ant_steps);
    EXPECT_EQ(a.stats.region_cells, b.stats.region_cells);
    ASSERT_EQ(a.trace.size(), b.trace.size());
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
        EXPECT_EQ(a.trace[i].best_fitness, b.trace[i].best_fitness);
        EXPECT_EQ(a.trace[i].mean_fitness, b.trace[i].mean_fitness);
    }
}

TEST_P(TimeBudget, AStopInTheSetUpLeavesNoHalfBuiltTables) {
    // Stopped at every few set-up polls, then run again without a budget on the same object:
    // the result is that of a fresh planner.
    const PlannerInfo& info = find_planner(GetParam());
    ParamOverrides overrides;
    if (info.traits.iterative) overrides = {{"ants", "10"}, {"iterations", "3"}};
    const auto params = resolve_params(info.name, info.params, overrides);
    const Grid g = test::random_grid(300, 300, 0.2, 9);
    const Problem p{g, {0, 0}, {299, 299}};
    const Problem other{test::random_grid(40, 40, 0.2, 2), {0, 0}, {39, 39}};
    const PlanResult fresh = info.make(params)->plan(p, {});
    auto planner = info.make(params);
    for (const double budget : {1.0, 3.0, 7.0, 15.0}) {
        planner->plan(other, {});  // tables of another map: p's are built anew below
        CountingClock clock;
        const StopCondition stop = clock.make(budget);
        PlanContext ctx;
        ctx.stop = &stop;
        EXPECT_EQ(planner->plan(p, ctx).stop_reason, StopReason::TimeBudget) << budget;
        const PlanResult again = planner->plan(p, {});
        EXPECT_EQ(again.status, fresh.status) << budget;
        EXPECT_EQ(again.path, fresh.path) << budget;
        EXPECT_EQ(again.stats.expansions, fresh.stats.expansions) << budget;
    }
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, TimeBudget, ::testing::ValuesIn(test::planner_names()),
                         test::PlannerTestName{});

// --- the map's set-up -------------------------------------------------------------------------

TEST(TimeBudgetMap, InflationAndClearanceFieldArePolled) {
    const Grid g = test::random_grid(1024, 1024, 0.2, 11);
    const Grid inflated = inflate(g, 1.5);
    const DistanceField field(g);
    {
        // One tick: the first poll ends them; the caller sees has_fired().
        CountingClock clock;
        const StopCondition stop = clock.make(1.0);
        inflate(g, 1.5, InflationRule::Overlap, &stop);
        EXPECT_TRUE(stop.has_fired());
        EXPECT_EQ(clock.reads, 2u);
        CountingClock clock2;
        const StopCondition stop2 = clock2.make(1.0);
        const DistanceField cut(g, &stop2);
        EXPECT_TRUE(stop2.has_fired());
        EXPECT_EQ(clock2.reads, 2u);
        EXPECT_EQ(cut.at({5, 5}), std::nullopt);  // an incomplete field claims nothing
    }
    {
        // A generous budget: polled many times (2 M cells of passes each), same results.
        CountingClock clock;
        const StopCondition stop = clock.make(1e12);
        const Grid b = inflate(g, 1.5, InflationRule::Overlap, &stop);
        EXPECT_GT(clock.reads, 20u);
        EXPECT_EQ(b.data(), inflated.data());
        const std::uint64_t before = clock.reads;
        const DistanceField f(g, &stop);
        EXPECT_GT(clock.reads, before + 20);
        EXPECT_FALSE(stop.has_fired());
        for (std::int32_t y = 0; y < 1024; y += 7)
            for (std::int32_t x = 0; x < 1024; x += 5)
                ASSERT_EQ(f.squared_at({x, y}), field.squared_at({x, y}));
    }
}

TEST(TimeBudgetMap, AnExpiredBudgetLeavesTheMapIncomplete) {
    CountingClock clock;
    const StopCondition stop = clock.make(1.0);
    PlanningMapOptions options;
    options.inflate = 1.0;
    options.stop = &stop;
    const PlanningMap map = load_planning_map(test::map_path("movingai/maze512-1-0.map"), options);
    EXPECT_TRUE(stop.has_fired());
    EXPECT_EQ(clock.reads, 2u);  // the reader's first poll: nothing inflated
    EXPECT_FALSE(map.complete);
    EXPECT_EQ(map.grid.size(), 0);  // no grid is allocated once the budget has ended
}

// Every reader polls as it reads (a large map's file takes longer to read and parse than a
// small budget): an expired budget ends the read at once, without allocating the grid, and a
// generous one is polled many times and changes nothing.
TEST(TimeBudgetMap, EveryParserIsPolled) {
    const Grid g = test::random_grid(300, 200, 0.3, 5);
    std::string matrix, movingai, p2 = "P2\n300 200\n255\n", p5 = "P5\n300 200\n255\n";
    {
        std::ostringstream m, a;
        write_matrix(g, m);
        write_movingai_map(g, a);
        matrix = m.str();
        movingai = a.str();
        for (std::int32_t y = 0; y < g.height(); ++y)
            for (std::int32_t x = 0; x < g.width(); ++x) {
                const bool b = g.is_blocked({x, y});
                p2 += b ? "0 " : "254 ";
                p5 += static_cast<char>(b ? 0 : 254);
            }
    }
    const std::string office = read_file_limited(test::map_path("synthetic/office.png"), 1 << 26);
    const std::string interlaced =
        read_file_limited(test::data_path("ros/interlaced_9x7.png"), 1 << 20);
    using Parse = std::function<Grid(const StopCondition*)>;
    struct Case {
        const char* name;
        Parse parse;
        std::int64_t stopped_width;  // the size ReadStopped reports at the first poll
    };
    const std::vector<Case> cases = {
        // A matrix's rows are counted before its size is known.
        {"matrix",
         [&](const StopCondition* s) {
             return parse_matrix(matrix, "m", kDefaultMaxCells, nullptr, s);
         },
         0},
        {"movingai",
         [&](const StopCondition* s) {
             return parse_movingai_map(movingai, "m", kDefaultMaxCells, nullptr, s);
         },
         300},
        {"pgm P2",
         [&](const StopCondition* s) {
             return parse_pgm_occupancy(p2, "m", {}, kDefaultMaxCells, nullptr, s).grid;
         },
         300},
        {"pgm P5",
         [&](const StopCondition* s) {
             return parse_pgm_occupancy(p5, "m", {}, kDefaultMaxCells, nullptr, s).grid;
         },
         300},
        {"png",
         [&](const StopCondition* s) {
             return decode_png_occupancy(office, "m", {}, kDefaultMaxCells, nullptr, s).grid;
         },
         1132},
        {"png interlaced",
         [&](const StopCondition* s) {
             return decode_png_occupancy(interlaced, "m", {}, kDefaultMaxCells, nullptr, s).grid;
         },
         9},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const Grid full = c.parse(nullptr);
        {
            CountingClock clock;
            const StopCondition stop = clock.make(1.0);
            try {
                c.parse(&stop);
                ADD_FAILURE() << "not stopped";
            } catch (const ReadStopped& e) {
                EXPECT_EQ(e.width(), c.stopped_width);
            }
            EXPECT_EQ(clock.reads, 2u);  // the first poll: stopped before any row
        }
        {
            CountingClock clock;
            const StopCondition stop = clock.make(1e12);
            EXPECT_EQ(c.parse(&stop), full);
            EXPECT_FALSE(stop.has_fired());
            // 16 Ki cells a poll: a few polls on a 60 000-cell map, one pass or two.
            if (full.size() > 50'000) {
                EXPECT_GE(clock.reads, 4u);
            }
        }
    }
}

// read_map polls while it reads the file and while it parses; a map cut short comes back
// incomplete with no grid, a ROS map with its frame.
TEST(TimeBudgetMap, ReadMapComesBackIncomplete) {
    for (const std::string& path : std::vector<std::string>{
             test::map_path("movingai/maze512-1-0.map"), test::map_path("ros/depot.yaml"),
             test::map_path("synthetic/office.yaml")}) {
        SCOPED_TRACE(path);
        const LoadedMap full = read_map(path);
        CountingClock clock;
        const StopCondition stop = clock.make(1.0);
        MapReadOptions options;
        options.stop = &stop;
        const LoadedMap cut = read_map(path, options);
        EXPECT_FALSE(cut.complete);
        EXPECT_EQ(cut.grid.size(), 0);
        EXPECT_EQ(cut.cut_width, 0);  // stopped in reading the file, before any header
        // Budgets that end after a ROS yaml is parsed, in its image: the frame is kept.
        bool frame_kept = full.format != MapFormat::RosYaml;
        for (double ticks = 2; ticks < 12 && !frame_kept; ++ticks) {
            CountingClock c;
            const StopCondition s = c.make(ticks);
            MapReadOptions o;
            o.stop = &s;
            const LoadedMap m = read_map(path, o);
            frame_kept = !m.complete && m.resolution == full.resolution &&
                         m.origin_x == full.origin_x && m.origin_y == full.origin_y;
        }
        EXPECT_TRUE(frame_kept);
        CountingClock clock2;
        const StopCondition generous = clock2.make(1e12);
        options.stop = &generous;
        const LoadedMap read = read_map(path, options);
        EXPECT_TRUE(read.complete);
        EXPECT_EQ(read.grid, full.grid);
        EXPECT_EQ(read.unknown, full.unknown);
        EXPECT_GT(clock2.reads, 3u);
    }
}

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
