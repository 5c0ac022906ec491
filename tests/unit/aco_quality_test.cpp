// Quality of the colony planners against exact planners, over fixed seeds: saco's raw length
// against astar's optimum (classic maps, small MovingAI maps, maze512), saco's path on
// turn-astar's objective against turn-astar's optimum, and the experiment harness behind saco's
// defaults (docs/aco-experiments.md). No wall-clock assertions.
//
// The DISABLED_ tests are the experiments and the full-size checks; run them with
//   aco_quality_test --gtest_also_run_disabled_tests --gtest_filter='*Experiment*'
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
    // The `count` problems of the highest buckets (the files list problems by bucket).
    void add_scen(const std::string& map, const std::string& scen, std::size_t count) {
        const Grid* g = add_grid("movingai/" + map);
        const auto problems = read_scen(test::map_path("movingai/" + scen));
        const std::size_t from = problems.size() > count ? problems.size() - count : 0;
        for (std::size_t i = from; i < problems.size(); ++i)
            add(map, g, problems[i].start, problems[i].goal);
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

TEST(AcoQuality, SacoWithinFivePercentOnSmallMovingAiMaps) {
    // The 3 longest problems per map here; the 10 of the experiment in DISABLED_FullMovingAi.
    const Suite s = movingai_suite(3);
    for (const Case& c : s.cases) {
        const Runs r = run_case("saco", c, {}, 10, 1);
        EXPECT_EQ(r.solved, 10) << c.map;
        EXPECT_LE(median(r.length), 1.05 * c.optimum)
            << c.map << " " << c.start.x << "," << c.start.y;
    }
}

TEST(AcoQuality, SacoWithinTenPercentOfTurnAStarObjective) {
    Suite s = classic_suite();
    Suite m = movingai_suite(2);
    for (const Suite* suite : {&s, &m}) {
        for (const Case& c : suite->cases) {
            const Runs r = run_case("saco", c, {}, 10, 1);
            EXPECT_LE(median(r.objective), 1.10 * turn_optimum(c)) << c.map;
        }
    }
}

TEST(AcoQuality, SacoSolvesLongMazeProblems) {
    // Two of the ten problems of bucket 1196, one seed; all ten in DISABLED_FullMaze512.
    const Suite s = maze_suite(2);
    for (const Case& c : s.cases) {
        const Runs r = run_case("saco", c, {}, 1, 1);
        EXPECT_EQ(r.solved, 1) << c.map;
        EXPECT_LE(median(r.length), 1.10 * c.optimum);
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
        std::size_t i = 0;
        while (i < s.cases.size()) {
            const std::string map = s.cases[i].map;
            int min_solved = seeds;
            std::vector<double> ratios, turn_ratios, times;
            for (; i < s.cases.size() && s.cases[i].map == map; ++i) {
                const Case& c = s.cases[i];
                const Runs r = run_case(planner, c, o, seeds, jobs);
                min_solved = std::min(min_solved, r.solved);
                ratios.push_back(median(r.length) / c.optimum);
                if (turn) turn_ratios.push_back(median(r.objective) / turn_optimum(c));
                times.push_back(median(r.ms));
            }
            const double worst = *std::max_element(ratios.begin(), ratios.end());
            std::printf(
                "  %-24s %2zu problems  min solved %2d/%d  length/opt median %.3f "
                "worst %.3f",
                map.c_str(), ratios.size(), min_solved, seeds, median(ratios), worst);
            if (turn) {
                std::printf("  J/J_opt median %.3f worst %.3f", median(turn_ratios),
                            *std::max_element(turn_ratios.begin(), turn_ratios.end()));
            }
            std::printf("  time median %.1f max %.1f ms\n", median(times),
                        *std::max_element(times.begin(), times.end()));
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
