// Experiment runner and summary: determinism across thread counts, statistics, Eq. 23 across
// planners, tables and the OMPL log layout.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "saco/experiment/summary.hpp"
#include "support/test_support.hpp"

namespace saco::experiment {
namespace {

Request small_request(int threads) {
    const std::string text =
        R"({"name": "t", "planners": [
            {"planner": "saco", "label": "SACO", "params": {"ants": 8, "iterations": 10}},
            {"planner": "aco", "label": "ACO", "params": {"ants": 8, "iterations": 10}},
            {"planner": "astar", "label": "A*"}],
        "maps": [{"file": ")" +
        test::map_path("classic/classic10.txt") +
        R"(", "label": "c10", "problems": ["corners", {"start": [0, 0], "goal": [9, 0]}]}],
        "seeds": {"base": 1, "count": 4}, "threads": )" +
        std::to_string(threads) + "}";
    return parse_request(text, "");
}

TEST(ExperimentStats, Type7QuartilesAndImprovement) {
    const Stat s = make_stat({4, 1, 3, 2});
    EXPECT_EQ(s.n, 4u);
    EXPECT_DOUBLE_EQ(s.median, 2.5);
    EXPECT_DOUBLE_EQ(s.q1, 1.75);
    EXPECT_DOUBLE_EQ(s.q3, 3.25);
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 4.0);
    EXPECT_TRUE(std::isnan(make_stat({}).median));
    // The paper's 20x20 figure: SACO 28.63 against ACO 32.73 is 12.52% shorter.
    EXPECT_NEAR(improvement_pct(28.63, 32.73), 12.527, 1e-3);
    EXPECT_TRUE(std::isnan(improvement_pct(1.0, 0.0)));
}

TEST(ExperimentRunner, ResultsDoNotDependOnThreads) {
    const Request one = small_request(1);
    const Request two = small_request(2);
    const auto runs = expand_runs(one);
    ASSERT_EQ(runs.size(), 24u);
    const auto a = run_experiment(one, runs);
    const auto b = run_experiment(two, runs);
    ASSERT_EQ(a.size(), runs.size());
    ASSERT_EQ(b.size(), runs.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].spec.index, i);
        EXPECT_EQ(a[i].report.result.status, b[i].report.result.status) << i;
        EXPECT_EQ(a[i].report.result.path, b[i].report.result.path) << i;
        EXPECT_EQ(a[i].report.result.stats.iterations, b[i].report.result.stats.iterations);
        // A fresh planner on the calling thread gives the same run, too.
        const RunRecord again = run_one(one, runs[i]);
        EXPECT_EQ(again.report.result.path, a[i].report.result.path) << i;
    }
}

TEST(ExperimentRunner, WarmUpRunsTheFirstRunOfEachPlannerAndMapTwice) {
    Request req = small_request(1);
    const auto runs = expand_runs(req);
    const auto warm = run_experiment(req, runs);
    std::size_t cold = 0;
    for (const RunRecord& r : warm) {
        if (!r.cold_runtime_ms) continue;
        ++cold;
        EXPECT_GE(*r.cold_runtime_ms, 0.0);
    }
    EXPECT_EQ(cold, req.planners.size() * req.maps.size());  // one worker: one per pair
    const Summary sum = summarise(req, warm);
    for (const GroupSummary& g : sum.groups)
        EXPECT_EQ(g.stats[static_cast<int>(Metric::RuntimeMsCold)].n, 1u);
    req.warmup = false;
    const auto plain = run_experiment(req, runs);
    for (std::size_t i = 0; i < plain.size(); ++i) {
        EXPECT_FALSE(plain[i].cold_runtime_ms);
        EXPECT_EQ(plain[i].report.result.path, warm[i].report.result.path) << i;
    }
}

TEST(ExperimentSummary, GroupsFitnessAndTables) {
    const Request req = small_request(2);
    const auto records = run_experiment(req, expand_runs(req));
    const Summary sum = summarise(req, records);
    ASSERT_EQ(sum.groups.size(), 3u);
    const GroupSummary* astar = sum.find(2, 0);
    ASSERT_NE(astar, nullptr);
    EXPECT_EQ(astar->runs, 8u);
    EXPECT_EQ(astar->solved, 8u);
    EXPECT_EQ((*astar)[Metric::Length].n, 8u);
    // Fitness: per problem, bounds over all planners' solved runs, so every value is in [0, 2].
    bool some_zero = false;
    for (std::size_t i = 0; i < records.size(); ++i) {
        if (!records[i].report.result.solved()) continue;
        EXPECT_GE(sum.fitness[i], 0.0);
        EXPECT_LE(sum.fitness[i], 2.0);
        some_zero = some_zero || sum.fitness[i] == 0.0 ||
                    (*sum.find(records[i].spec.planner, 0))[Metric::Fitness].min >= 0.0;
    }
    EXPECT_TRUE(some_zero);
    ASSERT_TRUE(req.reference.has_value());  // the one saco configuration
    std::ostringstream md, csv;
    write_summary_markdown(req, sum, md);
    write_summary_csv(req, sum, csv);
    EXPECT_NE(md.str().find("| SACO | "), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("Improvement of SACO"), std::string::npos);
    EXPECT_EQ(csv.str().find("planner,planner_name,map"), 0u);
    int lines = 0;
    for (char c : csv.str()) lines += c == '\n';
    EXPECT_EQ(lines, 4);
    const auto j = summary_json(req, sum);
    EXPECT_EQ(j["groups"].size(), 3u);
    EXPECT_EQ(j["improvements"].size(), 2u);
    EXPECT_FALSE(j.dump().find("NaN") != std::string::npos);
}

TEST(ExperimentSummary, RepresentativeRunIsTheShortest) {
    const Request req = small_request(1);
    const auto records = run_experiment(req, expand_runs(req));
    const auto idx = representative_run(req, records, 1, 0, 0);
    ASSERT_TRUE(idx.has_value());
    for (const auto& r : records) {
        if (r.spec.planner == 1 && r.spec.problem == 0 && r.report.result.solved()) {
            EXPECT_LE(records[*idx].report.metrics->length, r.report.metrics->length + 1e-12);
        }
    }
}

TEST(ExperimentOmpl, LogHasTheLayoutPlannerArenaReads) {
    const Request req = small_request(1);
    const auto records = run_experiment(req, expand_runs(req));
    const auto header = header_json(req, records.size(), 1, "2024-01-01T00:00:00Z");
    std::ostringstream out;
    write_ompl_log(req, records, 0, 0, header, 1.5, out);
    std::istringstream in(out.str());
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line.rfind("saco version ", 0), 0u);
    std::getline(in, line);
    EXPECT_EQ(line.rfind("Experiment ", 0), 0u);
    std::getline(in, line);
    EXPECT_EQ(line.rfind("Running on ", 0), 0u);
    std::getline(in, line);
    EXPECT_EQ(line, "Starting at 2024-01-01T00:00:00Z");
    const std::string text = out.str();
    EXPECT_NE(text.find("4 runs per planner\n"), std::string::npos);
    EXPECT_NE(text.find("1 enum type\nstatus|solved|"), std::string::npos);
    EXPECT_NE(text.find("3 planners\ngeometric_SACO\n"), std::string::npos);
    EXPECT_NE(text.find("properties for each run\ntime REAL\nsolved BOOLEAN\n"), std::string::npos);
    // Every run line has as many fields as properties, each ending in "; ".
    std::size_t runs_lines = 0;
    std::istringstream all(text);
    while (std::getline(all, line)) {
        if (line.size() > 2 && line.substr(line.size() - 2) == "; ") {
            ++runs_lines;
            std::size_t fields = 0;
            for (std::size_t p = line.find("; "); p != std::string::npos;
                 p = line.find("; ", p + 2)) {
                ++fields;
            }
            EXPECT_EQ(fields, 13u) << line;
        }
    }
    EXPECT_EQ(runs_lines, 12u);  // 3 planners x 4 seeds on problem 0
    EXPECT_EQ(std::count(text.begin(), text.end(), '.') >= 3, true);
}

}  // namespace
}  // namespace saco::experiment
