// The search's padded copy of a grid and its cache: reused while the grid's cells are the same
// (by revision, else by comparing the cells), rebuilt when any cell differs.

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "saco/core/grid.hpp"
#include "search/padded_grid.hpp"

namespace saco {
namespace {

Grid random_grid(std::int32_t w, std::int32_t h, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Grid g(w, h);
    for (std::int32_t y = 0; y < h; ++y)
        for (std::int32_t x = 0; x < w; ++x)
            if ((rng() & 3) == 0) g.set_blocked({x, y});
    return g;
}

void expect_copy_of(const detail::PaddedGrid& p, const Grid& g) {
    for (std::int32_t y = -1; y <= g.height(); ++y)
        for (std::int32_t x = -1; x <= g.width(); ++x)
            ASSERT_EQ(p.free(p.index({x, y})), g.is_free({x, y})) << x << "," << y;
}

TEST(PaddedGrid, KeepsItsCopyForTheSameCellsUnderAnotherRevision) {
    const Grid g = random_grid(37, 23, 1);
    detail::PaddedGrid p;
    ASSERT_TRUE(p.assign_cells_cached(g));
    expect_copy_of(p, g);
    const std::uint64_t built = p.version();

    ASSERT_TRUE(p.assign_cells_cached(g));  // the same revision
    EXPECT_EQ(p.version(), built);

    const Grid same(g.width(), g.height(), g.data());  // a new revision, the same cells
    ASSERT_NE(same.revision(), g.revision());
    ASSERT_TRUE(p.assign_cells_cached(same));
    EXPECT_EQ(p.version(), built);
    expect_copy_of(p, same);
}

TEST(PaddedGrid, RebuildsWhenAnyCellDiffers) {
    const Grid g = random_grid(29, 31, 2);
    std::mt19937_64 rng(3);
    for (int round = 0; round < 50; ++round) {
        detail::PaddedGrid p;
        ASSERT_TRUE(p.assign_cells_cached(g));
        const std::uint64_t built = p.version();
        const Cell c{static_cast<std::int32_t>(rng() % 29), static_cast<std::int32_t>(rng() % 31)};

        Grid changed = g;  // changed in place: a new revision
        changed.set_blocked(c, g.is_free(c));
        ASSERT_TRUE(p.assign_cells_cached(changed));
        EXPECT_NE(p.version(), built);
        expect_copy_of(p, changed);

        // Back to g's cells under a third revision: compared cell by cell, rebuilt again.
        const Grid back(g.width(), g.height(), g.data());
        const std::uint64_t rebuilt = p.version();
        ASSERT_TRUE(p.assign_cells_cached(back));
        EXPECT_NE(p.version(), rebuilt);
        expect_copy_of(p, back);
    }
}

TEST(PaddedGrid, RebuildsForAnotherShapeWithTheSameCellCount) {
    const Grid wide(40, 10);
    const Grid tall(10, 40);
    detail::PaddedGrid p;
    ASSERT_TRUE(p.assign_cells_cached(wide));
    const std::uint64_t built = p.version();
    ASSERT_TRUE(p.assign_cells_cached(tall));
    EXPECT_NE(p.version(), built);
    expect_copy_of(p, tall);
}

TEST(PaddedGrid, APlainAssignIsNotTakenForTheCache) {
    const Grid g = random_grid(16, 16, 4);
    detail::PaddedGrid p;
    ASSERT_TRUE(p.assign(g));
    const std::uint64_t built = p.version();
    ASSERT_TRUE(p.assign_cells_cached(g));
    EXPECT_NE(p.version(), built);
}

}  // namespace
}  // namespace saco
