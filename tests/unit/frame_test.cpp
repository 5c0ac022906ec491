// The map frame against Navigation2's Costmap2D conventions: worldToMap truncates
// (mx = int((wx - origin_x) / resolution)), mapToWorld gives the cell's centre, my counts rows
// from the bottom (the image's last row), and the origin's yaw rotates about the origin.

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/frame.hpp"
#include "saco/io/json.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {
namespace {

// Costmap2D::worldToMap, written out as Navigation2 defines it (yaw 0).
bool costmap_world_to_map(const MapFrame& f, int size_x, int size_y, double wx, double wy, int& mx,
                          int& my) {
    if (wx < f.origin_x || wy < f.origin_y) return false;
    mx = static_cast<int>((wx - f.origin_x) / f.resolution);
    my = static_cast<int>((wy - f.origin_y) / f.resolution);
    return mx < size_x && my < size_y;
}

TEST(MapFrame, WorldToCellIsCostmap2DsWorldToMap) {
    // tb3_sandbox: 384 x 384 cells of 0.05 m, origin (-10, -10).
    const MapFrame f{"map", 0.05, -10.0, -10.0, 0.0};
    const int w = 384, h = 384;
    int checked = 0;
    for (double wx = -10.2; wx < 9.3; wx += 0.0731) {
        for (double wy = -10.1; wy < 9.3; wy += 0.0917) {
            int mx = 0, my = 0;
            const bool inside = costmap_world_to_map(f, w, h, wx, wy, mx, my);
            const auto c = world_to_cell(f, w, h, wx, wy);
            ASSERT_EQ(inside, c.has_value()) << wx << "," << wy;
            if (!inside) continue;
            EXPECT_EQ(c->x, mx);
            EXPECT_EQ(c->y, h - 1 - my);  // row 0 of the grid is the image's top row
            ++checked;
        }
    }
    EXPECT_GT(checked, 10000);
    // Cell centres are Costmap2D::mapToWorld: origin + (m + 0.5) resolution.
    const Point centre = cell_to_world(f, h, Cell{10, h - 1 - 20});
    EXPECT_DOUBLE_EQ(centre.x, -10.0 + 10.5 * 0.05);
    EXPECT_DOUBLE_EQ(centre.y, -10.0 + 20.5 * 0.05);
    // And back.
    EXPECT_EQ(*world_to_cell(f, w, h, centre.x, centre.y), (Cell{10, h - 1 - 20}));
    // The map's corners: the origin is the lower-left corner of the bottom-left cell.
    EXPECT_EQ(*world_to_cell(f, w, h, -10.0, -10.0), (Cell{0, h - 1}));
    EXPECT_FALSE(world_to_cell(f, w, h, -10.0 + 384 * 0.05, 0.0).has_value());
}

TEST(MapFrame, YawRotatesAboutTheOrigin) {
    const double quarter = std::acos(0.0);  // 90 degrees
    const MapFrame f{"map", 0.5, 2.0, 1.0, quarter};
    // Rotated 90 degrees: the map's x axis points along the world's y.
    const Point p = cell_to_world(f, 4, Cell{0, 3});  // bottom-left cell: (0.25, 0.25) in the map
    EXPECT_NEAR(p.x, 2.0 - 0.25, 1e-12);
    EXPECT_NEAR(p.y, 1.0 + 0.25, 1e-12);
    const auto back = world_to_cell(f, 4, 4, p.x, p.y);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(*back, (Cell{0, 3}));
    EXPECT_FALSE(world_to_cell(f, 4, 4, 2.25, 1.25).has_value());  // the unrotated spot
    // A move east on the grid heads along the map's x axis: world yaw = origin yaw.
    EXPECT_NEAR(world_yaw(f, 1.0, 0.0), quarter, 1e-12);
    EXPECT_NEAR(world_yaw(MapFrame{}, 0.0, -1.0), quarter, 1e-12);  // grid north = world +y
}

TEST(MapFrame, InvalidFramesAreRefused) {
    EXPECT_THROW(validate(MapFrame{"map", 0.0, 0, 0, 0}), ConfigError);
    EXPECT_THROW(validate(MapFrame{"map", 1.0, NAN, 0, 0}), ConfigError);
    EXPECT_NO_THROW(validate(MapFrame{}));
}

// A huge yaw once looped for ever (2 pi subtracted at a time, a step below its ulp): each call
// runs in a child with a 5 s alarm, so a regression fails instead of hanging the suite.
TEST(MapFrame, WorldYawOfAHugeOriginYawEndsAndIsInRange) {
    const double kPi = std::acos(-1.0);
    for (const double yaw : {1e300, -1e300, 1e20, -1e20, 1e6, -1e6, 7.0 * kPi, -7.0 * kPi}) {
        const MapFrame f{"map", 1.0, 0.0, 0.0, yaw};
        EXPECT_EXIT(
            {
                ::alarm(5);
                const double a = world_yaw(f, 1.0, 0.0);
                const double b = normalize_angle(yaw);
                std::exit(std::isfinite(a) && a > -kPi && a <= kPi && a == b ? 0 : 3);
            },
            ::testing::ExitedWithCode(0), "")
            << "yaw " << yaw;
    }
}

TEST(MapFrame, NormalizeAngleIsInMinusPiToPi) {
    const double kPi = std::acos(-1.0);
    EXPECT_DOUBLE_EQ(normalize_angle(0.5), 0.5);
    EXPECT_NEAR(normalize_angle(0.5 + 8.0 * kPi), 0.5, 1e-12);
    EXPECT_NEAR(normalize_angle(-0.5 - 8.0 * kPi), -0.5, 1e-12);
    EXPECT_DOUBLE_EQ(normalize_angle(kPi), kPi);   // the upper end is included
    EXPECT_DOUBLE_EQ(normalize_angle(-kPi), kPi);  // the lower one is not
    EXPECT_NEAR(normalize_angle(3.0 * kPi), kPi, 1e-12);
}

TEST(MapFrame, HugeOrNonFiniteYawIsRefused) {
    for (const double yaw :
         {1e300, -1e300, 1e6 * 1.0000001, -2e6, double(NAN), double(INFINITY), -double(INFINITY)}) {
        EXPECT_FALSE(yaw_problem(yaw).empty()) << yaw;
        EXPECT_THROW(validate(MapFrame{"map", 1.0, 0.0, 0.0, yaw}), ConfigError) << yaw;
    }
    for (const double yaw : {0.0, 3.0, -1e6, 1e6}) {
        EXPECT_TRUE(yaw_problem(yaw).empty()) << yaw;
        EXPECT_NO_THROW(validate(MapFrame{"map", 1.0, 0.0, 0.0, yaw})) << yaw;
    }
    EXPECT_NE(yaw_problem(1e300).find("1e+300"), std::string::npos) << yaw_problem(1e300);
}

TEST(Resample, EvenSpacingOnTheLine) {
    const std::vector<Point> line = {{0, 0}, {3, 0}, {3, 2.5}};
    const auto r = resample_polyline(line, 1.0);
    ASSERT_EQ(r.size(), 7u);  // 0, 1, 2, 3 | 1, 2 up, then the end 2.5
    EXPECT_EQ(r.front(), (Point{0, 0}));
    EXPECT_EQ(r.back(), (Point{3, 2.5}));
    for (std::size_t i = 1; i + 1 < r.size(); ++i)
        EXPECT_NEAR(std::hypot(r[i].x - r[i - 1].x, r[i].y - r[i - 1].y), 1.0, 1e-9) << i;
    EXPECT_EQ(r[4], (Point{3, 1}));
}

TEST(Resample, CountIsBoundedBeforeTheWaypointsAreMade) {
    const std::vector<Point> line = {{0, 0}, {3, 0}, {3, 2.5}, {3, 2.5}, {0, 2.5}};
    for (const double spacing : {0.1, 0.7, 1.0, 2.5, 100.0}) {
        const double bound = resampled_size_bound(line, spacing);
        EXPECT_LE(static_cast<double>(resample_polyline(line, spacing).size()), bound) << spacing;
        EXPECT_LE(bound, 8.5 / spacing + 2.0) << spacing;
    }
    EXPECT_EQ(resampled_size_bound(line, 0.0), static_cast<double>(line.size()));
    EXPECT_TRUE(std::isfinite(resampled_size_bound(line, 1e-320)));
}

/// A solved report whose waypoints are `points` (grid coordinates).
PlanReport report_with_waypoints(std::vector<Point> points) {
    PlanReport report;
    report.result.status = PlanStatus::Solved;
    report.result.path = {Cell{0, 0}, Cell{9, 9}};
    report.smoothing = SmoothMode::Prune;
    report.waypoints = std::move(points);
    return report;
}

TEST(OutputWaypoints, TooManyAreRefusedBeforeTheyAreMade) {
    // 12.7 cells at 1e-6: about 12.7 million waypoints, over 256 MiB at kWaypointBytes each.
    const PlanReport report = report_with_waypoints({{0.5, 0.5}, {9.5, 9.5}});
    RunDescription run;
    run.waypoint_spacing = 1e-6;
    run.max_memory_bytes = std::int64_t{256} << 20;
    try {
        output_waypoints(run, report);
        ADD_FAILURE() << "not refused";
    } catch (const LimitError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("--waypoint-spacing 1e-06: ", 0), 0u) << what;
        EXPECT_NE(what.find("--max-memory 256 MiB"), std::string::npos) << what;
        EXPECT_NE(what.find("at least"), std::string::npos) << what;
    }
    // Whatever the memory limit, at most kMaxWaypoints (1e-300: counted, never made).
    run.waypoint_spacing = 1e-300;
    run.max_memory_bytes = std::numeric_limits<std::int64_t>::max();
    EXPECT_THROW(output_waypoints(run, report), LimitError);
    // The length counts, not the distance between the ends: a zigzag of 20 cells.
    std::vector<Point> zigzag;
    for (int i = 0; i <= 20; ++i) zigzag.push_back({0.5 + (i % 2), 0.5});
    run.max_memory_bytes = std::int64_t{1} << 20;  // 1 MiB: 2048 waypoints
    run.waypoint_spacing = 20.0 / 4000.0;
    EXPECT_THROW(output_waypoints(run, report_with_waypoints(zigzag)), LimitError);
    run.waypoint_spacing = 20.0 / 1000.0;
    EXPECT_LE(output_waypoints(run, report_with_waypoints(zigzag)).size(), 1002u);
    EXPECT_LE(max_output_waypoints(std::int64_t{1} << 20), 2048);
    EXPECT_EQ(max_output_waypoints(std::numeric_limits<std::int64_t>::max()), kMaxWaypoints);
}

}  // namespace
}  // namespace saco
