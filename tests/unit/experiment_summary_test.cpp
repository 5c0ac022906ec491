// Experiment runner and summary: determinism across thread counts, statistics, Eq. 23 across
// planners, tables and the OMPL log layout.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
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
    // Fitness: per problem, Eq. 22 bounds over all planners' solved runs. Recomputed from the
    // records: each value is the sum of the two min-max terms (so in [0, 2]), and on each
    // problem the shortest run's length term is 0, so its fitness is at most w_turn = 1.
    for (std::size_t prob = 0; prob < req.maps[0].problems.size(); ++prob) {
        const double inf = std::numeric_limits<double>::infinity();
        double lmin = inf, lmax = -inf, tmin = inf, tmax = -inf;
        for (const auto& r : records) {
            if (r.spec.problem != prob || !r.report.result.solved()) continue;
            lmin = std::min(lmin, r.report.metrics->length);
            lmax = std::max(lmax, r.report.metrics->length);
            tmin = std::min(tmin, r.report.metrics->turn_deg);
            tmax = std::max(tmax, r.report.metrics->turn_deg);
        }
        ASSERT_LT(lmin, inf) << "no solved run of problem " << prob;
        double lowest = inf;
        for (std::size_t i = 0; i < records.size(); ++i) {
            const auto& r = records[i];
            if (r.spec.problem != prob) continue;
            if (!r.report.result.solved()) {
                EXPECT_TRUE(std::isnan(sum.fitness[i])) << i;
                continue;
            }
            const double lt = lmax > lmin ? (r.report.metrics->length - lmin) / (lmax - lmin) : 0;
            const double tt = tmax > tmin ? (r.report.metrics->turn_deg - tmin) / (tmax - tmin) : 0;
            EXPECT_NEAR(sum.fitness[i], lt + tt, 1e-12) << i;
            EXPECT_GE(sum.fitness[i], 0.0);
            EXPECT_LE(sum.fitness[i], 2.0);
            lowest = std::min(lowest, sum.fitness[i]);
        }
        EXPECT_LE(lowest, 1.0) << "problem " << prob;
    }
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
    // The statistics added to the summary: every group has its intervals, and with a reference
    // the comparisons are SACO against each of the other two, three metrics each.
    for (const auto& g : j["groups"]) {
        EXPECT_TRUE(g.contains("success_rate_ci"));
        EXPECT_TRUE(g["metrics"]["length"].contains("median_ci"));
        EXPECT_TRUE(g["metrics_all_runs"].contains("length"));
    }
    EXPECT_EQ(j["comparisons"].size(), 2u * 3u);
    EXPECT_EQ(j["comparison_totals"].size(), 2u * 3u);
    EXPECT_NE(md.str().find("Pairwise comparisons"), std::string::npos);
    EXPECT_NE(md.str().find("Medians with bootstrap 95% intervals"), std::string::npos);
}

// --- the statistics of the summary, on records made by hand ----------------------------------

/// Three planners (A, B, C) on two maps (the same file twice) with two problems each, 5 seeds:
/// 20 runs per planner, 10 per planner and map. Nothing is run: the records are made up.
Request stats_request(const std::string& reference = "") {
    const std::string map = test::map_path("classic/classic10.txt");
    const std::string problems = R"("problems": ["corners", {"start": [0, 0], "goal": [9, 0]}])";
    return parse_request(
        R"({"name": "s", "planners": [{"planner": "astar", "label": "A"},
            {"planner": "dijkstra", "label": "B"}, {"planner": "astar", "label": "C"}],
          "maps": [{"file": ")" +
            map + R"(", "label": "m0", )" + problems + R"(}, {"file": ")" + map +
            R"(", "label": "m1", )" + problems + R"(}],
          "seeds": {"count": 5})" +
            (reference.empty() ? std::string() : R"(, "reference": ")" + reference + "\"") + "}",
        "");
}

/// A run's outcome: its raw length, nullopt = failed (NotFound). Inflection points are the
/// length's integer part; runtime 1 ms, so runtimes always tie.
using Outcome = std::function<std::optional<double>(const RunSpec&)>;

std::vector<RunRecord> made_up_records(const Request& req, const Outcome& outcome) {
    std::vector<RunRecord> records;
    for (const RunSpec& spec : expand_runs(req)) {
        RunRecord r;
        r.spec = spec;
        r.report.result.stats.runtime_ms = 1.0;
        if (const auto length = outcome(spec)) {
            r.report.result.status = PlanStatus::Solved;
            PathMetrics m;
            m.length = *length;
            m.inflection_points = static_cast<int>(*length);
            m.turn_deg = 45.0 * m.inflection_points;
            r.report.metrics = m;
        } else {
            r.report.result.status = PlanStatus::NotFound;
        }
        records.push_back(std::move(r));
    }
    return records;
}

const Comparison* find_comparison(const Summary& sum, std::size_t map, std::size_t a, std::size_t b,
                                  Metric metric) {
    for (const auto& c : sum.comparisons) {
        if (c.map == map && c.planner_a == a && c.planner_b == b && c.metric == metric) return &c;
    }
    return nullptr;
}

TEST(ExperimentSummaryStatistics, FailedRunsAreCountedNotDropped) {
    const Request req = stats_request();
    // Planner A on m0: seeds 1-2 of both problems fail (4 of 10 runs); on m1 seeds 1-2 of
    // problem 0 and seeds 1-3 of problem 1 fail (5 of 10). Solved runs: 10 + problem + seed.
    const auto records = made_up_records(req, [](const RunSpec& s) -> std::optional<double> {
        const bool fails =
            s.planner == 0 && (s.seed <= 2 || (s.map == 1 && s.problem == 1 && s.seed == 3));
        if (fails) return std::nullopt;
        return 10.0 + double(s.problem) + double(s.seed);
    });
    const Summary sum = summarise(req, records);
    const GroupSummary* a0 = sum.find(0, 0);
    ASSERT_NE(a0, nullptr);
    EXPECT_EQ(a0->runs, 10u);
    EXPECT_EQ(a0->solved, 6u);
    // R: prop.test(6, 10, correct = FALSE)$conf.int = 0.312673769733658 0.831819670293764.
    EXPECT_NEAR(a0->success_ci.low, 0.312673769733658, 1e-12);
    EXPECT_NEAR(a0->success_ci.high, 0.831819670293764, 1e-12);
    // Solved runs only, as before: lengths 13, 14, 15 and 14, 15, 16.
    EXPECT_EQ((*a0)[Metric::Length].n, 6u);
    EXPECT_DOUBLE_EQ((*a0)[Metric::Length].median, 14.5);
    // All runs: the 4 failures are +inf, the median is the mean of the 5th and 6th of
    // {13, 14, 14, 15, 15, 16, inf x 4}: 15.5.
    const AllRunsMedian& all0 = a0->all_runs[static_cast<int>(Metric::Length)];
    EXPECT_EQ(all0.n, 10u);
    EXPECT_EQ(all0.failed, 4u);
    EXPECT_DOUBLE_EQ(all0.median, 15.5);
    EXPECT_LE(all0.ci.low, 15.5);
    EXPECT_EQ(all0.ci.high, std::numeric_limits<double>::infinity());  // 4 of 10 failed
    EXPECT_EQ(a0->all_runs[static_cast<int>(Metric::Fitness)].failed, 4u);
    // Half failed on m1: the median over all runs is +inf (null in JSON, "inf" in CSV).
    const GroupSummary* a1 = sum.find(0, 1);
    ASSERT_NE(a1, nullptr);
    EXPECT_EQ(a1->all_runs[static_cast<int>(Metric::Length)].failed, 5u);
    EXPECT_EQ(a1->all_runs[static_cast<int>(Metric::Length)].median,
              std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isfinite((*a1)[Metric::Length].median));  // solved-only still finite
    // B solved everything: the all-runs median is the solved-runs median.
    const GroupSummary* b0 = sum.find(1, 0);
    EXPECT_DOUBLE_EQ(b0->all_runs[static_cast<int>(Metric::Length)].median,
                     (*b0)[Metric::Length].median);
    EXPECT_EQ(b0->success_ci.high, 1.0);

    const auto j = summary_json(req, sum);
    const auto& g0 = j["groups"][0];
    EXPECT_EQ(g0["planner"], "A");
    EXPECT_EQ(g0["map"], "m0");
    EXPECT_EQ(g0["metrics"]["length"]["n"], 6);
    EXPECT_EQ(g0["metrics_all_runs"]["length"]["n"], 10);
    EXPECT_EQ(g0["metrics_all_runs"]["length"]["failed"], 4);
    EXPECT_DOUBLE_EQ(g0["metrics_all_runs"]["length"]["median"].get<double>(), 15.5);
    EXPECT_TRUE(g0["metrics_all_runs"]["length"]["median_ci"]["high"].is_null());
    EXPECT_NEAR(g0["success_rate_ci"]["low"].get<double>(), 0.3127, 1e-4);
    EXPECT_TRUE(j["groups"][1]["metrics_all_runs"]["length"]["median"].is_null());
    EXPECT_EQ(j["groups"][1]["metrics_all_runs"]["length"]["n"], 10);
    EXPECT_EQ(j.dump().find("NaN"), std::string::npos);
    EXPECT_EQ(j.dump().find("Infinity"), std::string::npos);

    std::ostringstream md, csv;
    write_summary_markdown(req, sum, md);
    write_summary_csv(req, sum, csv);
    EXPECT_NE(md.str().find("| A | 6/10 | 0.31–0.83 |"), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("| A | solved 6 | 14.50 ("), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("| A | all 10, 4 failed = +inf | 15.50 ("), std::string::npos)
        << md.str();
    EXPECT_NE(md.str().find("| A | all 10, 5 failed = +inf | – |"), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("| B | all 10 (none failed) |"), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("a failed run counted as worse than every solved run (+inf)"),
              std::string::npos);
    // CSV: the new columns after the old ones; A on m1 has an infinite all-runs median.
    const std::string text = csv.str();
    const std::string header = text.substr(0, text.find('\n'));
    EXPECT_LT(header.find("mean,success_rate_ci_low"), header.find("length_all_median"));
    EXPECT_NE(text.find(",inf,"), std::string::npos);
}

TEST(ExperimentSummaryConvergence, CountsEverySeedSoTheMedianNeverRises) {
    // One iterative planner, one problem, 5 seeds, 6 iterations; traces made by hand. Seed 1
    // finds 20 in iteration 1; seeds 2 and 3 find 40 in iteration 3 (seed 3 then 30 in 5);
    // seed 4 finds 50 in iteration 6; seed 5 never finds a path. Counting only the seeds with a
    // path, the median would rise from 20 to 40.
    const Request req = parse_request(
        R"({"name": "c", "planners": [{"planner": "aco", "label": "A"}, {"planner": "astar",
            "label": "exact"}], "maps": [{"file": ")" +
            test::map_path("classic/classic10.txt") +
            R"(", "label": "m", "problems": ["corners"]}], "seeds": {"count": 5}})",
        "");
    ASSERT_TRUE(req.planners[0].iterative);
    const std::optional<double> none;
    const std::vector<std::vector<std::optional<double>>> lengths = {
        {20, none, 25, none, none, none},
        {none, none, 40, none, none, none},
        {none, none, 40, none, 30, none},
        {none, none, none, none, none, 50},
        {none, none, none, none, none, none}};
    auto records = made_up_records(req, [](const RunSpec& s) -> std::optional<double> {
        if (s.planner == 0 && s.seed == 5) return std::nullopt;
        return 10.0;
    });
    for (RunRecord& r : records) {
        if (r.spec.planner != 0) continue;
        for (std::size_t k = 0; k < 6; ++k) {
            TracePoint t;
            t.iteration = k + 1;
            t.best_length = lengths[r.spec.seed - 1][k];
            r.report.result.trace.push_back(t);
        }
    }
    const Summary sum = summarise(req, records);
    const GroupSummary* g = sum.find(0, 0);
    ASSERT_NE(g, nullptr);
    ASSERT_TRUE(g->convergence);
    const Convergence& c = *g->convergence;
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(c.runs, 5u);
    EXPECT_EQ(c.iteration, (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(c.solved, (std::vector<std::size_t>{1, 1, 3, 3, 3, 4}));
    // Best so far per seed at iteration 3: 20, 40, 40, inf, inf; at 5: 20, 40, 30, inf, inf;
    // at 6: 20, 40, 30, 50, inf. Over the solved seeds only it would be 20, 20, 40, 40, 30, 35.
    EXPECT_EQ(c.median_best_length, (std::vector<double>{inf, inf, 40, 40, 40, 40}));
    for (std::size_t k = 1; k < c.median_best_length.size(); ++k) {
        EXPECT_LE(c.median_best_length[k], c.median_best_length[k - 1]) << k;
        EXPECT_GE(c.solved[k], c.solved[k - 1]) << k;
    }
    EXPECT_FALSE(sum.find(1, 0)->convergence);  // an exact planner has none

    const auto j = summary_json(req, sum);
    const auto& jc = j["groups"][0]["convergence"];
    EXPECT_EQ(jc["iteration"], nlohmann::json({1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(jc["solved"], nlohmann::json({1, 1, 3, 3, 3, 4}));
    EXPECT_EQ(jc["median_best_length"],
              nlohmann::json::parse("[null, null, 40.0, 40.0, 40.0, 40.0]"));
    EXPECT_EQ(jc["runs"], 5);
    EXPECT_FALSE(j["groups"][1].contains("convergence"));
}

TEST(ExperimentSummaryStatistics, OneFailureInAPairIsALossAndTwoAreATie) {
    const Request req = stats_request();
    // B and C solve every run with length 10. A as well, but on m0 problem 0 it fails seeds 1
    // and 2, and C fails seed 2 there too: A vs C has one loss (seed 1) and a tie of two
    // failures (seed 2).
    const auto records = made_up_records(req, [](const RunSpec& s) -> std::optional<double> {
        const bool m0p0 = s.map == 0 && s.problem == 0;
        if (m0p0 && ((s.planner == 0 && s.seed <= 2) || (s.planner == 2 && s.seed == 2))) {
            return std::nullopt;
        }
        return 10.0;
    });
    const Summary sum = summarise(req, records);
    ASSERT_FALSE(req.reference.has_value());
    EXPECT_EQ(sum.comparisons.size(), 2u * 3u * 3u);  // maps x pairs x metrics
    const Comparison* ab = find_comparison(sum, 0, 0, 1, Metric::Length);
    ASSERT_NE(ab, nullptr);
    EXPECT_EQ(ab->n_pairs, 10u);
    EXPECT_EQ(ab->wins, 0u);
    EXPECT_EQ(ab->ties, 8u);
    EXPECT_EQ(ab->losses, 2u);
    EXPECT_EQ(ab->test.n, 2u);               // the two infinite differences, tied
    EXPECT_DOUBLE_EQ(ab->test.w_plus, 3.0);  // both positive (A - B = +inf), ranks 1.5 + 1.5
    EXPECT_DOUBLE_EQ(ab->test.p, 0.5);       // exact: 2 * P(W+ >= 3) = 2 * 1/4
    EXPECT_DOUBLE_EQ(ab->median_diff, 0.0);
    // A12 within problems: on problem 0, A's {inf, inf, 10, 10, 10} against B's 10 x 5: A is
    // never better, ties 3 x 5 of 25, so 0.3; on problem 1 all tie, 0.5; weighted 0.4.
    EXPECT_DOUBLE_EQ(ab->a12, 0.4);
    const Comparison* ac = find_comparison(sum, 0, 0, 2, Metric::Length);
    ASSERT_NE(ac, nullptr);
    EXPECT_EQ(ac->losses, 1u);
    EXPECT_EQ(ac->ties, 9u);  // seed 2: both failed
    EXPECT_EQ(ac->test.n, 1u);
    EXPECT_EQ(ac->test.zeros, 9u);
    // Inflection points treat a failure the same way; runtime counts every run (all 1 ms).
    EXPECT_EQ(find_comparison(sum, 0, 0, 1, Metric::InflectionPoints)->losses, 2u);
    const Comparison* rt = find_comparison(sum, 0, 0, 1, Metric::RuntimeMs);
    EXPECT_EQ(rt->n_pairs, 10u);
    EXPECT_EQ(rt->ties, 10u);
    EXPECT_EQ(rt->test.p, 1.0);
    // The pair on m1 all ties.
    EXPECT_EQ(find_comparison(sum, 1, 0, 1, Metric::Length)->ties, 10u);
    const auto j = summary_json(req, sum);
    const auto& c0 = j["comparisons"][0];
    for (const char* key : {"map", "planner_a", "planner_b", "metric", "n_pairs", "wins", "ties",
                            "losses", "median_diff", "w_plus", "p", "p_holm", "a12", "magnitude"}) {
        EXPECT_TRUE(c0.contains(key)) << key;
    }
    EXPECT_EQ(c0["map"], "m0");
    EXPECT_EQ(c0["planner_a"], "A");
    EXPECT_EQ(c0["planner_b"], "B");
    EXPECT_EQ(c0["metric"], "length");
    EXPECT_EQ(c0["losses"], 2);
}

Request claims_request(const std::string& claims) {
    const std::string map = test::map_path("classic/classic10.txt");
    const std::string problems = R"("problems": ["corners", {"start": [0, 0], "goal": [9, 0]}])";
    std::string maps;
    for (const auto& [label, group] : {std::pair{"m0", "g1"}, {"m1", "g1"}, {"m2", "g2"}}) {
        maps += std::string(maps.empty() ? "" : ", ") + R"({"file": ")" + map + R"(", "label": ")" +
                label + R"(", "group": ")" + group + R"(", )" + problems + "}";
    }
    return parse_request(R"({"name": "c", "planners": [{"planner": "astar", "label": "A"},
            {"planner": "dijkstra", "label": "B"}], "maps": [)" +
                             maps + R"(], "seeds": {"count": 5}, "claims": )" + claims + "}",
                         "");
}

TEST(ExperimentSummaryClaims, PooledAndPerGroupWithAVerdict) {
    const Request req = claims_request(
        R"([{"claim": "shorter", "planner": "A", "baseline": "B", "metric": "length"},
            {"claim": "faster", "planner": "A", "baseline": "B", "metric": "runtime_ms"},
            {"claim": "B shorter", "planner": "B", "baseline": "A", "metric": "length"}])");
    ASSERT_EQ(req.claims.size(), 3u);
    EXPECT_EQ(req.maps[2].group, "g2");
    // Group g1 (m0, m1): A is 10, B is 11 + seed, but A fails m0 problem 0 seed 5. Group g2
    // (m2): A is 20 + seed, B is 10. Runtimes all tie.
    const auto records = made_up_records(req, [](const RunSpec& s) -> std::optional<double> {
        if (s.map == 2) return s.planner == 0 ? 20.0 + double(s.seed) : 10.0;
        if (s.planner == 0) {
            if (s.map == 0 && s.problem == 0 && s.seed == 5) return std::nullopt;
            return 10.0;
        }
        return 11.0 + double(s.seed);
    });
    const Summary sum = summarise(req, records);
    ASSERT_EQ(sum.claims.size(), 3u);
    const ClaimResult& shorter = sum.claims[0];
    EXPECT_EQ(shorter.pooled.n_pairs, 30u);
    EXPECT_EQ(shorter.pooled.wins, 19u);
    EXPECT_EQ(shorter.pooled.losses, 11u);  // the failure and all of g2
    EXPECT_EQ(shorter.pooled.planner_solved, 29u);
    EXPECT_EQ(shorter.pooled.n_effect, 29u);  // the pair with a failure has no size
    ASSERT_EQ(shorter.groups.size(), 2u);
    const ClaimTest& g1 = shorter.groups[0];
    EXPECT_EQ(g1.group, "g1");
    EXPECT_EQ(g1.maps, 2u);
    EXPECT_EQ(g1.n_pairs, 20u);
    EXPECT_EQ(g1.wins, 19u);
    EXPECT_EQ(g1.verdict(), 1);
    // (10 - B) / B over the 19 solved pairs: the 10th smallest is seed 3's -2/7.
    EXPECT_NEAR(g1.effect_pct, -200.0 / 7.0, 1e-12);
    EXPECT_LE(g1.effect_ci.low, g1.effect_pct);
    EXPECT_GE(g1.effect_ci.high, g1.effect_pct);
    const ClaimTest& g2 = shorter.groups[1];
    EXPECT_EQ(g2.losses, 10u);
    EXPECT_EQ(g2.verdict(), -1);
    EXPECT_DOUBLE_EQ(g2.a12, 0.0);
    // One group for the claim and one against it: mixed, whatever the pooled test says.
    EXPECT_EQ(shorter.verdict, "mixed");
    EXPECT_EQ(sum.claims[1].verdict, "not supported");  // every runtime ties
    EXPECT_EQ(sum.claims[1].pooled.ties, 30u);
    EXPECT_EQ(sum.claims[2].verdict, "mixed");
    // Holm: the pooled p of the two length claims are equal, one family of three tests.
    EXPECT_GE(shorter.pooled.p_holm, shorter.pooled.test.p);

    const auto j = summary_json(req, sum);
    ASSERT_EQ(j["claims"].size(), 3u);
    EXPECT_EQ(j["claims"][0]["planner"], "A");
    EXPECT_EQ(j["claims"][0]["baseline"], "B");
    EXPECT_EQ(j["claims"][0]["metric"], "length");
    EXPECT_EQ(j["claims"][0]["verdict"], "mixed");
    EXPECT_TRUE(j["claims"][0]["pooled"]["group"].is_null());
    EXPECT_EQ(j["claims"][0]["groups"][1]["group"], "g2");
    EXPECT_EQ(j["claims"][0]["groups"][0]["verdict"], 1);
    // Pooled: the 10th to 15th smallest of the 29 sizes are g1's, the 15th is seed 4's -3/13.
    std::ostringstream md;
    write_summary_markdown(req, sum, md);
    EXPECT_NE(md.str().find("| shorter | A | B | length | -23.1% ["), std::string::npos) << md.str();
    EXPECT_NE(md.str().find("| 30 (29) |"), std::string::npos);
    EXPECT_NE(md.str().find("| mixed | g1 +, g2 − |"), std::string::npos);
}

TEST(ExperimentSummaryClaims, OneGroupDecidesWhenTheOtherTies) {
    const Request req = claims_request(
        R"([{"claim": "shorter", "planner": "A", "baseline": "B", "metric": "length"}])");
    // A shorter on g1, equal on g2: supported; then A longer on g1: reversed.
    for (const double a : {10.0, 30.0}) {
        const auto records = made_up_records(req, [a](const RunSpec& s) -> std::optional<double> {
            if (s.map == 2) return 10.0;
            return s.planner == 0 ? a : 11.0 + double(s.seed);
        });
        const Summary sum = summarise(req, records);
        EXPECT_EQ(sum.claims[0].verdict, a < 11.0 ? "supported" : "reversed");
        EXPECT_EQ(sum.claims[0].groups[1].verdict(), 0);
    }
}

TEST(ExperimentSummaryClaims, BadClaimsAreRefusedWithTheirKey) {
    const auto message = [](const std::string& claims) {
        try {
            claims_request(claims);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message(R"([{"claim": "x", "planner": "Z", "baseline": "B", "metric": "length"}])")
                  .find("a planner label (A, B)"),
              std::string::npos);
    EXPECT_NE(message(R"([{"claim": "x", "planner": "A", "baseline": "A", "metric": "length"}])")
                  .find("two different planners"),
              std::string::npos);
    EXPECT_NE(message(R"([{"claim": "x", "planner": "A", "baseline": "B", "metric": "speed"}])")
                  .find("convergence_iteration"),
              std::string::npos);
    EXPECT_NE(message(R"([{"claim": "x", "planner": "A", "baseline": "B"}])").find("metric"),
              std::string::npos);
}

TEST(ExperimentRunner, AMapsParamsOverrideEachPlannerThatHasThem) {
    const std::string map = test::map_path("classic/classic10.txt");
    const auto request = [&](const std::string& m1_params) {
        return parse_request(R"({"name": "p", "planners": [
            {"planner": "saco", "label": "S", "params": {"ants": 8, "iterations": 10}},
            {"planner": "astar", "label": "A"}],
          "maps": [{"file": ")" + map +
                                 R"(", "label": "m0"},
                   {"file": ")" + map +
                                 R"(", "label": "m1")" + m1_params + "}]," +
                                 R"("seeds": {"count": 3}, "threads": 2})",
                             "");
    };
    const Request req = request(R"(, "params": {"iterations": 3, "ants": 5})");
    EXPECT_EQ(planner_params(req, 0, 0).integer("ants"), 8);
    EXPECT_EQ(planner_params(req, 0, 1).integer("ants"), 5);
    EXPECT_EQ(planner_params(req, 0, 1).integer("iterations"), 3);
    EXPECT_FALSE(req.maps[1].planner_params[1].has_value());  // astar has neither key
    // The runs on m1 are those of a planner configured so, with the same seeds.
    const Request plain = parse_request(
        R"({"planners": [{"planner": "saco", "params": {"ants": 5, "iterations": 3}}],
            "maps": [{"file": ")" +
            map + R"("}], "seeds": {"count": 3}})",
        "");
    const auto records = run_experiment(req, expand_runs(req));
    const auto expected = run_experiment(plain, expand_runs(plain));
    std::size_t compared = 0;
    for (const RunRecord& r : records) {
        if (r.spec.planner != 0) continue;
        EXPECT_EQ(r.report.result.stats.iterations, r.spec.map == 1 ? 3 : 10);
        if (r.spec.map != 1) continue;
        EXPECT_EQ(r.report.result.path, expected[r.spec.seed - 1].report.result.path);
        EXPECT_EQ(run_json(req, r)["params"]["ants"], 5);
        ++compared;
    }
    EXPECT_EQ(compared, 3u);
    const auto error = [&](const std::string& params) {
        try {
            request(params);
        } catch (const std::exception& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(error(R"(, "params": {"antz": 5})").find("no planner of the request has it"),
              std::string::npos);
    EXPECT_NE(error(R"(, "params": {"ants": 0})").find("planner 'S'"), std::string::npos);
}

TEST(ExperimentSummaryStatistics, HolmIsAppliedOverEachMetricsFamily) {
    const Request req = stats_request();
    // On m0, A is shorter than B and C in all 10 pairs, by 10 distinct amounts; B and C tie.
    // On m1 everything ties. Length family: 2 maps x 3 pairs = 6 tests, raw p-values
    // 2/1024 (exact, W+ = 0 of 10), 2/1024 and four 1s. R: p.adjust(c(2/1024, 2/1024, 1, 1, 1,
    // 1), "holm") = 0.01171875 0.01171875 1 1 1 1.
    const auto records = made_up_records(req, [](const RunSpec& s) -> std::optional<double> {
        if (s.map == 0 && s.planner == 0) {
            return 20.0 - double(5 * s.problem + s.seed);  // 19 .. 10
        }
        return 30.0;
    });
    const Summary sum = summarise(req, records);
    const Comparison* ab = find_comparison(sum, 0, 0, 1, Metric::Length);
    const Comparison* ac = find_comparison(sum, 0, 0, 2, Metric::Length);
    const Comparison* bc = find_comparison(sum, 0, 1, 2, Metric::Length);
    ASSERT_TRUE(ab && ac && bc);
    EXPECT_EQ(ab->wins, 10u);
    EXPECT_DOUBLE_EQ(ab->test.w_plus, 0.0);
    EXPECT_NEAR(ab->test.p, 2.0 / 1024.0, 1e-15);
    EXPECT_NEAR(ab->p_holm, 0.01171875, 1e-15);  // 6 x p: the family spans both maps
    EXPECT_NEAR(ac->p_holm, 0.01171875, 1e-15);
    EXPECT_EQ(bc->p_holm, 1.0);
    EXPECT_DOUBLE_EQ(ab->a12, 1.0);
    EXPECT_EQ(ab->magnitude, stats::Magnitude::Large);
    EXPECT_EQ(ab->verdict(), 1);
    EXPECT_EQ(bc->verdict(), 0);
    // Inflection points: its own family of 6 (A's 19..10 points against 30), the same figures.
    EXPECT_NEAR(find_comparison(sum, 0, 0, 1, Metric::InflectionPoints)->p_holm, 0.01171875, 1e-15);
    // Runtime ties everywhere: p = 1 in its own family, not counted in the others.
    EXPECT_EQ(find_comparison(sum, 0, 0, 1, Metric::RuntimeMs)->p_holm, 1.0);
    // Totals over the maps: A better than B on one map of two, neither on the other.
    const auto j = summary_json(req, sum);
    bool found = false;
    for (const auto& t : j["comparison_totals"]) {
        if (t["planner_a"] != "A" || t["planner_b"] != "B" || t["metric"] != "length") continue;
        found = true;
        EXPECT_EQ(t["maps"], 2);
        EXPECT_EQ(t["better"], 1);
        EXPECT_EQ(t["worse"], 0);
        EXPECT_EQ(t["neither"], 1);
        EXPECT_EQ(t["better_maps"], nlohmann::json::array({"m0"}));
    }
    EXPECT_TRUE(found);
    std::ostringstream md;
    write_summary_markdown(req, sum, md);
    EXPECT_NE(
        md.str().find("| A vs B | length | 10 | 10 / 0 / 0 | -15.50 | 1.00 large | 0.001953 | "
                      "0.01172 | A |"),
        std::string::npos)
        << md.str();
    EXPECT_NE(md.str().find("Pairwise comparisons across maps"), std::string::npos);
    EXPECT_NE(md.str().find("(length 6, inflection points 6, runtime 6 tests)"), std::string::npos);
}

TEST(ExperimentSummaryStatistics, RoundingNoiseInLengthsIsATie) {
    const Request req = stats_request();
    // The same path length summed in another order: 10 + 4 sqrt 2 and a value 2 ulps off.
    const double len = 10.0 + 4.0 * std::sqrt(2.0);
    const double off = std::nextafter(std::nextafter(len, 100.0), 100.0);
    const auto records = made_up_records(
        req, [&](const RunSpec& s) -> std::optional<double> { return s.planner == 1 ? off : len; });
    const Summary sum = summarise(req, records);
    const Comparison* ab = find_comparison(sum, 0, 0, 1, Metric::Length);
    ASSERT_NE(ab, nullptr);
    EXPECT_EQ(ab->ties, 10u);
    EXPECT_EQ(ab->test.p, 1.0);
    EXPECT_DOUBLE_EQ(ab->a12, 0.5);
    EXPECT_EQ(ab->median_diff, 0.0);
}

TEST(ExperimentSummaryStatistics, ReferenceAgainstEachOtherPlanner) {
    const Request req = stats_request("C");
    const auto records =
        made_up_records(req, [](const RunSpec&) -> std::optional<double> { return 10.0; });
    const Summary sum = summarise(req, records);
    EXPECT_EQ(sum.comparisons.size(), 2u * 2u * 3u);  // maps x (C vs A, C vs B) x metrics
    for (const auto& c : sum.comparisons) {
        EXPECT_EQ(c.planner_a, 2u);
        EXPECT_NE(c.planner_b, 2u);
    }
    EXPECT_TRUE(sum.comparisons_note.empty());
}

// A label with '|', a line break or another control character stays in its cell: every row
// of every table of summary.md has as many cell borders as the table's header.
TEST(ExperimentSummary, LabelsCannotBreakMarkdownTables) {
    const std::string map = test::map_path("classic/classic10.txt");
    const Request req = parse_request(
        R"({"name": "n|a\nme", "planners": [{"planner": "astar", "label": "A|1"},
            {"planner": "dijkstra", "label": "B\nrow|"}, {"planner": "astar", "label": "C\t\r\u0007"}],
          "maps": [{"file": ")" +
            map + R"(", "label": "m|0\n", "problems": ["corners"]}, {"file": ")" + map +
            R"(", "label": "m1", "problems": ["corners"]}],
          "seeds": {"count": 5}, "reference": "A|1"})",
        "");
    const auto records = made_up_records(req, [](const RunSpec& r) -> std::optional<double> {
        return 10.0 + static_cast<double>(r.planner) + 0.1 * static_cast<double>(r.seed % 3);
    });
    std::ostringstream md;
    write_summary_markdown(req, summarise(req, records), md);
    const std::string text = md.str();
    // Cell borders: '|' not escaped by a backslash.
    const auto borders = [](const std::string& line) {
        int n = 0;
        for (std::size_t i = 0; i < line.size(); ++i)
            if (line[i] == '|' && (i == 0 || line[i - 1] != '\\')) ++n;
        return n;
    };
    std::istringstream in(text);
    std::string line;
    int header = -1, tables = 0;
    while (std::getline(in, line)) {
        for (const char c : line)
            EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20) << "control character in: " << line;
        if (line.empty() || line[0] != '|') {
            EXPECT_EQ(line.rfind("row", 0), std::string::npos) << "a label's line break: " << line;
            header = -1;
            continue;
        }
        if (header < 0) {
            header = borders(line);
            ++tables;
        } else {
            EXPECT_EQ(borders(line), header) << line;
        }
    }
    EXPECT_GE(tables, 4);
    EXPECT_NE(text.find("| A\\|1 |"), std::string::npos) << text;
    EXPECT_NE(text.find("| B row\\| |"), std::string::npos) << text;
    EXPECT_NE(text.find("## n|a me\n"), std::string::npos) << text;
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
            EXPECT_EQ(fields, 15u) << line;  // mean clearance and path cost last
        }
    }
    EXPECT_EQ(runs_lines, 12u);  // 3 planners x 4 seeds on problem 0
    EXPECT_EQ(std::count(text.begin(), text.end(), '.') >= 3, true);
}

}  // namespace
}  // namespace saco::experiment
