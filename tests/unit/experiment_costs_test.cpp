// Bench requests with cost layers: the map's Nav2 inflation settings and the planners'
// cost_travel_multiplier read and checked, the runs planned on the costs and logged with them,
// problems inside the margin escaping it, a refused configuration recorded as an error, and the
// safety/length trade-off of the summary.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "saco/core/error.hpp"
#include "saco/experiment/report.hpp"
#include "saco/experiment/run_log.hpp"
#include "saco/experiment/summary.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "support/test_support.hpp"

namespace saco::experiment {
namespace {

std::string sandbox() { return test::map_path("ros/tb3_sandbox.yaml"); }
std::string map20() { return test::map_path("paper/paper20_recon.txt"); }

/// TurtleBot3's sandbox with nav2_bringup's inflation settings and two problems across it.
std::string cost_request(const std::string& planners, const std::string& extra = "") {
    return R"({"name": "costs", "planners": )" + planners + R"(,
        "maps": [{"file": ")" +
           sandbox() + R"(", "label": "tb3", "robot_radius": 0.22, "inflation_radius": 0.70,
                  "cost_scaling_factor": 3.0, "problems": [{"far_apart": 2, "seed": 3}]}])" +
           extra + "}";
}

std::string error_of(const std::string& text) {
    try {
        parse_request(text, "req.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(BenchCosts, MapsCarryTheInflationLayerAndPlannersTheirMultiplier) {
    const Request r = parse_request(
        cost_request(R"([{"planner": "astar", "sweep": {"cost_travel_multiplier": [0, 0.5, 2]}},
                         {"planner": "dijkstra", "label": "D", "cost_travel_multiplier": 1}])"),
        "req.json");
    ASSERT_EQ(r.planners.size(), 4u);
    EXPECT_EQ(r.planners[0].label, "astar W=0");
    EXPECT_EQ(r.planners[1].label, "astar W=0.5");
    EXPECT_EQ(r.planners[2].label, "astar W=2");
    EXPECT_EQ(r.planners[3].label, "D");
    EXPECT_DOUBLE_EQ(r.planners[1].cost_travel_multiplier, 0.5);
    EXPECT_DOUBLE_EQ(r.planners[3].cost_travel_multiplier, 1.0);
    EXPECT_EQ(r.planners[2].entry_label, "astar");
    EXPECT_EQ(r.planners[3].entry_label, "D");
    const PlanningMap& map = *r.maps[0].map;
    ASSERT_FALSE(map.costs.empty());
    ASSERT_TRUE(map.cost_inflation.has_value());
    EXPECT_DOUBLE_EQ(map.cost_inflation->inflation_radius, 0.70);
    EXPECT_DOUBLE_EQ(map.cost_inflation->cost_scaling_factor, 3.0);
    EXPECT_DOUBLE_EQ(map.cost_inflation->inscribed_radius, 0.22);
    EXPECT_NEAR(map.inflate, 0.22 / 0.05, 1e-9);  // robot_radius is the margin too
}

TEST(BenchCosts, MapDefaultsGiveEveryMapItsCostsAndAnEntryOverridesThem) {
    const std::string text = R"({"planners": ["astar"],
        "map_defaults": {"robot_radius": 0.22, "inflation_radius": 0.70},
        "maps": [{"file": ")" +
                             sandbox() +
                             R"(", "label": "a", "problems": [{"far_apart": 1}]},
                 {"file": ")" +
                             sandbox() +
                             R"(", "label": "b", "inflate": 2, "inflation_radius": 0.3,
                  "cost_scaling_factor": 5, "problems": [{"far_apart": 1}]}]})";
    const Request r = parse_request(text, "req.json");
    ASSERT_EQ(r.maps.size(), 2u);
    EXPECT_DOUBLE_EQ(r.maps[0].map->cost_inflation->inflation_radius, 0.70);
    // Nav2's default cost_scaling_factor when none is given.
    EXPECT_DOUBLE_EQ(r.maps[0].map->cost_inflation->cost_scaling_factor, 10.0);
    EXPECT_DOUBLE_EQ(r.maps[0].map->cost_inflation->inscribed_radius, 0.22);
    EXPECT_DOUBLE_EQ(r.maps[1].map->cost_inflation->inflation_radius, 0.3);
    EXPECT_DOUBLE_EQ(r.maps[1].map->cost_inflation->cost_scaling_factor, 5.0);
    // The entry's margin in cells replaces the default robot radius (no inscribed radius).
    EXPECT_DOUBLE_EQ(r.maps[1].map->inflate, 2.0);
    EXPECT_DOUBLE_EQ(r.maps[1].map->cost_inflation->inscribed_radius, 0.0);
}

TEST(BenchCosts, BadCostValuesAreRefusedNamingTheirKey) {
    const auto planner_error = [](const std::string& planners) {
        return error_of(cost_request(planners));
    };
    EXPECT_EQ(planner_error(R"([{"planner": "astar", "cost_travel_multiplier": -1}])"),
              "bench request req.json: 'planners[0].cost_travel_multiplier' (astar) must be a "
              "number >= 0, not -1");
    EXPECT_EQ(
        planner_error(R"([{"planner": "astar", "sweep": {"cost_travel_multiplier": [1, "x"]}}])"),
        "bench request req.json: 'planners[0].sweep.cost_travel_multiplier[1]' (astar) must "
        "be a number >= 0, not 'x'");
    EXPECT_NE(planner_error(R"([{"planner": "astar", "cost_travel_multiplier": 1,
                                 "sweep": {"cost_travel_multiplier": [1, 2]}}])")
                  .find("give cost_travel_multiplier or sweep it, not both"),
              std::string::npos);
    const auto map_error = [](const std::string& keys) {
        return error_of(R"({"planners": ["astar"], "maps": [{"file": ")" + sandbox() +
                        R"(", "label": "tb3", )" + keys + "}]}");
    };
    EXPECT_EQ(map_error(R"("inflation_radius": "wide")"),
              "bench request req.json: 'maps[0].inflation_radius' (tb3) must be a number >= 0, "
              "not 'wide'");
    EXPECT_EQ(map_error(R"("cost_scaling_factor": 3)"),
              "bench request req.json: 'maps[0].cost_scaling_factor' (tb3): needs inflation_radius "
              "(Nav2's inflation layer) beside it or in map_defaults");
    EXPECT_NE(map_error(R"("inflation_radius": 0.5, "costmap": "c.pgm")")
                  .find("'maps[0].costmap' (tb3): give the costs either as inflation_radius"),
              std::string::npos);
    EXPECT_NE(map_error(R"("inflate": 1, "robot_radius": 0.2)")
                  .find("'maps[0].robot_radius' (tb3): give the margin either as inflate"),
              std::string::npos);
    EXPECT_NE(map_error(R"("costmap": "/no/such/costs.pgm")").find("/no/such/costs.pgm"),
              std::string::npos);
    EXPECT_NE(map_error(R"("robot_radius": -0.1)").find("'maps[0].robot_radius' (tb3) must be"),
              std::string::npos);
    // W > 0 on a map without a cost layer would plan binary without saying so.
    EXPECT_NE(error_of(R"({"planners": [{"planner": "astar", "cost_travel_multiplier": 2}],
                          "maps": [{"file": ")" +
                       map20() + R"("}]})")
                  .find("planner 'astar' has cost_travel_multiplier 2 but map 'paper20_recon' has "
                        "no cost layer"),
              std::string::npos);
    EXPECT_NE(error_of(cost_request(R"(["astar"])", R"(, "in_margin": "maybe")"))
                  .find("'in_margin' must be escape or refuse, not 'maybe'"),
              std::string::npos);
    EXPECT_NE(error_of(cost_request(R"(["astar"])", R"(, "map_defaults": {"costmap": "c.pgm"})"))
                  .find("unknown key 'map_defaults.costmap'"),
              std::string::npos);
}

TEST(BenchCosts, RunsPlanOnTheCostsAndTheirRecordsEchoThem) {
    const Request r = parse_request(
        cost_request(R"([{"planner": "astar", "sweep": {"cost_travel_multiplier": [0, 2]}}])"),
        "req.json");
    const auto runs = expand_runs(r);
    const auto records = run_experiment(r, runs);
    ASSERT_EQ(records.size(), 4u);
    const PlanningMap& map = *r.maps[0].map;
    for (const RunRecord& rec : records) {
        ASSERT_TRUE(rec.report.result.solved());
        const PathMetrics& m = *rec.report.metrics;
        ASSERT_TRUE(m.path_cost && m.mean_clearance);
        const double w = r.planners[rec.spec.planner].cost_travel_multiplier;
        // The objective is the Smac 2D cost with the configuration's W.
        EXPECT_NEAR(*m.path_cost,
                    path_cost(std::span<const Cell>(rec.report.result.path), map.costs, w),
                    1e-9 * *m.path_cost);
        EXPECT_NEAR(rec.report.result.cost, *m.path_cost, 1e-9 * *m.path_cost);
        const nlohmann::json j = run_json(r, rec);
        EXPECT_DOUBLE_EQ(j["cost_travel_multiplier"].get<double>(), w);
        EXPECT_EQ(j["map"]["costs"]["source"], "inflation");
        EXPECT_DOUBLE_EQ(j["map"]["costs"]["inflation_radius"].get<double>(), 0.70);
        EXPECT_DOUBLE_EQ(j["map"]["costs"]["cost_scaling_factor"].get<double>(), 3.0);
        EXPECT_DOUBLE_EQ(j["map"]["costs"]["inscribed_radius"].get<double>(), 0.22);
        EXPECT_TRUE(j["warnings"].is_array());
        EXPECT_TRUE(j["error"].is_null());
    }
    // Weighing costs keeps the path further from the walls, at some length.
    const PathMetrics& binary = *records[0].report.metrics;   // W = 0, problem 1
    const PathMetrics& weighed = *records[2].report.metrics;  // W = 2, problem 1
    EXPECT_GE(*weighed.mean_clearance, *binary.mean_clearance);
    EXPECT_GE(weighed.length, binary.length);

    // The OMPL log names the multiplier and the cost layer; its runs have the new columns.
    std::ostringstream log;
    write_ompl_log(r, records, 0, 0, nlohmann::json::object(), 1.0, log);
    EXPECT_NE(log.str().find("cost_travel_multiplier = 2\n"), std::string::npos) << log.str();
    EXPECT_NE(log.str().find("costs inflation_radius 0.7 cost_scaling_factor 3 inscribed_radius "
                             "0.22\n"),
              std::string::npos);
    EXPECT_NE(log.str().find("solution mean clearance REAL\nsolution path cost REAL\n"),
              std::string::npos);
}

TEST(BenchCosts, TheRunLogRoundTripsTheCostMetricsAndOldLogsLackThem) {
    const Request r = parse_request(
        cost_request(R"([{"planner": "astar", "cost_travel_multiplier": 1}])"), "req.json");
    const auto runs = expand_runs(r);
    const auto records = run_experiment(r, runs);
    ASSERT_FALSE(records.empty());
    const RunRecord& rec = records[0];
    nlohmann::json line = run_json(r, rec);
    const RunRecord back = run_from_json(r, rec.spec, line);
    ASSERT_TRUE(back.report.metrics.has_value());
    EXPECT_EQ(back.report.metrics->path_cost, rec.report.metrics->path_cost);
    EXPECT_EQ(back.report.metrics->mean_clearance, rec.report.metrics->mean_clearance);
    EXPECT_EQ(back.report.smoothed_metrics->mean_clearance,
              rec.report.smoothed_metrics->mean_clearance);
    // A log written before these figures: they are absent, and the line still reads.
    line["metrics"].erase("path_cost");
    line["metrics"].erase("mean_clearance");
    line["smoothed_metrics"].erase("mean_clearance");
    line.erase("warnings");
    line.erase("error");
    const RunRecord old = run_from_json(r, rec.spec, line);
    EXPECT_FALSE(old.report.metrics->path_cost.has_value());
    EXPECT_FALSE(old.report.metrics->mean_clearance.has_value());
    EXPECT_EQ(old.report.metrics->length, rec.report.metrics->length);
}

TEST(BenchCosts, AProblemInsideTheMarginEscapesItOrIsRefused) {
    // From a far-apart problem's start on TurtleBot3's sandbox (a 4.4-cell margin), the first
    // cell towards a wall that is free as read but inside the margin.
    const Request probe = parse_request(
        R"({"planners": ["astar"], "maps": [{"file": ")" + sandbox() + R"(", "robot_radius": 0.22,
                                            "problems": [{"far_apart": 1, "seed": 5}]}]})",
        "req.json");
    const PlanningMap& m = *probe.maps[0].map;
    const Cell from = probe.maps[0].problems[0].start, goal = probe.maps[0].problems[0].goal;
    Cell near{-1, -1};
    for (int dir = 0; dir < 8 && near.x < 0; ++dir) {
        for (Cell c = from; m.grid.in_bounds(c); c = step(c, dir)) {
            if (m.grid.is_free(c)) continue;
            if (m.original.is_free(c)) near = c;
            break;
        }
    }
    ASSERT_GE(near.x, 0);
    const auto xy = [](Cell c) {
        return "[" + std::to_string(c.x) + ", " + std::to_string(c.y) + "]";
    };
    const std::string named =
        "start (" + std::to_string(near.x) + "," + std::to_string(near.y) + ")";
    const auto request = [&](const std::string& extra) {
        return R"({"planners": ["astar", {"planner": "saco", "params": {"ants": 8, "iterations": 20}}],
            "maps": [{"file": ")" +
               sandbox() + R"(", "label": "m", "robot_radius": 0.22,
                      "problems": [{"id": "near", "start": )" +
               xy(near) + R"(, "goal": )" + xy(goal) + R"(}]}])" + extra + "}";
    };
    const Request r = parse_request(request(""), "req.json");
    const auto records = run_experiment(r, expand_runs(r));
    ASSERT_EQ(records.size(), 2u);
    for (const RunRecord& rec : records) {
        ASSERT_TRUE(rec.report.result.solved())
            << rec.spec.planner << " " << to_string(rec.report.result.status) << " "
            << rec.report.result.diagnosis << " " << near.x << "," << near.y;
        EXPECT_EQ(rec.report.result.path.front(), near);
        ASSERT_EQ(rec.report.warnings.size(), 1u);
        EXPECT_NE(rec.report.warnings[0].find(named + " is inside the inflation margin"),
                  std::string::npos)
            << rec.report.warnings[0];
        const nlohmann::json j = run_json(r, rec);
        ASSERT_EQ(j["warnings"].size(), 1u);
        EXPECT_EQ(run_from_json(r, rec.spec, j).report.warnings, rec.report.warnings);
    }
    // "refuse" keeps the old error, said when the request is read.
    const std::string e = error_of(request(R"(, "in_margin": "refuse")"));
    EXPECT_NE(e.find(named + " is inside the inflation margin of an obstacle (refused by "
                             "\"in_margin\": \"refuse\"; \"escape\" lets the path leave it)"),
              std::string::npos)
        << e;
    // An obstacle is refused either way.
    EXPECT_NE(error_of(R"({"planners": ["astar"], "maps": [{"file": ")" + map20() +
                       R"(", "inflate": 1, "problems": [{"start": [19, 0], "goal": [19, 19]}]}]})")
                  .find("is on an obstacle"),
              std::string::npos);
}

TEST(BenchCosts, ARefusedConfigurationIsRecordedAsAnErrorAndSummarised) {
    // jps never weighs costs: its W > 0 configuration is refused run by run, the others run.
    const Request r = parse_request(
        cost_request(R"([{"planner": "astar", "sweep": {"cost_travel_multiplier": [0, 1, 2]}},
                         {"planner": "jps", "sweep": {"cost_travel_multiplier": [0, 1]}}])",
                     R"(, "seeds": 2)"),
        "req.json");
    const auto runs = expand_runs(r);
    std::vector<RunRecord> records;
    ASSERT_NO_THROW(records = run_experiment(r, runs));
    ASSERT_EQ(records.size(), runs.size());
    std::size_t errors = 0;
    for (const RunRecord& rec : records) {
        const bool refused = r.planners[rec.spec.planner].label == "jps W=1";
        EXPECT_EQ(!rec.error.empty(), refused) << r.planners[rec.spec.planner].label;
        if (!refused) continue;
        ++errors;
        EXPECT_NE(rec.error.find("cost_travel_multiplier"), std::string::npos) << rec.error;
        EXPECT_FALSE(rec.report.result.solved());
        const nlohmann::json j = run_json(r, rec);
        EXPECT_EQ(j["status"], "error");
        EXPECT_EQ(j["error"], rec.error);
        const RunRecord back = run_from_json(r, rec.spec, j);
        EXPECT_EQ(back.error, rec.error);
    }
    EXPECT_EQ(errors, 4u);  // 2 problems x 2 seeds
    const Summary sum = summarise(r, records);
    const GroupSummary* refused = sum.find(4, 0);
    ASSERT_NE(refused, nullptr);
    EXPECT_EQ(refused->errors, 4u);
    EXPECT_EQ(refused->runs, 4u);
    EXPECT_EQ(refused->solved, 0u);
    const nlohmann::json doc = summary_json(r, sum);
    EXPECT_EQ(doc["groups"][4]["errors"], 4);
    EXPECT_NE(doc["groups"][4]["error"].get<std::string>().find("cost_travel_multiplier"),
              std::string::npos);
    EXPECT_EQ(doc["groups"][0]["errors"], 0);
    std::ostringstream md;
    write_summary_markdown(r, sum, md);
    EXPECT_NE(md.str().find("**Refused**: jps W=1 (4 of 4 runs): "), std::string::npos) << md.str();
    std::ostringstream log;
    write_ompl_log(r, records, 0, 0, nlohmann::json::object(), 1.0, log);
    EXPECT_NE(log.str().find("|invalid_goal|error\n"), std::string::npos);

    // The trade-off: astar's three W over the same runs, jps's refused point left without one.
    ASSERT_EQ(sum.trade_offs.size(), 2u);
    const TradeOff& astar = sum.trade_offs[0];
    EXPECT_EQ(astar.entry, "astar");
    EXPECT_TRUE(astar.map_units);
    ASSERT_EQ(astar.points.size(), 3u);
    EXPECT_EQ(astar.paired, 4u);
    for (std::size_t k = 1; k < astar.points.size(); ++k) {
        EXPECT_GT(astar.points[k].cost_travel_multiplier,
                  astar.points[k - 1].cost_travel_multiplier);
        EXPECT_GE(astar.points[k].length, astar.points[k - 1].length - 1e-12);
        // Higher W: a cheaper path at the one yardstick W = 1 can only come from W = 1 itself.
        EXPECT_GE(astar.points[k].cost_at_w1, astar.points[1].cost_at_w1 - 1e-9);
    }
    EXPECT_GE(astar.points[2].mean_clearance, astar.points[0].mean_clearance);
    // Map units: the length of W = 0 is the binary path's in metres (0.05 m cells).
    double binary = 0.0;
    for (const RunRecord& rec : records) {
        if (rec.spec.planner == 0) binary += rec.report.metrics->length * 0.05;
    }
    EXPECT_NEAR(astar.points[0].length, binary / 4.0, 1e-9);
    const TradeOff& jps = sum.trade_offs[1];
    ASSERT_EQ(jps.points.size(), 2u);
    EXPECT_EQ(jps.points[1].errors, 4u);
    EXPECT_TRUE(std::isnan(jps.points[1].length));
    EXPECT_FALSE(std::isnan(jps.points[0].length));
    EXPECT_EQ(doc["trade_offs"][0]["points"].size(), 3u);
    EXPECT_NE(md.str().find("### Safety/length trade-off"), std::string::npos);
    // The figure: a curve per entry, W = 1 and W = 2 ringed as Smac 2D's anchors.
    const ParetoChart chart = trade_off_chart(r, sum, true);
    ASSERT_EQ(chart.fronts.size(), 2u);
    ASSERT_EQ(chart.fronts[0].points.size(), 3u);
    EXPECT_EQ(chart.fronts[0].points[0].anchor, -1);
    EXPECT_EQ(chart.fronts[0].points[1].anchor, 0);
    EXPECT_EQ(chart.fronts[0].points[2].anchor, 1);
    EXPECT_EQ(chart.fronts[0].points[2].label, "W=2");
    EXPECT_EQ(chart.fronts[1].points.size(), 1u);
    EXPECT_NE(chart.fronts[1].label.find("W >= 1 refused"), std::string::npos)
        << chart.fronts[1].label;
    EXPECT_NE(chart.subtitle.find("inflation_radius 0.7, cost_scaling_factor 3, robot_radius 0.22 "
                                  "(nav2_bringup's"),
              std::string::npos)
        << chart.subtitle;
    ASSERT_EQ(chart.anchors.size(), 2u);
    EXPECT_NE(chart.anchors[0].find("W = 1"), std::string::npos);
    EXPECT_NE(chart.anchors[1].find("W = 2"), std::string::npos);
}

TEST(BenchCosts, SummariesReportPathCostAndMeanClearanceAndClaimsTakePathCost) {
    const Request r = parse_request(
        cost_request(R"([{"planner": "astar", "sweep": {"cost_travel_multiplier": [0, 1]}}])",
                     R"(, "claims": [{"claim": "cheaper", "planner": "astar W=1",
                                      "baseline": "astar W=0", "metric": "path_cost"}])"),
        "req.json");
    const auto records = run_experiment(r, expand_runs(r));
    const Summary sum = summarise(r, records);
    const nlohmann::json doc = summary_json(r, sum);
    for (const char* key : {"path_cost", "mean_clearance"}) {
        EXPECT_EQ(doc["groups"][0]["metrics"][key]["n"], 2) << key;
        EXPECT_TRUE(doc["groups"][0]["metrics"][key]["median"].is_number()) << key;
    }
    // W = 0: the path cost is the length.
    EXPECT_DOUBLE_EQ(doc["groups"][0]["metrics"]["path_cost"]["median"].get<double>(),
                     doc["groups"][0]["metrics"]["length"]["median"].get<double>());
    std::ostringstream csv;
    write_summary_csv(r, sum, csv);
    const std::string header = csv.str().substr(0, csv.str().find('\n'));
    EXPECT_NE(header.find(",path_cost_median,"), std::string::npos);
    EXPECT_NE(header.find(",mean_clearance_median,"), std::string::npos);
    // The old columns keep their places: the interval columns still follow runtime_ms_cold's.
    EXPECT_NE(header.find("runtime_ms_cold_mean,success_rate_ci_low"), std::string::npos);
    std::ostringstream md;
    write_summary_markdown(r, sum, md);
    EXPECT_NE(md.str().find("| W | min clearance | mean clearance | path cost |"),
              std::string::npos);
    ASSERT_EQ(sum.claims.size(), 1u);
    EXPECT_EQ(sum.claims[0].metric, Metric::PathCost);
    EXPECT_EQ(sum.claims[0].pooled.n_pairs, 2u);
}

}  // namespace
}  // namespace saco::experiment
