// The map frame through the CLI on the Navigation2 maps: --frame map endpoints land where
// Costmap2D::worldToMap puts them, path_map holds the cells' centres, --robot-radius is
// --inflate in map units, and --path-out writes CSV, GeoJSON and nav_msgs/Path YAML.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using nlohmann::json;

class Frame : public test::CliTest {
  protected:
    json plan(const std::string& args) {
        const auto r = saco("plan " + args + " --json -");
        EXPECT_EQ(r.code, 0) << r.err;
        return json::parse(r.out);
    }
};

// Costmap2D::worldToMap on tb3_sandbox (0.05 m, origin (-10, -10), 384 x 384).
void costmap(double wx, double wy, int& mx, int& my) {
    mx = static_cast<int>((wx - -10.0) / 0.05);
    my = static_cast<int>((wy - -10.0) / 0.05);
}

TEST_F(Frame, EndpointsInMetresLandOnCostmapCells) {
    const std::string map = test::map_path("ros/tb3_sandbox.yaml");
    const double sx = -1.93, sy = -0.52, gx = 1.87, gy = 0.61;  // open floor of the sandbox
    const json doc =
        plan(map + " --frame map --start " + std::to_string(sx) + "," + std::to_string(sy) +
             " --goal '(" + std::to_string(gx) + ", " + std::to_string(gy) + ")' --planner astar");
    int mx = 0, my = 0;
    costmap(sx, sy, mx, my);
    EXPECT_EQ(doc["start"][0], mx);
    EXPECT_EQ(doc["start"][1], 383 - my);
    const auto& first = doc["path_map"].front();
    EXPECT_NEAR(first[0].get<double>(), -10.0 + (mx + 0.5) * 0.05, 1e-9);
    EXPECT_NEAR(first[1].get<double>(), -10.0 + (my + 0.5) * 0.05, 1e-9);
    costmap(gx, gy, mx, my);
    EXPECT_EQ(doc["goal"][0], mx);
    EXPECT_EQ(doc["goal"][1], 383 - my);
    const auto& last = doc["path_map"].back();
    EXPECT_NEAR(last[0].get<double>(), -10.0 + (mx + 0.5) * 0.05, 1e-9);
    EXPECT_NEAR(last[1].get<double>(), -10.0 + (my + 0.5) * 0.05, 1e-9);
    EXPECT_EQ(doc["frame"]["name"], "map");
    EXPECT_DOUBLE_EQ(doc["frame"]["resolution"].get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(doc["frame"]["origin"][0].get<double>(), -10.0);
    EXPECT_NEAR(doc["metrics"]["length_m"].get<double>(),
                doc["metrics"]["length"].get<double>() * 0.05, 1e-12);
    // Outside the map: one clear error naming the extent.
    const auto out = saco("plan " + map + " --frame map --start 30,0 --goal 1,1 --json -");
    EXPECT_NE(out.code, 0);
    EXPECT_NE(out.err.find("outside the map"), std::string::npos) << out.err;
    EXPECT_NE(out.err.find("[-10, 9.2)"), std::string::npos) << out.err;
}

TEST_F(Frame, RobotRadiusIsInflateInMapUnits) {
    const std::string map = test::map_path("ros/tb3_sandbox.yaml");
    const std::string ends = " --frame map --start -1.93,-0.52 --goal 1.87,0.61 --planner astar";
    const json by_radius = plan(map + " --robot-radius 0.22" + ends);
    const json by_cells = plan(map + " --inflate 4.4" + ends);
    EXPECT_NEAR(by_radius["map"]["inflate"].get<double>(), 4.4, 1e-12);
    EXPECT_EQ(by_radius["path"], by_cells["path"]);
    const auto both = saco("plan " + map + " --robot-radius 0.22 --inflate 4.4" + ends);
    EXPECT_NE(both.code, 0);
    EXPECT_NE(both.err.find("not both"), std::string::npos) << both.err;
}

TEST_F(Frame, MatrixMapsTakeResolutionAndOrigin) {
    const std::string map = file("m.txt", "0 0 0 0\n0 1 1 0\n0 0 0 0\n");
    const json doc = plan(map +
                          " --resolution 0.5 --origin 10,20 --frame map --start 10.1,20.1 "
                          "--goal 11.9,21.4 --planner astar --smooth none");
    EXPECT_EQ(doc["start"], json::array({0, 2}));  // bottom-left cell
    EXPECT_EQ(doc["goal"], json::array({3, 0}));   // top-right cell
    EXPECT_NEAR(doc["path_map"].front()[0].get<double>(), 10.25, 1e-12);
    EXPECT_NEAR(doc["path_map"].front()[1].get<double>(), 20.25, 1e-12);
    // A ROS map has its own frame.
    const auto r = saco("plan " + test::map_path("ros/tb3_sandbox.yaml") + " --resolution 1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("own frame"), std::string::npos) << r.err;
}

TEST_F(Frame, PathOutWritesCsvGeoJsonAndRosPath) {
    const std::string map = test::map_path("ros/tb3_sandbox.yaml");
    const std::string ends = " --frame map --start -1.93,-0.52 --goal 1.87,0.61";
    const json doc = plan(map + ends + " --waypoint-spacing 0.25 --path-out " + path("p.csv"));
    const auto& wps = doc["waypoints_map"];
    ASSERT_GE(wps.size(), 2u);
    // CSV: a header and one row per waypoint, the same numbers as the JSON.
    std::ifstream csv(path("p.csv"));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, "x,y,yaw");
    std::size_t rows = 0;
    while (std::getline(csv, line)) {
        double x = 0, y = 0, yaw = 0;
        char c1 = 0, c2 = 0;
        std::istringstream is(line);
        ASSERT_TRUE(is >> x >> c1 >> y >> c2 >> yaw) << line;
        ASSERT_LT(rows, wps.size());
        EXPECT_NEAR(x, wps[rows][0].get<double>(), 1e-9);
        EXPECT_NEAR(y, wps[rows][1].get<double>(), 1e-9);
        EXPECT_NEAR(yaw, wps[rows][2].get<double>(), 1e-9);
        ++rows;
    }
    EXPECT_EQ(rows, wps.size());
    // Spacing 0.25 m between consecutive waypoints (the last may be closer).
    for (std::size_t i = 1; i + 1 < wps.size(); ++i) {
        const double d = std::hypot(wps[i][0].get<double>() - wps[i - 1][0].get<double>(),
                                    wps[i][1].get<double>() - wps[i - 1][1].get<double>());
        EXPECT_LE(d, 0.25 + 1e-9) << i;
    }
    // GeoJSON: a LineString Feature with the metrics.
    ASSERT_EQ(saco("plan " + map + ends + " --path-out " + path("p.geojson")).code, 0);
    std::ifstream gj(path("p.geojson"));
    const json feature = json::parse(gj);
    EXPECT_EQ(feature["type"], "Feature");
    EXPECT_EQ(feature["geometry"]["type"], "LineString");
    EXPECT_GE(feature["geometry"]["coordinates"].size(), 2u);
    EXPECT_TRUE(feature["properties"]["metrics"].contains("length_m"));
    // nav_msgs/Path as ros2 topic echo prints it.
    ASSERT_EQ(saco("plan " + map + ends + " --path-out " + path("p.yaml")).code, 0);
    const std::string yaml = test::slurp(path("p.yaml"));
    EXPECT_EQ(
        yaml.rfind("header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: map\nposes:\n", 0),
        0u)
        << yaml.substr(0, 200);
    EXPECT_NE(yaml.find("  pose:\n    position:\n      x: "), std::string::npos);
    EXPECT_NE(yaml.find("    orientation:\n      x: 0.0\n      y: 0.0\n      z: "),
              std::string::npos);
    EXPECT_EQ(yaml.substr(yaml.size() - 4), "---\n");
    // An unknown extension is refused before planning.
    const auto bad = saco("plan " + map + ends + " --path-out " + path("p.txt"));
    EXPECT_NE(bad.code, 0);
    EXPECT_NE(bad.err.find(".csv"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace saco
