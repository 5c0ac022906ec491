// A cold jps query on a large map keeps its records in a 2 MiB table (SparseJumpNodes) and goes
// on with one record a cell when the table fills: the same search either way.

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "planners/sparse_jump_nodes.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using detail::JumpNode;
using detail::JumpNodes;
using detail::SparseJumpNodes;

TEST(SparseJumpNodes, FindsWhatItHoldsAndReadsUnreachedCellsAsUnreached) {
    SparseJumpNodes t;
    t.begin();
    std::mt19937_64 rng(1);
    std::vector<std::int32_t> keys;
    for (int k = 0; k < 20000; ++k) {
        const auto i = static_cast<std::int32_t>(rng() % 3000000);
        ASSERT_TRUE(t.has_room(1));
        JumpNode& n = t[i];
        if (n.g == std::numeric_limits<double>::infinity()) {
            // Fresh: open at an infinite g, which any real cost beats.
            EXPECT_EQ(n.mark >> 4, t.open());
            EXPECT_TRUE(detail::reach(n, 1e300, 7, 3, t.open(), t.closed()));
            n = {static_cast<double>(i), i + 1, t.open() << 4 | 2u};
            keys.push_back(i);
        }
    }
    for (std::int32_t i : keys) {
        EXPECT_EQ(t.at(i).g, static_cast<double>(i));
        EXPECT_EQ(t.at(i).parent, i + 1);
    }
    // A new query sees none of it.
    t.begin();
    for (std::int32_t i : keys) {
        JumpNode& n = t[i];
        EXPECT_EQ(n.g, std::numeric_limits<double>::infinity()) << i;
        EXPECT_EQ(n.parent, -1);
    }
}

TEST(SparseJumpNodes, HoldsAtMostItsLimit) {
    SparseJumpNodes t;
    t.begin();
    std::size_t held = 0;
    for (std::int32_t i = 0; t.has_room(1); ++i, ++held) t[i * 97];
    EXPECT_EQ(held, SparseJumpNodes::kLimit);
    EXPECT_FALSE(t.has_room(1));
    t.begin();
    EXPECT_TRUE(t.has_room(SparseJumpNodes::kLimit));
}

TEST(SparseJumpNodes, GoesOnAsPerCellRecordsWithTheSameStates) {
    SparseJumpNodes t;
    t.begin();
    t.begin();  // query 2: its marks differ from the dense records' below
    t[5] = {1.0, -1, t.open() << 4 | 8u};
    t[900] = {2.5, 5, t.closed() << 4 | 3u};
    t[77];  // reached by nothing yet: stays an unreached record
    JumpNodes dense;
    dense.begin(1000);
    t.to_dense(dense);
    EXPECT_EQ(dense[5].mark >> 4, dense.open());
    EXPECT_EQ(dense[5].mark & 15u, 8u);
    EXPECT_EQ(dense[5].g, 1.0);
    EXPECT_EQ(dense[900].mark >> 4, dense.closed());
    EXPECT_EQ(dense[900].mark & 15u, 3u);
    EXPECT_EQ(dense[900].parent, 5);
    EXPECT_TRUE(detail::reach(dense.data()[77], 4.0, 1, 0, dense.open(), dense.closed()));
    EXPECT_EQ(dense[6].mark, 0u);
}

// Cold queries on a map of more than kFromCells padded cells against the warm search (the jump
// table's, with records of its own a cell), which expands the same jump points in the same
// order: a query that fits the table and queries that outgrow it.
TEST(JpsSparseRecords, ColdSearchOnALargeMapIsTheWarmOne) {
    const std::int32_t w = 1100, h = 1000;
    ASSERT_GE(static_cast<std::size_t>(w + 2) * (h + 2), SparseJumpNodes::kFromCells);
    PlanContext warm;
    warm.warm = true;
    bool outgrown = false, fit = false;
    for (const double density : {0.02, 0.3}) {
        Grid g = test::random_grid(w, h, density, 9);
        const std::vector<std::pair<Cell, Cell>> ends = {
            {{0, 0}, {w - 1, h - 1}}, {{w / 2, 3}, {w / 2 + 40, 60}}, {{5, h - 1}, {w - 1, 0}}};
        for (const auto& [a, b] : ends) {
            g.set_blocked(a, false);
            g.set_blocked(b, false);
        }
        auto warm_jps = make_planner("jps");
        // One planner for all queries too: after a query outgrows the table, the map's later
        // queries take per-cell records from the start.
        auto shared_cold = make_planner("jps");
        for (const auto& [a, b] : ends) {
            for (const CornerRule rule : {CornerRule::NoCornerCutting, CornerRule::Allow}) {
                MotionModel motion;
                motion.corner = rule;
                const Problem p{g, a, b, motion};
                const PlanResult cold = make_planner("jps")->plan(p, {});
                const PlanResult again = shared_cold->plan(p, {});
                EXPECT_EQ(again.path, cold.path);
                EXPECT_EQ(again.stats.expansions, cold.stats.expansions);
                const PlanResult ref = warm_jps->plan(p, warm);
                ASSERT_EQ(cold.status, ref.status);
                EXPECT_EQ(cold.path, ref.path);
                EXPECT_EQ(cold.cost, ref.cost);
                EXPECT_EQ(cold.stats.expansions, ref.stats.expansions);
                EXPECT_EQ(cold.stats.generated, ref.stats.generated);
                (cold.stats.generated > SparseJumpNodes::kLimit ? outgrown : fit) = true;
            }
        }
    }
    EXPECT_TRUE(outgrown) << "no query outgrew the table";
    EXPECT_TRUE(fit) << "no query fitted the table";
}

}  // namespace
}  // namespace saco
