// The summary as Markdown (summary.md of a bench): per map the tables of the groups, the
// medians with their intervals, the paper's figures beside saco's, the improvements the paper
// quotes and the pairwise comparisons; then the comparisons across maps.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "saco/core/format.hpp"
#include "saco/experiment/summary.hpp"

namespace saco::experiment {

namespace {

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

/// Summary::trade_offs: per planner entry, the means of each W over the curve's paired runs.
void write_trade_offs(const Summary& sum, std::ostream& out) {
    if (sum.trade_offs.empty()) return;
    const std::string unit = sum.trade_offs.front().map_units ? "map units" : "cells";
    out << "### Safety/length trade-off\n\n"
        << "| planner | W | solved | paired runs | mean length | mean min clearance | mean "
           "clearance | cost at W = 1 | note |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
    for (const TradeOff& t : sum.trade_offs) {
        for (const TradeOffPoint& p : t.points) {
            out << "| " << md_cell(t.entry) << " | " << fmt_sig(p.cost_travel_multiplier) << " | "
                << p.solved << "/" << p.runs << " | " << (p.errors ? std::size_t{0} : t.paired)
                << " | " << fmt(p.length, 3) << " | " << fmt(p.min_clearance, 3) << " | "
                << fmt(p.mean_clearance, 3) << " | " << fmt(p.cost_at_w1, 3) << " | "
                << (p.errors ? "refused: " + md_cell(p.error) : std::string()) << " |\n";
        }
    }
    out << "\nEach planner's configurations by W (Smac 2D's cost_travel_multiplier), over every "
           "map: the means over the runs (map, problem, seed) that every configuration of the "
           "planner that ran solved, so a planner's rows are over the same queries; lengths and "
           "clearances of the raw grid path in "
        << unit
        << "; *cost at W = 1*: the path's Smac 2D traversal cost with W = 1 (its default), one "
           "yardstick for every W. Smac 2D's code defaults to W = 1; its README suggests 2 as the "
           "trade-off.\n\n";
}

/// The request's claims: the pooled test and the verdict, then each group's verdict.
void write_claims(const Request& req, const Summary& sum, std::ostream& out) {
    if (sum.claims.empty()) return;
    out << "### Claims\n\n"
        << "| claim | planner | baseline | metric | effect [95% CI] | pairs (both solved) | Holm p "
           "| A12 | verdict | by group |\n"
        << "|---|---|---|---|---|---|---|---|---|---|\n";
    const auto signed_pct = [](double v) {
        if (std::isinf(v)) return std::string(v > 0 ? "+∞" : "-∞");
        return fmt_diff(v, 1) + (std::isfinite(v) ? "%" : "");
    };
    for (const auto& c : sum.claims) {
        const ClaimSpec& spec = req.claims[c.claim];
        const ClaimTest& t = c.pooled;
        std::string groups;
        for (const auto& g : c.groups) {
            groups += (groups.empty() ? "" : ", ") + md_cell(g.group) + " " +
                      (g.verdict() > 0   ? "+"
                       : g.verdict() < 0 ? "−"
                                         : "·");
        }
        out << "| " << md_cell(spec.claim) << " | " << md_cell(req.planners[spec.planner].label)
            << " | " << md_cell(req.planners[spec.baseline].label) << " | " << metric_key(c.metric)
            << " | "
            << (t.n_effect ? signed_pct(t.effect_pct) + " [" + signed_pct(t.effect_ci.low) + ", " +
                                 signed_pct(t.effect_ci.high) + "]"
                           : std::string("–"))
            << " | " << t.n_pairs << " (" << t.n_effect << ") | " << fmt_p(t.p_holm) << " | "
            << (t.n_pairs ? fmt(t.a12, 2) : std::string("–")) << " | " << c.verdict << " | "
            << groups << " |\n";
    }
    out << "\nEach claim: the planner's runs against the baseline's, paired by map, problem and "
           "seed over every map (per group: over the group's maps; + supported, − reversed, · "
           "neither); effect = median of (planner − baseline) / baseline over the pairs (negative: "
           "the planner is lower); Holm over the claims; verdicts as docs/bench.md, "
           "\"Claims\".\n\n";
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
        // The cost columns on a map with a cost layer only: elsewhere they would be empty.
        const bool costs = !map.map->costs.empty();
        out << "| planner | solved | solved 95% CI | shortest path | min | inflection points | "
               "turning (deg) | "
               "runtime (ms) | iterations | fitness |";
        if (any_opt) out << " length / optimal |";
        if (costs) out << " W | min clearance | mean clearance | path cost |";
        out << "\n|---|---|---|---|---|---|---|---|---|---|";
        if (any_opt) out << "---|";
        if (costs) out << "---|---|---|---|";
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
            if (costs) {
                out << " " << fmt_sig(cfg.cost_travel_multiplier) << " | "
                    << fmt_spread((*g)[Metric::MinClearance], 2) << " | "
                    << fmt_spread((*g)[Metric::MeanClearance], 2) << " | "
                    << fmt_spread((*g)[Metric::PathCost], 2) << " |";
            }
            out << "\n";
        }
        out << "\n*solved*: runs that found a path, of all runs; *solved 95% CI*: the Wilson score "
               "interval of the success rate. The path columns (shortest path, min, inflection "
               "points, "
               "turning, iterations, fitness"
            << (any_opt ? ", length / optimal" : "") << (costs ? ", clearances, path cost" : "")
            << ") are over the solved runs only: a failed run has no path to measure (the "
               "medians over all runs below count it); runtime is over all runs, solved or "
               "not."
            << (costs ? " *W*: Smac 2D's cost_travel_multiplier; clearances of the raw path in "
                        "cells; *path cost*: the sum over moves of length x (1 + W cost / 252) "
                        "(the length when W = 0)."
                      : "")
            << "\n\n";
        for (const auto* g : rows) {
            if (g->errors == 0) continue;
            out << "**Refused**: " << md_text(req.planners[g->planner].label) << " (" << g->errors
                << " of " << g->runs << " runs): " << md_text(g->error) << "\n\n";
        }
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
    write_trade_offs(sum, out);
    write_claims(req, sum, out);
}

}  // namespace saco::experiment
