// Optimal planners against the optimal lengths of the MovingAI benchmark scenarios.

#include <gtest/gtest.h>

#include <cmath>

#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

struct ScenCase {
    std::string scen;
    int stride;  // every stride-th problem (1 = all)
    friend void PrintTo(const ScenCase& c, std::ostream* os) { *os << c.scen << " /" << c.stride; }
};

class MovingAIOptimal : public ::testing::TestWithParam<ScenCase> {};

void check_scenarios(const std::string& planner_name, const ScenCase& c, bool warm = false) {
    const std::string scen = test::map_path("movingai/" + c.scen);
    const auto problems = read_scen(scen);
    ASSERT_FALSE(problems.empty());
    const Grid grid = read_map(resolve_scen_map(scen, problems.front().map)).grid;
    auto planner = make_planner(planner_name);
    PlanContext context;
    context.warm = warm;
    int checked = 0;
    for (std::size_t i = 0; i < problems.size(); i += static_cast<std::size_t>(c.stride)) {
        const auto& sp = problems[i];
        const Problem p{grid, sp.start, sp.goal};
        const auto r = planner->plan(p, context);
        ASSERT_TRUE(r.solved()) << c.scen << ":" << sp.line;
        const double len = compute_metrics(std::span<const Cell>(r.path)).length;
        ASSERT_TRUE(scen_length_matches(len, sp))
            << planner_name << " " << c.scen << ":" << sp.line << " length " << len << " optimal "
            << sp.optimal_length;
        ++checked;
    }
    EXPECT_GT(checked, 0);
}

TEST_P(MovingAIOptimal, AStar) { check_scenarios("astar", GetParam()); }
TEST_P(MovingAIOptimal, JumpPointSearch) { check_scenarios("jps", GetParam()); }
// On a warm map: the jumps read from the pre-computed table.
TEST_P(MovingAIOptimal, JumpPointSearchWarm) { check_scenarios("jps", GetParam(), true); }
TEST_P(MovingAIOptimal, Dijkstra) {
    ScenCase c = GetParam();
    if (c.stride > 1) c.stride *= 4;  // Dijkstra explores far more: sample the big maps thinner
    check_scenarios("dijkstra", c);
}

INSTANTIATE_TEST_SUITE_P(
    Bundled, MovingAIOptimal,
    ::testing::Values(
        ScenCase{"random-32-32-10-even-1.scen", 1}, ScenCase{"random-32-32-10-random-1.scen", 1},
        ScenCase{"maze-32-32-2-even-1.scen", 1}, ScenCase{"maze-32-32-2-random-1.scen", 1},
        ScenCase{"room-32-32-4-even-1.scen", 1}, ScenCase{"room-32-32-4-random-1.scen", 1},
        ScenCase{"empty-48-48-even-1.scen", 1}, ScenCase{"empty-48-48-random-1.scen", 1},
        ScenCase{"warehouse-10-20-10-2-1-even-1.scen", 1},
        ScenCase{"warehouse-10-20-10-2-1-random-1.scen", 1}, ScenCase{"den312d-even-1.scen", 1},
        ScenCase{"den312d-random-1.scen", 1}, ScenCase{"den312d.map.scen", 1},
        ScenCase{"arena.map.scen", 1}, ScenCase{"arena2.map.scen", 3},
        ScenCase{"maze512-1-0.map.scen", 60}, ScenCase{"hrt201d.map.scen", 5},
        ScenCase{"Berlin_0_512.map.scen", 10}, ScenCase{"16room_000.map.scen", 10},
        ScenCase{"random512-20-0.map.scen", 10}),
    [](const auto& param_info) {
        std::string n = param_info.param.scen;
        for (char& ch : n) {
            if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
        }
        return n;
    });

}  // namespace
}  // namespace saco
