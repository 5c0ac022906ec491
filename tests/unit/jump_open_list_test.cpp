// The jump point searches' open list (src/planners/jump_path.hpp) pops in the order of a binary
// heap under Later, through its sorted front and the front's spills into the heap; their node
// records start each query unseen without being cleared, also when made ahead of the first.
#include "planners/jump_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace saco::detail {
namespace {

// Pushes and pops drawn at random (f from few values, so that ties on f are common; g and node
// break them), against std::push_heap / std::pop_heap.
void check_against_heap(std::uint32_t seed, int steps, double pop_share, bool descending) {
    std::mt19937 rng(seed);
    JumpOpenList open;
    std::vector<OpenEntry> ref;
    for (int round = 0; round < 2; ++round) {  // the second round reuses the storage
        open.clear();
        ref.clear();
        double f = 100.0;
        for (int i = 0; i < steps; ++i) {
            if (!ref.empty() && std::uniform_real_distribution<double>(0, 1)(rng) < pop_share) {
                std::pop_heap(ref.begin(), ref.end(), Later{});
                const OpenEntry want = ref.back();
                ref.pop_back();
                const OpenEntry got = open.pop();
                ASSERT_EQ(got.f, want.f) << "seed " << seed << " step " << i;
                ASSERT_EQ(got.tie, want.tie) << "seed " << seed << " step " << i;
                continue;
            }
            // descending: each entry better than the last, so the front fills and spills.
            f = descending ? f - 0.5 : static_cast<double>(rng() % 7);
            const double g = static_cast<double>(rng() % 5);
            const auto node = static_cast<std::int32_t>(rng() % 1000);
            const OpenEntry e(f, g, node);
            open.push(e);
            ref.push_back(e);
            std::push_heap(ref.begin(), ref.end(), Later{});
        }
        while (!ref.empty()) {
            ASSERT_FALSE(open.empty());
            std::pop_heap(ref.begin(), ref.end(), Later{});
            const OpenEntry got = open.pop();
            ASSERT_EQ(got.f, ref.back().f) << "seed " << seed;
            ASSERT_EQ(got.tie, ref.back().tie) << "seed " << seed;
            ref.pop_back();
        }
        EXPECT_TRUE(open.empty());
    }
}

TEST(JumpOpenList, PopsInTheOrderOfABinaryHeap) {
    for (std::uint32_t seed = 1; seed <= 300; ++seed) {
        check_against_heap(seed, 400, 0.1 + 0.8 * static_cast<double>(seed % 5) / 4, false);
    }
}

TEST(JumpOpenList, SpillsAFullFrontIntoTheHeapInOrder) {
    for (std::uint32_t seed = 1; seed <= 50; ++seed) {
        check_against_heap(seed, 200, 0.05 * static_cast<double>(seed % 5), true);
    }
}

TEST(JumpNodes, ANewQuerySeesNoRecordOfThePrevious) {
    JumpNodes nodes;
    nodes.begin(10);
    JumpNode* n = nodes.data();
    n[3] = {1.5, 2, nodes.open() << 4 | 1u};
    n[4] = {2.5, 3, nodes.closed() << 4 | 8u};
    EXPECT_EQ(nodes[3].mark >> 4, nodes.open());
    EXPECT_EQ(nodes[4].mark >> 4, nodes.closed());
    nodes.begin(10);  // same size: kept, not cleared
    for (std::int32_t i = 0; i < 10; ++i) {
        EXPECT_NE(nodes[i].mark >> 4, nodes.open()) << i;
        EXPECT_NE(nodes[i].mark >> 4, nodes.closed()) << i;
    }
    nodes.begin(12);  // another size: fresh records
    for (std::int32_t i = 0; i < 12; ++i) EXPECT_EQ(nodes[i].mark, 0u) << i;
}

TEST(JumpNodes, RecordsMadeAheadServeTheQueriesUnseen) {
    JumpNodes nodes;
    nodes.allocate(10);  // a warm map's preparation
    JumpNode* made = nodes.data();
    ASSERT_NE(made, nullptr);
    for (std::int32_t i = 0; i < 10; ++i) EXPECT_EQ(nodes[i].mark, 0u) << i;
    nodes.begin(10);  // the first query keeps them
    EXPECT_EQ(nodes.data(), made);
    made[5] = {1.0, 4, nodes.closed() << 4 | 2u};
    nodes.allocate(10);  // the same size again: kept as they are
    nodes.begin(10);
    EXPECT_EQ(nodes.data(), made);
    for (std::int32_t i = 0; i < 10; ++i) {
        EXPECT_NE(nodes[i].mark >> 4, nodes.open()) << i;
        EXPECT_NE(nodes[i].mark >> 4, nodes.closed()) << i;
    }
    nodes.allocate(3);  // another size: fresh records
    for (std::int32_t i = 0; i < 3; ++i) EXPECT_EQ(nodes[i].mark, 0u) << i;
}

}  // namespace
}  // namespace saco::detail
