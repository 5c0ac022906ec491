// Experiment requests: parsing, expansion, and refusal of every kind of mistake before any run.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "saco/core/error.hpp"
#include "saco/experiment/request.hpp"
#include "support/test_support.hpp"

namespace saco::experiment {
namespace {

std::string map20() { return test::map_path("paper/paper20_recon.txt"); }

/// A minimal valid request on the 20x20 map with `extra` spliced into the top-level object.
std::string request_text(const std::string& planners = R"([{"planner": "astar"}])",
                         const std::string& extra = "") {
    return R"({"planners": )" + planners + R"(, "maps": [{"file": ")" + map20() +
           R"(", "label": "m20"}])" + extra + "}";
}

std::string error_of(const std::string& text) {
    try {
        parse_request(text, "req.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(ExperimentRequest, MinimalRequestHasDefaults) {
    const Request r = parse_request(request_text(), "req.json");
    ASSERT_EQ(r.planners.size(), 1u);
    EXPECT_EQ(r.planners[0].label, "astar");
    ASSERT_EQ(r.maps.size(), 1u);
    ASSERT_EQ(r.maps[0].problems.size(), 1u);
    EXPECT_EQ(r.maps[0].problems[0].id, "corners");
    EXPECT_EQ(r.maps[0].problems[0].goal, (Cell{19, 19}));
    EXPECT_EQ(r.seeds, std::vector<std::uint64_t>{1});
    EXPECT_EQ(r.smoothing, SmoothMode::Prune);
    EXPECT_TRUE(r.maps[0].map != nullptr);
}

TEST(ExperimentRequest, SweepExpandsToLabelledConfigurations) {
    const Request r = parse_request(
        request_text(R"([{"planner": "saco", "label": "S", "params": {"iterations": 5},
                          "sweep": {"epsilon": [1, 2, 3], "gamma": [2, 3]}}])",
                     R"(, "seeds": {"base": 7, "count": 3})"),
        "req.json");
    ASSERT_EQ(r.planners.size(), 6u);
    EXPECT_EQ(r.planners[0].label, "S epsilon=1 gamma=2");
    EXPECT_EQ(r.planners[5].label, "S epsilon=3 gamma=3");
    EXPECT_DOUBLE_EQ(r.planners[5].params.real("epsilon"), 3.0);
    EXPECT_DOUBLE_EQ(r.planners[5].params.real("iterations"), 5.0);
    EXPECT_EQ(r.seeds, (std::vector<std::uint64_t>{7, 8, 9}));
    const auto runs = expand_runs(r);
    ASSERT_EQ(runs.size(), 18u);
    EXPECT_EQ(runs[4].planner, 1u);
    EXPECT_EQ(runs[4].seed, 8u);
    EXPECT_EQ(runs[17].index, 17u);
    // One saco configuration is not unique: no default reference.
    EXPECT_FALSE(r.reference.has_value());
}

TEST(ExperimentRequest, ProblemsFromCellsIndicesAndScenarios) {
    const std::string scen = test::map_path("movingai/room-32-32-4-even-1.scen");
    const std::string room = test::map_path("movingai/room-32-32-4.map");
    const std::string text = R"({"planners": ["astar", "saco"], "maps": [
        {"file": ")" + map20() +
                             R"(", "problems": [
            {"start": [0, 0], "goal": "19,19"}, {"id": "p", "start_index": 1, "goal_index": 400}]},
        {"file": ")" + room + R"(", "problems": [{"scen": ")" +
                             scen + R"(", "buckets": [3, 4], "limit": 4}]}]})";
    const Request r = parse_request(text, "req.json");
    ASSERT_EQ(r.maps.size(), 2u);
    EXPECT_EQ(r.maps[0].label, "paper20_recon");
    EXPECT_EQ(r.maps[0].problems[0].id, "0,0-19,19");
    EXPECT_EQ(r.maps[0].problems[1].id, "p");
    EXPECT_EQ(r.maps[0].problems[1].goal, (Cell{19, 19}));
    ASSERT_EQ(r.maps[1].problems.size(), 4u);
    for (const auto& p : r.maps[1].problems) {
        EXPECT_TRUE(p.bucket == 3 || p.bucket == 4);
        EXPECT_TRUE(p.optimal_length.has_value());
    }
    EXPECT_EQ(r.reference, std::optional<std::string>("saco"));
}

TEST(ExperimentRequest, RelativePathsAreAgainstTheRequestFolder) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("saco_req_" + std::to_string(::getpid()));
    fs::create_directories(dir / "maps");
    fs::copy_file(map20(), dir / "maps" / "m.txt", fs::copy_options::overwrite_existing);
    {
        std::ofstream(dir / "r.json")
            << R"({"planners": ["astar"], "maps": [{"file": "maps/m.txt"}]})";
    }
    const Request r = read_request((dir / "r.json").string());
    EXPECT_EQ(r.maps[0].file, (dir / "maps" / "m.txt").string());
    EXPECT_EQ(r.maps[0].file_given, "maps/m.txt");
    fs::remove_all(dir);
}

TEST(ExperimentRequest, SyntaxErrorNamesFileAndLine) {
    try {
        parse_request("{\n  \"planners\": [\n    {\"planner\": \"astar\",}\n  ]\n}", "bad.json");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(e.file(), "bad.json");
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(std::string(e.what()).find("bad.json:3: invalid JSON"), std::string::npos)
            << e.what();
    }
}

TEST(ExperimentRequest, MistakesAreRefusedWithTheirNames) {
    EXPECT_NE(error_of(request_text(R"([{"planner": "astra"}])")).find("unknown planner 'astra'"),
              std::string::npos);
    EXPECT_NE(
        error_of(request_text(R"([{"planner": "saco", "params": {"antz": 3}}])")).find("antz"),
        std::string::npos);
    EXPECT_NE(error_of(request_text(R"([{"planner": "saco", "params": {"rho": 7}}])")).find("rho"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "seeds": [1, -2])")).find("seeds[1]"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "seeds": [1, 1])")).find("twice"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "seeds": [])")).find("seeds"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "seeds": "many")")).find("seeds"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar", "astar"])")).find("duplicate planner label"),
              std::string::npos);
    EXPECT_NE(
        error_of(request_text(R"(["astar"])", R"(, "smoothing": "wiggly")")).find("smoothing"),
        std::string::npos);
    EXPECT_NE(
        error_of(request_text(R"(["astar"])", R"(, "colour": 1)")).find("unknown key 'colour'"),
        std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "reference": "X")"))
                  .find("'reference' must be a planner label (astar), not 'X'"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"planners": ["astar"], "maps": [{"file": "/no/such/map.txt"}]})")
                  .find("/no/such/map.txt"),
              std::string::npos);
    EXPECT_NE(error_of(R"({"planners": ["astar"]})").find("'maps' is required"), std::string::npos);
    EXPECT_NE(error_of(R"([1, 2])").find("JSON object"), std::string::npos);
}

TEST(ExperimentRequest, InvalidProblemsAreRefused) {
    const auto with_problems = [](const std::string& problems) {
        return R"({"planners": ["astar"], "maps": [{"file": ")" + map20() + R"(", "problems": )" +
               problems + "}]}";
    };
    EXPECT_NE(
        error_of(with_problems(R"([{"start": [0, 0], "goal": [25, 3]}])")).find("outside the map"),
        std::string::npos);
    EXPECT_NE(error_of(with_problems(R"([{"start": [0, 0]}])")).find("needs a start and a goal"),
              std::string::npos);
    EXPECT_NE(error_of(with_problems(R"([{"start_index": 0, "goal_index": 400}])"))
                  .find("start_index' (paper20_recon) must be an integer in [1, 400], not 0"),
              std::string::npos);
    EXPECT_NE(error_of(with_problems(R"(["diagonal"])"))
                  .find("must be \"corners\", {\"start\", \"goal\"}"),
              std::string::npos);
    // A blocked cell of the 20x20 map: (19, 0) is an obstacle in the reconstruction.
    const std::string blocked =
        error_of(with_problems(R"([{"start": [19, 0], "goal": [19, 19]}])"));
    EXPECT_NE(blocked.find("obstacle"), std::string::npos) << blocked;
    // A scenario for another map size.
    const std::string scen = test::map_path("movingai/room-32-32-4-even-1.scen");
    EXPECT_NE(error_of(with_problems(R"([{"scen": ")" + scen + R"("}])")).find("32x32"),
              std::string::npos);
}

TEST(ExperimentRequest, AllViolationsAreListedTogether) {
    const std::string e =
        error_of(request_text(R"([{"planner": "astra"}])", R"(, "seeds": [-1], "threads": -3)"));
    EXPECT_NE(e.find("astra"), std::string::npos) << e;
    EXPECT_NE(e.find("seeds[0]"), std::string::npos) << e;
    EXPECT_NE(e.find("threads"), std::string::npos) << e;
    // One message style (saco/io/json_reader.hpp): the path to the key, what was expected, what
    // was found.
    EXPECT_EQ(error_of(request_text(R"(["astar"])",
                                    R"(, "seeds": [1, -2], "threads": 300, "motion": {"corne": 1},
                                        "sort_by": "len", "outputs": {"formats": [7]})")),
              "bench request req.json: unknown key 'motion.corne' (did you mean 'corner'? valid: "
              "connectivity, corner, max_turn_deg, max_length); 'seeds[1]' must be an integer >= "
              "0, not -2; 'threads' must be an integer in [0, 256], not 300; 'sort_by' must be "
              "request, fitness or length, not 'len' (did you mean 'length'?); "
              "'outputs.formats[0]' must be png or svg, not 7");
}

TEST(ExperimentRequest, ResourceLimitsAreCheckedBeforeAnyRun) {
    const Request r = parse_request(
        request_text(R"(["astar"])", R"(, "max_memory": 2, "max_work": 5e9)"), "req.json");
    EXPECT_EQ(r.limits.max_memory_bytes, 2 << 20);
    EXPECT_EQ(r.limits.max_work, 5e9);
    EXPECT_EQ(parse_request(request_text(), "req.json").limits.max_work, kDefaultMaxWork);

    // 40 ants x 1000 iterations x 400 cells = 1.6e7 > 1e7: the saco configuration is refused by
    // name, the A* one passes.
    const std::string work = error_of(request_text(
        R"(["astar", {"planner": "saco", "label": "S", "params": {"ants": 40, "iterations": 1000}}])",
        R"(, "max_work": 1e7)"));
    EXPECT_NE(work.find("planner 'S' on map 'm20'"), std::string::npos) << work;
    EXPECT_NE(work.find("work limit"), std::string::npos) << work;
    EXPECT_EQ(work.find("'astar'"), std::string::npos) << work;
    // Any planner's working memory: A* on 20x20 needs ~9 KB.
    const std::string memory = error_of(request_text(R"(["astar"])", R"(, "max_memory": 0.001)"));
    EXPECT_NE(memory.find("planner 'astar' on map 'm20'"), std::string::npos) << memory;
    EXPECT_NE(memory.find("MiB"), std::string::npos) << memory;
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "max_memory": 0)")).find("max_memory"),
              std::string::npos);
    EXPECT_NE(error_of(request_text(R"(["astar"])", R"(, "max_work": -1)")).find("max_work"),
              std::string::npos);
}

}  // namespace
}  // namespace saco::experiment
