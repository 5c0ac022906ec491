#include "saco/map/inflation.hpp"

#include <gtest/gtest.h>

#include "map/inflation_detail.hpp"

#include <cmath>
#include <limits>

#include "saco/core/error.hpp"
#include "saco/core/rng.hpp"
#include "saco/core/stop_condition.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

// ---------------------------------------------------------------------------------------------
// Second expansion

/// Brute force: every cell against every obstacle cell, straight from the definitions.
Grid inflate_reference(const Grid& g, double m, InflationRule rule) {
    const double off = rule == InflationRule::Overlap ? 1.0 : 0.5;
    Grid out = g;
    for (std::int32_t y = 0; y < g.height(); ++y) {
        for (std::int32_t x = 0; x < g.width(); ++x) {
            double best = std::numeric_limits<double>::infinity();
            for (std::int32_t oy = 0; oy < g.height(); ++oy) {
                for (std::int32_t ox = 0; ox < g.width(); ++ox) {
                    if (g.is_free({ox, oy})) continue;
                    const double gx = std::max(0.0, std::abs(x - ox) - off);
                    const double gy = std::max(0.0, std::abs(y - oy) - off);
                    best = std::min(best, std::sqrt(gx * gx + gy * gy));
                }
            }
            const bool close = rule == InflationRule::Overlap ? best < m : best <= m + 1e-9;
            if (close) out.set_blocked({x, y});
        }
    }
    return out;
}

TEST(Inflate, HalfCellOverlapBlocksAllEightNeighbours) {
    const Grid g = test::grid_from_rows({".....", ".....", "..#..", ".....", "....."});
    const Grid expected = test::grid_from_rows({".....", ".###.", ".###.", ".###.", "....."});
    EXPECT_EQ(inflate(g, 0.5, InflationRule::Overlap), expected);
}

TEST(Inflate, HalfCellCentreBlocksOnlySideNeighbours) {
    const Grid g = test::grid_from_rows({".....", ".....", "..#..", ".....", "....."});
    const Grid expected = test::grid_from_rows({".....", "..#..", ".###.", "..#..", "....."});
    EXPECT_EQ(inflate(g, 0.5, InflationRule::Centre), expected);
}

TEST(Inflate, ZeroMarginAddsNothing) {
    const Grid g = test::random_grid(17, 11, 0.2, 3);
    EXPECT_EQ(inflate(g, 0.0, InflationRule::Overlap), g);
    EXPECT_EQ(inflate(g, 0.0, InflationRule::Centre), g);
}

TEST(Inflate, OneCellOverlapIsStrict) {
    // Cells two away have square-to-square distance 1, which is not < 1; a hair more blocks
    // them, but not the far diagonals (sqrt 2).
    const Grid g = test::grid_from_rows({".....", ".....", "..#..", ".....", "....."});
    EXPECT_EQ(inflate(g, 1.0, InflationRule::Overlap),
              test::grid_from_rows({".....", ".###.", ".###.", ".###.", "....."}));
    EXPECT_EQ(inflate(g, 1.0001, InflationRule::Overlap),
              test::grid_from_rows({".###.", "#####", "#####", "#####", ".###."}));
}

TEST(Inflate, RejectsBadMargins) {
    const Grid g(4, 4);
    for (double m : {-0.1, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
        EXPECT_THROW(inflate(g, m, InflationRule::Overlap), ConfigError) << m;
    }
}

TEST(Inflate, HugeMarginBlocksEverythingWhenAnyObstacle) {
    Grid g(40, 30);
    EXPECT_EQ(inflate(g, 1e9, InflationRule::Centre).blocked_count(), 0);
    g.set_blocked({3, 4});
    EXPECT_EQ(inflate(g, 1e9, InflationRule::Centre).blocked_count(), g.size());
    EXPECT_EQ(inflate(g, 1e9, InflationRule::Overlap).blocked_count(), g.size());
}

TEST(Inflate, MatchesBruteForceOnRandomGrids) {
    int cases = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const std::int32_t w = 5 + static_cast<std::int32_t>(seed * 7 % 23);
        const std::int32_t h = 4 + static_cast<std::int32_t>(seed * 5 % 19);
        const double density = seed % 3 == 0 ? 0.02 : (seed % 3 == 1 ? 0.1 : 0.3);
        const Grid g = test::random_grid(w, h, density, seed);
        for (double m : {0.0, 0.5, 1.0, 1.5, 2.3, 4.0, 0.70710678118654757}) {
            for (auto rule : {InflationRule::Overlap, InflationRule::Centre}) {
                EXPECT_EQ(inflate(g, m, rule), inflate_reference(g, m, rule))
                    << "seed " << seed << " margin " << m << " rule " << to_string(rule);
                ++cases;
            }
        }
    }
    EXPECT_EQ(cases, 12 * 7 * 2);
}

TEST(Inflate, RowDilationIsTheDistanceTransformOnRandomMaps) {
    // Widths around the 64-cell words, densities from lone obstacles to clutter, margins on and
    // next to the rules' boundaries (integers, halves, sqrt 2, a hair either side) up to the
    // largest the row dilation takes.
    const std::vector<double> margins = {0.1,
                                         0.5,
                                         0.5 + 1e-12,
                                         0.70710678118654757,
                                         1.0,
                                         1.0 - 1e-12,
                                         1.0001,
                                         1.41421356237309515,
                                         1.5,
                                         2.0,
                                         2.2360679774997898,
                                         2.5,
                                         3.0,
                                         3.5,
                                         4.0,
                                         5.0,
                                         7.3,
                                         12.0,
                                         31.5,
                                         63.0,
                                         63.9,
                                         detail::kRowDilationMaxMargin};
    const std::vector<std::int32_t> widths = {1, 2, 7, 63, 64, 65, 127, 128, 129, 200};
    Rng rng(2026);
    int cases = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const std::int32_t w = widths[seed % widths.size()];
        const std::int32_t h = 1 + static_cast<std::int32_t>(rng.below(90));
        const double density = std::vector<double>{0.0005, 0.01, 0.05, 0.2, 0.5}[seed % 5];
        const Grid g = test::random_grid(w, h, density, seed);
        for (double m : margins) {
            if (m > 8.0 && seed % 4 != 0) continue;  // wide margins on fewer maps: they are slow
            for (auto rule : {InflationRule::Overlap, InflationRule::Centre}) {
                const Grid rows = detail::inflate_by_rows(g, m, rule, nullptr);
                const Grid transform = detail::inflate_by_transform(g, m, rule, nullptr);
                ASSERT_EQ(rows, transform) << "seed " << seed << " " << w << "x" << h << " margin "
                                           << m << " rule " << to_string(rule);
                ++cases;
            }
        }
    }
    EXPECT_GT(cases, 900);
}

TEST(Inflate, RowDilationOnALargeMapIsTheDistanceTransform) {
    const Grid g = test::random_grid(1500, 700, 0.01, 5);
    for (double m : {0.5, 1.5, 3.0, 4.2, 10.0}) {
        for (auto rule : {InflationRule::Overlap, InflationRule::Centre}) {
            EXPECT_EQ(inflate(g, m, rule), detail::inflate_by_transform(g, m, rule, nullptr))
                << "margin " << m << " rule " << to_string(rule);
        }
    }
}

TEST(Inflate, ParsesRuleNames) {
    EXPECT_EQ(parse_inflation_rule("overlap"), InflationRule::Overlap);
    EXPECT_EQ(parse_inflation_rule("centre"), InflationRule::Centre);
    EXPECT_EQ(parse_inflation_rule("center"), InflationRule::Centre);
    EXPECT_EQ(parse_inflation_rule(to_string(InflationRule::Centre)), InflationRule::Centre);
    try {
        parse_inflation_rule("round");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("overlap, centre"), std::string::npos);
    }
}

// ---------------------------------------------------------------------------------------------
// First expansion

Scene empty_scene(double w, double h, double cell = 1.0) {
    Scene s;
    s.cell_size = cell;
    s.max_x = w;
    s.max_y = h;
    return s;
}

Polygon rect(double x0, double y0, double x1, double y1) {
    return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}};
}

TEST(Rasterize, GridSizeAndOrientation) {
    // y is north: an obstacle near max_y lands in row 0; one near min_x in column 0.
    Scene s = empty_scene(6, 4);
    s.polygons.push_back(rect(0.2, 3.2, 0.8, 3.8));
    const Grid g = rasterize(s);
    EXPECT_EQ(g.width(), 6);
    EXPECT_EQ(g.height(), 4);
    EXPECT_EQ(g.blocked_count(), 1);
    EXPECT_TRUE(g.is_blocked({0, 0}));
}

TEST(Rasterize, CellAlignedRectangleDoesNotSpillOverBorders) {
    Scene s = empty_scene(10, 6);
    s.polygons.push_back(rect(2, 1, 5, 3));  // y 1..3 -> rows 3, 4
    const Grid g = rasterize(s);
    EXPECT_EQ(g.blocked_count(), 6);
    for (std::int32_t x = 2; x <= 4; ++x) {
        EXPECT_TRUE(g.is_blocked({x, 3}));
        EXPECT_TRUE(g.is_blocked({x, 4}));
    }
}

TEST(Rasterize, FractionalCellSizeSnapsToBorders) {
    Scene s = empty_scene(3.0, 0.7, 0.1);  // 0.7 / 0.1 = 6.999999999999999
    s.polygons.push_back(rect(0.3, 0.1, 0.6, 0.4));
    const Grid g = rasterize(s);
    EXPECT_EQ(g.width(), 30);
    EXPECT_EQ(g.height(), 7);
    EXPECT_EQ(g.blocked_count(), 9);
}

TEST(Rasterize, PartlyCoveredCellsAreBlocked) {
    Scene s = empty_scene(5, 5);
    s.polygons.push_back({{{1.9, 1.9}, {2.1, 1.9}, {2.1, 2.1}}});  // a sliver around a corner
    const Grid g = rasterize(s);
    // Corner (2, 2) touches cells (1,2), (2,2), (1,3), (2,3) in grid rows (y up -> row 5-y).
    EXPECT_EQ(g.blocked_count(), 3);  // the triangle misses the north-west cell
    EXPECT_TRUE(g.is_blocked({1, 3}));
    EXPECT_TRUE(g.is_blocked({2, 3}));
    EXPECT_TRUE(g.is_blocked({2, 2}));
    EXPECT_TRUE(g.is_free({1, 2}));
}

TEST(Rasterize, NonConvexPolygonKeepsItsNotch) {
    // A U shape: the notch x in [2, 3], y in [2, 5] is open.
    Scene s = empty_scene(6, 6);
    s.polygons.push_back({{{1, 1}, {4, 1}, {4, 5}, {3, 5}, {3, 2}, {2, 2}, {2, 5}, {1, 5}}});
    const Grid g = rasterize(s);
    for (std::int32_t row = 1; row <= 3; ++row) EXPECT_TRUE(g.is_free({2, row})) << row;
    EXPECT_TRUE(g.is_blocked({2, 4}));  // the bottom of the U (y 1..2)
    EXPECT_TRUE(g.is_blocked({1, 1}));
    EXPECT_TRUE(g.is_blocked({3, 1}));
    EXPECT_EQ(g.blocked_count(), 3 * 4 - 3);
}

TEST(Rasterize, CirclesBlockOnlyRealOverlap) {
    Scene s = empty_scene(10, 10);
    s.circles.push_back({{5, 5}, 1.0});  // tangent to its 8 surrounding cells' outer squares
    EXPECT_EQ(rasterize(s).blocked_count(), 4);
    s.circles[0].radius = 1.0001;  // now overlaps the 4 side neighbours' squares too
    EXPECT_EQ(rasterize(s).blocked_count(), 12);
    s.circles[0] = {{0.5, 0.5}, 0.1};  // small disc inside one cell (bottom-left)
    const Grid g = rasterize(s);
    EXPECT_EQ(g.blocked_count(), 1);
    EXPECT_TRUE(g.is_blocked({0, 9}));
}

TEST(Rasterize, ObstaclesOutsideTheMapAreClipped) {
    Scene s = empty_scene(4, 4);
    s.polygons.push_back(rect(-100, -100, 100, 0.5));
    s.circles.push_back({{-50, 2}, 50.5});
    const Grid g = rasterize(s);
    EXPECT_EQ(g.blocked_count(), 4 + 3);  // bottom row, plus column 0 of the other rows
}

// Polygon area inside the open square (c, c+1) x (r, r+1) in cell units, by Sutherland-Hodgman
// clipping: an independent reference for "positive-area overlap".
double clipped_area(std::vector<Point> poly, double c, double r) {
    const auto clip = [&](auto inside, auto cut) {
        std::vector<Point> out;
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const Point a = poly[i], b = poly[(i + 1) % poly.size()];
            if (inside(b)) {
                if (!inside(a)) out.push_back(cut(a, b));
                out.push_back(b);
            } else if (inside(a)) {
                out.push_back(cut(a, b));
            }
        }
        poly = out;
    };
    const auto at_x = [](double x) {
        return [x](Point a, Point b) {
            const double t = (x - a.x) / (b.x - a.x);
            return Point{x, a.y + t * (b.y - a.y)};
        };
    };
    const auto at_y = [](double y) {
        return [y](Point a, Point b) {
            const double t = (y - a.y) / (b.y - a.y);
            return Point{a.x + t * (b.x - a.x), y};
        };
    };
    clip([c](Point p) { return p.x >= c; }, at_x(c));
    clip([c](Point p) { return p.x <= c + 1; }, at_x(c + 1));
    clip([r](Point p) { return p.y >= r; }, at_y(r));
    clip([r](Point p) { return p.y <= r + 1; }, at_y(r + 1));
    double area = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
        const Point a = poly[i], b = poly[(i + 1) % poly.size()];
        area += a.x * b.y - b.x * a.y;
    }
    return std::abs(area) / 2.0;
}

TEST(Rasterize, RandomStarPolygonsMatchClippedAreaReference) {
    Rng rng(42);
    for (int trial = 0; trial < 60; ++trial) {
        Scene s = empty_scene(24, 18);
        Polygon poly;
        const double cx = 2 + rng.uniform01() * 20, cy = 2 + rng.uniform01() * 14;
        const int n = 3 + static_cast<int>(rng.below(12));
        for (int k = 0; k < n; ++k) {
            const double angle = 2 * 3.14159265358979 * (k + 0.8 * rng.uniform01()) / n;
            const double radius = 0.3 + rng.uniform01() * 7;
            poly.vertices.push_back({cx + radius * std::cos(angle), cy + radius * std::sin(angle)});
        }
        s.polygons.push_back(poly);
        const Grid g = rasterize(s);
        // The same polygon in cell units: u = x, v = max_y - y.
        std::vector<Point> cells_poly;
        for (Point p : poly.vertices) cells_poly.push_back({p.x, 18 - p.y});
        for (std::int32_t r = 0; r < g.height(); ++r) {
            for (std::int32_t c = 0; c < g.width(); ++c) {
                const bool expected = clipped_area(cells_poly, c, r) > 1e-12;
                EXPECT_EQ(g.is_blocked({c, r}), expected)
                    << "trial " << trial << " cell " << c << "," << r;
            }
        }
    }
}

TEST(Rasterize, RandomCirclesMatchBruteForce) {
    Rng rng(7);
    for (int trial = 0; trial < 40; ++trial) {
        Scene s = empty_scene(20, 15, 0.5);  // 40 x 30 cells
        const Circle circle{{rng.uniform01() * 24 - 2, rng.uniform01() * 19 - 2},
                            0.05 + rng.uniform01() * 5};
        s.circles.push_back(circle);
        const Grid g = rasterize(s);
        for (std::int32_t r = 0; r < g.height(); ++r) {
            for (std::int32_t c = 0; c < g.width(); ++c) {
                // Nearest point of the cell's square (map units) to the centre.
                const double x0 = c * 0.5, x1 = x0 + 0.5, y1 = 15 - r * 0.5, y0 = y1 - 0.5;
                const double nx = std::clamp(circle.centre.x, x0, x1);
                const double ny = std::clamp(circle.centre.y, y0, y1);
                const bool expected =
                    std::hypot(nx - circle.centre.x, ny - circle.centre.y) < circle.radius;
                EXPECT_EQ(g.is_blocked({c, r}), expected) << trial << " " << c << "," << r;
            }
        }
    }
}

TEST(Rasterize, ValidatesTheScene) {
    Scene s = empty_scene(10, 10);
    s.cell_size = 0;
    EXPECT_THROW(rasterize(s), ConfigError);
    s = empty_scene(10, 10);
    s.max_x = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(rasterize(s), ConfigError);
    s = empty_scene(10, 10);
    s.polygons.push_back({{{1, 1}, {2, 2}}});
    EXPECT_THROW(rasterize(s), ConfigError);
    s = empty_scene(10, 10);
    s.circles.push_back({{1, 1}, -1});
    EXPECT_THROW(rasterize(s), ConfigError);
    s = empty_scene(10, 10);
    s.polygons.push_back({{{1, 1}, {2, 2}, {1e300, 3}}});
    EXPECT_THROW(rasterize(s), ConfigError);
    s = empty_scene(10, 10);
    s.margin = -1;
    EXPECT_THROW(validate_scene(s), ConfigError);
}

TEST(Rasterize, RefusesHugeGridsBeforeAllocating) {
    Scene s = empty_scene(1e6, 1e6);
    EXPECT_THROW(scene_grid_size(s), LimitError);
    EXPECT_THROW(rasterize(s, 1000), LimitError);
    s = empty_scene(1e308, 1e308);
    s.min_x = -1e308;
    EXPECT_THROW(rasterize(s), LimitError);
    s = empty_scene(10, 10, 1e-300);
    EXPECT_THROW(rasterize(s), LimitError);
    EXPECT_EQ(scene_grid_size(empty_scene(30, 20, 0.5)).width, 60);
}

TEST(Environment, BothStages) {
    Scene s = empty_scene(7, 7);
    s.circles.push_back({{3.5, 3.5}, 0.3});
    s.margin = 0.5;
    const Environment env = model_environment(s, scene_margin_cells(s), scene_inflation_rule(s));
    EXPECT_EQ(env.original.blocked_count(), 1);
    EXPECT_EQ(env.inflated.blocked_count(), 9);
    s.cell_size = 0.5;
    s.max_x = s.max_y = 3.5;
    EXPECT_DOUBLE_EQ(scene_margin_cells(s), 1.0);
    s.margin.reset();
    EXPECT_DOUBLE_EQ(scene_margin_cells(s), kDefaultMarginCells);
}

TEST(Rasterize, AScenesFillingIsPolledByTheBudget) {
    // 200 squares covering a 2000 x 2000 map: 800 M cells filled without a budget.
    Scene s;
    s.cell_size = 1.0;
    s.min_x = s.min_y = 0.0;
    s.max_x = s.max_y = 2000.0;
    for (int i = 0; i < 200; ++i)
        s.polygons.push_back(Polygon{{{0, 0}, {2000, 0}, {2000, 2000}, {0, 2000}}});
    // A fake clock: one second per poll, a budget of 3 s.
    double now = 0.0;
    StopCondition stop;
    stop.set_clock([&] { return now += 1.0; });
    stop.set_time_budget(3.0);
    stop.arm();
    int polls = 0;
    stop.set_clock([&] {
        ++polls;
        return now += 1.0;
    });
    (void)rasterize(s, kDefaultMaxCells, &stop);
    EXPECT_TRUE(stop.has_fired());
    EXPECT_LE(polls, 5);
    // Without a budget the same scene is one block.
    Scene small = s;
    small.max_x = small.max_y = 20.0;
    small.polygons.resize(3);
    for (auto& p : small.polygons) p = Polygon{{{0, 0}, {20, 0}, {20, 20}, {0, 20}}};
    EXPECT_EQ(rasterize(small).blocked_count(), 400);
}

}  // namespace
}  // namespace saco
