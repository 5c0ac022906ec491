// OMPL's benchmark log format (ompl_benchmark_statistics.py and Planner Arena read it): one log
// per map and problem, the planners' runs with their properties.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <ostream>

#include "saco/experiment/summary.hpp"
#include "saco/io/version.hpp"
#include "summary_format.hpp"

namespace saco::experiment {

using nlohmann::json;
using summary_detail::csv_number;

namespace {

/// The status enum's value of a refused configuration (after PlanStatus's five).
constexpr int kErrorStatus = 5;

/// "costs inflation ..." for a map with a cost layer, "" without one.
std::string costs_line(const PlanningMap& map) {
    if (map.costs.empty()) return "";
    if (!map.cost_inflation) return "costs costmap " + map.costmap + "\n";
    const CostInflation& c = *map.cost_inflation;
    return "costs inflation_radius " + csv_number(c.inflation_radius) + " cost_scaling_factor " +
           csv_number(c.cost_scaling_factor) + " inscribed_radius " +
           csv_number(c.inscribed_radius) + "\n";
}

}  // namespace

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
        << costs_line(*m.map) << "motion " << static_cast<int>(req.motion.connectivity)
        << "-connected, " << to_string(req.motion.corner) << "; smoothing "
        << to_string(req.smoothing) << "\n"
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
    // "error": a configuration the planner refused (RunRecord::error).
    out << "status|solved|no_path|not_found|invalid_start|invalid_goal|error\n";
    out << req.planners.size() << " planners\n";
    const auto num = [](double v) { return std::isfinite(v) ? csv_number(v) : std::string(); };
    for (std::size_t k = 0; k < req.planners.size(); ++k) {
        const PlannerConfig& cfg = req.planners[k];
        out << "geometric_" << sanitize(cfg.label) << "\n";
        const ParamValues& params = planner_params(req, k, map);  // this map's
        const auto& specs = params.specs();
        out << specs.size() + 2 << " common properties\n";
        out << "planner = " << cfg.planner << "\n";
        out << "cost_travel_multiplier = "
            << csv_number(m.map->costs.empty() ? 0.0 : cfg.cost_travel_multiplier) << "\n";
        for (const auto& spec : specs) {
            out << spec.key << " = "
                << (spec.type == ParamType::Choice ? params.choice(spec.key)
                                                   : csv_number(params.real(spec.key)))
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
                                       "expansions INTEGER",
                                       "solution mean clearance REAL",
                                       "solution path cost REAL"};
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
                << (r->error.empty() ? static_cast<int>(res.status) : kErrorStatus) << "; "
                << r->spec.seed << "; " << (ok ? num(rep.metrics->length) : "") << "; "
                << (ok ? std::to_string(rep.metrics->inflection_points) : "") << "; "
                << (ok ? num(rep.metrics->turn_deg) : "") << "; "
                << (ok && rep.metrics->min_clearance ? num(*rep.metrics->min_clearance) : "")
                << "; " << (sm ? num(rep.smoothed_metrics->length) : "") << "; "
                << (sm ? std::to_string(rep.smoothed_metrics->inflection_points) : "") << "; "
                << res.stats.iterations << "; "
                << (res.stats.best_found_at_iteration
                        ? std::to_string(*res.stats.best_found_at_iteration)
                        : "")
                << "; " << res.stats.expansions << "; "
                << (ok && rep.metrics->mean_clearance ? num(*rep.metrics->mean_clearance) : "")
                << "; " << (ok && rep.metrics->path_cost ? num(*rep.metrics->path_cost) : "")
                << "; \n";
        }
        out << ".\n";
    }
}

}  // namespace saco::experiment
