// The summary as JSON (summary.json of a bench): every group's statistics, the improvements
// over the reference, the comparisons and how each figure was computed.

#include "saco/experiment/summary.hpp"
#include "saco/io/json.hpp"
#include "saco/io/version.hpp"
#include "summary_format.hpp"

namespace saco::experiment {

using nlohmann::json;
using summary_detail::kNaN;

namespace {

json interval_json(const stats::Interval& ci) {
    return {{"low", json_number(ci.low)}, {"high", json_number(ci.high)}};
}

json stat_json(const Stat& s) {
    return {{"n", s.n},
            {"median", json_number(s.median)},
            {"q1", json_number(s.q1)},
            {"q3", json_number(s.q3)},
            {"min", json_number(s.min)},
            {"max", json_number(s.max)},
            {"mean", json_number(s.mean)}};
}

}  // namespace

json summary_json(const Request& request, const Summary& summary) {
    json doc;
    doc["schema_version"] = kRequestSchemaVersion;
    doc["saco_version"] = std::string(version());
    doc["name"] = request.name;
    doc["description"] = request.description;
    doc["seeds"] = request.seeds.size();
    doc["planned_runs"] = summary.planned_runs;
    doc["completed_runs"] = summary.completed_runs;
    doc["complete"] = summary.complete();
    doc["interrupted"] = summary.complete() ? json(nullptr) : json(summary.interrupted_note());
    doc["smoothing"] = std::string(to_string(request.smoothing));
    doc["fitness"] = {
        {"w_length", json_number(request.weights.w_length)},
        {"w_turn", json_number(request.weights.w_turn)},
        {"normalisation",
         "Eq. 22 min-max bounds of raw length and total turning over all solved runs of every "
         "planner on the same map and problem in this experiment"}};
    json groups = json::array();
    for (const auto& g : summary.groups) {
        const PlannerConfig& cfg = request.planners[g.planner];
        json j;
        j["planner"] = cfg.label;
        j["planner_name"] = cfg.planner;
        j["params"] = params_json(cfg.params);
        j["map"] = request.maps[g.map].label;
        j["map_file"] = request.maps[g.map].file;
        j["problems"] = request.maps[g.map].problems.size();
        j["runs"] = g.runs;
        j["solved"] = g.solved;
        j["success_rate"] = json_number(g.success_rate());
        j["success_rate_ci"] = interval_json(g.success_ci);
        j["errors"] = g.errors;
        j["error"] = g.error.empty() ? json(nullptr) : json(g.error);
        j["cost_travel_multiplier"] = json_number(cfg.cost_travel_multiplier);
        json metrics, all_runs;
        for (int k = 0; k < kMetricCount; ++k) {
            const char* key = metric_key(static_cast<Metric>(k));
            metrics[key] = stat_json(g.stats[k]);
            if (!is_quality_metric(static_cast<Metric>(k))) continue;
            metrics[key]["median_ci"] = interval_json(g.median_ci[k]);
            const AllRunsMedian& a = g.all_runs[k];
            all_runs[key] = {{"n", a.n},
                             {"failed", a.failed},
                             {"median", json_number(a.median)},
                             {"median_ci", interval_json(a.ci)}};
        }
        j["metrics"] = std::move(metrics);
        j["metrics_all_runs"] = std::move(all_runs);
        if (g.convergence) {
            const Convergence& c = *g.convergence;
            json lengths = json::array();
            for (double v : c.median_best_length) lengths.push_back(json_number(v));
            j["convergence"] = {{"iteration", c.iteration},
                                {"median_best_length", std::move(lengths)},
                                {"solved", c.solved},
                                {"runs", c.runs}};
        }
        groups.push_back(std::move(j));
    }
    doc["groups"] = std::move(groups);
    json trade = json::array();
    for (const TradeOff& t : summary.trade_offs) {
        json points = json::array();
        for (const TradeOffPoint& p : t.points) {
            points.push_back({{"planner", request.planners[p.planner].label},
                              {"cost_travel_multiplier", json_number(p.cost_travel_multiplier)},
                              {"runs", p.runs},
                              {"solved", p.solved},
                              {"errors", p.errors},
                              {"error", p.error.empty() ? json(nullptr) : json(p.error)},
                              {"length", json_number(p.length)},
                              {"min_clearance", json_number(p.min_clearance)},
                              {"mean_clearance", json_number(p.mean_clearance)},
                              {"cost_at_w1", json_number(p.cost_at_w1)}});
        }
        trade.push_back({{"entry", t.entry},
                         {"planner_name", t.planner},
                         {"paired_runs", t.paired},
                         {"unit", t.map_units ? "map units" : "cells"},
                         {"points", std::move(points)}});
    }
    doc["trade_offs"] = std::move(trade);
    json imp = json::array();
    if (request.reference) {
        std::size_t ref = 0;
        for (std::size_t p = 0; p < request.planners.size(); ++p) {
            if (request.planners[p].label == *request.reference) ref = p;
        }
        for (std::size_t m = 0; m < request.maps.size(); ++m) {
            const GroupSummary* r = summary.find(ref, m);
            for (std::size_t p = 0; p < request.planners.size(); ++p) {
                if (p == ref) continue;
                const GroupSummary* o = summary.find(p, m);
                if (!r || !o) continue;
                imp.push_back(
                    {{"map", request.maps[m].label},
                     {"reference", *request.reference},
                     {"other", request.planners[p].label},
                     {"statistic", "median"},
                     {"length_pct", json_number(improvement_pct((*r)[Metric::Length].median,
                                                                (*o)[Metric::Length].median))},
                     {"inflection_points_pct",
                      json_number(improvement_pct((*r)[Metric::InflectionPoints].median,
                                                  (*o)[Metric::InflectionPoints].median))},
                     {"turn_deg_pct", json_number(improvement_pct((*r)[Metric::TurnDeg].median,
                                                                  (*o)[Metric::TurnDeg].median))},
                     {"runtime_pct", json_number(improvement_pct((*r)[Metric::RuntimeMs].median,
                                                                 (*o)[Metric::RuntimeMs].median))},
                     {"best_length_pct", json_number(improvement_pct((*r)[Metric::Length].min,
                                                                     (*o)[Metric::Length].min))}});
            }
        }
    }
    doc["improvements"] = std::move(imp);
    json comparisons = json::array();
    for (const auto& c : summary.comparisons) {
        comparisons.push_back(
            {{"map", request.maps[c.map].label},
             {"planner_a", request.planners[c.planner_a].label},
             {"planner_b", request.planners[c.planner_b].label},
             {"metric", metric_key(c.metric)},
             {"n_pairs", c.n_pairs},
             {"wins", c.wins},
             {"ties", c.ties},
             {"losses", c.losses},
             {"median_diff", json_number(c.median_diff)},
             {"n_nonzero", c.test.n},
             {"exact", c.test.exact},
             {"w_plus", json_number(c.n_pairs ? c.test.w_plus : kNaN)},
             {"p", json_number(c.test.p)},
             {"p_holm", json_number(c.p_holm)},
             {"a12", json_number(c.a12)},
             {"magnitude", c.n_pairs ? json(stats::to_string(c.magnitude)) : json(nullptr)},
             {"verdict", c.verdict()}});
    }
    doc["comparisons"] = std::move(comparisons);
    json totals = json::array();
    for (const auto& t : summary.comparison_totals) {
        json better = json::array(), worse = json::array();
        for (const auto& c : summary.comparisons) {
            if (c.planner_a != t.planner_a || c.planner_b != t.planner_b || c.metric != t.metric) {
                continue;
            }
            if (c.verdict() > 0) better.push_back(request.maps[c.map].label);
            if (c.verdict() < 0) worse.push_back(request.maps[c.map].label);
        }
        totals.push_back({{"planner_a", request.planners[t.planner_a].label},
                          {"planner_b", request.planners[t.planner_b].label},
                          {"metric", metric_key(t.metric)},
                          {"maps", t.maps},
                          {"better", t.better},
                          {"worse", t.worse},
                          {"neither", t.neither},
                          {"better_maps", std::move(better)},
                          {"worse_maps", std::move(worse)}});
    }
    doc["comparison_totals"] = std::move(totals);
    const auto claim_test = [&](const ClaimTest& t) {
        return json{
            {"group", t.group.empty() ? json(nullptr) : json(t.group)},
            {"maps", t.maps},
            {"n_pairs", t.n_pairs},
            {"wins", t.wins},
            {"ties", t.ties},
            {"losses", t.losses},
            {"planner_solved", t.planner_solved},
            {"baseline_solved", t.baseline_solved},
            {"n_nonzero", t.test.n},
            {"p", json_number(t.test.p)},
            {"p_holm", json_number(t.p_holm)},
            {"a12", json_number(t.a12)},
            {"magnitude", t.n_pairs ? json(stats::to_string(t.magnitude)) : json(nullptr)},
            {"effect_pct", json_number(t.effect_pct)},
            {"effect_ci",
             {{"low", json_number(t.effect_ci.low)}, {"high", json_number(t.effect_ci.high)}}},
            {"n_effect", t.n_effect},
            {"verdict", t.verdict()}};
    };
    json claims = json::array();
    for (const auto& c : summary.claims) {
        const ClaimSpec& spec = request.claims[c.claim];
        json by_group = json::array();
        for (const auto& g : c.groups) by_group.push_back(claim_test(g));
        claims.push_back({{"claim", spec.claim},
                          {"planner", request.planners[spec.planner].label},
                          {"baseline", request.planners[spec.baseline].label},
                          {"metric", metric_key(c.metric)},
                          {"verdict", c.verdict},
                          {"pooled", claim_test(c.pooled)},
                          {"groups", std::move(by_group)}});
    }
    doc["claims"] = std::move(claims);
    doc["comparisons_note"] =
        summary.comparisons_note.empty() ? json(nullptr) : json(summary.comparisons_note);
    doc["statistics"] = {
        {"confidence", 0.95},
        {"success_rate_ci", "Wilson score interval (no continuity correction)"},
        {"median_ci",
         {{"method", "percentile bootstrap of the median"},
          {"resamples", stats::kBootstrapResamples},
          {"seed", stats::kBootstrapSeed},
          {"bounds", "the ceil(B/40)-th smallest and largest of the B resampled medians"}}},
        {"quality_metrics", json::array()},
        {"failed_runs",
         "metrics.*: over the solved runs only (n says how many), runtime over all runs. "
         "metrics_all_runs.*: over all runs the metric applies to, a failed run counted as +inf "
         "(worse than every solved run); a median or bound that is +inf is null (with n > 0)."},
        {"comparisons",
         {{"pairing", "runs of the same map, problem and seed"},
          {"pairs", request.reference ? "the reference against each other planner"
                                      : "every pair of planners"},
          {"values",
           "length and inflection_points: a failed run is +inf, two failed runs tie; runtime_ms: "
           "every run's runtime; values within a relative 1e-9 are equal (lengths summed in "
           "another order)"},
          {"differences", "planner_a - planner_b; wins = pairs where planner_a is lower"},
          {"test",
           "Wilcoxon signed-rank, two-sided; zero differences dropped (Wilcoxon's method), "
           "midranks for ties; exact for n_nonzero <= 50, else normal approximation with tie "
           "and continuity correction; p = 1 when every pair ties"},
          {"p_holm",
           "Holm step-down over the family of all comparisons of the same metric in this "
           "summary (every map and pair with n_pairs > 0)"},
          {"a12",
           "Vargha-Delaney A12 that planner_a is better (lower), ties 1/2, within each problem "
           "and averaged over problems weighted by pairs"},
          {"magnitude", "Vargha-Delaney: max(a12, 1 - a12) >= 0.56 small, 0.64 medium, 0.71 large"},
          {"verdict", "1: planner_a better (p_holm < 0.05 and a12 > 0.5), -1: worse, 0: neither"},
          {"median_diff",
           "null when not finite: half or more of the pairs have one side failed (wins and "
           "losses say which)"}}},
        {"claims",
         {{"pairing",
           "runs of the same map, problem and seed, over every map (pooled) and over "
           "the maps of each group"},
          {"values",
           "a failed run is +inf on every metric but runtime_ms (its own runtime); "
           "convergence_iteration: the iteration the run's best path was found"},
          {"test", "as comparisons: Wilcoxon signed-rank, A12 within each (map, problem)"},
          {"p_holm",
           "Holm over the pooled tests of every claim; the group tests are a second family"},
          {"effect_pct",
           "median over the pairs of (planner - baseline) / baseline * 100 (negative: the "
           "planner lower), path metrics over the pairs both solved (n_effect), runtime over "
           "all; effect_ci its percentile bootstrap 95% interval"},
          {"verdict",
           "supported: pooled p_holm < 0.05 with a12 > 0.5; reversed: the same with a12 < 0.5; "
           "mixed: one group supported and another reversed; not supported otherwise"}}}};
    for (int k = 0; k < kMetricCount; ++k) {
        if (is_quality_metric(static_cast<Metric>(k))) {
            doc["statistics"]["quality_metrics"].push_back(metric_key(static_cast<Metric>(k)));
        }
    }
    return doc;
}

}  // namespace saco::experiment
