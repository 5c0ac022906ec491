// Exact segment clearance (saco/map/segment_clearance.hpp) against references of its own: dense
// sampling with the point-to-square distance, and a scan of every blocked cell.

#include "saco/map/segment_clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "saco/core/rng.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

double point_to_square(Point p, Cell c) {
    return std::hypot(std::max(0.0, std::abs(p.x - c.x) - 0.5),
                      std::max(0.0, std::abs(p.y - c.y) - 0.5));
}

TEST(SegmentSquareDistance, KnownValues) {
    // Beside, above, diagonal to a corner, crossing and touching the square of (0,0).
    EXPECT_DOUBLE_EQ(segment_square_distance({2, -3}, {2, 3}, {0, 0}), 1.5);
    EXPECT_DOUBLE_EQ(segment_square_distance({-3, 2}, {3, 2}, {0, 0}), 1.5);
    EXPECT_NEAR(segment_square_distance({1.5, 0.5}, {0.5, 1.5}, {0, 0}), std::sqrt(0.5), 1e-15);
    EXPECT_EQ(segment_square_distance({-2, -2}, {2, 2}, {0, 0}), 0.0);
    EXPECT_EQ(segment_square_distance({0.5, -2}, {0.5, 2}, {0, 0}), 0.0);
    EXPECT_DOUBLE_EQ(segment_square_distance({3, 0}, {3, 0}, {0, 0}), 2.5);
}

TEST(SegmentSquareDistance, MatchesDenseSampling) {
    Rng rng(7);
    for (int i = 0; i < 3000; ++i) {
        const Point a{rng.uniform01() * 10 - 5, rng.uniform01() * 10 - 5};
        const Point b{rng.uniform01() * 10 - 5, rng.uniform01() * 10 - 5};
        const Cell c{static_cast<std::int32_t>(rng.uniform01() * 6) - 3,
                     static_cast<std::int32_t>(rng.uniform01() * 6) - 3};
        const double exact = segment_square_distance(a, b, c);
        constexpr int kSamples = 4000;
        double sampled = 1e300;
        for (int k = 0; k <= kSamples; ++k) {
            const double t = static_cast<double>(k) / kSamples;
            sampled = std::min(sampled,
                               point_to_square({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}, c));
        }
        // The distance is 1-Lipschitz along the segment: samples miss at most half a step.
        const double step = std::hypot(b.x - a.x, b.y - a.y) / kSamples;
        EXPECT_LE(exact, sampled + 1e-12) << i;
        EXPECT_GE(exact, sampled - step / 2 - 1e-12) << i;
    }
}

TEST(SegmentObstacleDistance, EqualsTheNearestBlockedCellOverTheWholeMap) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const Grid g = test::random_grid(17, 13, 0.08, seed);
        Rng rng(seed * 31);
        for (int i = 0; i < 60; ++i) {
            // Some endpoints off the map: cells outside it are no obstacles.
            const Point a{rng.uniform01() * 19 - 1.5, rng.uniform01() * 15 - 1.5};
            const Point b{rng.uniform01() * 19 - 1.5, rng.uniform01() * 15 - 1.5};
            const double limit = 0.2 + rng.uniform01() * 5;
            double reference = limit;
            for (std::int32_t y = 0; y < g.height(); ++y)
                for (std::int32_t x = 0; x < g.width(); ++x)
                    if (g.is_blocked({x, y}))
                        reference = std::min(reference, segment_square_distance(a, b, {x, y}));
            EXPECT_EQ(segment_obstacle_distance(g, a, b, limit), reference) << seed << " " << i;
            EXPECT_EQ(segment_keeps_clearance(g, a, b, limit), reference >= limit - 1e-9);
        }
    }
}

TEST(SegmentObstacleDistance, EdgeCases) {
    const Grid empty(5, 5);
    EXPECT_EQ(segment_obstacle_distance(empty, {0, 0}, {4, 4}, 3.0), 3.0);
    EXPECT_TRUE(segment_keeps_clearance(empty, {0, 0}, {4, 4}, 100.0));
    const Grid g = test::grid_from_rows({".....", "..#..", "....."});
    // A radius of 0 is always kept; a segment exactly the radius away keeps it.
    EXPECT_TRUE(segment_keeps_clearance(g, {0, 1}, {4, 1}, 0.0));
    EXPECT_EQ(segment_obstacle_distance(g, {0, 1}, {4, 1}, 2.0), 0.0);
    EXPECT_DOUBLE_EQ(segment_obstacle_distance(g, {0, 0}, {1, 0}, 2.0), std::hypot(0.5, 0.5));
    EXPECT_TRUE(segment_keeps_clearance(g, {0, 0}, {1, 0}, std::hypot(0.5, 0.5)));
    EXPECT_FALSE(segment_keeps_clearance(g, {0, 0}, {1, 0}, std::hypot(0.5, 0.5) + 1e-6));
    // A point: its own distance.
    const Point p{4, 2};
    EXPECT_DOUBLE_EQ(polyline_obstacle_distance(g, std::span<const Point>(&p, 1), 9.0),
                     std::hypot(1.5, 0.5));
    const std::vector<Point> line{{0, 0}, {4, 0}, {4, 2}};
    EXPECT_DOUBLE_EQ(polyline_obstacle_distance(g, line, 9.0), 0.5);
}

}  // namespace
}  // namespace saco
