// Cell costs through `saco plan`: a cost image plans alone and beside a map, Nav2's inflation
// layer from the options, the cost-aware objective in the JSON, and the refusals.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using nlohmann::json;

// 5 x 3 costs (P2): a lethal column with a gap in the middle row, whose cell costs 200.
const char* kCostImage =
    "P2\n5 3\n255\n"
    "0 0 254 0 0\n"
    "0 0 200 0 0\n"
    "0 0 254 0 0\n";

// A ROS map (all free: 254 is white) and, in a folder of its own, a yaml costmap whose image
// holds kCostImage's costs, named relative to that yaml as map_server resolves it.
struct YamlCostmap {
    std::string map, costs;
};

class Costs : public test::CliTest {
  protected:
    YamlCostmap yaml_costmap(const std::string& costs_yaml) const {
        std::filesystem::create_directories(path("costs"));
        file("map.pgm",
             "P2\n5 3\n255\n254 254 254 254 254\n254 254 254 254 254\n254 254 254 254 254\n");
        file("costs/c.pgm", kCostImage);
        return {file("map.yaml", "image: map.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n"),
                file("costs/costs.yaml", costs_yaml)};
    }
};

TEST_F(Costs, CostImageAlonePlansWithTheObjective) {
    const std::string pgm = file("costs.pgm", kCostImage);
    const auto r = saco("plan " + pgm + " --costmap " + pgm +
                        " --planner astar --start 0,1 --goal 4,1 --cost-travel-multiplier 2 "
                        "--json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const json doc = json::parse(r.out);
    const json& m = doc["metrics"];
    // Four straight moves, one into the 200 cell: 4 + 2 * 200 / 252.
    EXPECT_NEAR(m["path_cost"].get<double>(), 4.0 + 2.0 * 200.0 / 252.0, 1e-12) << r.out;
    EXPECT_NEAR(m["length"].get<double>(), 4.0, 1e-12);
    EXPECT_TRUE(m.contains("mean_clearance"));
    EXPECT_EQ(doc["costs"]["source"], "costmap");
    EXPECT_EQ(doc["costs"]["cost_travel_multiplier"], 2.0);
}

TEST_F(Costs, TurnAStarAndLimitedSearchesTakeTheObjective) {
    const std::string pgm = file("costs.pgm", kCostImage);
    for (const std::string planner :
         {"turn-astar", "astar --max-turn 45", "dijkstra --max-length 4.5",
          "astar --max-turn 90 --max-length 4"}) {
        const auto r = saco("plan " + pgm + " --costmap " + pgm + " --planner " + planner +
                            " --start 0,1 --goal 4,1 --cost-travel-multiplier 2 --json -");
        ASSERT_EQ(r.code, 0) << planner << ": " << r.err;
        const json doc = json::parse(r.out);
        // Straight through the gap: no turn, so the objective is the path cost.
        EXPECT_NEAR(doc["metrics"]["path_cost"].get<double>(), 4.0 + 2.0 * 200.0 / 252.0, 1e-12)
            << planner << ": " << r.out;
        EXPECT_NEAR(doc["cost"].get<double>(), 4.0 + 2.0 * 200.0 / 252.0, 1e-12) << planner;
    }
}

TEST_F(Costs, CostImageBesideAMapMustMatchItsSize) {
    const std::string pgm = file("costs.pgm", kCostImage);
    const std::string map = file("map.txt", "0 0 0\n0 0 0\n");
    const auto r = saco("plan " + map + " --costmap " + pgm + " --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("5x3"), std::string::npos) << r.err;
}

TEST_F(Costs, InflationLayerFromTheOptions) {
    const std::string map = file("map.txt",
                                 "0 0 0 0 0 0 0\n"
                                 "0 0 0 1 0 0 0\n"
                                 "0 0 0 0 0 0 0\n"
                                 "0 0 0 0 0 0 0\n");
    const auto binary = saco("plan " + map + " --planner astar --start 0,1 --goal 6,1 --json -");
    ASSERT_EQ(binary.code, 0) << binary.err;
    const auto costed = saco("plan " + map +
                             " --planner astar --start 0,1 --goal 6,1 --inflation-radius 2 "
                             "--cost-scaling-factor 1 --cost-travel-multiplier 5 --json -");
    ASSERT_EQ(costed.code, 0) << costed.err;
    const json b = json::parse(binary.out)["metrics"];
    const json c = json::parse(costed.out)["metrics"];
    EXPECT_TRUE(b["path_cost"].is_null());
    EXPECT_TRUE(json::parse(binary.out)["costs"].is_null());
    const json settings = json::parse(costed.out)["costs"];
    EXPECT_EQ(settings["source"], "inflation");
    EXPECT_EQ(settings["inflation_radius"], 2.0);
    EXPECT_EQ(settings["cost_scaling_factor"], 1.0);
    EXPECT_EQ(settings["inscribed_radius"], 0.0);
    ASSERT_TRUE(c["path_cost"].is_number());
    // Costs push the path away from the obstacle.
    EXPECT_GE(c["mean_clearance"].get<double>(), b["mean_clearance"].get<double>());
    EXPECT_GE(c["length"].get<double>(), b["length"].get<double>());
}

TEST_F(Costs, RefusalsNameTheRule) {
    const std::string map = file("map.txt", "0 0 0\n0 0 0\n");
    auto r = saco("plan " + map + " --planner jps --inflation-radius 1 --cost-travel-multiplier 1");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("planners that do: dijkstra, astar"), std::string::npos) << r.err;
    r = saco("plan " + map + " --planner astar --cost-travel-multiplier 1");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--cost-travel-multiplier needs a cost layer"), std::string::npos)
        << r.err;
    r = saco("plan " + map + " --planner astar --cost-scaling-factor 3");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("--cost-scaling-factor needs --inflation-radius"), std::string::npos)
        << r.err;
}

// A start on an inscribed cell (253) of a costmap leaves it the cheapest way, with a warning;
// one on a lethal cell (254) is an error even where the map beside it is free.
TEST_F(Costs, AStartOnAnInscribedCellEscapesTheCheapestWay) {
    const std::string pgm = file("costs.pgm",
                                 "P2\n5 3\n255\n"
                                 "253 253 254 0 0\n"
                                 "253 100 254 0 0\n"
                                 "0 0 0 0 0\n");
    const auto r = saco("plan " + pgm + " --costmap " + pgm +
                        " --planner astar --start 0,0 --goal 4,0 --cost-travel-multiplier 2 "
                        "--json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const json doc = json::parse(r.out);
    ASSERT_EQ(doc["warnings"].size(), 1u) << r.out;
    EXPECT_NE(doc["warnings"][0].get<std::string>().find("cheapest way out"), std::string::npos)
        << doc["warnings"];
    // Out through the 100 cell (1 + 2 * 100 / 252 for a diagonal, the shortest being through a
    // 253 cell), then along the bottom row and up: the objective counts the way out.
    const json& m = doc["metrics"];
    EXPECT_NEAR(m["path_cost"].get<double>(), doc["cost"].get<double>(), 1e-9) << r.out;
    EXPECT_EQ(doc["path"][1], json::array({1, 1})) << doc["path"];

    const auto refused = saco("plan " + pgm + " --costmap " + pgm +
                              " --planner astar --start 0,0 --goal 4,0 --in-margin refuse");
    EXPECT_EQ(refused.code, 1);
    EXPECT_NE(refused.err.find("inscribed radius of an obstacle (cost 253)"), std::string::npos)
        << refused.err;

    const std::string map = file("map.txt", "0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n");
    const auto lethal =
        saco("plan " + map + " --costmap " + pgm + " --planner astar --start 2,0 --goal 4,2");
    EXPECT_EQ(lethal.code, 1);
    EXPECT_NE(lethal.err.find("lethal cell of the costmap (cost 254)"), std::string::npos)
        << lethal.err;
}

TEST_F(Costs, YamlCostmapReadsItsImageWithTheRawValues) {
    const YamlCostmap f = yaml_costmap("image: c.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
    const auto r = saco("plan " + f.map + " --costmap " + f.costs +
                        " --planner astar --start 0,1 --goal 4,1 --cost-travel-multiplier 2 "
                        "--json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const json doc = json::parse(r.out);
    // Trinary thresholds would make 254 free and 0 occupied: the path crosses the 200 cell.
    EXPECT_NEAR(doc["metrics"]["path_cost"].get<double>(), 4.0 + 2.0 * 200.0 / 252.0, 1e-12)
        << r.out;
    EXPECT_EQ(doc["costs"]["source"], "costmap");
    EXPECT_EQ(doc["costs"]["costmap"], f.costs);
    EXPECT_EQ(r.err, "");
}

TEST_F(Costs, YamlCostmapMustHaveTheMapsFrame) {
    YamlCostmap f = yaml_costmap("image: c.pgm\nresolution: 0.25\norigin: [1.0, 2.0, 0.0]\n");
    auto r = saco("plan " + f.map + " --costmap " + f.costs + " --planner astar");
    EXPECT_EQ(r.code, 1);
    // One error at the costmap's line, naming both files.
    EXPECT_NE(r.err.find("costs.yaml:2: the costmap's resolution 0.25 is not the map '" + f.map +
                         "''s 0.5"),
              std::string::npos)
        << r.err;
    f = yaml_costmap("image: c.pgm\nresolution: 0.5\norigin: [1.0, 2.5, 0.0]\n");
    r = saco("plan " + f.map + " --costmap " + f.costs + " --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("costs.yaml:3: the costmap's origin [1, 2.5, 0] is not the map '" + f.map +
                         "''s [1, 2, 0]"),
              std::string::npos)
        << r.err;
    // --resolution and --origin give a PGM map the frame checked against.
    r = saco("plan " + path("map.pgm") + " --resolution 0.5 --origin 1,2.5 --costmap " + f.costs +
             " --planner astar --start 0,1 --goal 4,1");
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(Costs, YamlCostmapErrorsNameTheFileAndLine) {
    YamlCostmap f = yaml_costmap("image: c.pgm\nresolution: abc\norigin: [1.0, 2.0, 0.0]\n");
    auto r = saco("plan " + f.map + " --costmap " + f.costs + " --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("costs.yaml:2: resolution 'abc' is not a finite number"),
              std::string::npos)
        << r.err;
    f = yaml_costmap("resolution: 0.5\norigin: [1.0, 2.0, 0.0]\nimage: missing.pgm\n");
    r = saco("plan " + f.map + " --costmap " + f.costs + " --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("costs.yaml:3: image: cannot open"), std::string::npos) << r.err;
    file("costs/bad.pgm", "P2\n5 3\n255\n0 0\n");
    f = yaml_costmap("image: bad.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
    r = saco("plan " + f.map + " --costmap " + f.costs + " --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("costs.yaml:1: image: "), std::string::npos) << r.err;
}

TEST_F(Costs, YamlCostmapAloneGivesItsFrame) {
    const YamlCostmap f = yaml_costmap("image: c.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
    const auto r = saco("plan " + f.costs + " --costmap " + f.costs +
                        " --planner astar --frame map --start 1.25,2.75 --goal 3.25,2.75 "
                        "--cost-travel-multiplier 2 --json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const json doc = json::parse(r.out);
    EXPECT_NEAR(doc["metrics"]["path_cost"].get<double>(), 4.0 + 2.0 * 200.0 / 252.0, 1e-12)
        << r.out;
}

TEST_F(Costs, YamlCostmapBesideAMapWithoutAFrameWarns) {
    const YamlCostmap f = yaml_costmap("image: c.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 0.0]\n");
    const std::string map = file("map.txt", "0 0 0 0 0\n0 0 0 0 0\n0 0 0 0 0\n");
    const auto r =
        saco("plan " + map + " --costmap " + f.costs + " --planner astar --start 0,1 --goal 4,1");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(
        r.err.find("warning: " + f.costs + ":2: the costmap's resolution and origin are not used"),
        std::string::npos)
        << r.err;
}

}  // namespace
}  // namespace saco

namespace saco {
namespace {

// The NavFn-style costmap of the office (values 50 / 253 / 254, as NavFn's Willow Garage test
// costmap) loads as a cost image alone and plans: on a uniform 50 the objective is the length
// times 1 + 50 / 252, with the binary planners' length.
TEST_F(Costs, NavFnStyleCostmapPlansAlone) {
    const std::string pgm = test::map_path("synthetic/office_navfn_costs.png");
    const std::string ends = " --start 354,856 --goal 834,140 --json -";
    const auto binary = saco("plan " + pgm + " --costmap " + pgm + " --planner jps" + ends);
    ASSERT_EQ(binary.code, 0) << binary.err;
    const auto costed = saco("plan " + pgm + " --costmap " + pgm +
                             " --planner astar --cost-travel-multiplier 1" + ends);
    ASSERT_EQ(costed.code, 0) << costed.err;
    const json b = json::parse(binary.out), c = json::parse(costed.out);
    ASSERT_EQ(b["status"], "solved");
    ASSERT_EQ(c["status"], "solved");
    const double length = b["metrics"]["length"].get<double>();
    EXPECT_NEAR(length, 2235.15432893255, 1e-9);  // the bench's far-apart problem's optimum
    EXPECT_NEAR(c["metrics"]["length"].get<double>(), length, 1e-9 * length);
    EXPECT_NEAR(c["metrics"]["path_cost"].get<double>(), length * (1.0 + 50.0 / 252.0),
                1e-9 * length);
    EXPECT_EQ(c["costs"]["source"], "costmap");
}

}  // namespace
}  // namespace saco
