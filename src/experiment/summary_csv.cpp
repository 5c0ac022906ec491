// The summary as CSV (summary.csv of a bench): one row per group, every metric's statistics.

#include <ostream>

#include "saco/experiment/summary.hpp"
#include "summary_format.hpp"

namespace saco::experiment {

using summary_detail::csv_number;

namespace {

std::string csv_field(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

/// As csv_number, but +inf (a median or bound that is a failed run) is written "inf", which
/// R's read.csv and pandas read as infinity.
std::string csv_number_inf(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return csv_number(v);
}

}  // namespace

void write_summary_csv(const Request& req, const Summary& sum, std::ostream& out) {
    out << "planner,planner_name,map,map_file,problems,runs,solved,success_rate";
    for (int k = 0; k < kCsvLeadingMetrics; ++k) {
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
    for (int k = kCsvLeadingMetrics; k < kMetricCount; ++k) {
        const std::string key = metric_key(static_cast<Metric>(k));
        for (const char* f : {"n", "median", "q1", "q3", "min", "max", "mean"}) {
            out << "," << key << "_" << f;
        }
    }
    out << ",errors,cost_travel_multiplier\n";
    for (const auto& g : sum.groups) {
        const PlannerConfig& cfg = req.planners[g.planner];
        const MapSpec& map = req.maps[g.map];
        out << csv_field(cfg.label) << "," << csv_field(cfg.planner) << "," << csv_field(map.label)
            << "," << csv_field(map.file) << "," << map.problems.size() << "," << g.runs << ","
            << g.solved << "," << csv_number(g.success_rate());
        const auto stat = [&out](const Stat& s) {
            out << "," << s.n << "," << csv_number(s.median) << "," << csv_number(s.q1) << ","
                << csv_number(s.q3) << "," << csv_number(s.min) << "," << csv_number(s.max) << ","
                << csv_number(s.mean);
        };
        for (int k = 0; k < kCsvLeadingMetrics; ++k) stat(g.stats[k]);
        out << "," << csv_number(g.success_ci.low) << "," << csv_number(g.success_ci.high);
        for (int k = 0; k < kMetricCount; ++k) {
            if (!is_quality_metric(static_cast<Metric>(k))) continue;
            const AllRunsMedian& a = g.all_runs[k];
            out << "," << csv_number(g.median_ci[k].low) << "," << csv_number(g.median_ci[k].high)
                << "," << a.n << "," << a.failed << "," << csv_number_inf(a.median) << ","
                << csv_number_inf(a.ci.low) << "," << csv_number_inf(a.ci.high);
        }
        for (int k = kCsvLeadingMetrics; k < kMetricCount; ++k) stat(g.stats[k]);
        out << "," << g.errors << "," << csv_number(cfg.cost_travel_multiplier) << "\n";
    }
}

}  // namespace saco::experiment
