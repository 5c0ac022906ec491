// Grid::revision names a grid's contents, so the planners' per-map caches skip comparing every
// cell on each query; a stale revision would plan on the old map.
#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "saco/core/grid.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

TEST(GridRevision, CopiesKeepItAndEveryChangeGivesANewOne) {
    Grid a(8, 8);
    EXPECT_NE(a.revision(), 0u);
    const Grid copy = a;
    EXPECT_EQ(copy.revision(), a.revision());
    const std::uint64_t before = a.revision();
    a.set_blocked({3, 3});
    EXPECT_NE(a.revision(), before);
    EXPECT_NE(a.revision(), 0u);
    // Equality is the cells', not the revisions'.
    Grid b(8, 8);
    b.set_blocked({3, 3});
    EXPECT_NE(a.revision(), b.revision());
    EXPECT_EQ(a, b);
    EXPECT_NE(Grid(8, 8).revision(), Grid(8, 8).revision());
}

TEST(GridRevision, ThreadsNeverHandOutTheSameOne) {
    std::vector<std::vector<std::uint64_t>> seen(4);
    std::vector<std::thread> threads;
    for (auto& s : seen) {
        threads.emplace_back([&s] {
            for (int i = 0; i < 2000; ++i) s.push_back(Grid(2, 2).revision());
        });
    }
    for (auto& t : threads) t.join();
    std::vector<std::uint64_t> all;
    for (const auto& s : seen) all.insert(all.end(), s.begin(), s.end());
    std::sort(all.begin(), all.end());
    EXPECT_EQ(std::adjacent_find(all.begin(), all.end()), all.end());
}

// A planner object reused on one grid changed in place plans on the changed grid, cold and warm.
TEST(GridRevision, APlannerReusedOnAGridChangedInPlaceSeesTheChange) {
    for (const char* name : {"astar", "jps"}) {
        for (const bool warm : {false, true}) {
            const auto planner = make_planner(name);
            Grid grid(9, 9);
            const Problem p{grid, {0, 4}, {8, 4}};
            PlanContext ctx;
            ctx.warm = warm;
            const PlanResult open = planner->plan(p, ctx);
            ASSERT_EQ(open.status, PlanStatus::Solved);
            EXPECT_EQ(open.path.size(), 9u) << name;
            for (std::int32_t y = 0; y < 8; ++y) grid.set_blocked({4, y});
            const PlanResult walled = planner->plan(p, ctx);
            ASSERT_EQ(walled.status, PlanStatus::Solved) << name;
            for (const Cell c : walled.path) EXPECT_TRUE(grid.is_free(c)) << name;
            grid.set_blocked({4, 8});
            EXPECT_EQ(planner->plan(p, ctx).status, PlanStatus::NoPath) << name << warm;
        }
    }
}

}  // namespace
}  // namespace saco
