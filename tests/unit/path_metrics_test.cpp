#include "saco/metrics/path_metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "support/test_support.hpp"

namespace saco {
namespace {

TEST(TurnAngle, Eq8OnGridMoves) {
    EXPECT_NEAR(turn_angle_deg({0, 0}, {1, 0}, {2, 0}), 0.0, 1e-12);
    EXPECT_NEAR(turn_angle_deg({0, 0}, {1, 0}, {2, 1}), 45.0, 1e-12);
    EXPECT_NEAR(turn_angle_deg({0, 0}, {1, 0}, {1, 1}), 90.0, 1e-12);
    EXPECT_NEAR(turn_angle_deg({0, 0}, {1, 0}, {0, 1}), 135.0, 1e-12);
    EXPECT_NEAR(turn_angle_deg({0, 0}, {1, 0}, {0, 0}), 180.0, 1e-12);
    EXPECT_EQ(turn_angle_deg({0, 0}, {0, 0}, {1, 0}), 0.0);  // empty segment: no turn
}

TEST(TurnAngle, StraightOnIsTheFullFormulaBitForBit) {
    // The straight-on shortcut gives what the lengths and atan2 give, for grid and real points.
    const auto full = [](Point a, Point b, Point c) {
        const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
        const double nu = std::hypot(ux, uy), nv = std::hypot(vx, vy);
        if (nu == 0.0 || nv == 0.0) return 0.0;
        return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / kPi;
    };
    std::mt19937_64 rng(8);
    std::uniform_int_distribution<int> cell(-3, 3);
    std::uniform_real_distribution<double> real(-1e3, 1e3);
    int straight = 0;
    for (int i = 0; i < 200000; ++i) {
        Point a, b, c;
        if (i % 2 == 0) {
            a = {static_cast<double>(cell(rng)), static_cast<double>(cell(rng))};
            b = {static_cast<double>(cell(rng)), static_cast<double>(cell(rng))};
            c = {static_cast<double>(cell(rng)), static_cast<double>(cell(rng))};
        } else {
            a = {real(rng), real(rng)};
            b = {real(rng), real(rng)};
            const double t = i % 4 == 1 ? 0.25 * static_cast<double>(cell(rng)) : real(rng) / 7.0;
            c = {b.x + t * (b.x - a.x), b.y + t * (b.y - a.y)};  // often on the line a-b
        }
        const double want = full(a, b, c), got = turn_angle_deg(a, b, c);
        ASSERT_EQ(std::signbit(got), std::signbit(want));
        ASSERT_EQ(got, want) << a.x << "," << a.y << " " << b.x << "," << b.y << " " << c.x << ","
                             << c.y;
        if (got == 0.0) ++straight;
    }
    EXPECT_GT(straight, 10000);
}

TEST(PathMetrics, LengthTurnsAndInflections) {
    // Right 2, diagonal down-right 1, down 1: turns 45 then 45.
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 0}, {3, 1}, {3, 2}};
    const PathMetrics m = compute_metrics(std::span<const Cell>(path));
    EXPECT_NEAR(m.length, 3.0 + kSqrt2, 1e-12);
    EXPECT_EQ(m.inflection_points, 2);
    EXPECT_NEAR(m.turn_deg, 90.0, 1e-9);
    EXPECT_NEAR(m.max_turn_deg, 45.0, 1e-9);
    EXPECT_FALSE(m.min_clearance.has_value());
}

TEST(PathMetrics, CollinearWaypointsAreNotInflections) {
    const std::vector<Point> pts = {{0, 0}, {2, 2}, {2, 2}, {5, 5}, {5, 9}};
    const PathMetrics m = compute_metrics(std::span<const Point>(pts));
    EXPECT_EQ(m.inflection_points, 1);
    EXPECT_NEAR(m.length, 5 * kSqrt2 + 4, 1e-12);
}

TEST(PathMetrics, EmptyAndSingleCellPaths) {
    EXPECT_EQ(compute_metrics(std::span<const Cell>()).length, 0.0);
    const std::vector<Cell> one = {{3, 3}};
    const PathMetrics m = compute_metrics(std::span<const Cell>(one));
    EXPECT_EQ(m.length, 0.0);
    EXPECT_EQ(m.inflection_points, 0);
}

TEST(PathMetrics, MeanClearanceWeighsEverySample) {
    const Grid g = test::grid_from_rows({"#...."});
    const DistanceField field(g);
    // (1,0) -> (3,0): the start and 20 samples every 0.1 cell, which fall in cells 1 (x 1.1 to
    // 1.4), 2 (1.5 to 2.4) and 3 (2.5 to 3.0): (1 * 5 + 2 * 10 + 3 * 6) / 21.
    const std::vector<Cell> path = {{1, 0}, {2, 0}, {3, 0}};
    const PathMetrics m = compute_metrics(std::span<const Cell>(path), &field);
    ASSERT_TRUE(m.mean_clearance.has_value());
    EXPECT_NEAR(*m.mean_clearance, 43.0 / 21.0, 1e-12);
    EXPECT_EQ(*m.min_clearance, 1.0);
    EXPECT_FALSE(m.path_cost.has_value());
    EXPECT_FALSE(compute_metrics(std::span<const Cell>(path)).mean_clearance.has_value());
}

TEST(PathMetrics, NearLengthCountsTheStepsWithinTheDistance) {
    const Grid g = test::grid_from_rows({"#...."});
    const DistanceField field(g);
    // (1,0) -> (3,0) as above: the steps ending at x 1.1 to 1.4 lie in cell 1 (clearance 1),
    // those ending at 1.5 to 2.4 in cell 2 (clearance 2), the rest in cell 3.
    const std::vector<Cell> path = {{1, 0}, {2, 0}, {3, 0}};
    const auto near = [&](double d) {
        const PathMetrics m = compute_metrics(std::span<const Cell>(path), &field, d);
        EXPECT_EQ(m.near_distance, d);
        return m.near_length.value_or(-1.0);
    };
    EXPECT_NEAR(near(1.0), 0.4, 1e-12);
    EXPECT_NEAR(near(1.5), 0.4, 1e-12);
    EXPECT_NEAR(near(2.0), 1.4, 1e-12);
    EXPECT_NEAR(near(3.0), 2.0, 1e-12);
    EXPECT_NEAR(near(0.5), 0.0, 1e-12);
    // Not asked, or no field: absent.
    EXPECT_FALSE(compute_metrics(std::span<const Cell>(path), &field).near_length.has_value());
    EXPECT_FALSE(compute_metrics(std::span<const Cell>(path), nullptr, 2.0).near_length);
}

// The clearance metrics as defined: every sample every 0.1 cell computed and looked up. The
// library visits the samples of a move between neighbouring cells without computing each; the
// sums must be the same bit for bit.
struct SampledClearance {
    double min = -1.0, mean = -1.0, near = 0.0;
};
SampledClearance sampled_clearance(const std::vector<Point>& input, const DistanceField& field,
                                   double near_distance) {
    std::vector<Point> pts;
    for (Point p : input)
        if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
    long long least = -1, seen = 0;
    double sum = 0.0, near = 0.0;
    const auto visit = [&](Point p, double step) {
        const Cell c{static_cast<std::int32_t>(std::floor(p.x + 0.5)),
                     static_cast<std::int32_t>(std::floor(p.y + 0.5))};
        const long long sq = field.squared_at(c);
        if (sq < 0) return;
        if (least < 0 || sq < least) least = sq;
        sum += std::sqrt(static_cast<double>(sq));
        ++seen;
        if (near_distance > 0.0 && static_cast<double>(sq) <= near_distance * near_distance)
            near += step;
    };
    visit(pts.front(), 0.0);
    for (std::size_t i = 1; i < pts.size(); ++i) {
        const double len = std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
        const int n = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
        for (int s = 1; s <= n; ++s) {
            const double t = static_cast<double>(s) / n;
            visit({pts[i - 1].x + t * (pts[i].x - pts[i - 1].x),
                   pts[i - 1].y + t * (pts[i].y - pts[i - 1].y)},
                  len / n);
        }
    }
    SampledClearance r;
    if (least >= 0) r.min = std::sqrt(static_cast<double>(least));
    if (seen > 0) r.mean = sum / static_cast<double>(seen);
    r.near = near;
    return r;
}

TEST(PathMetrics, ClearanceIsEverySampleBitForBit) {
    std::mt19937_64 rng(31);
    for (int round = 0; round < 300; ++round) {
        const Grid g = test::random_grid(40, 30, 0.15, 100 + static_cast<std::uint64_t>(round));
        const DistanceField field(g);
        // A random walk of grid moves (both signs, axis and diagonal, repeats) with now and then
        // a longer jump or a point off the cell centres; in the later rounds mostly those.
        std::vector<Point> pts{{static_cast<double>(rng() % 40), static_cast<double>(rng() % 30)}};
        for (int k = 0; k < 120; ++k) {
            Point p = pts.back();
            const unsigned kind = static_cast<unsigned>(rng() % (round < 150 ? 20 : 3));
            if (kind == 0) {
                p = {static_cast<double>(rng() % 40), static_cast<double>(rng() % 30)};
            } else if (kind == 1) {
                p = {p.x + 0.25 * static_cast<double>(rng() % 5), p.y + 0.5};
            } else if (kind == 2) {  // anywhere, any angle (a smoothed path's segments)
                p = {static_cast<double>(rng() % 39000) / 1000.0,
                     static_cast<double>(rng() % 29000) / 1000.0};
            } else {
                p.x += static_cast<double>(static_cast<int>(rng() % 3) - 1);
                p.y += static_cast<double>(static_cast<int>(rng() % 3) - 1);
            }
            pts.push_back({std::clamp(p.x, 0.0, 39.0), std::clamp(p.y, 0.0, 29.0)});
        }
        const double near_distance = static_cast<double>(rng() % 4);
        const SampledClearance want = sampled_clearance(pts, field, near_distance);
        const PathMetrics got = compute_metrics(std::span<const Point>(pts), &field, near_distance);
        ASSERT_EQ(got.min_clearance.value_or(-1.0), want.min) << round;
        ASSERT_EQ(got.mean_clearance.value_or(-1.0), want.mean) << round;
        ASSERT_EQ(got.near_length.value_or(0.0), want.near) << round;
    }
}

TEST(PathMetrics, MinClearanceFromTheDistanceField) {
    const Grid g = test::grid_from_rows({
        ".....",
        ".....",
        "....#",
    });
    const DistanceField field(g);
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 1}, {3, 1}};
    const PathMetrics m = compute_metrics(std::span<const Cell>(path), &field);
    ASSERT_TRUE(m.min_clearance.has_value());
    EXPECT_NEAR(*m.min_clearance, kSqrt2, 1e-12);  // (3,1) is diagonal to the obstacle (4,2)
}

TEST(DistanceField, ExactEuclideanDistances) {
    const Grid g = test::random_grid(23, 17, 0.05, 11);
    const DistanceField field(g);
    for (int y = 0; y < g.height(); ++y) {
        for (int x = 0; x < g.width(); ++x) {
            long long best = -1;
            for (int v = 0; v < g.height(); ++v) {
                for (int u = 0; u < g.width(); ++u) {
                    if (!g.is_blocked({u, v})) continue;
                    const long long d = 1LL * (u - x) * (u - x) + 1LL * (v - y) * (v - y);
                    if (best < 0 || d < best) best = d;
                }
            }
            ASSERT_EQ(field.squared_at({x, y}), best) << x << "," << y;
        }
    }
}

TEST(DistanceField, NoObstaclesMeansNoDistance) {
    const Grid g(4, 4);
    const DistanceField field(g);
    EXPECT_FALSE(field.has_obstacles());
    EXPECT_FALSE(field.at({1, 1}).has_value());
}

TEST(CheckPath, ReportsTheFirstViolation) {
    const Grid g = test::grid_from_rows({
        "...",
        ".#.",
        "...",
    });
    const Problem p{g, {0, 0}, {2, 2}};
    EXPECT_TRUE(check_path(p, std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}}).ok);
    EXPECT_FALSE(check_path(p, std::vector<Cell>{{0, 0}, {1, 1}, {2, 2}}).ok);  // blocked
    EXPECT_FALSE(check_path(p, std::vector<Cell>{{0, 0}, {2, 0}, {2, 2}}).ok);  // jumps
    EXPECT_FALSE(check_path(p, std::vector<Cell>{{1, 0}, {2, 0}, {2, 1}, {2, 2}}).ok);
    EXPECT_FALSE(check_path(p, std::vector<Cell>{}).ok);
    // Diagonal past the obstacle's corner: refused without corner cutting, allowed with it.
    const std::vector<Cell> cut = {{0, 0}, {1, 0}, {2, 1}, {2, 2}};
    EXPECT_FALSE(check_path(p, cut).ok);
    const Problem allow{g, {0, 0}, {2, 2}, MotionModel{Connectivity::Eight, CornerRule::Allow}};
    EXPECT_TRUE(check_path(allow, cut).ok);
    const Problem four{g, {0, 0}, {2, 2}, MotionModel{Connectivity::Four}};
    EXPECT_TRUE(check_path(four, std::vector<Cell>{{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}}).ok);
    EXPECT_FALSE(check_path(four, std::vector<Cell>{{0, 0}, {0, 1}, {1, 2}, {2, 2}}).ok);
}

}  // namespace
}  // namespace saco
