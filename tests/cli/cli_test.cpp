// The command-line contract: exit codes, one-line errors, JSON schema, no half-written outputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "saco/core/motion.hpp"
#include "saco/io/movingai.hpp"
#include "saco/planners/registry.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using test::CliRun;
using test::slurp;

class Cli : public test::CliTest {
  protected:
    static std::string map(const std::string& rel) { return test::map_path(rel); }
};

void expect_one_error_line(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
}

TEST_F(Cli, HelpAndPlanners) {
    const CliRun help = saco("--help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("plan"), std::string::npos);
    EXPECT_NE(help.out.find("Exit codes"), std::string::npos);
    const CliRun list = saco("planners");
    EXPECT_EQ(list.code, 0);
    for (const char* name : {"dijkstra", "astar-manhattan", "turn-astar", "w_turn"}) {
        EXPECT_NE(list.out.find(name), std::string::npos) << name;
    }
}

// A budget smaller than reading the map takes ends the read itself: a result (exit 2) naming
// the map's size, not a run that overruns its budget by the whole read.
TEST_F(Cli, ABudgetEndsTheMapRead) {
    const std::string file = path("big.map");
    {
        std::ofstream out(file);
        out << "type octile\nheight 1500\nwidth 1500\nmap\n";
        const std::string row(1500, '.');
        for (int y = 0; y < 1500; ++y) out << row << "\n";
    }
    const CliRun r = saco("plan " + file + " --planner astar --time-budget 0.000001 --json -");
    ASSERT_EQ(r.code, 2) << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["status"], "not_found");
    EXPECT_EQ(doc["stop_reason"], "time_budget");
    EXPECT_NE(doc["diagnosis"].get<std::string>().find("while the map was read"), std::string::npos)
        << doc["diagnosis"];
    // Stopped at the first poll, before the header: the size is not known.
    EXPECT_TRUE(doc["map"]["width"].is_null()) << doc["map"];
    EXPECT_EQ(doc["start"], nlohmann::json::array({0, 0}));
    // No picture of a map that was not read, and no claim that one was written.
    const CliRun pic =
        saco("plan " + file + " --planner astar --time-budget 0.000001 --png " + path("p.png"));
    EXPECT_EQ(pic.code, 2) << pic.err;
    EXPECT_NE(pic.err.find("no picture"), std::string::npos) << pic.err;
    EXPECT_EQ(pic.out.find("wrote"), std::string::npos) << pic.out;
    EXPECT_FALSE(std::filesystem::exists(path("p.png")));
}

TEST_F(Cli, PlanPrintsASummary) {
    const CliRun r = saco("plan " + map("classic/classic10.txt") + " --planner astar");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("status solved"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("seed 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("inflection points"), std::string::npos) << r.out;
}

TEST_F(Cli, JsonResultFollowsTheSchema) {
    const CliRun r = saco("plan " + map("paper/paper20_recon.txt") +
                          " --planner astar --start-index 1 --goal-index 400 --seed 9 --json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc.at("schema_version"), 1);
    EXPECT_EQ(doc.at("planner"), "astar");
    EXPECT_EQ(doc.at("seed"), 9);
    EXPECT_EQ(doc.at("status"), "solved");
    EXPECT_EQ(doc.at("map").at("width"), 20);
    EXPECT_EQ(doc.at("start"), nlohmann::json::array({0, 0}));
    EXPECT_EQ(doc.at("goal"), nlohmann::json::array({19, 19}));
    EXPECT_EQ(doc.at("path").front(), nlohmann::json::array({0, 0}));
    EXPECT_NEAR(doc.at("metrics").at("length").get<double>(), 28.6274, 1e-4);  // the optimum
    for (const char* key : {"inflection_points", "turn_deg", "max_turn_deg", "min_clearance"}) {
        EXPECT_TRUE(doc.at("metrics").contains(key)) << key;
    }
    for (const char* key :
         {"runtime_ms", "expansions", "iterations", "ant_steps", "best_found_at_iteration"}) {
        EXPECT_TRUE(doc.at("stats").contains(key)) << key;
    }
    // The phases around the planner: present, as numbers of milliseconds.
    for (const char* key : {"setup_ms", "load_ms", "smooth_ms", "metrics_ms"}) {
        ASSERT_TRUE(doc.at("stats").at(key).is_number()) << key;
        EXPECT_GE(doc.at("stats").at(key).get<double>(), 0.0) << key;
    }
    for (const char* key : {"waypoints", "smoothed_metrics", "trace"}) {
        EXPECT_TRUE(doc.contains(key)) << key;
    }
    EXPECT_EQ(r.out.find("NaN"), std::string::npos);
    EXPECT_EQ(r.out.find("Infinity"), std::string::npos);
}

TEST_F(Cli, WritesJsonAndPictures) {
    const CliRun r = saco("plan " + map("classic/classic20.txt") + " --planner turn-astar --json " +
                          path("r.json") + " --png " + path("r.png") + " --svg " + path("r.svg"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(slurp(path("r.json"))).at("status"), "solved");
    EXPECT_EQ(slurp(path("r.png")).substr(1, 3), "PNG");
    EXPECT_NE(slurp(path("r.svg")).find("<svg"), std::string::npos);
}

TEST_F(Cli, FsyncWritesTheSameFiles) {
    const std::string args = "plan " + map("classic/classic20.txt") + " --planner astar --json ";
    const CliRun plain = saco(args + path("a.json") + " --svg " + path("a.svg"));
    const CliRun synced = saco(args + path("b.json") + " --svg " + path("b.svg") + " --fsync");
    ASSERT_EQ(plain.code, 0) << plain.err;
    ASSERT_EQ(synced.code, 0) << synced.err;
    auto a = nlohmann::json::parse(slurp(path("a.json")));
    auto b = nlohmann::json::parse(slurp(path("b.json")));
    a.erase("stats");
    b.erase("stats");
    EXPECT_EQ(a, b);
    EXPECT_EQ(slurp(path("a.svg")), slurp(path("b.svg")));
    const CliRun gen = saco("generate random --width 12 --height 9 --density 0.2 --out " +
                            path("g.map") + " --fsync");
    ASSERT_EQ(gen.code, 0) << gen.err;
    EXPECT_EQ(slurp(path("g.map")).rfind("type octile", 0), 0u);
}

// The executable maps blocks of 1 MiB and more itself, in whole 2 MiB pages (its own operator
// new): on a 1.2 M-cell map each per-cell buffer is such a block, and the plan is the library's.
TEST_F(Cli, ALargeMapPlansAsInTheLibrary) {
    Grid g = test::random_grid(1200, 1000, 0.2, 5);
    g.set_blocked({0, 0}, false);
    g.set_blocked({1199, 999}, false);
    {
        std::ofstream out(path("big.map"));
        write_movingai_map(g, out);
    }
    const CliRun r =
        saco("plan " + path("big.map") +
             " --planner jps --start 0,0 --goal 1199,999 --smooth none --json " + path("big.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto doc = nlohmann::json::parse(slurp(path("big.json")));
    const Problem p{g, {0, 0}, {1199, 999}, MotionModel{}};
    const PlanResult lib = make_planner("jps")->plan(p, {});
    ASSERT_TRUE(lib.solved());
    std::vector<Cell> cli;
    for (const auto& c : doc.at("path")) cli.push_back({c.at(0).get<int>(), c.at(1).get<int>()});
    EXPECT_EQ(cli, lib.path);
    EXPECT_NEAR(doc.at("cost").get<double>(), lib.cost, 1e-9);
}

TEST_F(Cli, PictureSizeBoundsTheImageOfABigMap) {
    std::string rows;
    const std::string row = [] {
        std::string r;
        for (int x = 0; x < 900; ++x) r += x == 0 ? "0" : " 0";
        return r + "\n";
    }();
    for (int y = 0; y < 700; ++y) rows += row;
    const std::string m = file("big.txt", rows);
    const CliRun r = saco("plan " + m + " --planner astar --smooth none --picture-size 500 --png " +
                          path("big.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string png = slurp(path("big.png"));
    ASSERT_GE(png.size(), 24u);
    auto be32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(png[at + i]);
        return v;
    };
    EXPECT_LE(be32(16), 500u);  // IHDR width
    EXPECT_LE(be32(20), 500u);  // IHDR height
    EXPECT_GE(be32(16), 300u);
    EXPECT_NE(saco("plan " + m + " --picture-size 10 --png " + path("x.png")).code, 0);
}

TEST_F(Cli, NoPathExitsWithTwo) {
    const std::string m = file("wall.txt", "0 1 0\n0 1 0\n0 1 0\n");
    const CliRun r = saco("plan " + m + " --planner astar --json " + path("r.json"));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(nlohmann::json::parse(slurp(path("r.json"))).at("status"), "no_path");
}

// The reported case: the matrix map "1 0 / 0 1 / 0 1" (3 rows, 2 columns), from (0,2) to (1,0).
// The only way is north to (0,1), then the diagonal past two blocked corners: legal under
// `--corner allow` only. astar finds it, and so must every colony planner (aco, iaco, saco,
// saco-paper and any other registered one: exit 0, solved); under the default rule there is
// no path (exit 2).
TEST_F(Cli, CornerAllowReproIsSolvedByEveryPlanner) {
    const std::string m = file("repro.txt", "1 0\n0 1\n0 1\n");
    std::vector<std::string> planners = {"astar", "aco", "iaco", "saco"};
    for (const PlannerInfo& info : planner_registry()) {
        if (std::find(planners.begin(), planners.end(), info.name) == planners.end())
            planners.push_back(info.name);
    }
    for (const std::string& planner : planners) {
        const std::string args = "plan " + m + " --start 0,2 --goal 1,0 --corner allow --planner " +
                                 planner + " --json -";
        const CliRun r = saco(args);
        ASSERT_EQ(r.code, 0) << "saco " << args << "\n" << r.err << r.out;
        const auto doc = nlohmann::json::parse(r.out);
        EXPECT_EQ(doc.at("status"), "solved") << planner;
        EXPECT_EQ(doc.at("path"), nlohmann::json::parse("[[0, 2], [0, 1], [1, 0]]")) << planner;
        const CliRun strict = saco("plan " + m + " --start 0,2 --goal 1,0 --planner " + planner);
        EXPECT_EQ(strict.code, 2) << planner << ": " << strict.out << strict.err;
        EXPECT_NE(strict.out.find("status no_path"), std::string::npos) << strict.out;
    }
}

TEST_F(Cli, BadInputsGiveOneErrorLine) {
    const std::string ok = file("ok.txt", "0 0 0\n0 1 0\n0 0 0\n");
    expect_one_error_line(saco("plan " + path("missing.txt")), "missing.txt");
    expect_one_error_line(saco("plan " + file("empty.txt", "")), "empty.txt");
    expect_one_error_line(saco("plan " + file("ragged.txt", "0 0 0\n0 0\n0 0 0\n")),
                          "ragged.txt:2");
    expect_one_error_line(saco("plan " + file("bad.map", "type octile\nheigth 3\nwidth 3\nmap\n")),
                          "bad.map:2");
    expect_one_error_line(
        saco("plan " + file("short.map", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n")),
        "short.map");
    expect_one_error_line(
        saco("plan " + file("huge.map", "type octile\nheight 100000\nwidth 100000\nmap\n")),
        "exceeds");
    expect_one_error_line(saco("plan " + ok + " --start 5,0"), "outside the map");
    expect_one_error_line(saco("plan " + ok + " --goal 1,1"), "on an obstacle");
    expect_one_error_line(saco("plan " + ok + " --start-index 10"), "outside the map");
    expect_one_error_line(saco("plan " + ok + " --start 1"), "X,Y");
    expect_one_error_line(saco("plan " + ok + " --planner bogus"), "astar");
    expect_one_error_line(saco("plan " + ok + " --planner turn-astar --param bogus=1"),
                          "valid: w_turn, w_count");
    expect_one_error_line(saco("plan " + ok + " --planner turn-astar --param w_turn=-2"),
                          "out of range");
    expect_one_error_line(saco("plan " + ok + " --planner turn-astar --param w_turn"), "KEY=VALUE");
    expect_one_error_line(saco("plan " + ok + " --corner sideways"), "corner rule");
    expect_one_error_line(saco("plan " + ok + " --connectivity 6"), "connectivity");
    expect_one_error_line(saco("plan " + ok + " --smooth wobbly"), "wobbly");
    expect_one_error_line(saco("plan " + ok + " --inflate -1"), "inflate");
    expect_one_error_line(saco("plan"), "map");
    expect_one_error_line(saco("frobnicate"), "frobnicate");
}

TEST_F(Cli, NothingIsWrittenOnFailure) {
    const std::string ok = file("ok.txt", "0 0 0\n0 1 0\n0 0 0\n");
    // The picture's folder does not exist: refused before planning, the JSON is not written.
    const CliRun r = saco("plan " + ok + " --planner astar --json " + path("r.json") + " --png " +
                          path("no/such/dir/r.png"));
    expect_one_error_line(r, "no/such/dir/r.png");
    EXPECT_EQ(leftovers({"ok.txt"}), std::vector<std::string>{});
    // An invalid goal: an error, and no result file either.
    const CliRun g = saco("plan " + ok + " --goal 1,1 --json " + path("g.json"));
    expect_one_error_line(g, "goal");
    EXPECT_EQ(leftovers({"ok.txt"}), std::vector<std::string>{});
}

// A start inside the inflation margin (free as read) leaves it by its shortest way out: a warning
// on stderr and in the JSON, named in the units the start was given in; refused on request.
TEST_F(Cli, AStartInsideTheMarginLeavesIt) {
    const std::string m = file("wall.txt",
                               "0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0\n0 0 1 1 1 1 0 0\n"
                               "0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0\n0 0 0 0 0 0 0 0\n");
    const CliRun r =
        saco("plan " + m + " --inflate 1 --start 3,3 --goal 7,5 --planner astar" + " --json -");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string warning =
        "start (3,3) is inside the inflation margin of an obstacle: planned from (3,4), the end "
        "of its shortest way out through cells free in the map as read (1 cell)";
    EXPECT_EQ(r.err, "warning: " + warning + "\n");
    const auto doc = nlohmann::json::parse(r.out);
    EXPECT_EQ(doc["warnings"], nlohmann::json::array({warning}));
    EXPECT_EQ(doc["start"], nlohmann::json::array({3, 3}));
    EXPECT_EQ(doc["path"][0], nlohmann::json::array({3, 3}));
    EXPECT_EQ(doc["path"][1], nlohmann::json::array({3, 4}));
    EXPECT_DOUBLE_EQ(doc["metrics"]["length"].get<double>(), 1.0 + 3.0 + kSqrt2);
    EXPECT_DOUBLE_EQ(doc["cost"].get<double>(), 1.0 + 3.0 + kSqrt2);
    // In the map frame: the point as given and the way out in map units.
    const CliRun world = saco("plan " + m + " --inflate 1 --resolution 0.5 --frame map" +
                              " --start 1.6,1.2 --goal 3.7,0.2 --planner astar --json -");
    ASSERT_EQ(world.code, 0) << world.err;
    EXPECT_EQ(world.err,
              "warning: start (1.6, 1.2) is inside the inflation margin of an obstacle: planned "
              "from (1.75, 0.75), the end of its shortest way out through cells free in the map "
              "as read (0.5 map units)\n");
    // Plans that needed no escape say nothing.
    const CliRun plain = saco("plan " + m + " --inflate 1 --start 3,4 --goal 7,5 --json -");
    ASSERT_EQ(plain.code, 0) << plain.err;
    EXPECT_EQ(plain.err, "");
    EXPECT_EQ(nlohmann::json::parse(plain.out)["warnings"], nlohmann::json::array());
    expect_one_error_line(saco("plan " + m + " --inflate 1 --start 3,3 --in-margin refuse"),
                          "start (3,3) is inside the inflation margin of an obstacle (refused by "
                          "--in-margin refuse; --in-margin escape lets the path leave it)");
    expect_one_error_line(saco("plan " + m + " --inflate 1 --start 3,2"),
                          "start (3,2) is on an obstacle");
}

TEST_F(Cli, ScenCheckOptimal) {
    const CliRun r =
        saco("scen " + map("movingai/maze-32-32-2-even-1.scen") + " --check-optimal --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("problems 230\toptimal 230\tsuboptimal 0\tfailed 0"), std::string::npos)
        << r.out;
    // A planner that is not optimal is reported, not failed.
    const CliRun m = saco("scen " + map("movingai/arena.map.scen") +
                          " --planner astar-manhattan --check-optimal --quiet");
    EXPECT_EQ(m.code, 0) << m.err;
    expect_one_error_line(saco("scen " + file("x.scen", "version 1\n0 x.map 3 3 0 0 q 1 1\n")),
                          "x.scen:2");
}

}  // namespace
}  // namespace saco
