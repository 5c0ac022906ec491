#include "saco/smoothing/smoothing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "saco/core/error.hpp"
#include "saco/core/rng.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

constexpr MotionModel kNoCut{Connectivity::Eight, CornerRule::NoCornerCutting};
constexpr MotionModel kOneSide{Connectivity::Eight, CornerRule::AllowIfOneSideFree};
constexpr MotionModel kAllow{Connectivity::Eight, CornerRule::Allow};

std::vector<Point> pts(std::initializer_list<Point> list) { return list; }

// ---------------------------------------------------------------------------------------------
// segment_is_free

TEST(SegmentIsFree, StraightAndDiagonalLines) {
    const Grid g = test::grid_from_rows({
        ".....",
        "..#..",
        ".....",
    });
    EXPECT_TRUE(segment_is_free(g, {0, 0}, {4, 0}, kNoCut));
    EXPECT_FALSE(segment_is_free(g, {0, 1}, {4, 1}, kNoCut));
    EXPECT_TRUE(segment_is_free(g, {0, 2}, {4, 2}, kNoCut));
    EXPECT_FALSE(segment_is_free(g, {0, 0}, {4, 2}, kAllow));  // through the centre of (2,1)
    EXPECT_TRUE(segment_is_free(g, {0, 0}, {0, 0}, kNoCut));
    EXPECT_FALSE(segment_is_free(g, {2, 1}, {2, 1}, kNoCut));
}

TEST(SegmentIsFree, SupercoverTouchesEveryCrossedCell) {
    // (0,0) -> (3,1) enters (1,0), passes the corner (1.5, 0.5) exactly, then enters (2,1)
    // and (3,1); (2,0) and (1,1) are the cells beside the corner.
    const Grid g = test::grid_from_rows({"....", "#..."});
    EXPECT_TRUE(segment_is_free(g, {0, 0}, {3, 1}, kNoCut));
    const Grid g2 = test::grid_from_rows({"....", ".#.."});
    EXPECT_FALSE(segment_is_free(g2, {0, 0}, {3, 1}, kNoCut));   // (1,1) beside the corner
    EXPECT_TRUE(segment_is_free(g2, {0, 0}, {3, 1}, kOneSide));  // (2,0) is free
    const Grid g3 = test::grid_from_rows({"..#.", "...."});
    EXPECT_FALSE(segment_is_free(g3, {0, 0}, {3, 1}, kNoCut));
    EXPECT_TRUE(segment_is_free(g3, {0, 0}, {3, 1}, kAllow));
    // (0,0) -> (2,1): crosses y = 0.5 at x = 1, inside cell (1,*): enters (1,0) and (1,1).
    const Grid g4 = test::grid_from_rows({"...", ".#."});
    EXPECT_FALSE(segment_is_free(g4, {0, 0}, {2, 1}, kAllow));
    const Grid g5 = test::grid_from_rows({".#.", "..."});
    EXPECT_FALSE(segment_is_free(g5, {0, 0}, {2, 1}, kAllow));
}

TEST(SegmentIsFree, CornerRuleAtExactCorners) {
    const Grid one_side = test::grid_from_rows({"..", "#."});
    EXPECT_FALSE(segment_is_free(one_side, {0, 0}, {1, 1}, kNoCut));
    EXPECT_TRUE(segment_is_free(one_side, {0, 0}, {1, 1}, kOneSide));
    EXPECT_TRUE(segment_is_free(one_side, {0, 0}, {1, 1}, kAllow));
    const Grid both = test::grid_from_rows({".#", "#."});
    EXPECT_FALSE(segment_is_free(both, {0, 0}, {1, 1}, kOneSide));
    EXPECT_TRUE(segment_is_free(both, {0, 0}, {1, 1}, kAllow));
    // Four-connected motion never squeezes between diagonal cells.
    EXPECT_FALSE(
        segment_is_free(one_side, {0, 0}, {1, 1}, {Connectivity::Four, CornerRule::Allow}));
}

TEST(SegmentIsFree, BorderRunningNeedsBothSides) {
    const Grid g = test::grid_from_rows({"...", "#.."});
    // Along the border y = 0.5 between rows 0 and 1.
    EXPECT_FALSE(segment_is_free(g, {0, 0.5}, {2, 0.5}, kAllow));
    EXPECT_TRUE(segment_is_free(g, {1, 0.5}, {2, 0.5}, kAllow));
    EXPECT_FALSE(segment_is_free(g, {0.5, 0}, {0.5, 1}, kAllow));  // along x = 0.5
    // Ending exactly at a corner counts as passing it: (0,0) -> (0.5,0.5) then onwards.
    EXPECT_FALSE(segment_is_free(g, {0, 0}, {0.5, 0.5}, kNoCut));
    EXPECT_TRUE(segment_is_free(g, {0, 0}, {0.5, 0.5}, kOneSide));
}

TEST(SegmentIsFree, OutsideOrNonFiniteIsNotFree) {
    const Grid g(4, 4);
    EXPECT_FALSE(segment_is_free(g, {0, 0}, {4, 0}, kAllow));
    EXPECT_FALSE(segment_is_free(g, {-0.5, 0}, {1, 0}, kAllow));
    EXPECT_FALSE(segment_is_free(g, {0, 0}, {std::numeric_limits<double>::quiet_NaN(), 1}, kAllow));
    EXPECT_FALSE(segment_is_free(g, {0, 0}, {1e300, 1}, kAllow));
    EXPECT_TRUE(segment_is_free(g, {-0.49, -0.49}, {3.49, 3.49}, kNoCut));
}

TEST(SegmentIsFree, MatchesDenseSamplingOnRandomMaps) {
    // Cross-check against sampling: any sample strictly inside a blocked cell means not free.
    int checked = 0;
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        const Grid g = test::random_grid(12, 9, 0.15, seed);
        Rng rng(seed);
        for (int k = 0; k < 60; ++k) {
            const Cell a{static_cast<std::int32_t>(rng.below(12)),
                         static_cast<std::int32_t>(rng.below(9))};
            const Cell b{static_cast<std::int32_t>(rng.below(12)),
                         static_cast<std::int32_t>(rng.below(9))};
            bool sample_hit = false;
            for (int s = 0; s <= 4000 && !sample_hit; ++s) {
                const double t = s / 4000.0;
                const double x = a.x + t * (b.x - a.x) + 0.5, y = a.y + t * (b.y - a.y) + 0.5;
                if (x == std::floor(x) || y == std::floor(y)) continue;  // on a border
                sample_hit = g.is_blocked({static_cast<std::int32_t>(std::floor(x)),
                                           static_cast<std::int32_t>(std::floor(y))});
            }
            if (sample_hit) {
                EXPECT_FALSE(segment_is_free(g, centre(a), centre(b), kAllow))
                    << to_string(a) << " " << to_string(b);
                ++checked;
            }
            // Under NoCornerCutting a free segment is also free under the looser rules.
            if (segment_is_free(g, centre(a), centre(b), kNoCut)) {
                EXPECT_TRUE(segment_is_free(g, centre(a), centre(b), kOneSide));
                EXPECT_TRUE(segment_is_free(g, centre(a), centre(b), kAllow));
            }
        }
    }
    EXPECT_GT(checked, 100);
}

TEST(SegmentIsFree, AgreesWithTheMotionModelOnSingleSteps) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const Grid g = test::random_grid(8, 8, 0.3, seed);
        for (const MotionModel& m : {kNoCut, kOneSide, kAllow}) {
            for (std::int32_t y = 0; y < 8; ++y) {
                for (std::int32_t x = 0; x < 8; ++x) {
                    const Cell c{x, y};
                    if (g.is_blocked(c)) continue;
                    for (int dir = 0; dir < kNumDirections; ++dir) {
                        const Cell n = step(c, dir);
                        if (!g.in_bounds(n)) continue;
                        EXPECT_EQ(segment_is_free(g, centre(c), centre(n), m),
                                  m.can_step(g, c, dir))
                            << to_string(c) << " dir " << dir << " " << to_string(m.corner);
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// prune_path

std::vector<Cell> plan(const Problem& p) {
    auto planner = make_planner("astar");
    const auto r = planner->plan(p, {});
    return r.solved() ? r.path : std::vector<Cell>{};
}

TEST(PrunePath, StraightCorridorGivesTwoPoints) {
    const Grid g = test::grid_from_rows({"#######", ".......", "#######"});
    const Problem p{g, {0, 1}, {6, 1}};
    const auto raw = plan(p);
    ASSERT_FALSE(raw.empty());
    EXPECT_EQ(prune_path(p, raw), pts({{0, 1}, {6, 1}}));
}

TEST(PrunePath, LShapedRoomKeepsTheCorner) {
    const Grid g = test::grid_from_rows({
        "...####",
        "...####",
        "...####",
        ".......",
        ".......",
    });
    const Problem p{g, {0, 0}, {6, 4}};
    const auto raw = plan(p);
    ASSERT_FALSE(raw.empty());
    const auto pruned = prune_path(p, raw);
    ASSERT_EQ(pruned.size(), 3u);
    EXPECT_EQ(pruned.front(), centre(p.start));
    EXPECT_EQ(pruned.back(), centre(p.goal));
    for (std::size_t i = 1; i < pruned.size(); ++i) {
        EXPECT_TRUE(segment_is_free(g, pruned[i - 1], pruned[i], p.motion));
    }
}

TEST(PrunePath, StaircaseOnAnEmptyMapGivesTwoPoints) {
    const Grid g(8, 5);
    const std::vector<Cell> stairs = {{0, 0}, {1, 0}, {2, 1}, {3, 1},
                                      {4, 2}, {5, 2}, {6, 3}, {7, 4}};
    const Problem p{g, {0, 0}, {7, 4}};
    EXPECT_EQ(prune_path(p, stairs), pts({{0, 0}, {7, 4}}));
}

TEST(PrunePath, ObstacleCornerIsCutOnlyWhenTheRuleAllows) {
    const Grid g = test::grid_from_rows({"..", "#."});
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {1, 1}};
    Problem p{g, {0, 0}, {1, 1}};
    p.motion = kNoCut;  // the shortcut would pass the corner of (0,1)
    EXPECT_EQ(prune_path(p, path), pts({{0, 0}, {1, 0}, {1, 1}}));
    p.motion = kOneSide;
    EXPECT_EQ(prune_path(p, path), pts({{0, 0}, {1, 1}}));
    p.motion = kAllow;
    EXPECT_EQ(prune_path(p, path), pts({{0, 0}, {1, 1}}));
}

TEST(PrunePath, LongerShortcutPastAnObstacleCorner) {
    const Grid g = test::grid_from_rows({
        ".....",
        "..#..",
        ".....",
    });
    const std::vector<Cell> path = {{0, 1}, {1, 0}, {2, 0}, {3, 0}, {4, 1}};
    Problem p{g, {0, 1}, {4, 1}};
    p.motion = kNoCut;
    // (0,1) -> (3,0) would pass the corner (1.5, 0.5) of the obstacle (2,1).
    EXPECT_EQ(prune_path(p, path), pts({{0, 1}, {2, 0}, {4, 1}}));
    p.motion = kAllow;
    EXPECT_EQ(prune_path(p, path), pts({{0, 1}, {3, 0}, {4, 1}}));
}

TEST(PrunePath, TurnLimitBlocksSharpShortcuts) {
    // Around the end of a wall: the shortcut (7,0) -> (7,2) turns by 90 degrees at (7,0), where
    // the raw path turned by 45 only.
    const Grid g = test::grid_from_rows({
        ".........",
        "#######..",
        ".........",
    });
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 0}, {3, 0}, {4, 0}, {5, 0},
                                    {6, 0}, {7, 0}, {8, 1}, {7, 2}, {6, 2}, {5, 2},
                                    {4, 2}, {3, 2}, {2, 2}, {1, 2}, {0, 2}};
    Problem p{g, {0, 0}, {0, 2}};
    EXPECT_EQ(prune_path(p, path), pts({{0, 0}, {7, 0}, {7, 2}, {0, 2}}));
    p.constraints.max_turn_deg = 45.0;
    // Only the raw path's own 90-degree turn at (8,1) remains above the limit.
    EXPECT_EQ(prune_path(p, path), pts({{0, 0}, {7, 0}, {8, 1}, {7, 2}, {0, 2}}));
}

TEST(PrunePath, ShortPaths) {
    const Grid g(3, 3);
    const Problem p{g, {1, 1}, {1, 1}};
    EXPECT_TRUE(prune_path(p, {}).empty());
    const std::vector<Cell> one = {{1, 1}};
    EXPECT_EQ(prune_path(p, one), pts({{1, 1}}));
}

// ---------------------------------------------------------------------------------------------
// smooth_curve and modes

TEST(SmoothCurve, RoundsCornersAndKeepsEndpoints) {
    const Grid g(10, 10);
    const Problem p{g, {0, 0}, {8, 8}};
    const auto wp = pts({{0, 0}, {8, 0}, {8, 8}});
    const auto curve = smooth_curve(p, wp, {0.1, 0.5});
    EXPECT_EQ(curve.front(), wp.front());
    EXPECT_EQ(curve.back(), wp.back());
    const auto m = compute_metrics(std::span<const Point>(curve));
    EXPECT_LT(m.length, 16.0);
    EXPECT_LT(m.max_turn_deg, 10.0);  // no sharp corner left
    for (std::size_t i = 1; i < curve.size(); ++i) {
        EXPECT_LE(std::hypot(curve[i].x - curve[i - 1].x, curve[i].y - curve[i - 1].y), 0.1 + 1e-9);
    }
}

TEST(SmoothCurve, ShrinksACornerThatWouldCollide) {
    // The diagonal passes the corner of (2,1) (allowed by the rule); the widest curve round the
    // corner at (2,2) would cut through (2,1), a smaller one does not.
    const Grid g = test::grid_from_rows({
        ".....",
        "..#..",
        ".....",
    });
    Problem p{g, {0, 0}, {4, 2}};
    p.motion = kAllow;
    const auto wp = pts({{0, 0}, {2, 2}, {4, 2}});
    ASSERT_TRUE(segment_is_free(g, wp[0], wp[1], p.motion));
    const auto curve = smooth_curve(p, wp, {0.1, 1.0});
    EXPECT_EQ(curve.front(), wp.front());
    EXPECT_EQ(curve.back(), wp.back());
    double nearest = 1e9;
    for (std::size_t i = 1; i < curve.size(); ++i) {
        EXPECT_TRUE(segment_is_free(g, curve[i - 1], curve[i], p.motion)) << i;
        nearest = std::min(nearest, std::hypot(curve[i].x - 2.0, curve[i].y - 2.0));
    }
    EXPECT_LT(compute_metrics(std::span<const Point>(curve)).max_turn_deg, 45.0);  // rounded
    // The fraction-1 curve passes 0.25 from the vertex (2,2), the accepted fraction-1/2 one about
    // 0.12.
    EXPECT_GT(nearest, 0.05);
    EXPECT_LT(nearest, 0.2);
}

TEST(SmoothCurve, ValidatesOptions) {
    const Grid g(3, 3);
    const Problem p{g, {0, 0}, {2, 2}};
    const auto wp = pts({{0, 0}, {2, 2}});
    EXPECT_THROW(smooth_curve(p, wp, {0.0, 0.5}), ConfigError);
    EXPECT_THROW(smooth_curve(p, wp, {std::numeric_limits<double>::quiet_NaN(), 0.5}), ConfigError);
    EXPECT_THROW(smooth_curve(p, wp, {0.1, 1.5}), ConfigError);
    EXPECT_THROW(smooth_curve(p, wp, {1e-12, 0.5}), LimitError);
}

TEST(SmoothMode, Names) {
    for (auto m : {SmoothMode::None, SmoothMode::Prune, SmoothMode::Curve}) {
        EXPECT_EQ(parse_smooth_mode(to_string(m)), m);
    }
    try {
        parse_smooth_mode("spline");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("none, prune, curve"), std::string::npos);
    }
    const Grid g(4, 1);
    const Problem p{g, {0, 0}, {3, 0}};
    const std::vector<Cell> raw = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    EXPECT_EQ(smooth(p, raw, SmoothMode::None).size(), 4u);
    EXPECT_EQ(smooth(p, raw, SmoothMode::Prune).size(), 2u);
    EXPECT_EQ(smooth(p, raw, SmoothMode::Curve).size(), 31u);
}

// ---------------------------------------------------------------------------------------------
// Properties over random maps

int raw_index(std::span<const Cell> raw, Point p) {
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (centre(raw[i]) == p) return static_cast<int>(i);
    }
    return -1;
}

TEST(SmoothingProperties, RandomMaps) {
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 150; ++seed) {
        const std::int32_t w = 8 + static_cast<std::int32_t>(seed % 25);
        const std::int32_t h = 6 + static_cast<std::int32_t>(seed * 7 % 21);
        const double density = 0.1 + 0.05 * static_cast<double>(seed % 5);
        const Grid g = test::random_grid(w, h, density, seed);
        const MotionModel motions[] = {
            kNoCut, kOneSide, kAllow, {Connectivity::Four, CornerRule::NoCornerCutting}};
        const MotionModel motion = motions[seed % 4];
        for (double max_turn : {180.0, 90.0}) {
            Problem p{g, {0, 0}, {w - 1, h - 1}, motion};
            p.constraints.max_turn_deg = max_turn;
            // Raw paths from plain A* (it ignores the turn limit; pruning must not add to it).
            const auto raw = plan(Problem{g, p.start, p.goal, motion});
            if (raw.empty()) continue;
            ++solved;
            const auto rm = compute_metrics(std::span<const Cell>(raw));
            const auto pruned = prune_path(p, raw);
            const auto pm = compute_metrics(std::span<const Point>(pruned));
            const std::string ctx =
                "seed " + std::to_string(seed) + " turn " + std::to_string(max_turn);
            ASSERT_GE(pruned.size(), 2u) << ctx;
            EXPECT_EQ(pruned.front(), centre(p.start)) << ctx;
            EXPECT_EQ(pruned.back(), centre(p.goal)) << ctx;
            EXPECT_LE(pm.length, rm.length + 1e-9) << ctx;
            EXPECT_LE(pm.inflection_points, rm.inflection_points) << ctx;
            for (std::size_t i = 1; i < pruned.size(); ++i) {
                EXPECT_TRUE(segment_is_free(g, pruned[i - 1], pruned[i], motion)) << ctx;
            }
            // Eq. 5: every kept vertex within the limit, or within what the raw path turned.
            for (std::size_t i = 1; i + 1 < pruned.size(); ++i) {
                const int r = raw_index(raw, pruned[i]);
                ASSERT_GT(r, 0) << ctx;
                const double raw_turn =
                    turn_angle_deg(centre(raw[r - 1]), centre(raw[r]), centre(raw[r + 1]));
                EXPECT_LE(turn_angle_deg(pruned[i - 1], pruned[i], pruned[i + 1]),
                          std::max(max_turn, raw_turn) + 1e-9)
                    << ctx << " vertex " << i;
            }
            const auto curve = smooth_curve(p, pruned, {});
            EXPECT_EQ(curve.front(), pruned.front()) << ctx;
            EXPECT_EQ(curve.back(), pruned.back()) << ctx;
            for (std::size_t i = 1; i < curve.size(); ++i) {
                EXPECT_TRUE(segment_is_free(g, curve[i - 1], curve[i], motion)) << ctx << " " << i;
            }
        }
    }
    EXPECT_GT(solved, 100);
}

}  // namespace
}  // namespace saco
