// LocalClearance against its oracle, the whole-map DistanceField: every cell of random maps
// and of the bundled maps has the same squared distance, and the same absent values.

#include "saco/map/local_clearance.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <string>

#include "saco/io/map_io.hpp"
#include "saco/map/distance_field.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

/// Every cell, a few outside the map, in an order that makes the memo hold cells of both far
/// and near rows before they are asked again.
void expect_same(const Grid& g, const std::string& what) {
    const DistanceField field(g);
    const LocalClearance local(g);
    ASSERT_EQ(local.has_obstacles(), field.has_obstacles()) << what;
    for (const Cell c : {Cell{-1, 0}, Cell{0, -1}, Cell{g.width(), 0}, Cell{0, g.height()}})
        EXPECT_EQ(local.squared_at(c), -1) << what;
    for (int pass = 0; pass < 2; ++pass) {
        for (std::int32_t y = pass; y < g.height(); y += 2) {
            for (std::int32_t x = 0; x < g.width(); ++x) {
                const Cell c{x, y};
                ASSERT_EQ(local.squared_at(c), field.squared_at(c))
                    << what << " at " << to_string(c);
            }
        }
    }
    // Asked again, in another order.
    for (std::int32_t y = 0; y < g.height(); y += 3)
        for (std::int32_t x = 0; x < g.width(); x += 5)
            ASSERT_EQ(local.squared_at({x, y}), field.squared_at({x, y})) << what;
    EXPECT_EQ(local.at({0, 0}), field.at({0, 0})) << what;
}

TEST(LocalClearance, EqualsTheDistanceFieldOnRandomMaps) {
    std::mt19937_64 rng(26);
    for (int i = 0; i < 300; ++i) {
        const auto w = static_cast<std::int32_t>(1 + rng() % 90);
        const auto h = static_cast<std::int32_t>(1 + rng() % 90);
        // Densities down to a few obstacles in a large map: long searches and long row scans.
        const double density = std::array{0.0, 0.0005, 0.003, 0.02, 0.1, 0.3, 0.6, 1.0}[i % 8];
        Grid g = test::random_grid(w, h, density, rng());
        if (i % 16 == 1) {  // a single obstacle in a corner or on an edge
            g = Grid(w, h);
            g.set_blocked({static_cast<std::int32_t>(rng() % 2) * (w - 1),
                           static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(h))});
        }
        expect_same(g, "random map " + std::to_string(i) + " (" + std::to_string(w) + "x" +
                           std::to_string(h) + ", density " + std::to_string(density) + ")");
    }
}

TEST(LocalClearance, EqualsTheDistanceFieldAlongWalksAndInRandomOrder) {
    // A path's cells (king's moves, the rows' free runs kept from one to the next, the previous
    // cell's nearest obstacle as the bound) and cells far apart (stale runs and bounds).
    std::mt19937_64 rng(2627);
    for (int i = 0; i < 200; ++i) {
        const auto w = static_cast<std::int32_t>(1 + rng() % 120);
        const auto h = static_cast<std::int32_t>(1 + rng() % 120);
        const double density = std::array{0.0005, 0.003, 0.02, 0.1, 0.3}[i % 5];
        const Grid g = test::random_grid(w, h, density, rng());
        const DistanceField field(g);
        const LocalClearance local(g);
        Cell c{static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(w)),
               static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(h))};
        for (int s = 0; s < 2000; ++s) {
            if (s % 50 == 49) {
                c = {static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(w)),
                     static_cast<std::int32_t>(rng() % static_cast<std::uint64_t>(h))};
            } else {
                const Cell next{c.x + static_cast<std::int32_t>(rng() % 3) - 1,
                                c.y + static_cast<std::int32_t>(rng() % 3) - 1};
                if (g.in_bounds(next)) c = next;
            }
            ASSERT_EQ(local.squared_at(c), field.squared_at(c))
                << "map " << i << " step " << s << " at " << to_string(c);
        }
    }
}

TEST(LocalClearance, EqualsTheDistanceFieldOnWideAndTallMaps) {
    // Rows longer than a word scan's step, with obstacles only far along them.
    Grid wide(700, 3);
    wide.set_blocked({693, 0});
    wide.set_blocked({2, 2});
    expect_same(wide, "wide");
    Grid tall(2, 500);
    tall.set_blocked({1, 499});
    expect_same(tall, "tall");
    expect_same(Grid(130, 70), "no obstacle");
    Grid one(1, 1);
    expect_same(one, "one free cell");
    one.set_blocked({0, 0});
    expect_same(one, "one blocked cell");
}

TEST(LocalClearance, EqualsTheDistanceFieldOnTheBundledMaps) {
    namespace fs = std::filesystem;
    int maps = 0;
    for (const auto& entry : fs::recursive_directory_iterator(test::map_path(""))) {
        const std::string ext = entry.path().extension().string();
        const std::string dir = entry.path().parent_path().filename().string();
        // MovingAI and ROS maps, the paper's and the classic matrices; not the fair set (its
        // many generated maps are like the random ones above) nor the cost images.
        const bool map_file = ext == ".map" || ext == ".yaml" ||
                              (ext == ".txt" && (dir == "paper" || dir == "classic"));
        if (!entry.is_regular_file() || !map_file) continue;
        if (entry.path().filename().string().find("costs") != std::string::npos) continue;
        const Grid g = read_map(entry.path().string()).grid;
        expect_same(g, entry.path().filename().string());
        ++maps;
    }
    EXPECT_GE(maps, 10);
}

}  // namespace
}  // namespace saco
