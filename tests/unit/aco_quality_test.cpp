// Quality of the colony planners against exact planners, over fixed seeds: saco's raw length
// against astar's optimum (classic maps, small MovingAI maps, maze512), saco's path on
// turn-astar's objective against turn-astar's optimum, and the experiment harness behind saco's
// defaults (docs/aco-experiments.md). No wall-clock assertions.
//
// The DISABLED_ tests are the experiment harness and the full maze512 check; run them with
//   aco_quality_test --gtest_also_run_disabled_tests --gtest_filter='*Experiment*'
//   SACO_SEEDS=5 aco_quality_test --gtest_also_run_disabled_tests --gtest_filter='*FullMaze512*'
// Environment: SACO_CONFIGS="k=v k=v;k=v" (saco overrides, ';' between configurations),
// SACO_SUITES="paper,classic,movingai,turn,maze" (default: all but maze), SACO_SEEDS (20),
// SACO_JOBS (2: seeds run on this many threads, one planner per thread), SACO_PLANNER (saco).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

double median(std::vector<double> v) {
    if (v.empty()) return std::nan("");
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One problem of a suite, with the map it lives on (maps are shared between problems).
struct Case {
    std::string map;   // name for the report
    const Grid* grid;  // owned by the suite
    Cell start, goal;
    ParamOverrides size;  // the paper's M, T on its maps; empty elsewhere
    double optimum = 0;   // astar's length
};

struct Suite {
    std::vector<std::unique_ptr<Grid>> grids;
    std::vector<Case> cases;

    const Grid* add_grid(const std::string& relative) {
        grids.push_back(std::make_unique<Grid>(read_map(test::map_path(relative)).grid));
        return grids.back().get();
    }
    void add(const std::string& name, const Grid* g, Cell s, Cell t, ParamOverrides size = {}) {
        Case c{name, g, s, t, std::move(size), 0};
        const PlanResult r = make_planner("astar")->plan(Problem{*g, s, t}, {});
        EXPECT_TRUE(r.solved()) << name;
        c.optimum = r.cost;
        cases.push_back(std::move(c));
    }
    // The `count` problems of the highest buckets: sorted by bucket, highest first, file order
    // within a bucket (the MAPF "-even-" files are not sorted by bucket).
    void add_scen(const std::string& map, const std::string& scen, std::size_t count) {
        const Grid* g = add_grid("movingai/" + map);
        auto problems = read_scen(test::map_path("movingai/" + scen));
        std::stable_sort(
            problems.begin(), problems.end(),
            [](const ScenProblem& a, const ScenProblem& b) { return a.bucket > b.bucket; });
        problems.resize(std::min(count, problems.size()));
        for (const ScenProblem& sp : problems) add(map, g, sp.start, sp.goal);
    }
};

ParamOverrides paper_size(int n) {
    if (n == 20) return {{"ants", "40"}, {"iterations", "60"}};
    if (n == 30) return {{"ants", "100"}, {"iterations", "150"}};
    return {{"ants", "100"}, {"iterations", "400"}};
}

Suite paper_suite() {
    Suite s;
    for (int n : {20, 30, 40}) {
        const Grid* g = s.add_grid("paper/paper" + std::to_string(n) + "_recon.txt");
        s.add("paper" + std::to_string(n), g, {0, 0}, {n - 1, n - 1}, paper_size(n));
    }
    return s;
}

Suite classic_suite() {
    Suite s;
    for (const char* name : {"classic10", "classic20"}) {
        const Grid* g = s.add_grid(std::string("classic/") + name + ".txt");
        s.add(name, g, {0, 0}, {g->width() - 1, g->height() - 1});
    }
    return s;
}

// The small MovingAI maps, 10 problems of the longest buckets each (per_map smaller in the
// default test run).
Suite movingai_suite(std::size_t per_map) {
    Suite s;
    for (const char* m : {"random-32-32-10", "maze-32-32-2", "room-32-32-4", "empty-48-48",
                          "warehouse-10-20-10-2-1"})
        s.add_scen(std::string(m) + ".map", std::string(m) + "-even-1.scen", per_map);
    s.add_scen("den312d.map", "den312d.map.scen", per_map);
    s.add_scen("arena.map", "arena.map.scen", per_map);
    return s;
}

Suite maze_suite(std::size_t count) {
    Suite s;
    s.add_scen("maze512-1-0.map", "maze512-1-0.map.scen", count);
    return s;
}

// The runs of one planner configuration on one case over seeds 1..seeds.
struct Runs {
    int solved = 0;
    std::vector<double> length, inflections, turn_deg, objective, ms;
};

// turn-astar's weights for the comparison of saco with turn-astar (docs/aco-experiments.md).
constexpr TurnCostWeights kTurnWeights{1.0, 0.0};

int env_int(const char* name, int def) {
    const char* v = std::getenv(name);
    return v != nullptr ? std::atoi(v) : def;
}

Runs run_case(const std::string& planner, const Case& c, const ParamOverrides& config, int seeds,
              int jobs, int threads = 1) {
    ParamOverrides o = c.size;
    o.insert(o.end(), config.begin(), config.end());
    const Problem p{*c.grid, c.start, c.goal};
    std::vector<PlanResult> results(static_cast<std::size_t>(seeds));
    std::vector<double> ms(static_cast<std::size_t>(seeds));
    const auto work = [&](int first) {
        auto pl = make_planner(planner, o);
        for (int seed = first; seed <= seeds; seed += jobs) {
            PlanContext ctx;
            ctx.seed = static_cast<std::uint64_t>(seed);
            ctx.threads = threads;
            const auto t0 = std::chrono::steady_clock::now();
            results[static_cast<std::size_t>(seed - 1)] = pl->plan(p, ctx);
            ms[static_cast<std::size_t>(seed - 1)] =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count();
        }
    };
    std::vector<std::thread> pool;
    for (int j = 1; j < jobs; ++j) pool.emplace_back(work, j + 1);
    work(1);
    for (auto& t : pool) t.join();
    Runs r;
    for (std::size_t i = 0; i < results.size(); ++i) {
        const PlanResult& res = results[i];
        r.ms.push_back(ms[i]);
        if (!res.solved()) continue;
        const auto check = check_path(p, res.path);
        EXPECT_TRUE(check.ok) << c.map << ": " << check.problem;
        ++r.solved;
        const PathMetrics m = compute_metrics(std::span<const Cell>(res.path));
        r.length.push_back(m.length);
        r.inflections.push_back(m.inflection_points);
        r.turn_deg.push_back(m.turn_deg);
        r.objective.push_back(turn_objective(std::span<const Cell>(res.path), kTurnWeights));
    }
    return r;
}

double turn_optimum(const Case& c) {
    TurnAStar ta(kTurnWeights);
    const PlanResult r = ta.plan(Problem{*c.grid, c.start, c.goal}, {});
    EXPECT_TRUE(r.solved()) << c.map;
    return turn_objective(std::span<const Cell>(r.path), kTurnWeights);
}

ParamOverrides parse_config(const std::string& text) {
    ParamOverrides o;
    std::istringstream is(text);
    for (std::string kv; is >> kv;) o.push_back(split_param(kv));
    return o;
}

// --- Default test run: statistical checks at the defaults -------------------------------------

TEST(AcoQuality, SacoWithinFivePercentOnTheClassicMaps) {
    const Suite s = classic_suite();
    for (const Case& c : s.cases) {
        const Runs r = run_case("saco", c, {}, 20, 1);
        EXPECT_EQ(r.solved, 20) << c.map;
        EXPECT_LE(median(r.length), 1.05 * c.optimum) << c.map;
    }
}

// Per map: the median over its problems of (median length over the seeds / optimum), and the
// same for turn-astar's objective J. The targets are on these per-map medians.
struct MapFigures {
    std::string map;
    std::size_t problems = 0;
    int min_solved = 0;
    double length_ratio = 0, worst_length_ratio = 0;
    double turn_ratio = 0, worst_turn_ratio = 0;
    double median_ms = 0, max_ms = 0;
};

std::vector<MapFigures> per_map(const std::string& planner, const Suite& s, const ParamOverrides& o,
                                int seeds, int jobs, bool turn) {
    std::vector<MapFigures> out;
    std::size_t i = 0;
    while (i < s.cases.size()) {
        MapFigures f;
        f.map = s.cases[i].map;
        f.min_solved = seeds;
        std::vector<double> ratios, turn_ratios, times;
        for (; i < s.cases.size() && s.cases[i].map == f.map; ++i) {
            const Case& c = s.cases[i];
            const Runs r = run_case(planner, c, o, seeds, jobs);
            f.min_solved = std::min(f.min_solved, r.solved);
            ratios.push_back(median(r.length) / c.optimum);
            if (turn) turn_ratios.push_back(median(r.objective) / turn_optimum(c));
            times.push_back(median(r.ms));
        }
        f.problems = ratios.size();
        f.length_ratio = median(ratios);
        f.worst_length_ratio = *std::max_element(ratios.begin(), ratios.end());
        if (turn) {
            f.turn_ratio = median(turn_ratios);
            f.worst_turn_ratio = *std::max_element(turn_ratios.begin(), turn_ratios.end());
        }
        f.median_ms = median(times);
        f.max_ms = *std::max_element(times.begin(), times.end());
        out.push_back(f);
    }
    return out;
}

void expect_targets(const std::vector<MapFigures>& figures, int seeds) {
    for (const MapFigures& f : figures) {
        EXPECT_EQ(f.min_solved, seeds) << f.map;
        // room-32-32-4 is the tightest (1.048 with the defaults, docs/aco-experiments.md).
        EXPECT_LE(f.length_ratio, 1.05) << f.map;
        EXPECT_LE(f.turn_ratio, 1.10) << f.map;
    }
}

// The targets as stated: 10 problems of the longest buckets per map, 20 seeds each, every
// run solved, per-map median of the length ratio <= 1.05 and of the J ratio <= 1.10 (about 20 s
// on two threads in Release: the seeds run on SACO_JOBS threads, default 2).
TEST(AcoQuality, SacoNearTheOptimaOnSmallMovingAiMaps) {
    expect_targets(per_map("saco", movingai_suite(10), {}, 20, env_int("SACO_JOBS", 2), true), 20);
}

TEST(AcoQuality, SacoWithinTenPercentOfTurnAStarOnTheClassicMaps) {
    expect_targets(per_map("saco", classic_suite(), {}, 20, 1, true), 20);
}

TEST(AcoQuality, SacoSolvesLongMazeProblems) {
    // Two of the ten problems of bucket 1196, one seed; all ten in DISABLED_FullMaze512. With
    // the defaults, pruning and the corridor leave only the solution corridor, so the ants have
    // no choice to make; without them the ants walk the whole maze and choose at every junction.
    const Suite s = maze_suite(2);
    const ParamOverrides whole_maze = {{"prune", "0"}, {"corridor", "-1"}, {"backtrack", "1"}};
    for (const Case& c : s.cases) {
        for (const ParamOverrides& o : {ParamOverrides{}, whole_maze}) {
            const Runs r = run_case("saco", c, o, 1, 1);
            EXPECT_EQ(r.solved, 1) << c.map << " " << o.size();
            EXPECT_LE(median(r.length), 1.10 * c.optimum) << o.size();
        }
        const Grid& g = *c.grid;
        const PlanResult r =
            make_planner("saco", whole_maze)->plan(Problem{g, c.start, c.goal}, {});
        EXPECT_EQ(r.stats.region_cells, static_cast<std::uint64_t>(g.width()) * g.height() -
                                            static_cast<std::uint64_t>(g.blocked_count()))
            << "prune=0 corridor=-1 must leave the ants the whole maze";
    }
}

// All ten problems of bucket 1196 (optima 4786-4787), SACO_SEEDS seeds (default 5) each: every
// run solved, median length within 10% of the optimum per problem. Prints the times (the target
// is under 2 s per problem; time is measured, not asserted).
TEST(AcoQuality, DISABLED_FullMaze512) {
    const int seeds = env_int("SACO_SEEDS", 5);
    for (const Case& c : maze_suite(10).cases) {
        const Runs r = run_case("saco", c, {}, seeds, 1, env_int("SACO_THREADS", 1));
        EXPECT_EQ(r.solved, seeds) << c.start.x << "," << c.start.y;
        EXPECT_LE(median(r.length), 1.10 * c.optimum);
        std::printf(
            "  (%d,%d)->(%d,%d) optimum %.3f solved %d/%d median length %.3f (%+.2f%%) "
            "median %.0f ms max %.0f ms\n",
            c.start.x, c.start.y, c.goal.x, c.goal.y, c.optimum, r.solved, seeds, median(r.length),
            100 * (median(r.length) / c.optimum - 1), median(r.ms),
            *std::max_element(r.ms.begin(), r.ms.end()));
    }
}

// --- Experiments (disabled by default) --------------------------------------------------------

void report(const std::string& planner, const std::string& config, const std::string& suites,
            int seeds, int jobs) {
    const ParamOverrides o = parse_config(config);
    std::printf("[%s %s]\n", planner.c_str(), config.c_str());
    const auto has = [&](const char* name) { return suites.find(name) != std::string::npos; };
    if (has("paper")) {
        const Suite s = paper_suite();
        for (const Case& c : s.cases) {
            const Runs r = run_case(planner, c, o, seeds, jobs);
            std::printf(
                "  %-10s solved %2d/%d  median length %8.3f (opt %8.3f, %+5.1f%%)  "
                "median turns %4.1f  median %.1f ms\n",
                c.map.c_str(), r.solved, seeds, median(r.length), c.optimum,
                100 * (median(r.length) / c.optimum - 1), median(r.inflections), median(r.ms));
        }
    }
    const auto by_map = [&](const Suite& s, bool turn) {
        for (const MapFigures& f : per_map(planner, s, o, seeds, jobs, turn)) {
            std::printf(
                "  %-26s %2zu problems  min solved %2d/%d  length/opt median %.3f "
                "worst %.3f",
                f.map.c_str(), f.problems, f.min_solved, seeds, f.length_ratio,
                f.worst_length_ratio);
            if (turn)
                std::printf("  J/J_opt median %.3f worst %.3f", f.turn_ratio, f.worst_turn_ratio);
            std::printf("  time median %.1f max %.1f ms\n", f.median_ms, f.max_ms);
        }
    };
    if (has("classic")) by_map(classic_suite(), has("turn"));
    if (has("movingai")) by_map(movingai_suite(10), has("turn"));
    if (has("maze")) by_map(maze_suite(10), false);
    std::fflush(stdout);
}

TEST(AcoQuality, DISABLED_Experiment) {
    const char* configs = std::getenv("SACO_CONFIGS");
    const char* suites = std::getenv("SACO_SUITES");
    const char* planner = std::getenv("SACO_PLANNER");
    std::stringstream ss(configs != nullptr ? configs : "");
    std::vector<std::string> list;
    for (std::string item; std::getline(ss, item, ';');) list.push_back(item);
    if (list.empty()) list.push_back("");
    for (const std::string& config : list)
        report(planner != nullptr ? planner : "saco", config,
               suites != nullptr ? suites : "paper,classic,movingai,turn",
               env_int("SACO_SEEDS", 20), env_int("SACO_JOBS", 2));
}

}  // namespace
}  // namespace saco
