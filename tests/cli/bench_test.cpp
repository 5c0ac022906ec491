// `saco bench`: the output folder of an experiment, and requests refused before any run.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "saco/planners/registry.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::slurp;

class Bench : public test::CliTest {};

std::string request(const std::string& planners, const std::string& map,
                    const std::string& extra = "") {
    return R"({"name": "small", "planners": )" + planners + R"(, "maps": [{"file": ")" + map +
           R"(", "label": "c10"}], "seeds": [1, 2, 3])" + extra + "}";
}

void expect_refused(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST_F(Bench, WritesRunsSummaryTablesPicturesAndOmplLogs) {
    const std::string req = file(
        "r.json",
        request(R"([{"planner": "saco", "label": "SACO", "params": {"ants": 8, "iterations": 8}},
                    {"planner": "astar", "label": "A*"}])",
                test::map_path("classic/classic10.txt"), R"(, "outputs": {"heat_map": true})"));
    const fs::path out = dir_ / "out";
    const CliRun r = saco("bench " + req + " --out " + out.string() + " --threads 2");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;  // no progress bar: stderr is not a terminal
    EXPECT_NE(r.out.find("| SACO | 3/3 |"), std::string::npos) << r.out;

    // runs.jsonl: a header record, then one self-contained line per run.
    std::istringstream lines(slurp(out / "runs.jsonl"));
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));
    const auto header = nlohmann::json::parse(line);
    EXPECT_EQ(header.at("record"), "header");
    for (const char* key : {"saco_version", "git_commit", "compiler", "cpu", "start_time",
                            "request", "threads", "runs"}) {
        EXPECT_TRUE(header.contains(key)) << key;
    }
    EXPECT_EQ(header.at("runs"), 6);
    std::set<std::string> keys;
    int runs = 0;
    while (std::getline(lines, line)) {
        const auto run = nlohmann::json::parse(line);
        ++runs;
        EXPECT_EQ(run.at("record"), "run");
        EXPECT_EQ(run.at("status"), "solved");
        keys.insert(run.at("key").dump());
        for (const char* key : {"metrics", "smoothed_metrics", "stats", "trace", "path", "seed"}) {
            EXPECT_TRUE(run.contains(key)) << key;
        }
    }
    EXPECT_EQ(runs, 6);
    EXPECT_EQ(keys.size(), 6u);
    EXPECT_FALSE(fs::exists(out / "runs.jsonl.part"));

    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(summary.at("groups").size(), 2u);
    EXPECT_EQ(summary.at("groups")[0].at("metrics").at("length").at("n"), 3);
    EXPECT_NE(slurp(out / "summary.md").find("Improvement of SACO"), std::string::npos);
    EXPECT_EQ(slurp(out / "summary.csv").rfind("planner,", 0), 0u);
    EXPECT_NE(slurp(out / "ompl" / "c10.log").find("2 planners"), std::string::npos);
    for (const char* pic : {"paths_c10", "convergence_c10", "box_length_c10", "box_runtime_c10",
                            "pheromone_c10_SACO"}) {
        EXPECT_EQ(slurp(out / (std::string(pic) + ".png")).substr(1, 3), "PNG") << pic;
        const std::string svg = slurp(out / (std::string(pic) + ".svg"));
        EXPECT_NE(svg.find("<svg"), std::string::npos) << pic;
        EXPECT_NE(svg.find("</svg>"), std::string::npos) << pic;
    }
    // The legend of the path picture names every planner.
    const std::string paths_svg = slurp(out / "paths_c10.svg");
    EXPECT_NE(paths_svg.find("SACO"), std::string::npos);
    EXPECT_NE(paths_svg.find("A*"), std::string::npos);
}

TEST_F(Bench, EveryIterativePlannerHasItsIterationsConvergenceAndPheromone) {
    // Read from the planners' declared traits, so a planner registered later is covered too.
    std::string planners = "[";
    std::vector<std::pair<std::string, const PlannerInfo*>> iterative;
    for (const PlannerInfo& info : planner_registry()) {
        if (!info.traits.iterative) continue;
        const std::string label = "L" + std::to_string(iterative.size());
        iterative.emplace_back(label, &info);
        planners += std::string(iterative.size() > 1 ? ", " : "") + R"({"planner": ")" + info.name +
                    R"(", "label": ")" + label + R"(", "params": {"ants": 6, "iterations": 6}})";
    }
    planners += R"(, {"planner": "astar", "label": "exact"}])";
    ASSERT_GE(iterative.size(), 4u);  // aco, iaco, saco, saco-paper
    const std::string req =
        file("r.json", request(planners, test::map_path("classic/classic10.txt"),
                               R"(, "outputs": {"heat_map": true})"));
    const fs::path out = dir_ / "out";
    const CliRun r = saco("bench " + req + " --out " + out.string() + " --threads 2");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string md = slurp(out / "summary.md");
    // The chart's <desc> names its axes and its series.
    const std::string svg = slurp(out / "convergence_c10.svg");
    const std::size_t desc = svg.find("<desc>");
    ASSERT_NE(desc, std::string::npos);
    const std::string convergence = svg.substr(desc, svg.find("</desc>", desc) - desc) + ";";
    for (const auto& [label, info] : iterative) {
        SCOPED_TRACE(info->name);
        // The summary row's "best at iteration" column has a number, not "–".
        const std::size_t row = md.find("| " + label + " | ");
        ASSERT_NE(row, std::string::npos) << md;
        std::vector<std::string> cells;
        std::istringstream line(md.substr(row + 2, md.find('\n', row) - row - 2));
        for (std::string cell; std::getline(line, cell, '|');) cells.push_back(cell);
        ASSERT_GE(cells.size(), 10u) << md.substr(row, 200);
        EXPECT_NE(cells[8].find_first_of("0123456789"), std::string::npos) << cells[8];
        // The legend names the planner with the seeds it solved ("L0: 3 of 3 solved").
        const std::size_t entry = convergence.find("; " + label + ": ");
        ASSERT_NE(entry, std::string::npos) << convergence;
        const std::string text =
            convergence.substr(entry, convergence.find(';', entry + 1) - entry);
        EXPECT_NE(text.find(" solved"), std::string::npos) << text;
        if (info->traits.pheromone) {
            EXPECT_EQ(slurp(out / ("pheromone_c10_" + label + ".png")).substr(1, 3), "PNG");
        }
    }
    EXPECT_NE(convergence.find("; seeds solved;"), std::string::npos) << convergence;
    // An exact planner has none of these.
    const std::size_t exact = md.find("| exact | ");
    ASSERT_NE(exact, std::string::npos);
    EXPECT_NE(md.substr(exact, md.find('\n', exact) - exact).find("–"), std::string::npos);
    EXPECT_FALSE(fs::exists(out / "pheromone_c10_exact.png"));
    // summary.json: each iterative planner's group has its convergence series, one entry per
    // iteration, never rising, with the seeds solved; the exact planner's has none.
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    for (const auto& g : summary["groups"]) {
        SCOPED_TRACE(g["planner"].get<std::string>());
        if (g["planner"] == "exact") {
            EXPECT_FALSE(g.contains("convergence"));
            continue;
        }
        ASSERT_TRUE(g.contains("convergence")) << g.dump();
        const auto& c = g["convergence"];
        ASSERT_EQ(c["iteration"].size(), 6u) << c.dump();
        ASSERT_EQ(c["median_best_length"].size(), 6u);
        ASSERT_EQ(c["solved"].size(), 6u);
        EXPECT_EQ(c["runs"], g["runs"]);
        double previous = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < 6; ++k) {
            EXPECT_EQ(c["iteration"][k], k + 1);
            const auto& m = c["median_best_length"][k];
            const double v =
                m.is_null() ? std::numeric_limits<double>::infinity() : m.get<double>();
            EXPECT_LE(v, previous) << k;
            previous = v;
            if (k > 0) {
                EXPECT_GE(c["solved"][k], c["solved"][k - 1]);
            }
        }
        EXPECT_EQ(c["solved"][5], g["solved"]);  // every seed's path is found by the last one
    }
}

TEST_F(Bench, SameRequestSameRunsAtAnyThreadCount) {
    const std::string req =
        file("r.json", request(R"([{"planner": "aco", "params": {"ants": 6, "iterations": 6}}])",
                               test::map_path("classic/classic10.txt")));
    ASSERT_EQ(
        saco("bench " + req + " --out " + (dir_ / "a").string() + " --threads 1 --quiet").code, 0);
    ASSERT_EQ(
        saco("bench " + req + " --out " + (dir_ / "b").string() + " --threads 2 --quiet").code, 0);
    const auto paths = [](const fs::path& f) {
        std::map<std::string, std::string> by_key;
        std::istringstream lines(slurp(f));
        std::string line;
        std::getline(lines, line);
        while (std::getline(lines, line)) {
            const auto run = nlohmann::json::parse(line);
            by_key[run.at("key").dump()] = run.at("path").dump() + run.at("status").dump();
        }
        return by_key;
    };
    EXPECT_EQ(paths(dir_ / "a" / "runs.jsonl"), paths(dir_ / "b" / "runs.jsonl"));
}

TEST_F(Bench, MistakesAreRefusedBeforeAnyRun) {
    const std::string map = test::map_path("classic/classic10.txt");
    const fs::path out = dir_ / "out";
    expect_refused(
        saco("bench " + file("a.json", request(R"(["astra"])", map)) + " --out " + out.string()),
        "unknown planner 'astra'");
    expect_refused(saco("bench " + file("b.json", request(R"(["astar"])", "/no/such/map.txt")) +
                        " --out " + out.string()),
                   "/no/such/map.txt");
    expect_refused(
        saco("bench " +
             file("c.json", request(R"(["astar"])", map, R"(, "seeds": {"base": 1, "count": 0})")) +
             " --out " + out.string()),
        "seeds.count");
    expect_refused(
        saco("bench " + file("d.json", "{\n\"planners\": [\"astar\"\n") + " --out " + out.string()),
        "d.json:3: invalid JSON");
    expect_refused(
        saco("bench " +
             file("e.json", request(R"([{"planner": "saco", "params": {"ants": 0}}])", map)) +
             " --out " + out.string()),
        "ants");
    expect_refused(saco("bench " + (dir_ / "missing.json").string() + " --out " + out.string()),
                   "missing.json");
    // Found by fuzz_bench_request: a number beyond double's range is a ParseError with its line.
    expect_refused(
        saco("bench " + file("f.json", "{\n\"seeds\": [1,\n 1e999]}") + " --out " + out.string()),
        "f.json:3: invalid JSON: number overflow parsing '1e999'");
    // Found by fuzz_bench_request: a section that is not an object (it used to escape as
    // nlohmann's invalid_iterator).
    expect_refused(
        saco("bench " + file("h.json", request(R"(["astar"])", map, R"(, "fitness": [1, 2])")) +
             " --out " + out.string()),
        "'fitness' must be an object, not an array [1,2]");
    // A sweep's product is refused before any of it is built (7^6 configurations here).
    std::string sweep;
    for (const char* key : {"alpha", "beta", "rho", "q", "tau0", "epsilon"}) {
        sweep += std::string(sweep.empty() ? "" : ", ") + "\"" + key + "\": [1, 2, 3, 4, 5, 6, 7]";
    }
    expect_refused(
        saco("bench " +
             file("g.json", request(R"([{"planner": "saco", "sweep": {)" + sweep + "}}]", map)) +
             " --out " + out.string()),
        "more than 10000 planner configurations");
    // Nothing ran, nothing was written.
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(Bench, DryRunCountsRuns) {
    const std::string req = file(
        "r.json", request(R"(["astar", "dijkstra"])", test::map_path("classic/classic10.txt")));
    const CliRun r = saco("bench " + req + " --dry-run");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("= 6 runs"), std::string::npos) << r.out;
}

TEST_F(Bench, PresetsAreValid) {
    for (const auto& e : fs::directory_iterator(fs::path(SACO_SOURCE_DIR) / "bench/experiments")) {
        if (e.path().extension() != ".json") continue;
        const CliRun r = saco("bench " + e.path().string() + " --dry-run");
        EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    }
}

// The presets of large/ read maps that are not bundled, from ../shared/maps beside the checkout.
TEST_F(Bench, LargePresetsAreValidWhereTheirMapsAre) {
    if (!fs::exists(fs::path(SACO_SOURCE_DIR) / "../shared/maps/ros/warehouse.yaml"))
        GTEST_SKIP() << "../shared/maps is not beside this checkout";
    const fs::path dir = fs::path(SACO_SOURCE_DIR) / "bench/experiments/large";
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() != ".json") continue;
        const CliRun r = saco("bench " + e.path().string() + " --dry-run");
        EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    }
}

TEST_F(Bench, ResumeRefusesALinkPlantedInTheFolder) {
    // summary.md replaced by a link to a file outside: --resume refuses it by name, before it
    // runs anything, and neither the outside file nor the link is written.
    const std::string req =
        file("r.json", request(R"(["astar"])", test::map_path("classic/classic10.txt")));
    const fs::path out = dir_ / "out";
    ASSERT_EQ(saco("bench " + req + " --out " + out.string() + " --quiet --no-pictures").code, 0);
    const std::string outside = file("outside.md", "not the bench's\n");
    fs::remove(out / "summary.md");
    fs::create_symlink(outside, out / "summary.md");
    const CliRun r = saco("bench --resume " + out.string() + " --quiet --no-pictures");
    expect_refused(r, "'" + (out / "summary.md").string() +
                          "': it is a symbolic link (a bench folder's files are never written "
                          "through links");
    EXPECT_EQ(slurp(outside), "not the bench's\n");
    EXPECT_TRUE(fs::is_symlink(out / "summary.md"));
    EXPECT_FALSE(fs::exists(out / "runs.jsonl.part"));
    // Once the link is gone, the bench resumes and writes its summary in the folder.
    fs::remove(out / "summary.md");
    ASSERT_EQ(saco("bench --resume " + out.string() + " --quiet --no-pictures").code, 0);
    EXPECT_FALSE(fs::is_symlink(out / "summary.md"));
    EXPECT_NE(slurp(out / "summary.md").find("astar"), std::string::npos);
    EXPECT_EQ(slurp(outside), "not the bench's\n");
}

// A worker's planner objects repeat queries on each map: jps builds its jump table once per
// (worker, map), recorded apart from runtime_ms on the run after the warm-up that built it.
TEST_F(Bench, JpsRecordsItsJumpTableApartOncePerWorkerAndMap) {
    const std::string req =
        file("r.json", request(R"([{"planner": "jps"}])", test::map_path("classic/classic10.txt")));
    const fs::path out = dir_ / "out";
    ASSERT_EQ(saco("bench " + req + " --out " + out.string() + " --threads 1 --quiet").code, 0);
    std::istringstream lines(slurp(out / "runs.jsonl"));
    std::string line;
    ASSERT_TRUE(std::getline(lines, line));  // the header
    int runs = 0, built = 0;
    while (std::getline(lines, line)) {
        const auto stats = nlohmann::json::parse(line).at("stats");
        ++runs;
        if (!stats.contains("precompute_bytes")) continue;
        ++built;
        EXPECT_EQ(stats.at("precompute_bytes"), 12 * 12 * 8 * 2) << line;  // 10x10, padded
        EXPECT_GE(stats.at("precompute_ms").get<double>(), 0.0);
    }
    EXPECT_EQ(runs, 3);
    EXPECT_EQ(built, 1);
}

}  // namespace
}  // namespace saco
