// The fair-map generator (saco/generate/fair_maps.hpp) and the bundled family data/maps/fair/:
// every bundled file is what the generator makes from its manifest entry, byte for byte, and
// every instance's start and goal are connected on the map the bench plans on.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "saco/core/error.hpp"
#include "saco/generate/fair_maps.hpp"
#include "saco/io/scene_io.hpp"
#include "saco/setup/planning_map.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

std::string fair_path(const std::string& relative) {
    return std::string(SACO_SOURCE_DIR) + "/data/maps/fair/" + relative;
}

using test::read_bytes;

nlohmann::json manifest() { return nlohmann::json::parse(read_bytes(fair_path("manifest.json"))); }

TEST(FairMaps, RandomGridBlocksExactlyRoundDensityTimesCellsAndKeepsTheCornersConnected) {
    for (const double density : {0.0, 0.1, 0.25, 0.3}) {
        for (std::uint64_t seed = 1; seed <= 5; ++seed) {
            const GeneratedGrid g = generate_random_grid({23, 17, density, seed});
            EXPECT_EQ(g.grid.blocked_count(), std::llround(density * 23 * 17));
            EXPECT_EQ(g.blocked, g.grid.blocked_count());
            EXPECT_EQ(g.start, (Cell{0, 0}));
            EXPECT_EQ(g.goal, (Cell{22, 16}));
            EXPECT_TRUE(cells_connected(g.grid, g.start, g.goal));
            EXPECT_GE(g.attempt, 1);
        }
    }
}

TEST(FairMaps, RandomGridIsAFunctionOfItsSeed) {
    const GeneratedGrid a = generate_random_grid({30, 30, 0.2, 7});
    EXPECT_EQ(a.text, generate_random_grid({30, 30, 0.2, 7}).text);
    EXPECT_NE(a.grid, generate_random_grid({30, 30, 0.2, 8}).grid);
    EXPECT_EQ(a.command, "saco generate random --width 30 --height 30 --density 0.2 --seed 7");
    EXPECT_EQ(a.text.rfind("# " + a.command + "\n", 0), 0u) << a.text.substr(0, 200);
    EXPECT_EQ(a.movingai.rfind("type octile\nheight 30\nwidth 30\nmap\n", 0), 0u);
}

TEST(FairMaps, RandomGridRedrawsUntilConnectedAndRecordsTheAttempt) {
    // At 40% a 12x12 grid is often cut between the corners (4-connected site percolation needs
    // about 59% free): some seed needs a redraw, and its map is still connected.
    bool redrawn = false;
    for (std::uint64_t seed = 1; seed <= 40 && !redrawn; ++seed) {
        const GeneratedGrid g = generate_random_grid({12, 12, 0.4, seed});
        EXPECT_TRUE(cells_connected(g.grid, g.start, g.goal));
        if (g.attempt > 1) {
            redrawn = true;
            EXPECT_NE(g.text.find("attempt " + std::to_string(g.attempt)), std::string::npos);
        }
    }
    EXPECT_TRUE(redrawn);
}

TEST(FairMaps, RandomGridRefusesWhatCannotBeMade) {
    EXPECT_THROW(generate_random_grid({20, 20, 1.0, 1}), ConfigError);
    EXPECT_THROW(generate_random_grid({20, 20, -0.1, 1}), ConfigError);
    EXPECT_THROW(generate_random_grid({1, 20, 0.1, 1}), ConfigError);
    RandomGridSpec dense{20, 20, 0.8, 1};
    dense.max_attempts = 5;
    try {
        generate_random_grid(dense);
        FAIL() << "a 80% map connected its corners";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("too high"), std::string::npos) << e.what();
    }
}

TEST(FairMaps, DamSceneIsAValidSceneWithItsStartAndGoalConnectedAfterTheMargin) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        DamSpec spec;
        spec.width_m = 60;
        spec.height_m = 40;
        spec.cell_size = 0.5;
        spec.seed = seed;
        const GeneratedScene g = generate_dam_scene(spec);
        const Scene scene = parse_scene(g.json, "dam");
        EXPECT_DOUBLE_EQ(scene.cell_size, 0.5);
        EXPECT_DOUBLE_EQ(*scene.margin, 0.25);
        // Wall, 5 piers, 2 towers with 2 pipes, 48 rocks, 16 logs (the defaults for 60 x 40 m),
        // less any debris that found no place away from the start and goal.
        EXPECT_GE(scene.polygons.size() + scene.circles.size(), 50u);
        const Environment env =
            model_environment(scene, scene_margin_cells(scene), scene_inflation_rule(scene));
        EXPECT_TRUE(cells_connected(env.inflated, g.start, g.goal));
        EXPECT_GT(g.start.y, 60);  // near the south edge (the last rows)
        EXPECT_LT(g.goal.y, 20);   // in front of the face (the first rows)
        EXPECT_EQ(g.json, generate_dam_scene(spec).json);
        EXPECT_NE(g.json.find("Start cell [" + std::to_string(g.start.x)), std::string::npos);
    }
}

TEST(FairMaps, DamSceneRefusesBadScales) {
    DamSpec spec;
    spec.width_m = 5;
    EXPECT_THROW(generate_dam_scene(spec), ConfigError);
    spec = {};
    spec.cell_size = 0.01;
    EXPECT_THROW(generate_dam_scene(spec), ConfigError);
    spec = {};
    spec.gates = 2;
    spec.piers = 4;
    EXPECT_THROW(generate_dam_scene(spec), ConfigError);
}

TEST(FairMaps, EveryBundledFileIsWhatTheGeneratorMakesFromItsManifestEntry) {
    const auto m = manifest();
    std::map<std::string, std::set<std::string>> sets_per_class;
    std::set<std::uint64_t> seeds;
    std::size_t random = 0, dam = 0;
    for (const auto& e : m.at("instances")) {
        const std::string file = e.at("file").get<std::string>();
        SCOPED_TRACE(file);
        const auto seed = e.at("seed").get<std::uint64_t>();
        EXPECT_TRUE(seeds.insert(seed).second) << "seed " << seed << " is used twice";
        sets_per_class[e.at("class").get<std::string>()].insert(e.at("set").get<std::string>());
        std::string made, command;
        int attempt = 0;
        Cell start, goal;
        if (e.at("kind") == "random") {
            ++random;
            const GeneratedGrid g = generate_random_grid({e.at("width").get<std::int32_t>(),
                                                          e.at("height").get<std::int32_t>(),
                                                          e.at("density").get<double>(), seed});
            made = g.text;
            command = g.command;
            attempt = g.attempt;
            start = g.start;
            goal = g.goal;
        } else {
            ++dam;
            const std::string scale = e.at("scale").get<std::string>();
            DamSpec spec;
            spec.width_m = std::stod(scale.substr(0, scale.find('x')));
            spec.height_m = std::stod(scale.substr(scale.find('x') + 1));
            spec.cell_size = e.at("cell_size").get<double>();
            spec.seed = seed;
            const GeneratedScene g = generate_dam_scene(spec);
            made = g.json;
            command = g.command;
            attempt = g.attempt;
            start = g.start;
            goal = g.goal;
        }
        EXPECT_EQ(read_bytes(fair_path(file)), made);
        EXPECT_EQ(e.at("command").get<std::string>(), command);
        EXPECT_EQ(e.at("attempt").get<int>(), attempt);
        EXPECT_EQ(e.at("start").at(0).get<int>(), start.x);
        EXPECT_EQ(e.at("start").at(1).get<int>(), start.y);
        EXPECT_EQ(e.at("goal").at(0).get<int>(), goal.x);
        EXPECT_EQ(e.at("goal").at(1).get<int>(), goal.y);
        // Solvable on the map the bench plans on (the file read back, a scene inflated by its
        // own margin).
        const PlanningMap map = load_planning_map(fair_path(file), {});
        EXPECT_TRUE(cells_connected(map.grid, start, goal));
    }
    EXPECT_GE(random, 9u * 10u);
    EXPECT_GE(dam, 3u * 5u);
    for (const auto& [cls, sets] : sets_per_class) {
        EXPECT_EQ(sets, (std::set<std::string>{"tuning", "evaluation", "held-back"})) << cls;
    }
}

}  // namespace
}  // namespace saco
