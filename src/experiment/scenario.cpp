#include "saco/experiment/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "saco/core/error.hpp"
#include "saco/metrics/path_metrics.hpp"

namespace saco::experiment {

std::string_view to_string(ScenVerdict verdict) {
    switch (verdict) {
        case ScenVerdict::Optimal:
            return "optimal";
        case ScenVerdict::Suboptimal:
            return "suboptimal";
        case ScenVerdict::Failed:
            return "failed";
    }
    return "?";
}

double stated_optimum_tolerance(const ScenProblem& problem) {
    return scen_optimum_tolerance(problem);
}

bool matches_stated_optimum(double length, const ScenProblem& problem) {
    return scen_length_matches(length, problem);  // one rule for the library and the CLI
}

std::vector<ScenProblem> select_scen_problems(const std::string& scen_path,
                                              const ScenOptions& options) {
    std::vector<ScenProblem> problems = read_scen(scen_path);
    if (options.bucket) {
        std::erase_if(problems, [&](const ScenProblem& p) { return p.bucket != *options.bucket; });
    }
    if (options.limit > 0 && problems.size() > options.limit) problems.resize(options.limit);
    return problems;
}

ScenSummary run_scenario(const std::string& scen_path, Planner& planner, const ScenOptions& options,
                         const std::function<void(const ScenOutcome&)>& on_outcome) {
    const std::vector<ScenProblem> problems = select_scen_problems(scen_path, options);
    // One scenario file may name several maps: its problems are grouped by map, and the maps
    // are read one at a time, in the order the selection first names them.
    std::vector<std::string> map_order;
    std::map<std::string, std::vector<std::size_t>> by_map;
    for (std::size_t i = 0; i < problems.size(); ++i) {
        const std::string map_path = options.map_override.empty()
                                         ? resolve_scen_map(scen_path, problems[i].map)
                                         : options.map_override;
        auto [it, first] = by_map.try_emplace(map_path);
        if (first) map_order.push_back(map_path);
        it->second.push_back(i);
    }
    std::vector<double> times;
    ScenSummary summary;
    summary.problems = problems.size();
    for (const std::string& map_path : map_order) {
        const Grid grid = read_map(map_path, options.read).grid;  // freed before the next map
        for (const std::size_t i : by_map.at(map_path)) {
            const ScenProblem& p = problems[i];
            if (grid.width() != p.map_width || grid.height() != p.map_height) {
                throw ParseError(printable_path(scen_path), p.line,
                                 "problem names a " + std::to_string(p.map_width) + "x" +
                                     std::to_string(p.map_height) + " map but " +
                                     quote_path(map_path) + " is " + std::to_string(grid.width()) +
                                     "x" + std::to_string(grid.height()));
            }
            const Problem problem{grid, p.start, p.goal, options.motion, options.constraints};
            StopCondition stop;
            if (options.time_budget > 0) stop.set_time_budget(options.time_budget);
            PlanContext ctx = options.context;
            ctx.stop = &stop;
            const PlanResult r = planner.plan(problem, ctx);

            ScenOutcome out;
            out.index = i + 1;
            out.problem = p;
            out.status = r.status;
            out.runtime_ms = r.stats.runtime_ms;
            if (r.solved()) {
                out.length = compute_metrics(std::span<const Cell>(r.path)).length;
                out.verdict = matches_stated_optimum(*out.length, p) ? ScenVerdict::Optimal
                                                                     : ScenVerdict::Suboptimal;
            }
            switch (out.verdict) {
                case ScenVerdict::Optimal:
                    ++summary.optimal;
                    break;
                case ScenVerdict::Suboptimal:
                    ++summary.suboptimal;
                    break;
                case ScenVerdict::Failed:
                    ++summary.failed;
                    break;
            }
            times.push_back(out.runtime_ms);
            summary.precompute_ms += r.stats.precompute_ms;
            summary.precompute_bytes = std::max(summary.precompute_bytes, r.stats.precompute_bytes);
            if (on_outcome) on_outcome(out);
        }
    }
    if (!times.empty()) {
        summary.mean_ms =
            std::accumulate(times.begin(), times.end(), 0.0) / static_cast<double>(times.size());
        std::sort(times.begin(), times.end());
        const std::size_t n = times.size();
        summary.median_ms = n % 2 == 1 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    }
    return summary;
}

}  // namespace saco::experiment
