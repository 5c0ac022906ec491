// The real-map suite, short form (label `realmap`, in every test run): saco's defaults on the
// Navigation2 sample maps, the large MovingAI maps and a synthetic office floor against the
// exact planners, on problems and seeds that tuning did not use (docs/aco-experiments.md).
// Every run finds a valid path; per map, the median raw length is within 2% of the optimum and
// the median number of inflection points is at most astar's and at most twice turn-astar's.
// No wall-clock assertions: speed is measured by bench/experiments/realmap*.json.
//
// SACO_REALMAP_FULL=1 runs 5 problems x 5 seeds per map instead of 2 x 3; the warehouse map
// (1.68 M cells) is read from ../shared/maps/ros when it is there (RealMapLarge).

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "saco/io/map_io.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

bool full() {
    const char* v = std::getenv("SACO_REALMAP_FULL");
    return v != nullptr && std::string(v) == "1";
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Query {
    Cell start, goal;
    double optimum;
};

// Far-apart problems of seed 3 (tuning used seed 1, the bench presets seed 2) or the longest
// scenario bucket's problems.
std::vector<Query> queries(const Grid& g, const std::string& scen, std::size_t count) {
    std::vector<Query> out;
    if (scen.empty()) {
        for (const SampledProblem& p : far_apart_problems(g, {}, static_cast<int>(count), 3))
            out.push_back({p.start, p.goal, p.optimal_length});
        return out;
    }
    auto problems = read_scen(test::map_path("movingai/" + scen));
    std::stable_sort(
        problems.begin(), problems.end(),
        [](const ScenProblem& a, const ScenProblem& b) { return a.bucket > b.bucket; });
    for (std::size_t i = 0; i < std::min(count, problems.size()); ++i)
        out.push_back({problems[i].start, problems[i].goal, problems[i].optimal_length});
    return out;
}

bool valid_walk(const Grid& g, const std::vector<Cell>& path, Cell s, Cell t) {
    if (path.empty() || !(path.front() == s) || !(path.back() == t)) return false;
    const MotionModel motion;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int d = direction_between(path[i - 1], path[i]);
        if (d < 0 || !motion.can_step(g, path[i - 1], d)) return false;
    }
    return true;
}

void check_map(const std::string& file, const std::string& scen) {
    const std::size_t problems = full() ? 5 : 2;
    const int seeds = full() ? 5 : 3;
    const Grid g = read_map(file).grid;
    const auto qs = queries(g, scen, problems);
    ASSERT_EQ(qs.size(), problems) << file;
    auto saco = make_planner("saco");
    auto astar = make_planner("astar");
    TurnAStar turn(TurnCostWeights{1, 0});  // turn-astar's defaults
    std::vector<double> ratio, turns, astar_turns, turn_turns;
    for (const Query& q : qs) {
        const Problem p{g, q.start, q.goal};
        const PlanResult a = astar->plan(p, {});
        const PlanResult t = turn.plan(p, {});
        ASSERT_TRUE(a.solved() && t.solved()) << file;
        EXPECT_NEAR(a.cost, q.optimum, 5e-3) << file;
        astar_turns.push_back(compute_metrics(std::span<const Cell>(a.path)).inflection_points);
        turn_turns.push_back(compute_metrics(std::span<const Cell>(t.path)).inflection_points);
        for (int seed = 1; seed <= seeds; ++seed) {
            PlanContext c;
            c.seed = static_cast<std::uint64_t>(100 + seed);  // seeds tuning never used
            const PlanResult r = saco->plan(p, c);
            ASSERT_TRUE(r.solved()) << file << " seed " << c.seed << ": " << r.diagnosis;
            ASSERT_TRUE(valid_walk(g, r.path, q.start, q.goal)) << file;
            const PathMetrics m = compute_metrics(std::span<const Cell>(r.path));
            ratio.push_back(m.length / a.cost);
            turns.push_back(m.inflection_points);
        }
    }
    EXPECT_LE(median(ratio), 1.02) << file;
    EXPECT_LE(median(turns), median(astar_turns)) << file;
    EXPECT_LE(median(turns), 2.0 * median(turn_turns)) << file;
    std::printf("  %-28s saco length/opt %.4f  inflections %.1f (astar %.1f, turn-astar %.1f)\n",
                fs::path(file).filename().c_str(), median(ratio), median(turns),
                median(astar_turns), median(turn_turns));
}

TEST(RealMap, Nav2Depot) { check_map(test::map_path("ros/depot.yaml"), ""); }
TEST(RealMap, Nav2Tb3Sandbox) { check_map(test::map_path("ros/tb3_sandbox.yaml"), ""); }
TEST(RealMap, SyntheticOffice) { check_map(test::map_path("synthetic/office.yaml"), ""); }
TEST(RealMap, Hrt201d) { check_map(test::map_path("movingai/hrt201d.map"), "hrt201d.map.scen"); }
TEST(RealMap, Berlin) {
    check_map(test::map_path("movingai/Berlin_0_512.map"), "Berlin_0_512.map.scen");
}
TEST(RealMap, SixteenRooms) {
    check_map(test::map_path("movingai/16room_000.map"), "16room_000.map.scen");
}
TEST(RealMap, Random512) {
    check_map(test::map_path("movingai/random512-20-0.map"), "random512-20-0.map.scen");
}

// python_motion_planning's default problem (its ACO: ~11 s, paths 13% over the optimum).
TEST(RealMap, PythonMotionPlanningDefaultProblem) {
    const Grid g = read_map(test::map_path("peers/pmp51x31.map")).grid;
    const Problem p{g, {5, 5}, {45, 25}};
    const PlanResult best = make_planner("astar")->plan(p, {});
    ASSERT_TRUE(best.solved());
    auto saco = make_planner("saco");
    std::vector<double> ratio;
    for (int seed = 101; seed <= 120; ++seed) {
        PlanContext c;
        c.seed = static_cast<std::uint64_t>(seed);
        const PlanResult r = saco->plan(p, c);
        ASSERT_TRUE(r.solved()) << seed;
        ASSERT_TRUE(valid_walk(g, r.path, p.start, p.goal));
        ratio.push_back(compute_metrics(std::span<const Cell>(r.path)).length / best.cost);
    }
    EXPECT_LE(median(ratio), 1.01);
}

TEST(RealMapLarge, Nav2Warehouse) {
    const std::string file = std::string(SACO_SOURCE_DIR) + "/../shared/maps/ros/warehouse.yaml";
    if (!fs::exists(file)) GTEST_SKIP() << "not here: " << file;
    check_map(file, "");
}

}  // namespace
}  // namespace saco
