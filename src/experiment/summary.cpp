#include "saco/experiment/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <ostream>
#include <tuple>

#include "saco/core/format.hpp"
#include "saco/io/json.hpp"
#include "saco/io/plot.hpp"
#include "saco/io/version.hpp"

namespace saco::experiment {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool run_solved(const RunRecord& r) { return r.report.result.solved() && r.report.metrics; }

/// A compared metric's value of one run: a failed run is +inf on the path metrics (worse than
/// any path), its own runtime on runtime.
double compared_value(Metric m, const RunRecord& r) {
    switch (m) {
        case Metric::Length:
            return run_solved(r) ? r.report.metrics->length : kInf;
        case Metric::InflectionPoints:
            return run_solved(r) ? double(r.report.metrics->inflection_points) : kInf;
        case Metric::RuntimeMs:
            return r.report.result.stats.runtime_ms;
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
    }
    return kNaN;
}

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

std::string fmt(double v, int decimals) {
    if (!std::isfinite(v)) return "–";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

/// "median [q1, q3]".
std::string fmt_spread(const Stat& s, int decimals) {
    if (s.n == 0) return "–";
    if (s.n == 1 || s.q1 == s.q3) return fmt(s.median, decimals);
    return fmt(s.median, decimals) + " [" + fmt(s.q1, decimals) + ", " + fmt(s.q3, decimals) + "]";
}

/// "median (low–high)" for a median and its interval; "–" when there is no median (none of the
/// runs counted, or a median over all runs that is +inf: half or more failed); an infinite
/// upper bound is "∞".
std::string fmt_ci(double median, const stats::Interval& ci, int decimals) {
    if (!std::isfinite(median)) return "–";
    const std::string hi = std::isinf(ci.high) ? std::string("∞") : fmt(ci.high, decimals);
    if (!std::isfinite(ci.low) || std::isnan(ci.high)) return fmt(median, decimals);
    return fmt(median, decimals) + " (" + fmt(ci.low, decimals) + "–" + hi + ")";
}

/// "0.76–0.99": the Wilson interval of a group's success rate.
std::string fmt_success_ci(const GroupSummary& g) {
    return fmt(g.success_ci.low, 2) + "–" + fmt(g.success_ci.high, 2);
}

/// A p-value: 4 significant digits, "< 1e-4" below that.
std::string fmt_p(double p) {
    if (!std::isfinite(p)) return "–";
    if (p < 1e-4) return "< 1e-4";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.4g", p);
    return buf;
}

/// A difference that may be infinite (a failed run against a solved one).
std::string fmt_diff(double v, int decimals) {
    if (std::isinf(v)) return v > 0 ? "+∞" : "-∞";
    if (!std::isfinite(v)) return "–";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%+.*f", decimals, v);
    return buf;
}

std::string fmt_pct(double v) {
    if (!std::isfinite(v)) return "–";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.1f%%", v);
    return buf;
}

/// Three significant digits, for runtimes that range from microseconds to seconds.
std::string fmt_sig(double v) {
    if (!std::isfinite(v)) return "–";
    char buf[64];
    if (std::fabs(v) >= 100) {
        saco::format_c(buf, sizeof buf, "%.0f", v);
    } else {
        saco::format_c(buf, sizeof buf, "%.3g", v);
    }
    return buf;
}

std::string fmt_spread_sig(const Stat& s) {
    if (s.n == 0) return "–";
    if (s.n == 1 || s.q1 == s.q3) return fmt_sig(s.median);
    return fmt_sig(s.median) + " [" + fmt_sig(s.q1) + ", " + fmt_sig(s.q3) + "]";
}

/// A runtime improvement: a percentage, or "N x slower" once the reference is over twice as slow.
std::string fmt_speed(double ref, double other) {
    const double pct = improvement_pct(ref, other);
    if (std::isfinite(pct) && pct < -100.0 && other > 0) {
        char buf[64];
        saco::format_c(buf, sizeof buf, "%s× slower", fmt_sig(ref / other).c_str());
        return buf;
    }
    return fmt_pct(pct);
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

/// Text in a Markdown line outside a table (a heading, a sentence): a line break or another
/// control character is one space, so a label cannot end the line it is on.
std::string md_text(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        out += c < 0x20 || c == 0x7f ? ' ' : ch;
    }
    return out;
}

/// Text in a Markdown table cell: as md_text, and '|' escaped as GFM's `\|`, so a label
/// cannot split its cell or end its row.
std::string md_cell(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    for (const char ch : md_text(s)) {
        if (ch == '|') out += '\\';
        out += ch;
    }
    return out;
}

std::string csv_number(double v) {
    if (!std::isfinite(v)) return "";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.10g", v);
    return buf;
}

/// As csv_number, but +inf (a median or bound that is a failed run) is written "inf", which
/// R's read.csv and pandas read as infinity.
std::string csv_number_inf(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return csv_number(v);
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
        std::vector<double> diffs;
        // Per problem, the two planners' values of the paired runs, for the within-problem A12.
        std::map<std::size_t, std::pair<std::vector<double>, std::vector<double>>> by_problem;
        for (std::size_t i = 0; i < values_a.size(); ++i) {
            const double va = values_a[i], vb = values_b[i];
            ++c.n_pairs;
            if (va < vb) {
                ++c.wins;
            } else if (va > vb) {
                ++c.losses;
            } else {
                ++c.ties;
            }
            diffs.push_back(va == vb ? 0.0 : va - vb);  // both failed: a tie, not inf - inf
            by_problem[problem[i]].first.push_back(va);
            by_problem[problem[i]].second.push_back(vb);
        }
        c.median_diff = stats::median(diffs);
        c.test = stats::wilcoxon_signed_rank(diffs);
        double weighted = 0.0;
        for (const auto& [prob, v] : by_problem) {
            weighted += stats::a12_lower_is_better(v.first, v.second) * double(v.first.size());
        }
        c.a12 = c.n_pairs ? weighted / double(c.n_pairs) : kNaN;
        c.magnitude = stats::a12_magnitude(c.n_pairs ? c.a12 : 0.5);
        if (c.n_pairs == 0) c.test.p = kNaN;  // nothing tested: outside the Holm family
        c.p_holm = kNaN;
        out.push_back(std::move(c));
    }
}

const PublishedRow* published_row(const Request& req, const std::string& map,
                                  const std::string& label, std::string* source = nullptr) {
    for (const auto& pub : req.published) {
        if (!pub.map.empty() && pub.map != map) continue;
        for (const auto& row : pub.rows) {
            if (row.label == label) {
                if (source) *source = pub.source;
                return &row;
            }
        }
    }
    return nullptr;
}

/// Group order of a map's table: request order, or sorted as the request asks.
std::vector<const GroupSummary*> table_rows(const Request& req, const Summary& sum,
                                            std::size_t map) {
    std::vector<const GroupSummary*> rows;
    for (const auto& g : sum.groups) {
        if (g.map == map) rows.push_back(&g);
    }
    if (req.sort_by == "fitness") {
        // As the paper's Table 1: by mean fitness, worst first, best last.
        std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) {
            const double fa = (*a)[Metric::Fitness].mean, fb = (*b)[Metric::Fitness].mean;
            return (std::isnan(fa) ? 1e300 : fa) > (std::isnan(fb) ? 1e300 : fb);
        });
    } else if (req.sort_by == "length") {
        std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) {
            const double la = (*a)[Metric::Length].median, lb = (*b)[Metric::Length].median;
            return (std::isnan(la) ? 1e300 : la) < (std::isnan(lb) ? 1e300 : lb);
        });
    }
    return rows;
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
        groups.push_back(std::move(j));
    }
    doc["groups"] = std::move(groups);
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
           "losses say which)"}}}};
    for (int k = 0; k < kMetricCount; ++k) {
        if (is_quality_metric(static_cast<Metric>(k))) {
            doc["statistics"]["quality_metrics"].push_back(metric_key(static_cast<Metric>(k)));
        }
    }
    return doc;
}

namespace {

const char* compared_name(Metric m) {
    switch (m) {
        case Metric::Length:
            return "length";
        case Metric::InflectionPoints:
            return "inflection points";
        case Metric::RuntimeMs:
            return "runtime (ms)";
        default:
            return metric_key(m);
    }
}

/// The medians of the quality metrics with their bootstrap intervals: over the solved runs and
/// over all runs (failed = +inf), one row each, or one row when every run solved.
void write_median_intervals(const Request& req, const std::vector<const GroupSummary*>& rows,
                            bool any_opt, std::ostream& out) {
    struct Column {
        Metric metric;
        const char* title;
        int decimals;
    };
    std::vector<Column> cols = {{Metric::Length, "shortest path", 2},
                                {Metric::InflectionPoints, "inflection points", 1},
                                {Metric::TurnDeg, "turning (deg)", 0},
                                {Metric::Fitness, "fitness", 3}};
    if (req.smoothing != SmoothMode::None)
        cols.push_back({Metric::SmoothedLength, "smoothed length", 2});
    if (any_opt) cols.push_back({Metric::LengthOverOptimal, "length / optimal", 3});
    out << "Medians with bootstrap 95% intervals:\n\n| planner | runs |";
    for (const auto& c : cols) out << " " << c.title << " |";
    out << "\n|---|---|";
    for (std::size_t i = 0; i < cols.size(); ++i) out << "---|";
    out << "\n";
    for (const auto* g : rows) {
        const std::string label = md_cell(req.planners[g->planner].label);
        if (g->solved < g->runs) {
            out << "| " << label << " | solved " << g->solved << " |";
            for (const auto& c : cols) {
                const int k = static_cast<int>(c.metric);
                out << " " << fmt_ci(g->stats[k].median, g->median_ci[k], c.decimals) << " |";
            }
            out << "\n";
        }
        out << "| " << label << " | all " << g->runs;
        if (g->solved < g->runs) {
            out << ", " << g->runs - g->solved << " failed = +inf |";
        } else {
            out << " (none failed) |";
        }
        for (const auto& c : cols) {
            const AllRunsMedian& a = g->all_runs[static_cast<int>(c.metric)];
            out << " " << fmt_ci(a.median, a.ci, c.decimals) << " |";
        }
        out << "\n";
    }
    out << "\n*solved*: the median over the solved runs only (as above). *all*: the median over "
           "all runs, a failed run counted as worse than every solved run (+inf), so failures "
           "weigh instead of vanishing; – when half or more of the runs failed (the median run "
           "is a failure), ∞ as the upper bound when 2.5% or more of the resampled medians are "
           "failures. One *all* row when every run solved (the two medians are then equal)"
        << (any_opt ? "; length / optimal counts only the problems with an optimal length" : "")
        << ". Intervals: percentile bootstrap of the median, " << stats::kBootstrapResamples
        << " resamples from a fixed seed (the same runs give the same interval); coarse below "
           "about 10 runs, and a single point for a deterministic planner on one problem.\n\n";
}

/// The pairwise comparisons of one map.
void write_comparisons(const Request& req, const Summary& sum, std::size_t map, std::ostream& out) {
    std::size_t family[kMetricCount] = {};
    bool any = false;
    for (const auto& c : sum.comparisons) {
        if (c.n_pairs) ++family[static_cast<int>(c.metric)];
        any = any || c.map == map;
    }
    if (!any) return;
    out << "Pairwise comparisons (runs paired by problem and seed; A − B, lower is better):\n\n"
        << "| A vs B | metric | pairs | A wins / ties / losses | median A − B | A12 (A better) | "
           "p | p (Holm) | better |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : sum.comparisons) {
        if (c.map != map) continue;
        const std::string a = md_cell(req.planners[c.planner_a].label);
        const std::string b = md_cell(req.planners[c.planner_b].label);
        std::string diff;
        if (c.metric == Metric::RuntimeMs && std::isfinite(c.median_diff)) {
            char buf[64];
            saco::format_c(buf, sizeof buf, "%+.3g", c.median_diff);
            diff = buf;
        } else {
            diff = fmt_diff(c.median_diff, c.metric == Metric::Length ? 2 : 1);
        }
        const int v = c.verdict();
        out << "| " << a << " vs " << b << " | " << compared_name(c.metric) << " | " << c.n_pairs
            << " | " << c.wins << " / " << c.ties << " / " << c.losses << " | " << diff << " | "
            << (c.n_pairs ? fmt(c.a12, 2) + " " + stats::to_string(c.magnitude) : std::string("–"))
            << " | " << fmt_p(c.test.p) << " | " << fmt_p(c.p_holm) << " | "
            << (v > 0   ? a
                : v < 0 ? b
                        : std::string("–"))
            << " |\n";
    }
    out << "\nWilcoxon signed-rank test on the paired differences, two-sided: zero differences "
           "(ties) dropped, midranks for tied magnitudes; exact p up to "
        << stats::kWilcoxonExactMax
        << " non-zero pairs, else the normal approximation with tie and continuity correction. "
           "A failed run counts as +inf on length and inflection points (worse than any path; "
           "two failed runs tie, so a pair with one failure is a loss for the failed side); "
           "runtime is every run's. *p (Holm)*: Holm's step-down correction over the family of "
           "all comparisons of the same metric in this summary, every map and pair (length "
        << family[static_cast<int>(Metric::Length)] << ", inflection points "
        << family[static_cast<int>(Metric::InflectionPoints)] << ", runtime "
        << family[static_cast<int>(Metric::RuntimeMs)]
        << " tests). *A12*: Vargha-Delaney probability that A's run is better than B's (ties "
           "1/2), within each problem and averaged over them; by max(A12, 1 − A12) small from "
           "0.56, medium from 0.64, large from 0.71, else negligible. *better*: p (Holm) < "
        << fmt(kComparisonAlpha, 2) << " and A12 on that planner's side.\n\n";
}

/// Over all maps: on how many maps each planner of a pair was significantly better.
void write_comparison_totals(const Request& req, const Summary& sum, std::ostream& out) {
    if (!sum.comparisons_note.empty()) {
        out << "Pairwise comparisons: " << sum.comparisons_note << ".\n\n";
        return;
    }
    if (req.maps.size() < 2 || sum.comparison_totals.empty()) return;
    out << "### Pairwise comparisons across maps\n\n"
        << "| A vs B | metric | maps | A better | A worse | neither |\n"
        << "|---|---|---|---|---|---|\n";
    for (const auto& t : sum.comparison_totals) {
        out << "| " << md_cell(req.planners[t.planner_a].label) << " vs "
            << md_cell(req.planners[t.planner_b].label) << " | " << compared_name(t.metric) << " | "
            << t.maps << " | " << t.better << " | " << t.worse << " | " << t.neither << " |\n";
    }
    out << "\nMaps on which A is significantly better (worse) than B: Holm-adjusted p < "
        << fmt(kComparisonAlpha, 2)
        << " and A12 in A's (B's) favour, as in each map's pairwise comparisons; *maps* counts "
           "the maps with at least one pair of runs.\n\n";
}

}  // namespace

void write_summary_markdown(const Request& req, const Summary& sum, std::ostream& out) {
    out << "## " << md_text(req.name) << "\n\n";
    if (!sum.complete()) {
        out << "**Interrupted: " << sum.completed_runs << " of " << sum.planned_runs
            << " runs completed.** The tables cover only those; `saco bench --resume DIR` runs "
               "the rest.\n\n";
    }
    if (!req.description.empty()) out << req.description << "\n\n";
    out << req.seeds.size() << " seed" << (req.seeds.size() == 1 ? "" : "s") << " per planner and "
        << "problem; smoothing `" << to_string(req.smoothing)
        << "`. Cells are median [first quartile, third quartile] over the solved runs (runtime: "
           "over all runs); *min* is the shortest path of all runs. Lengths in cells (raw grid "
           "path, Eq. 7), turning in degrees (Eq. 9). Fitness: Eq. 23 with w_L = "
        << fmt(req.weights.w_length, 2) << ", w_theta = " << fmt(req.weights.w_turn, 2)
        << ", normalised over all solved runs of every planner on the same problem (lower is "
           "better).\n\n";
    for (std::size_t m = 0; m < req.maps.size(); ++m) {
        const MapSpec& map = req.maps[m];
        out << "### Map `" << md_text(map.label) << "` (" << map.map->grid.width() << "x"
            << map.map->grid.height() << ", `" << md_text(map.file) << "`";
        if (map.map->inflate > 0) out << ", inflated by " << map.map->inflate;
        out << "), " << map.problems.size() << " problem" << (map.problems.size() == 1 ? "" : "s");
        if (map.problems.size() == 1) {
            const auto& p = map.problems[0];
            out << ": (" << p.start.x << "," << p.start.y << ") to (" << p.goal.x << "," << p.goal.y
                << ")";
        }
        out << "\n\n";
        const auto rows = table_rows(req, sum, m);
        bool any_opt = false;
        for (const auto* g : rows) any_opt = any_opt || (*g)[Metric::LengthOverOptimal].n > 0;
        out << "| planner | solved | solved 95% CI | shortest path | min | inflection points | "
               "turning (deg) | "
               "runtime (ms) | iterations | fitness |";
        if (any_opt) out << " length / optimal |";
        out << "\n|---|---|---|---|---|---|---|---|---|---|";
        if (any_opt) out << "---|";
        out << "\n";
        for (const auto* g : rows) {
            const PlannerConfig& cfg = req.planners[g->planner];
            out << "| " << md_cell(cfg.label) << " | " << g->solved << "/" << g->runs << " | "
                << fmt_success_ci(*g) << " | " << fmt_spread((*g)[Metric::Length], 2) << " | "
                << fmt((*g)[Metric::Length].min, 2) << " | "
                << fmt_spread((*g)[Metric::InflectionPoints], 1) << " | "
                << fmt_spread((*g)[Metric::TurnDeg], 0) << " | "
                << fmt_spread_sig((*g)[Metric::RuntimeMs]) << " | "
                << (cfg.iterative ? fmt_spread((*g)[Metric::ConvergenceIter], 0) : "–") << " | "
                << fmt_spread((*g)[Metric::Fitness], 3) << " |";
            if (any_opt) out << " " << fmt_spread((*g)[Metric::LengthOverOptimal], 3) << " |";
            out << "\n";
        }
        out << "\n*solved*: runs that found a path, of all runs; *solved 95% CI*: the Wilson score "
               "interval of the success rate. The path columns (shortest path, min, inflection "
               "points, "
               "turning, iterations, fitness"
            << (any_opt ? ", length / optimal" : "")
            << ") are over the solved runs only: a failed run has no path to measure (the "
               "medians over all runs below count it); runtime is over all runs, solved or "
               "not.\n\n";
        if (req.smoothing != SmoothMode::None) {
            out << "After smoothing (`" << to_string(req.smoothing) << "`):\n\n"
                << "| planner | length | inflection points | turning (deg) | min clearance |\n"
                << "|---|---|---|---|---|\n";
            for (const auto* g : rows) {
                out << "| " << md_cell(req.planners[g->planner].label) << " | "
                    << fmt_spread((*g)[Metric::SmoothedLength], 2) << " | "
                    << fmt_spread((*g)[Metric::SmoothedInflectionPoints], 1) << " | "
                    << fmt_spread((*g)[Metric::SmoothedTurnDeg], 0) << " | "
                    << fmt_spread((*g)[Metric::MinClearance], 2) << " |\n";
            }
            out << "\nOver the solved runs only, as above.\n\n";
        }
        write_median_intervals(req, rows, any_opt, out);
        // Published figures beside saco's.
        bool any_pub = false;
        std::string source;
        for (const auto* g : rows) {
            any_pub =
                any_pub || published_row(req, map.label, req.planners[g->planner].label, &source);
        }
        if (any_pub) {
            out << "Against the paper (" << md_text(source)
                << "; saco: median of the runs and the best run):\n\n"
                << "| planner | length: paper | saco median | saco best | inflection points: "
                   "paper | saco median | best run's | turning (deg): paper | saco median | "
                   "runtime: paper (s) | saco median (ms) | iterations: paper | saco median | "
                   "fitness: paper | saco mean |\n"
                << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
            for (const auto* g : rows) {
                const PlannerConfig& cfg = req.planners[g->planner];
                const PublishedRow* pr = published_row(req, map.label, cfg.label);
                const auto pub = [&](const std::optional<double>& v, int d) {
                    return pr && v ? fmt(*v, d) : std::string("–");
                };
                const std::string best_turns =
                    g->best_run ? std::to_string(g->best_inflection_points) : std::string("–");
                out << "| " << md_cell(cfg.label) << " | " << pub(pr ? pr->length : std::nullopt, 2)
                    << " | " << fmt((*g)[Metric::Length].median, 2) << " | "
                    << fmt((*g)[Metric::Length].min, 2) << " | "
                    << pub(pr ? pr->inflection_points : std::nullopt, 0) << " | "
                    << fmt((*g)[Metric::InflectionPoints].median, 1) << " | " << best_turns << " | "
                    << pub(pr ? pr->turn_deg : std::nullopt, 1) << " | "
                    << fmt((*g)[Metric::TurnDeg].median, 1) << " | "
                    << pub(pr ? pr->runtime_s : std::nullopt, 1) << " | "
                    << fmt_sig((*g)[Metric::RuntimeMs].median) << " | "
                    << pub(pr ? pr->iterations : std::nullopt, 0) << " | "
                    << (cfg.iterative ? fmt((*g)[Metric::ConvergenceIter].median, 0) : "–") << " | "
                    << pub(pr ? pr->fitness : std::nullopt, 4) << " | "
                    << fmt((*g)[Metric::Fitness].mean, 4) << " |\n";
            }
            out << "\nsaco's figures over its solved runs (runtime: all runs).\n\n";
        }
        // The percentages the paper quotes.
        if (req.reference) {
            std::size_t ref = 0;
            for (std::size_t p = 0; p < req.planners.size(); ++p) {
                if (req.planners[p].label == *req.reference) ref = p;
            }
            const GroupSummary* r = sum.find(ref, m);
            const PublishedRow* rp = published_row(req, map.label, *req.reference);
            bool header = false;
            for (std::size_t p = 0; p < req.planners.size() && r; ++p) {
                if (p == ref) continue;
                const GroupSummary* o = sum.find(p, m);
                if (!o) continue;
                if (!header) {
                    const std::string reference = md_text(*req.reference);
                    out << "Improvement of " << reference << " over each planner, (other - "
                        << reference
                        << ") / other, on medians (best runs; the paper's figure where it has "
                           "one). Positive = "
                        << reference << " shorter / fewer / faster:\n\n"
                        << "| " << md_cell(*req.reference)
                        << " vs | shorter by | best run shorter by | paper | fewer inflection "
                           "points by | paper | less turning by | faster by | paper |\n"
                        << "|---|---|---|---|---|---|---|---|---|\n";
                    header = true;
                }
                const PublishedRow* op = published_row(req, map.label, req.planners[p].label);
                const auto paper_pct = [&](auto field) {
                    if (!rp || !op || !(rp->*field) || !(op->*field)) return std::string("–");
                    return fmt_pct(improvement_pct(*(rp->*field), *(op->*field)));
                };
                out << "| " << md_cell(req.planners[p].label) << " | "
                    << fmt_pct(improvement_pct((*r)[Metric::Length].median,
                                               (*o)[Metric::Length].median))
                    << " | "
                    << fmt_pct(improvement_pct((*r)[Metric::Length].min, (*o)[Metric::Length].min))
                    << " | " << paper_pct(&PublishedRow::length) << " | "
                    << fmt_pct(improvement_pct((*r)[Metric::InflectionPoints].median,
                                               (*o)[Metric::InflectionPoints].median))
                    << " | " << paper_pct(&PublishedRow::inflection_points) << " | "
                    << fmt_pct(improvement_pct((*r)[Metric::TurnDeg].median,
                                               (*o)[Metric::TurnDeg].median))
                    << " | "
                    << fmt_speed((*r)[Metric::RuntimeMs].median, (*o)[Metric::RuntimeMs].median)
                    << " | " << paper_pct(&PublishedRow::runtime_s) << " |\n";
            }
            if (header) {
                out << "\nOn the medians of the table above: path figures over each planner's "
                       "solved runs, runtime over all runs. Whether a difference is more than "
                       "noise: the pairwise comparisons below.\n\n";
            }
        }
        write_comparisons(req, sum, m, out);
        for (const auto& pub : req.published) {
            if ((pub.map.empty() || pub.map == map.label) && !pub.note.empty()) {
                out << "Note (" << pub.source << "): " << pub.note << "\n\n";
            }
        }
    }
    write_comparison_totals(req, sum, out);
}

void write_summary_csv(const Request& req, const Summary& sum, std::ostream& out) {
    out << "planner,planner_name,map,map_file,problems,runs,solved,success_rate";
    for (int k = 0; k < kMetricCount; ++k) {
        const std::string key = metric_key(static_cast<Metric>(k));
        for (const char* f : {"n", "median", "q1", "q3", "min", "max", "mean"}) {
            out << "," << key << "_" << f;
        }
    }
    // Appended after the columns above, which keep their places.
    out << ",success_rate_ci_low,success_rate_ci_high";
    for (int k = 0; k < kMetricCount; ++k) {
        if (!is_quality_metric(static_cast<Metric>(k))) continue;
        const std::string key = metric_key(static_cast<Metric>(k));
        for (const char* f : {"median_ci_low", "median_ci_high", "all_n", "all_failed",
                              "all_median", "all_median_ci_low", "all_median_ci_high"}) {
            out << "," << key << "_" << f;
        }
    }
    out << "\n";
    for (const auto& g : sum.groups) {
        const PlannerConfig& cfg = req.planners[g.planner];
        const MapSpec& map = req.maps[g.map];
        out << csv_field(cfg.label) << "," << csv_field(cfg.planner) << "," << csv_field(map.label)
            << "," << csv_field(map.file) << "," << map.problems.size() << "," << g.runs << ","
            << g.solved << "," << csv_number(g.success_rate());
        for (int k = 0; k < kMetricCount; ++k) {
            const Stat& s = g.stats[k];
            out << "," << s.n << "," << csv_number(s.median) << "," << csv_number(s.q1) << ","
                << csv_number(s.q3) << "," << csv_number(s.min) << "," << csv_number(s.max) << ","
                << csv_number(s.mean);
        }
        out << "," << csv_number(g.success_ci.low) << "," << csv_number(g.success_ci.high);
        for (int k = 0; k < kMetricCount; ++k) {
            if (!is_quality_metric(static_cast<Metric>(k))) continue;
            const AllRunsMedian& a = g.all_runs[k];
            out << "," << csv_number(g.median_ci[k].low) << "," << csv_number(g.median_ci[k].high)
                << "," << a.n << "," << a.failed << "," << csv_number_inf(a.median) << ","
                << csv_number_inf(a.ci.low) << "," << csv_number_inf(a.ci.high);
        }
        out << "\n";
    }
}

// --- OMPL benchmark log ------------------------------------------------------------------------

void write_ompl_log(const Request& req, const std::vector<RunRecord>& records, std::size_t map,
                    std::size_t problem, const json& header, double total_seconds,
                    std::ostream& out) {
    const MapSpec& m = req.maps[map];
    const ProblemSpec& p = m.problems[problem];
    const auto sanitize = [](const std::string& s) {
        std::string o;
        for (char c : s) o += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
        return o;
    };
    double max_runtime_s = 0.0;
    for (const auto& r : records) {
        if (r.spec.map == map && r.spec.problem == problem) {
            max_runtime_s = std::max(max_runtime_s, r.report.result.stats.runtime_ms / 1000.0);
        }
    }
    out << "saco version " << version() << "\n";
    out << "Experiment " << sanitize(req.name + "_" + m.label + "_" + p.id) << "\n";
    out << "Running on "
        << (header.contains("host") && header["host"].is_string()
                ? header["host"].get<std::string>()
                : std::string("UNKNOWN"))
        << "\n";
    out << "Starting at " << header.value("start_time", std::string("unknown")) << "\n";
    out << "<<<|\n"
        << "saco bench request " << req.name << "\n"
        << "map " << m.file << " (" << m.map->grid.width() << "x" << m.map->grid.height()
        << ", inflate " << m.map->inflate << ")\n"
        << "problem " << p.id << ": start " << p.start.x << "," << p.start.y << " goal " << p.goal.x
        << "," << p.goal.y << "\n"
        << "motion " << static_cast<int>(req.motion.connectivity) << "-connected, "
        << to_string(req.motion.corner) << "; smoothing " << to_string(req.smoothing) << "\n"
        << "git commit "
        << (header.contains("git_commit") && header["git_commit"].is_string()
                ? header["git_commit"].get<std::string>()
                : std::string("unknown"))
        << "\n|>>>\n";
    out << "<<<|\n" << header.value("cpu", std::string("unknown")) << "\n|>>>\n";
    out << (req.seeds.empty() ? 0 : req.seeds.front()) << " is the random seed\n";
    out << (req.time_budget > 0 ? req.time_budget : max_runtime_s) << " seconds per run\n";
    out << "0 MB per run\n";
    out << req.seeds.size() << " runs per planner\n";
    out << total_seconds << " seconds spent to collect the data\n";
    out << "1 enum type\n";
    out << "status|solved|no_path|not_found|invalid_start|invalid_goal\n";
    out << req.planners.size() << " planners\n";
    const auto num = [](double v) { return std::isfinite(v) ? csv_number(v) : std::string(); };
    for (std::size_t k = 0; k < req.planners.size(); ++k) {
        const PlannerConfig& cfg = req.planners[k];
        out << "geometric_" << sanitize(cfg.label) << "\n";
        const auto& specs = cfg.params.specs();
        out << specs.size() + 1 << " common properties\n";
        out << "planner = " << cfg.planner << "\n";
        for (const auto& spec : specs) {
            out << spec.key << " = "
                << (spec.type == ParamType::Choice ? cfg.params.choice(spec.key)
                                                   : csv_number(cfg.params.real(spec.key)))
                << "\n";
        }
        static const char* kProps[] = {"time REAL",
                                       "solved BOOLEAN",
                                       "status ENUM",
                                       "seed INTEGER",
                                       "solution length REAL",
                                       "solution inflection points INTEGER",
                                       "solution turning deg REAL",
                                       "solution clearance REAL",
                                       "smoothed length REAL",
                                       "smoothed inflection points INTEGER",
                                       "iterations INTEGER",
                                       "best found at iteration INTEGER",
                                       "expansions INTEGER"};
        out << std::size(kProps) << " properties for each run\n";
        for (const char* prop : kProps) out << prop << "\n";
        std::vector<const RunRecord*> runs;
        for (const auto& r : records) {
            if (r.spec.planner == k && r.spec.map == map && r.spec.problem == problem) {
                runs.push_back(&r);
            }
        }
        out << runs.size() << " runs\n";
        for (const RunRecord* r : runs) {
            const PlanReport& rep = r->report;
            const PlanResult& res = rep.result;
            const bool ok = res.solved() && rep.metrics.has_value();
            const bool sm = ok && rep.smoothed_metrics.has_value();
            out << num(res.stats.runtime_ms / 1000.0) << "; " << (res.solved() ? 1 : 0) << "; "
                << static_cast<int>(res.status) << "; " << r->spec.seed << "; "
                << (ok ? num(rep.metrics->length) : "") << "; "
                << (ok ? std::to_string(rep.metrics->inflection_points) : "") << "; "
                << (ok ? num(rep.metrics->turn_deg) : "") << "; "
                << (ok && rep.metrics->min_clearance ? num(*rep.metrics->min_clearance) : "")
                << "; " << (sm ? num(rep.smoothed_metrics->length) : "") << "; "
                << (sm ? std::to_string(rep.smoothed_metrics->inflection_points) : "") << "; "
                << res.stats.iterations << "; "
                << (res.stats.best_found_at_iteration
                        ? std::to_string(*res.stats.best_found_at_iteration)
                        : "")
                << "; " << res.stats.expansions << "; \n";
        }
        out << ".\n";
    }
}

}  // namespace saco::experiment
