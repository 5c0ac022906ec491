#include "saco/planners/astar.hpp"

#include <gtest/gtest.h>

#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

TEST(GridSearch, GoesAroundAWall) {
    const Grid g = test::grid_from_rows({
        ".....",
        "..#..",
        "..#..",
        "..#..",
        ".....",
    });
    const Problem p{g, {0, 2}, {4, 2}};
    for (const char* name : {"astar", "dijkstra", "astar-euclidean", "astar-chebyshev"}) {
        auto planner = make_planner(name);
        const auto r = planner->plan(p, {});
        ASSERT_TRUE(r.solved()) << name;
        EXPECT_TRUE(check_path(p, r.path).ok) << name << ": " << check_path(p, r.path).problem;
        // Around the wall without cutting its corners: 4 straight steps and 2 diagonals.
        EXPECT_NEAR(r.cost, 4 + 2 * kSqrt2, 1e-9) << name;
    }
}

TEST(GridSearch, ReportsNoPathOnDisconnectedMap) {
    const Grid g = test::grid_from_rows({"..#..", "..#..", "..#.."});
    const Problem p{g, {0, 0}, {4, 0}};
    auto planner = make_planner("astar");
    EXPECT_EQ(planner->plan(p, {}).status, PlanStatus::NoPath);
}

}  // namespace
}  // namespace saco
