#include "saco/experiment/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <ostream>
#include <tuple>

#include "saco/io/json.hpp"
#include "saco/io/plot.hpp"
#include "saco/io/version.hpp"

namespace saco::experiment {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

/// "median [q1, q3]".
std::string fmt_spread(const Stat& s, int decimals) {
    if (s.n == 0) return "–";
    if (s.n == 1 || s.q1 == s.q3) return fmt(s.median, decimals);
    return fmt(s.median, decimals) + " [" + fmt(s.q1, decimals) + ", " + fmt(s.q3, decimals) + "]";
}

std::string fmt_pct(double v) {
    if (!std::isfinite(v)) return "–";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f%%", v);
    return buf;
}

/// Three significant digits, for runtimes that range from microseconds to seconds.
std::string fmt_sig(double v) {
    if (!std::isfinite(v)) return "–";
    char buf[64];
    if (std::fabs(v) >= 100) {
        std::snprintf(buf, sizeof buf, "%.0f", v);
    } else {
        std::snprintf(buf, sizeof buf, "%.3g", v);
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
        std::snprintf(buf, sizeof buf, "%s× slower", fmt_sig(ref / other).c_str());
        return buf;
    }
    return fmt_pct(pct);
}

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string csv_number(double v) {
    if (!std::isfinite(v)) return "";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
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
            for (std::size_t i = 0; i < records.size(); ++i) {
                const auto& r = records[i];
                if (r.spec.planner != p || r.spec.map != m) continue;
                ++g.runs;
                if (r.report.result.solved()) ++g.solved;
                for (int k = 0; k < kMetricCount; ++k) {
                    double v = metric_value(static_cast<Metric>(k), r, sum.fitness[i]);
                    if (static_cast<Metric>(k) == Metric::LengthOverOptimal) {
                        const auto& opt = request.maps[m].problems[r.spec.problem].optimal_length;
                        v = opt && *opt > 0 && r.report.metrics && r.report.result.solved()
                                ? r.report.metrics->length / *opt
                                : kNaN;
                    }
                    if (std::isfinite(v)) values[k].push_back(v);
                }
            }
            for (int k = 0; k < kMetricCount; ++k) g.stats[k] = make_stat(values[k]);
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
        json metrics;
        for (int k = 0; k < kMetricCount; ++k) {
            metrics[metric_key(static_cast<Metric>(k))] = stat_json(g.stats[k]);
        }
        j["metrics"] = std::move(metrics);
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
    return doc;
}

void write_summary_markdown(const Request& req, const Summary& sum, std::ostream& out) {
    out << "## " << req.name << "\n\n";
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
        out << "### Map `" << map.label << "` (" << map.map->grid.width() << "x"
            << map.map->grid.height() << ", `" << map.file << "`";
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
        out << "| planner | solved | shortest path | min | inflection points | turning (deg) | "
               "runtime (ms) | iterations | fitness |";
        if (any_opt) out << " length / optimal |";
        out << "\n|---|---|---|---|---|---|---|---|---|";
        if (any_opt) out << "---|";
        out << "\n";
        for (const auto* g : rows) {
            const PlannerConfig& cfg = req.planners[g->planner];
            out << "| " << cfg.label << " | " << g->solved << "/" << g->runs << " | "
                << fmt_spread((*g)[Metric::Length], 2) << " | " << fmt((*g)[Metric::Length].min, 2)
                << " | " << fmt_spread((*g)[Metric::InflectionPoints], 1) << " | "
                << fmt_spread((*g)[Metric::TurnDeg], 0) << " | "
                << fmt_spread_sig((*g)[Metric::RuntimeMs]) << " | "
                << (cfg.colony ? fmt_spread((*g)[Metric::ConvergenceIter], 0) : "–") << " | "
                << fmt_spread((*g)[Metric::Fitness], 3) << " |";
            if (any_opt) out << " " << fmt_spread((*g)[Metric::LengthOverOptimal], 3) << " |";
            out << "\n";
        }
        out << "\n";
        if (req.smoothing != SmoothMode::None) {
            out << "After smoothing (`" << to_string(req.smoothing) << "`):\n\n"
                << "| planner | length | inflection points | turning (deg) | min clearance |\n"
                << "|---|---|---|---|---|\n";
            for (const auto* g : rows) {
                out << "| " << req.planners[g->planner].label << " | "
                    << fmt_spread((*g)[Metric::SmoothedLength], 2) << " | "
                    << fmt_spread((*g)[Metric::SmoothedInflectionPoints], 1) << " | "
                    << fmt_spread((*g)[Metric::SmoothedTurnDeg], 0) << " | "
                    << fmt_spread((*g)[Metric::MinClearance], 2) << " |\n";
            }
            out << "\n";
        }
        // Published figures beside saco's.
        bool any_pub = false;
        std::string source;
        for (const auto* g : rows) {
            any_pub =
                any_pub || published_row(req, map.label, req.planners[g->planner].label, &source);
        }
        if (any_pub) {
            out << "Against the paper (" << source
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
                out << "| " << cfg.label << " | " << pub(pr ? pr->length : std::nullopt, 2) << " | "
                    << fmt((*g)[Metric::Length].median, 2) << " | "
                    << fmt((*g)[Metric::Length].min, 2) << " | "
                    << pub(pr ? pr->inflection_points : std::nullopt, 0) << " | "
                    << fmt((*g)[Metric::InflectionPoints].median, 1) << " | " << best_turns << " | "
                    << pub(pr ? pr->turn_deg : std::nullopt, 1) << " | "
                    << fmt((*g)[Metric::TurnDeg].median, 1) << " | "
                    << pub(pr ? pr->runtime_s : std::nullopt, 1) << " | "
                    << fmt_sig((*g)[Metric::RuntimeMs].median) << " | "
                    << pub(pr ? pr->iterations : std::nullopt, 0) << " | "
                    << (cfg.colony ? fmt((*g)[Metric::ConvergenceIter].median, 0) : "–") << " | "
                    << pub(pr ? pr->fitness : std::nullopt, 4) << " | "
                    << fmt((*g)[Metric::Fitness].mean, 4) << " |\n";
            }
            out << "\n";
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
                    out << "Improvement of " << *req.reference << " over each planner, (other - "
                        << *req.reference
                        << ") / other, on medians (best runs; the paper's figure where it has "
                           "one). Positive = "
                        << *req.reference << " shorter / fewer / faster:\n\n"
                        << "| " << *req.reference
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
                out << "| " << req.planners[p].label << " | "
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
            if (header) out << "\n";
        }
        for (const auto& pub : req.published) {
            if ((pub.map.empty() || pub.map == map.label) && !pub.note.empty()) {
                out << "Note (" << pub.source << "): " << pub.note << "\n\n";
            }
        }
    }
}

void write_summary_csv(const Request& req, const Summary& sum, std::ostream& out) {
    out << "planner,planner_name,map,map_file,problems,runs,solved,success_rate";
    for (int k = 0; k < kMetricCount; ++k) {
        const std::string key = metric_key(static_cast<Metric>(k));
        for (const char* f : {"n", "median", "q1", "q3", "min", "max", "mean"}) {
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
