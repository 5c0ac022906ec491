// The aggregation of a bench's runs: per (planner, map) group the metrics' statistics, the
// success rate, the medians with their intervals, the best run; the pairwise comparisons with
// Holm's correction. The output formats are one file each: summary_json.cpp,
// summary_markdown.cpp, summary_csv.cpp and summary_ompl.cpp (OMPL's benchmark log).

#include "saco/experiment/summary.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <tuple>

#include "saco/io/plot.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "summary_format.hpp"

namespace saco::experiment {

using summary_detail::kInf;
using summary_detail::kNaN;

namespace {

bool run_solved(const RunRecord& r) { return r.report.result.solved() && r.report.metrics; }

/// A compared metric's value of one run: a failed run is +inf on the path metrics (worse than
/// any path), its own runtime on runtime.
double compared_value(Metric m, const RunRecord& r, double fitness = kNaN) {
    switch (m) {
        case Metric::Length:
            return run_solved(r) ? r.report.metrics->length : kInf;
        case Metric::InflectionPoints:
            return run_solved(r) ? double(r.report.metrics->inflection_points) : kInf;
        case Metric::TurnDeg:
            return run_solved(r) ? r.report.metrics->turn_deg : kInf;
        case Metric::RuntimeMs:
            return r.report.result.stats.runtime_ms;
        case Metric::ConvergenceIter: {
            // A run without iterations (an exact planner) cannot be compared on it.
            const auto& at = r.report.result.stats.best_found_at_iteration;
            if (!run_solved(r)) return kInf;
            return at ? double(*at) : kNaN;
        }
        case Metric::Fitness:
            return run_solved(r) && std::isfinite(fitness) ? fitness : kInf;
        case Metric::PathCost:
            // A map without costs has no path cost to compare.
            if (!run_solved(r)) return kInf;
            return r.report.metrics->path_cost ? *r.report.metrics->path_cost : kNaN;
        default:
            return kNaN;
    }
}

double metric_value(Metric m, const RunRecord& r, double fitness) {
    const PlanReport& rep = r.report;
    const bool solved = rep.result.solved() && rep.metrics.has_value();
    switch (m) {
        case Metric::RuntimeMs:
            return rep.result.stats.runtime_ms;
        case Metric::RuntimeMsCold:
            return r.cold_runtime_ms ? *r.cold_runtime_ms : kNaN;
        case Metric::Length:
            return solved ? rep.metrics->length : kNaN;
        case Metric::InflectionPoints:
            return solved ? rep.metrics->inflection_points : kNaN;
        case Metric::TurnDeg:
            return solved ? rep.metrics->turn_deg : kNaN;
        case Metric::SmoothedLength:
            return solved && rep.smoothed_metrics ? rep.smoothed_metrics->length : kNaN;
        case Metric::SmoothedInflectionPoints:
            return solved && rep.smoothed_metrics ? rep.smoothed_metrics->inflection_points : kNaN;
        case Metric::SmoothedTurnDeg:
            return solved && rep.smoothed_metrics ? rep.smoothed_metrics->turn_deg : kNaN;
        case Metric::MinClearance:
            return solved && rep.metrics->min_clearance ? *rep.metrics->min_clearance : kNaN;
        case Metric::ConvergenceIter:
            return solved && rep.result.stats.best_found_at_iteration
                       ? double(*rep.result.stats.best_found_at_iteration)
                       : kNaN;
        case Metric::Fitness:
            return solved ? fitness : kNaN;
        case Metric::LengthOverOptimal:
            return kNaN;  // needs the problem: filled by summarise()
        case Metric::MeanClearance:
            return solved && rep.metrics->mean_clearance ? *rep.metrics->mean_clearance : kNaN;
        case Metric::PathCost:
            return solved && rep.metrics->path_cost ? *rep.metrics->path_cost : kNaN;
    }
    return kNaN;
}

/// The pairs of planners compared: the reference against each other planner, else every pair
/// (i < j) up to kMaxAllPairsPlanners planners.
std::vector<std::pair<std::size_t, std::size_t>> compared_pairs(const Request& req,
                                                                std::string* note) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    const std::size_t np = req.planners.size();
    if (req.reference) {
        std::size_t ref = 0;
        for (std::size_t p = 0; p < np; ++p) {
            if (req.planners[p].label == *req.reference) ref = p;
        }
        for (std::size_t p = 0; p < np; ++p) {
            if (p != ref) pairs.emplace_back(ref, p);
        }
    } else if (np > kMaxAllPairsPlanners) {
        if (note) {
            *note = std::to_string(np) + " planners and no reference: no pairwise comparisons (" +
                    "all pairs are compared up to " + std::to_string(kMaxAllPairsPlanners) +
                    " planners; set \"reference\" to compare one planner against the others)";
        }
    } else {
        for (std::size_t a = 0; a < np; ++a) {
            for (std::size_t b = a + 1; b < np; ++b) pairs.emplace_back(a, b);
        }
    }
    if (note && pairs.empty() && note->empty() && np < 2) *note = "fewer than two planners";
    return pairs;
}

/// Equal paths whose lengths were summed in another order differ in the last bits; left alone,
/// that noise would decide wins, ranks and A12. Values within a relative 1e-9 (at least 1e-9)
/// of the smallest value of their cluster are made equal to it, in `a` and `b` together.
/// Integer metrics are unchanged, and runtimes are never that close unless equal.
void merge_close_values(std::vector<double>& a, std::vector<double>& b) {
    std::vector<double> all;
    for (const auto* v : {&a, &b}) {
        for (double x : *v) {
            if (std::isfinite(x)) all.push_back(x);
        }
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    std::vector<double> rep(all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
        const bool close =
            i > 0 &&
            all[i] - rep[i - 1] <= 1e-9 * std::max({1.0, std::fabs(rep[i - 1]), std::fabs(all[i])});
        rep[i] = close ? rep[i - 1] : all[i];
    }
    for (auto* v : {&a, &b}) {
        for (double& x : *v) {
            if (!std::isfinite(x)) continue;
            x = rep[static_cast<std::size_t>(std::lower_bound(all.begin(), all.end(), x) -
                                             all.begin())];
        }
    }
}

/// The paired statistics of a Comparison or a ClaimTest: wins, ties and losses of A, the
/// Wilcoxon test of A - B, and A12 within each `key` (a problem) weighted by its pairs. Returns
/// the differences.
template <class Key, class Out>
std::vector<double> paired_test(const std::vector<double>& a, const std::vector<double>& b,
                                const std::vector<Key>& key, Out& out) {
    std::vector<double> diffs;
    std::map<Key, std::pair<std::vector<double>, std::vector<double>>> by_key;
    for (std::size_t i = 0; i < a.size(); ++i) {
        ++out.n_pairs;
        ++(a[i] < b[i] ? out.wins : a[i] > b[i] ? out.losses : out.ties);
        diffs.push_back(a[i] == b[i] ? 0.0 : a[i] - b[i]);  // both failed: a tie, not inf - inf
        by_key[key[i]].first.push_back(a[i]);
        by_key[key[i]].second.push_back(b[i]);
    }
    out.test = stats::wilcoxon_signed_rank(diffs);
    double weighted = 0.0;
    for (const auto& [k, v] : by_key)
        weighted += stats::a12_lower_is_better(v.first, v.second) * double(v.first.size());
    out.a12 = out.n_pairs ? weighted / double(out.n_pairs) : kNaN;
    out.magnitude = stats::a12_magnitude(out.n_pairs ? out.a12 : 0.5);
    if (out.n_pairs == 0) out.test.p = kNaN;  // nothing tested: outside the Holm family
    return diffs;
}

/// The comparisons of A and B on one map: one per kComparedMetrics entry. `a_runs`, `b_runs`:
/// (problem, seed) -> record index of each planner's runs on the map.
void compare_pair(const std::vector<RunRecord>& records,
                  const std::map<std::pair<std::size_t, std::uint64_t>, std::size_t>& a_runs,
                  const std::map<std::pair<std::size_t, std::uint64_t>, std::size_t>& b_runs,
                  Comparison base, std::vector<Comparison>& out) {
    for (const Metric metric : kComparedMetrics) {
        Comparison c = base;
        c.metric = metric;
        std::vector<double> values_a, values_b;
        std::vector<std::size_t> problem;
        for (const auto& [key, ia] : a_runs) {
            const auto it = b_runs.find(key);
            if (it == b_runs.end()) continue;
            values_a.push_back(compared_value(metric, records[ia]));
            values_b.push_back(compared_value(metric, records[it->second]));
            problem.push_back(key.first);
        }
        merge_close_values(values_a, values_b);
        c.median_diff = stats::median(paired_test(values_a, values_b, problem, c));
        c.p_holm = kNaN;
        out.push_back(std::move(c));
    }
}

/// (planner - baseline) / baseline in percent; equal values are 0 (two zero-turn paths).
double relative_pct(double a, double b) {
    if (a == b) return 0.0;
    if (b == 0.0) return a > 0.0 ? kInf : -kInf;
    return (a - b) / std::fabs(b) * 100.0;
}

/// One claim over `maps` (indices into the request's maps).
ClaimTest test_claim(const Request& req, const std::vector<RunRecord>& records,
                     const std::vector<double>& fitness, const ClaimSpec& claim, Metric metric,
                     const std::vector<std::size_t>& maps, std::string group) {
    ClaimTest t;
    t.group = std::move(group);
    t.maps = maps.size();
    // (map, problem, seed) -> record, per side.
    using Key = std::tuple<std::size_t, std::size_t, std::uint64_t>;
    std::map<Key, std::size_t> a_runs, b_runs;
    std::vector<bool> wanted(req.maps.size(), false);
    for (const std::size_t m : maps) wanted[m] = true;
    for (std::size_t i = 0; i < records.size(); ++i) {
        const auto& s = records[i].spec;
        if (s.map >= wanted.size() || !wanted[s.map]) continue;
        if (s.planner == claim.planner) a_runs[{s.map, s.problem, s.seed}] = i;
        if (s.planner == claim.baseline) b_runs[{s.map, s.problem, s.seed}] = i;
    }
    std::vector<double> va, vb;
    std::vector<std::pair<std::size_t, std::size_t>> cell;  // (map, problem) of each pair
    for (const auto& [key, ia] : a_runs) {
        const auto it = b_runs.find(key);
        if (it == b_runs.end()) continue;
        const double x = compared_value(metric, records[ia], fitness[ia]);
        const double y = compared_value(metric, records[it->second], fitness[it->second]);
        if (std::isnan(x) || std::isnan(y)) continue;
        va.push_back(x);
        vb.push_back(y);
        cell.emplace_back(std::get<0>(key), std::get<1>(key));
        t.planner_solved += run_solved(records[ia]);
        t.baseline_solved += run_solved(records[it->second]);
    }
    merge_close_values(va, vb);
    paired_test(va, vb, cell, t);
    std::vector<double> effects;
    for (std::size_t i = 0; i < va.size(); ++i) {
        if (std::isfinite(va[i]) && std::isfinite(vb[i]))
            effects.push_back(relative_pct(va[i], vb[i]));
    }
    t.n_effect = effects.size();
    if (!effects.empty()) {
        t.effect_pct = stats::median(effects);
        t.effect_ci = stats::bootstrap_median_interval(effects);
    }
    return t;
}

/// Request::claims over every map and per group, Holm-corrected within each family.
std::vector<ClaimResult> test_claims(const Request& req, const std::vector<RunRecord>& records,
                                     const std::vector<double>& fitness) {
    std::vector<ClaimResult> out;
    std::vector<std::string> groups;
    std::vector<std::vector<std::size_t>> group_maps;
    std::vector<std::size_t> all;
    for (std::size_t m = 0; m < req.maps.size(); ++m) {
        all.push_back(m);
        const std::string& g = req.maps[m].group.empty() ? req.maps[m].label : req.maps[m].group;
        const auto it = std::find(groups.begin(), groups.end(), g);
        if (it == groups.end()) {
            groups.push_back(g);
            group_maps.push_back({m});
        } else {
            group_maps[static_cast<std::size_t>(it - groups.begin())].push_back(m);
        }
    }
    for (std::size_t c = 0; c < req.claims.size(); ++c) {
        const ClaimSpec& spec = req.claims[c];
        ClaimResult r;
        r.claim = c;
        for (const Metric m : kClaimMetrics) {
            if (spec.metric == metric_key(m)) r.metric = m;
        }
        r.pooled = test_claim(req, records, fitness, spec, r.metric, all, "");
        for (std::size_t g = 0; g < groups.size(); ++g)
            r.groups.push_back(
                test_claim(req, records, fitness, spec, r.metric, group_maps[g], groups[g]));
        out.push_back(std::move(r));
    }
    // Holm: the pooled tests are one family, the group tests another.
    std::vector<double> p;
    for (const auto& r : out) p.push_back(r.pooled.test.p);
    auto adjusted = stats::holm_adjust(p);
    for (std::size_t i = 0; i < out.size(); ++i) out[i].pooled.p_holm = adjusted[i];
    p.clear();
    for (const auto& r : out) {
        for (const auto& g : r.groups) p.push_back(g.test.p);
    }
    adjusted = stats::holm_adjust(p);
    std::size_t k = 0;
    for (auto& r : out) {
        bool some_for = false, some_against = false;
        for (auto& g : r.groups) {
            g.p_holm = adjusted[k++];
            some_for = some_for || g.verdict() > 0;
            some_against = some_against || g.verdict() < 0;
        }
        const int v = r.pooled.verdict();
        r.verdict = some_for && some_against ? "mixed"
                    : v > 0                  ? "supported"
                    : v < 0                  ? "reversed"
                                             : "not supported";
    }
    return out;
}

/// Summary::trade_offs: per planner entry, its configurations' means over the runs every one
/// of them solved (TradeOff).
std::vector<TradeOff> trade_offs(const Request& req, const std::vector<RunRecord>& records) {
    std::vector<TradeOff> out;
    const bool weighed =
        std::any_of(req.planners.begin(), req.planners.end(),
                    [](const PlannerConfig& c) { return c.cost_travel_multiplier > 0.0; });
    if (!weighed) return out;
    const bool map_units = std::all_of(req.maps.begin(), req.maps.end(), [](const MapSpec& m) {
        return m.map && m.map->frame_given;
    });
    using Key = std::tuple<std::size_t, std::size_t, std::uint64_t>;  // map, problem, seed
    for (std::size_t p = 0; p < req.planners.size(); ++p) {
        const std::string& entry = req.planners[p].entry_label;
        const auto seen = std::find_if(out.begin(), out.end(),
                                       [&entry](const TradeOff& t) { return t.entry == entry; });
        if (seen != out.end()) continue;
        TradeOff t;
        t.entry = entry;
        t.planner = req.planners[p].planner;
        t.map_units = map_units;
        for (std::size_t q = p; q < req.planners.size(); ++q) {
            if (req.planners[q].entry_label != entry) continue;
            TradeOffPoint point;
            point.planner = q;
            point.cost_travel_multiplier = req.planners[q].cost_travel_multiplier;
            t.points.push_back(point);
        }
        std::stable_sort(t.points.begin(), t.points.end(), [](const auto& a, const auto& b) {
            return a.cost_travel_multiplier < b.cost_travel_multiplier;
        });
        // Each configuration's runs by key; the paired keys: solved by every configuration that
        // ran (a refused one has no runs to pair).
        std::vector<std::map<Key, std::size_t>> solved(t.points.size());
        for (std::size_t i = 0; i < records.size(); ++i) {
            const RunRecord& r = records[i];
            for (std::size_t k = 0; k < t.points.size(); ++k) {
                TradeOffPoint& point = t.points[k];
                if (r.spec.planner != point.planner) continue;
                ++point.runs;
                if (!r.error.empty() && point.errors++ == 0) point.error = r.error;
                if (run_solved(r)) {
                    ++point.solved;
                    solved[k][{r.spec.map, r.spec.problem, r.spec.seed}] = i;
                }
            }
        }
        std::vector<Key> paired;
        bool first = true;
        for (std::size_t k = 0; k < t.points.size(); ++k) {
            if (t.points[k].errors == t.points[k].runs && t.points[k].runs > 0) continue;
            if (first) {
                for (const auto& [key, i] : solved[k]) paired.push_back(key);
                first = false;
                continue;
            }
            std::vector<Key> kept;
            for (const Key& key : paired) {
                if (solved[k].count(key)) kept.push_back(key);
            }
            paired = std::move(kept);
        }
        t.paired = paired.size();
        for (std::size_t k = 0; k < t.points.size(); ++k) {
            TradeOffPoint& point = t.points[k];
            if (solved[k].empty() || paired.empty()) continue;
            double length = 0.0, min_c = 0.0, mean_c = 0.0, cost = 0.0;
            std::size_t with_cost = 0;
            for (const Key& key : paired) {
                const RunRecord& r = records[solved[k].at(key)];
                const MapSpec& map = req.maps[std::get<0>(key)];
                const double unit = map_units ? map.map->frame.resolution : 1.0;
                const PathMetrics& m = *r.report.metrics;
                length += m.length * unit;
                min_c += m.min_clearance.value_or(kNaN) * unit;
                mean_c += m.mean_clearance.value_or(kNaN) * unit;
                if (!map.map->costs.empty()) {
                    cost += path_cost(std::span<const Cell>(r.report.result.path), map.map->costs,
                                      1.0) *
                            unit;
                    ++with_cost;
                }
            }
            const double n = static_cast<double>(paired.size());
            point.length = length / n;
            point.min_clearance = min_c / n;
            point.mean_clearance = mean_c / n;
            if (with_cost == paired.size()) point.cost_at_w1 = cost / n;
        }
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace

const char* metric_key(Metric m) {
    switch (m) {
        case Metric::Length:
            return "length";
        case Metric::InflectionPoints:
            return "inflection_points";
        case Metric::TurnDeg:
            return "turn_deg";
        case Metric::SmoothedLength:
            return "smoothed_length";
        case Metric::SmoothedInflectionPoints:
            return "smoothed_inflection_points";
        case Metric::SmoothedTurnDeg:
            return "smoothed_turn_deg";
        case Metric::MinClearance:
            return "min_clearance";
        case Metric::RuntimeMs:
            return "runtime_ms";
        case Metric::RuntimeMsCold:
            return "runtime_ms_cold";
        case Metric::ConvergenceIter:
            return "convergence_iteration";
        case Metric::Fitness:
            return "fitness";
        case Metric::LengthOverOptimal:
            return "length_over_optimal";
        case Metric::MeanClearance:
            return "mean_clearance";
        case Metric::PathCost:
            return "path_cost";
    }
    return "?";
}

bool is_quality_metric(Metric m) {
    switch (m) {
        case Metric::Length:
        case Metric::InflectionPoints:
        case Metric::TurnDeg:
        case Metric::SmoothedLength:
        case Metric::Fitness:
        case Metric::LengthOverOptimal:
            return true;
        default:
            return false;
    }
}

int ClaimTest::verdict() const {
    if (n_pairs == 0 || !(p_holm < kComparisonAlpha)) return 0;
    if (a12 > 0.5) return 1;
    if (a12 < 0.5) return -1;
    return 0;
}

int Comparison::verdict() const {
    if (n_pairs == 0 || !(p_holm < kComparisonAlpha)) return 0;
    if (a12 > 0.5) return 1;
    if (a12 < 0.5) return -1;
    return 0;
}

Stat make_stat(const std::vector<double>& values) {
    const BoxStats b = box_stats(values);
    Stat s;
    s.n = b.n;
    if (b.n == 0) {
        s.median = s.q1 = s.q3 = s.min = s.max = s.mean = kNaN;
        return s;
    }
    s.median = b.median;
    s.q1 = b.q1;
    s.q3 = b.q3;
    s.min = b.min;
    s.max = b.max;
    s.mean = b.mean;
    return s;
}

double improvement_pct(double ref, double other) {
    if (!std::isfinite(ref) || !std::isfinite(other) || other == 0.0) return kNaN;
    return (other - ref) / other * 100.0;
}

const GroupSummary* Summary::find(std::size_t planner, std::size_t map) const {
    for (const auto& g : groups) {
        if (g.planner == planner && g.map == map) return &g;
    }
    return nullptr;
}

std::string Summary::interrupted_note() const {
    if (complete()) return "";
    return "interrupted: " + std::to_string(completed_runs) + " of " +
           std::to_string(planned_runs) + " runs";
}

Convergence convergence(const std::vector<RunRecord>& records, std::size_t planner, std::size_t map,
                        std::optional<std::size_t> problem) {
    // Each run's shortest length so far per iteration, +inf before its first path.
    std::vector<std::vector<double>> per_run;
    std::vector<double> without_trace;  // runs without a trace: their result throughout
    std::size_t longest = 0;
    for (const auto& r : records) {
        if (r.spec.planner != planner || r.spec.map != map) continue;
        if (problem && r.spec.problem != *problem) continue;
        if (r.report.result.trace.empty()) {
            without_trace.push_back(run_solved(r) ? r.report.metrics->length : kInf);
            continue;
        }
        std::vector<double> curve;
        double best = kInf;
        for (const auto& t : r.report.result.trace) {
            if (t.best_length && *t.best_length < best) best = *t.best_length;
            curve.push_back(best);
        }
        longest = std::max(longest, curve.size());
        per_run.push_back(std::move(curve));
    }
    Convergence c;
    c.runs = per_run.size() + without_trace.size();
    for (std::size_t k = 0; k < longest; ++k) {
        std::vector<double> values = without_trace;
        for (const auto& run : per_run) {
            // A run that stopped early (stagnation, time budget) keeps its final best.
            values.push_back(k < run.size() ? run[k] : run.back());
        }
        c.iteration.push_back(k + 1);
        c.median_best_length.push_back(stats::median(values));
        c.solved.push_back(static_cast<std::size_t>(
            std::count_if(values.begin(), values.end(), [](double v) { return v < kInf; })));
    }
    return c;
}

Summary summarise(const Request& request, const std::vector<RunRecord>& records) {
    Summary sum;
    sum.completed_runs = records.size();
    std::size_t problems = 0;
    for (const auto& m : request.maps) problems += m.problems.size();
    sum.planned_runs = request.planners.size() * problems * request.seeds.size();
    // Eq. 22 bounds per (map, problem) over every solved run of every planner.
    std::map<std::pair<std::size_t, std::size_t>, aco::FitnessBounds> bounds;
    for (const auto& r : records) {
        if (r.report.result.solved() && r.report.metrics) {
            bounds[{r.spec.map, r.spec.problem}].add(r.report.metrics->length,
                                                     r.report.metrics->turn_deg);
        }
    }
    sum.fitness.assign(records.size(), kNaN);
    for (std::size_t i = 0; i < records.size(); ++i) {
        const auto& r = records[i];
        if (!r.report.result.solved() || !r.report.metrics) continue;
        sum.fitness[i] =
            aco::paper_fitness(true, r.report.metrics->length, r.report.metrics->turn_deg,
                               bounds[{r.spec.map, r.spec.problem}], request.weights);
    }
    for (std::size_t p = 0; p < request.planners.size(); ++p) {
        for (std::size_t m = 0; m < request.maps.size(); ++m) {
            GroupSummary g;
            g.planner = p;
            g.map = m;
            std::vector<double> values[kMetricCount];
            std::vector<double> all_values[kMetricCount];  // quality metrics, failed = +inf
            for (std::size_t i = 0; i < records.size(); ++i) {
                const auto& r = records[i];
                if (r.spec.planner != p || r.spec.map != m) continue;
                ++g.runs;
                if (r.report.result.solved()) ++g.solved;
                if (!r.error.empty() && g.errors++ == 0) g.error = r.error;
                const auto& opt = request.maps[m].problems[r.spec.problem].optimal_length;
                const bool has_opt = opt && *opt > 0;
                for (int k = 0; k < kMetricCount; ++k) {
                    const auto metric = static_cast<Metric>(k);
                    double v = metric_value(metric, r, sum.fitness[i]);
                    if (metric == Metric::LengthOverOptimal) {
                        v = has_opt && r.report.metrics && r.report.result.solved()
                                ? r.report.metrics->length / *opt
                                : kNaN;
                    }
                    if (std::isfinite(v)) values[k].push_back(v);
                    if (!is_quality_metric(metric)) continue;
                    // Over all runs: a failed run is +inf where the metric applies to it.
                    if (run_solved(r)) {
                        if (std::isfinite(v)) all_values[k].push_back(v);
                    } else if (!(metric == Metric::LengthOverOptimal && !has_opt) &&
                               !(metric == Metric::SmoothedLength &&
                                 request.smoothing == SmoothMode::None)) {
                        all_values[k].push_back(kInf);
                    }
                }
            }
            g.success_ci = stats::wilson_interval(g.solved, g.runs);
            for (int k = 0; k < kMetricCount; ++k) {
                g.stats[k] = make_stat(values[k]);
                if (!is_quality_metric(static_cast<Metric>(k))) continue;
                g.median_ci[k] = stats::bootstrap_median_interval(values[k]);
                AllRunsMedian& all = g.all_runs[k];
                all.n = all_values[k].size();
                all.failed = static_cast<std::size_t>(
                    std::count(all_values[k].begin(), all_values[k].end(), kInf));
                all.median = stats::median(all_values[k]);
                all.ci = stats::bootstrap_median_interval(all_values[k]);
            }
            // The best run: shortest raw path, then fewest inflection points, then lowest seed.
            for (std::size_t i = 0; i < records.size(); ++i) {
                const auto& r = records[i];
                if (r.spec.planner != p || r.spec.map != m) continue;
                if (!r.report.result.solved() || !r.report.metrics) continue;
                const auto key = std::make_tuple(r.report.metrics->length,
                                                 r.report.metrics->inflection_points, r.spec.seed);
                if (!g.best_run || key < std::make_tuple(g.best_length, g.best_inflection_points,
                                                         records[*g.best_run].spec.seed)) {
                    g.best_run = i;
                    g.best_length = r.report.metrics->length;
                    g.best_inflection_points = r.report.metrics->inflection_points;
                }
            }
            if (request.planners[p].iterative) g.convergence = convergence(records, p, m);
            sum.groups.push_back(std::move(g));
        }
    }
    // Pairwise comparisons, paired by (problem, seed) on each map.
    const auto pairs = compared_pairs(request, &sum.comparisons_note);
    using RunIndex = std::map<std::pair<std::size_t, std::uint64_t>, std::size_t>;
    for (std::size_t m = 0; m < request.maps.size() && !pairs.empty(); ++m) {
        std::vector<RunIndex> runs(request.planners.size());
        for (std::size_t i = 0; i < records.size(); ++i) {
            const auto& r = records[i];
            if (r.spec.map == m) runs[r.spec.planner][{r.spec.problem, r.spec.seed}] = i;
        }
        for (const auto& [a, b] : pairs) {
            Comparison base;
            base.map = m;
            base.planner_a = a;
            base.planner_b = b;
            compare_pair(records, runs[a], runs[b], base, sum.comparisons);
        }
    }
    // Holm within each metric's family: all its comparisons in this summary (every map and
    // pair) that had pairs to test.
    for (const Metric metric : kComparedMetrics) {
        std::vector<double> p;
        std::vector<std::size_t> index;
        for (std::size_t i = 0; i < sum.comparisons.size(); ++i) {
            if (sum.comparisons[i].metric != metric) continue;
            p.push_back(sum.comparisons[i].test.p);
            index.push_back(i);
        }
        const auto adjusted = stats::holm_adjust(p);
        for (std::size_t j = 0; j < index.size(); ++j) {
            sum.comparisons[index[j]].p_holm = adjusted[j];
        }
    }
    for (const auto& [a, b] : pairs) {
        for (const Metric metric : kComparedMetrics) {
            ComparisonTotal t;
            t.planner_a = a;
            t.planner_b = b;
            t.metric = metric;
            for (const auto& c : sum.comparisons) {
                if (c.planner_a != a || c.planner_b != b || c.metric != metric || !c.n_pairs) {
                    continue;
                }
                ++t.maps;
                const int v = c.verdict();
                ++(v > 0 ? t.better : v < 0 ? t.worse : t.neither);
            }
            sum.comparison_totals.push_back(t);
        }
    }
    sum.claims = test_claims(request, records, sum.fitness);
    sum.trade_offs = trade_offs(request, records);
    return sum;
}

std::optional<std::size_t> representative_run(const Request& request,
                                              const std::vector<RunRecord>& records,
                                              std::size_t planner, std::size_t map,
                                              std::size_t problem) {
    std::vector<std::tuple<double, int, std::uint64_t, std::size_t>> solved;
    for (std::size_t i = 0; i < records.size(); ++i) {
        const auto& r = records[i];
        if (r.spec.planner != planner || r.spec.map != map || r.spec.problem != problem) continue;
        if (!r.report.result.solved() || !r.report.metrics) continue;
        solved.emplace_back(r.report.metrics->length, r.report.metrics->inflection_points,
                            r.spec.seed, i);
    }
    if (solved.empty()) return std::nullopt;
    std::sort(solved.begin(), solved.end());
    const std::size_t k = request.outputs.picture_run == "median" ? (solved.size() - 1) / 2 : 0;
    return std::get<3>(solved[k]);
}

}  // namespace saco::experiment
