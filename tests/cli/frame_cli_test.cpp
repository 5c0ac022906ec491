// The map frame through the CLI on the Navigation2 maps: --frame map endpoints land where
// Costmap2D::worldToMap puts them, path_map holds the cells' centres, --robot-radius is
// --inflate in map units, and --path-out writes CSV, GeoJSON and nav_msgs/Path YAML.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using nlohmann::json;

// The Navigation2 maps' frames, written out here rather than read from their yaml files, so that
// the test is an independent oracle: Costmap2D::worldToMap is mx = (int)((wx - origin_x) / res)
// for wx >= origin_x, my likewise, and row my counts up from the image's last row.
struct Nav2Map {
    std::string yaml, pgm;
    double resolution, origin_x, origin_y;
    int width, height;
};

// (column, row) of every pixel of a binary PGM (P5) at or above 250.
std::vector<std::pair<int, int>> free_pixels(const std::string& pgm) {
    std::ifstream in(pgm, std::ios::binary);
    std::string magic;
    int w = 0, h = 0, maxval = 0;
    in >> magic;
    const auto skip_comments = [&in] {
        while (in >> std::ws && in.peek() == '#') in.ignore(1 << 20, '\n');
    };
    skip_comments();
    in >> w;
    skip_comments();
    in >> h;
    skip_comments();
    in >> maxval;
    in.get();
    std::vector<std::pair<int, int>> out;
    if (magic != "P5" || maxval != 255) return out;
    std::vector<unsigned char> px(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
    in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            if (px[static_cast<std::size_t>(r) * w + c] >= 250) out.emplace_back(c, r);
        }
    }
    return out;
}

std::string g17(double v) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

class Frame : public test::CliTest {
  protected:
    json plan(const std::string& args) {
        const auto r = saco("plan " + args + " --json -");
        EXPECT_EQ(r.code, 0) << r.err;
        return json::parse(r.out);
    }
    void check_endpoints(const Nav2Map& m);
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

// Random points over the whole map, some exactly on cell edges (where a different rounding
// would pick the neighbour): every solved plan starts and ends on Costmap2D's cells, and
// path_map's ends are those cells' centres.
void Frame::check_endpoints(const Nav2Map& m) {
    std::uint64_t state = 0x9e3779b97f4a7c15ULL ^ static_cast<std::uint64_t>(m.width);
    const auto next = [&state] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>(state >> 11) * 0x1.0p-53;
    };
    // Points in free pixels of the image (p >= 250: occupancy below free_thresh on all three),
    // anywhere in the pixel or exactly on its lower-left corner, computed as a user types it.
    const std::vector<std::pair<int, int>> free = free_pixels(m.pgm);
    ASSERT_GT(free.size(), 100u) << m.pgm;
    const auto point = [&](bool on_edge) {
        const auto [col, row] =
            free[static_cast<std::size_t>(next() * static_cast<double>(free.size()))];
        const int my = m.height - 1 - row;
        const double fx = on_edge ? 0.0 : next(), fy = on_edge ? 0.0 : next();
        return std::pair<double, double>{m.origin_x + (col + fx) * m.resolution,
                                         m.origin_y + (my + fy) * m.resolution};
    };
    int solved = 0;
    for (int attempt = 0; attempt < 30 && solved < 8; ++attempt) {
        const auto [sx, sy] = point(attempt % 2 == 1);
        const auto [gx, gy] = point(attempt % 3 == 2);
        const auto r = saco("plan " + m.yaml + " --frame map --start " + g17(sx) + "," + g17(sy) +
                            " --goal " + g17(gx) + "," + g17(gy) + " --planner jps --json -");
        if (r.code == 1) {  // a free pixel next to a wall: blocked by the corner rule or inflation
            EXPECT_TRUE(r.err.find("obstacle") != std::string::npos ||
                        r.err.find("unknown") != std::string::npos)
                << r.err;
            continue;
        }
        if (r.code != 0) continue;  // no path between two free cells (walled-off rooms)
        ++solved;
        const json doc = json::parse(r.out);
        const auto cell = [&](double wx, double wy) {
            const int mx = static_cast<int>((wx - m.origin_x) / m.resolution);
            const int my = static_cast<int>((wy - m.origin_y) / m.resolution);
            return std::pair<int, int>{mx, my};
        };
        const auto [smx, smy] = cell(sx, sy);
        const auto [gmx, gmy] = cell(gx, gy);
        EXPECT_EQ(doc["start"], json::array({smx, m.height - 1 - smy}))
            << g17(sx) << "," << g17(sy);
        EXPECT_EQ(doc["goal"], json::array({gmx, m.height - 1 - gmy})) << g17(gx) << "," << g17(gy);
        const auto& first = doc["path_map"].front();
        const auto& last = doc["path_map"].back();
        EXPECT_NEAR(first[0].get<double>(), m.origin_x + (smx + 0.5) * m.resolution, 1e-9);
        EXPECT_NEAR(first[1].get<double>(), m.origin_y + (smy + 0.5) * m.resolution, 1e-9);
        EXPECT_NEAR(last[0].get<double>(), m.origin_x + (gmx + 0.5) * m.resolution, 1e-9);
        EXPECT_NEAR(last[1].get<double>(), m.origin_y + (gmy + 0.5) * m.resolution, 1e-9);
        EXPECT_DOUBLE_EQ(doc["frame"]["resolution"].get<double>(), m.resolution);
        EXPECT_DOUBLE_EQ(doc["frame"]["origin"][0].get<double>(), m.origin_x);
        EXPECT_DOUBLE_EQ(doc["frame"]["origin"][1].get<double>(), m.origin_y);
    }
    EXPECT_GE(solved, 5) << m.yaml;
}

TEST_F(Frame, EndpointsLandOnCostmapCellsOnTheBundledNav2Maps) {
    check_endpoints({test::map_path("ros/tb3_sandbox.yaml"), test::map_path("ros/tb3_sandbox.pgm"),
                     0.05, -10.0, -10.0, 384, 384});
    check_endpoints({test::map_path("ros/depot.yaml"), test::map_path("ros/depot.pgm"), 0.05, 0.0,
                     0.0, 604, 307});
}

// The 1.68 M-cell warehouse (0.03 m) is read from ../shared/maps when it is there.
TEST_F(Frame, EndpointsLandOnCostmapCellsOnTheWarehouse) {
    const std::string dir = std::string(SACO_SOURCE_DIR) + "/../shared/maps/ros/";
    if (!std::filesystem::exists(dir + "warehouse.yaml")) GTEST_SKIP() << dir << " is not here";
    check_endpoints(
        {dir + "warehouse.yaml", dir + "warehouse.pgm", 0.03, -15.1, -25.0, 1006, 1674});
}

// --robot-radius R is --inflate R / resolution on every resolution (0.22 m: 4.4 cells at 0.05 m,
// 7.33 at 0.03 m).
TEST_F(Frame, RobotRadiusIsInflateOnDepot) {
    const std::string map = test::map_path("ros/depot.yaml");
    const std::string ends = " --frame map --start 2.0,2.0 --goal 27.0,12.0 --planner astar";
    const json by_radius = plan(map + " --robot-radius 0.22" + ends);
    const json by_cells = plan(map + " --inflate 4.4" + ends);
    EXPECT_NEAR(by_radius["map"]["inflate"].get<double>(), 4.4, 1e-12);
    EXPECT_EQ(by_radius["path"], by_cells["path"]);
    // near_distance is the margin + 1 cell: 0.22 / 0.05 and 4.4 differ in the last bit.
    json radius_metrics = by_radius["metrics"], cells_metrics = by_cells["metrics"];
    for (const char* key : {"near_distance", "near_distance_m"}) {
        EXPECT_NEAR(radius_metrics[key].get<double>(), cells_metrics[key].get<double>(), 1e-12);
        radius_metrics.erase(key);
        cells_metrics.erase(key);
    }
    EXPECT_EQ(radius_metrics, cells_metrics);
    const json bare = plan(map + ends);
    EXPECT_LT(bare["metrics"]["min_clearance"].get<double>(),
              by_radius["metrics"]["min_clearance"].get<double>());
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
    // One YAML document: no `---` separator (ros2 topic echo's, between messages).
    EXPECT_EQ(yaml.find("---"), std::string::npos) << yaml.substr(yaml.size() - 40);
    // A YAML parser reads it back: one pose per waypoint, at the waypoint, facing its yaw.
    const json plain = plan(map + ends);
    const YAML::Node msg = YAML::Load(yaml);
    ASSERT_EQ(msg["header"]["frame_id"].as<std::string>(), "map");
    const YAML::Node poses = msg["poses"];
    const auto& ways = plain["waypoints_map"];
    ASSERT_EQ(poses.size(), ways.size());
    for (std::size_t i = 0; i < ways.size(); ++i) {
        const YAML::Node p = poses[i]["pose"];
        EXPECT_EQ(poses[i]["header"]["frame_id"].as<std::string>(), "map");
        EXPECT_NEAR(p["position"]["x"].as<double>(), ways[i][0].get<double>(), 1e-9);
        EXPECT_NEAR(p["position"]["y"].as<double>(), ways[i][1].get<double>(), 1e-9);
        const double yaw = ways[i][2].get<double>();
        EXPECT_NEAR(p["orientation"]["z"].as<double>(), std::sin(yaw / 2), 1e-9);
        EXPECT_NEAR(p["orientation"]["w"].as<double>(), std::cos(yaw / 2), 1e-9);
    }
    // An unknown extension is refused before planning.
    const auto bad = saco("plan " + map + ends + " --path-out " + path("p.txt"));
    EXPECT_NE(bad.code, 0);
    EXPECT_NE(bad.err.find(".csv"), std::string::npos) << bad.err;
}

/// Whether Debian's python3-yaml is there to read a file the way Python users will.
bool have_python_yaml() {
    return std::system("/usr/bin/python3 -c 'import yaml' >/dev/null 2>&1") == 0;
}

/// `yaml.safe_load` of `file`: the number of poses, or -1 when it refuses the file.
int python_yaml_poses(const std::string& file) {
    const std::string cmd =
        "/usr/bin/python3 -c 'import sys, yaml; d = yaml.safe_load(open(sys.argv[1])); "
        "assert d[\"header\"][\"frame_id\"] == \"map\"; sys.exit(len(d[\"poses\"]))' " +
        file + " 2>/dev/null";
    const int status = std::system(cmd.c_str());
    if (!WIFEXITED(status)) return -1;
    const int code = WEXITSTATUS(status);
    return code == 1 ? -1 : code;  // 1: an exception (at most a few poses are asked for)
}

TEST_F(Frame, PathOutOfARunWithoutPathIsAnEmptyPath) {
    // A wall between start and goal: exit 2. Each --path-out left by an earlier run is
    // replaced by an empty path, and the run says so.
    const std::string map = file("walled.txt", "0 1 0\n0 1 0\n0 1 0\n");
    const std::string ends = " --planner astar --start 0,0 --goal 2,0";
    for (const char* name : {"p.csv", "p.geojson", "p.yaml"}) {
        file(name, "an earlier run's path\n");
        const auto r = saco("plan " + map + ends + " --path-out " + path(name));
        ASSERT_EQ(r.code, 2) << r.err;
        EXPECT_NE(r.out.find("wrote " + path(name) + " (no path: an empty path)"),
                  std::string::npos)
            << r.out;
        EXPECT_EQ(test::slurp(path(name)).find("earlier"), std::string::npos) << name;
    }
    EXPECT_EQ(test::slurp(path("p.csv")), "x,y,yaw\n");
    // GeoJSON: a Feature with a null geometry (RFC 7946 3.2: an unlocated feature).
    const json feature = json::parse(test::slurp(path("p.geojson")));
    EXPECT_EQ(feature["type"], "Feature");
    EXPECT_TRUE(feature["geometry"].is_null()) << feature.dump();
    EXPECT_EQ(feature["properties"]["status"], "no_path");
    EXPECT_EQ(feature["properties"]["yaw"], json::array());
    // nav_msgs/Path with no poses.
    const YAML::Node msg = YAML::LoadFile(path("p.yaml"));
    EXPECT_EQ(msg["header"]["frame_id"].as<std::string>(), "map");
    EXPECT_EQ(msg["poses"].size(), 0u);
    if (have_python_yaml()) {
        EXPECT_EQ(python_yaml_poses(path("p.yaml")), 0);
    }
    // On stdout: the CSV header alone.
    const auto r = saco("plan " + map + ends + " --path-out -");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(r.out, "x,y,yaw\n");
}

TEST_F(Frame, GeoJsonOfStartEqualsGoalHasTwoPositions) {
    // RFC 7946 3.1.4: a LineString has two or more positions; start == goal gives the point
    // twice (and its yaw twice).
    const std::string map = test::map_path("classic/classic10.txt");
    for (const char* smooth : {"none", "prune"}) {
        const auto r = saco("plan " + map + " --planner astar --start 0,0 --goal 0,0 --smooth " +
                            smooth + " --path-out " + path("p.geojson"));
        ASSERT_EQ(r.code, 0) << r.err;
        const json feature = json::parse(test::slurp(path("p.geojson")));
        EXPECT_EQ(feature["geometry"]["type"], "LineString");
        const json& coords = feature["geometry"]["coordinates"];
        ASSERT_EQ(coords.size(), 2u) << feature.dump();
        EXPECT_EQ(coords[0], coords[1]);
        EXPECT_EQ(feature["properties"]["yaw"].size(), 2u);
    }
}

TEST_F(Frame, RosPathYamlIsOneDocumentPythonReads) {
    if (!have_python_yaml()) GTEST_SKIP() << "Debian's python3-yaml is not installed";
    const std::string map = test::map_path("classic/classic10.txt");
    ASSERT_EQ(saco("plan " + map + " --planner astar --path-out " + path("p.yaml")).code, 0);
    const int poses = python_yaml_poses(path("p.yaml"));
    EXPECT_GE(poses, 2) << test::slurp(path("p.yaml"));
}

}  // namespace
}  // namespace saco
