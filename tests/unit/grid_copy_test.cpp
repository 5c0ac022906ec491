// Grid copies share their cells until one changes a cell: every copy still behaves as a value of
// its own.

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <thread>
#include <utility>
#include <vector>

#include "saco/core/grid.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

TEST(GridCopy, ACopySharesTheCellsUntilEitherChanges) {
    Grid a = test::random_grid(30, 20, 0.3, 1);
    const std::vector<std::uint8_t> before = a.data();
    Grid b = a;
    EXPECT_EQ(&a.data(), &b.data());  // the same cells, not a second copy
    EXPECT_EQ(b, a);

    b.set_blocked({3, 4}, !a.is_blocked({3, 4}));
    EXPECT_NE(&a.data(), &b.data());
    EXPECT_EQ(a.data(), before);  // the source is unchanged
    EXPECT_NE(b.is_blocked({3, 4}), a.is_blocked({3, 4}));
    EXPECT_FALSE(b == a);

    // The source changed in turn: its own cells, nothing of b's.
    const std::vector<std::uint8_t> b_cells = b.data();
    Grid c = a;
    a.set_blocked({5, 6}, !a.is_blocked({5, 6}));
    EXPECT_EQ(b.data(), b_cells);
    EXPECT_EQ(c.data(), before);
    EXPECT_NE(a.data(), before);
}

TEST(GridCopy, ASoleHolderChangesInPlace) {
    Grid a(10, 10);
    const std::uint8_t* cells = a.data().data();
    a.set_blocked({1, 1});
    EXPECT_EQ(a.data().data(), cells);
    {
        const Grid b = a;  // gone again before the next change
    }
    a.set_blocked({2, 2});
    EXPECT_EQ(a.data().data(), cells);
    EXPECT_TRUE(a.is_blocked({1, 1}));
    EXPECT_TRUE(a.is_blocked({2, 2}));
}

TEST(GridCopy, AssignmentAndMoveKeepValueSemantics) {
    Grid a = test::random_grid(12, 9, 0.4, 2);
    Grid b = test::random_grid(12, 9, 0.4, 3);
    const std::vector<std::uint8_t> a_cells = a.data();
    b = a;
    EXPECT_EQ(b.data(), a_cells);
    const Grid& same = b;
    b = same;  // self-assignment keeps the cells
    EXPECT_EQ(b.data(), a_cells);
    Grid moved = std::move(b);
    EXPECT_EQ(moved.data(), a_cells);
    moved.set_blocked({0, 0}, !moved.is_blocked({0, 0}));
    EXPECT_EQ(a.data(), a_cells);
    Grid d = test::random_grid(3, 3, 0.5, 4);
    d = std::move(moved);
    EXPECT_NE(d.data(), a_cells);
    EXPECT_EQ(d.width(), 12);
    const Grid empty;
    EXPECT_TRUE(empty.data().empty());
    Grid from_empty = empty;
    EXPECT_TRUE(from_empty.data().empty());
    EXPECT_EQ(from_empty, empty);
}

// Copies made, changed and dropped on several threads at once: each keeps its own cells
// (under ThreadSanitizer, no race between a holder's reads and another's write in place).
TEST(GridCopy, CopiesOnThreadsStayTheirOwn) {
    const Grid source = test::random_grid(64, 64, 0.3, 5);
    const std::vector<std::uint8_t> want = source.data();
    std::vector<std::thread> threads;
    std::vector<int> wrong(4, 0);
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            std::mt19937_64 rng(static_cast<std::uint64_t>(t));
            for (int round = 0; round < 200; ++round) {
                Grid mine = source;
                const Cell c{static_cast<std::int32_t>(rng() % 64),
                             static_cast<std::int32_t>(rng() % 64)};
                const bool was = mine.is_blocked(c);
                mine.set_blocked(c, !was);
                if (mine.is_blocked(c) == was) ++wrong[static_cast<std::size_t>(t)];
                Grid other = mine;  // shared again, then dropped while mine changes back
                mine.set_blocked(c, was);
                if (other.is_blocked(c) == was || mine.data() != want)
                    ++wrong[static_cast<std::size_t>(t)];
            }
        });
    }
    for (auto& th : threads) th.join();
    for (int t = 0; t < 4; ++t) EXPECT_EQ(wrong[static_cast<std::size_t>(t)], 0) << t;
    EXPECT_EQ(source.data(), want);
}

}  // namespace
}  // namespace saco
