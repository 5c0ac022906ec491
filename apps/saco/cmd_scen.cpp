#include <charconv>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>

#include "commands.hpp"
#include "options.hpp"
#include "saco/core/error.hpp"
#include "saco/experiment/scenario.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"

namespace saco::cli {
namespace {

struct ScenArgs {
    std::string scen;
    std::string map;
    bool check_optimal = false;
    long long limit = 0;
    long long bucket = -1;
    bool quiet = false;
    bool cold = false;
    RequestOptions options;
    long long max_cells = kDefaultMaxCells;
};

/// A whole number >= `min` (CLI11 would otherwise take `-7` for --bucket, or stop at the point
/// of `2.5`), with a one-line message naming the value.
CLI::Validator integer_at_least(long long min) {
    return CLI::Validator(
        [min](std::string& text) -> std::string {
            long long v = 0;
            const char* first = text.data();
            const char* last = first + text.size();
            const auto [ptr, ec] = std::from_chars(first, last, v);
            if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range";
            if (text.empty() || ec != std::errc() || ptr != last) {
                return "'" + text + "' is not a whole number";
            }
            if (v < min) return "'" + text + "' must be >= " + std::to_string(min);
            return {};
        },
        "INTEGER >= " + std::to_string(min));
}

int run_scen(const ScenArgs& a) {
    // The planner, motion and limit options are checked as `saco plan` checks them.
    const PlanSetup setup = check_plan_request(a.options.request());
    const PlannerInfo& info = *setup.info;
    experiment::ScenOptions options;
    options.map_override = a.map;
    if (a.bucket >= 0) options.bucket = static_cast<int>(a.bucket);
    options.limit = static_cast<std::size_t>(a.limit);
    options.read.max_cells = a.max_cells;
    options.motion = setup.motion;
    options.constraints = setup.constraints;
    options.context = setup.context(nullptr);
    // Every problem of a map runs on one planner: a warm map, unless each is asked to run cold.
    options.context.warm = !a.cold;
    options.time_budget = setup.request.time_budget;
    auto planner = setup.make_planner();
    {
        // --max-memory covers each map read and its runs: checked from the map's header.
        RunMemoryPlan memory;
        memory.planning_map = false;
        memory.planner =
            planner_memory(*planner, options.context, options.motion, options.constraints);
        options.read.memory =
            run_memory_budget(options.context.limits.max_memory_bytes, std::move(memory));
    }
    const auto print = [&a](const experiment::ScenOutcome& o) {
        if (a.quiet) return;
        const ScenProblem& p = o.problem;
        std::printf("%zu\tbucket %d\t%d,%d -> %d,%d\toptimal %.*f\tlength %.*f\t%s\t%.6f ms\t%s\n",
                    o.index, p.bucket, p.start.x, p.start.y, p.goal.x, p.goal.y, p.optimal_decimals,
                    p.optimal_length, p.optimal_decimals, o.length.value_or(0.0),
                    std::string(to_string(o.status)).c_str(), o.runtime_ms,
                    std::string(to_string(o.verdict)).c_str());
    };
    const experiment::ScenSummary s = experiment::run_scenario(a.scen, *planner, options, print);
    std::printf(
        "summary\tplanner %s\tseed %llu\tproblems %zu\toptimal %zu\tsuboptimal %zu\tfailed "
        "%zu\tmean %.6f ms\tmedian %.6f ms",
        info.name.c_str(), static_cast<unsigned long long>(setup.request.seed), s.problems,
        s.optimal, s.suboptimal, s.failed, s.mean_ms, s.median_ms);
    // The per-map tables, apart from the per-problem times (printed only when some were built).
    if (s.precompute_bytes > 0) {
        std::printf("\tprecompute %.3f ms %.2f MiB", s.precompute_ms,
                    static_cast<double>(s.precompute_bytes) / (1024.0 * 1024.0));
    }
    std::printf("\n");
    flush_stdout();
    if (a.check_optimal && (s.suboptimal > 0 || s.failed > 0)) {
        if (info.traits.optimal) {
            throw Error(info.name + ": " + std::to_string(s.suboptimal + s.failed) + " of " +
                        std::to_string(s.problems) + " problems not solved optimally");
        }
        std::fprintf(stderr,
                     "note: %s is not an optimal planner; --check-optimal only reports it\n",
                     info.name.c_str());
    }
    return kExitFound;
}

}  // namespace

void add_scen_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<ScenArgs>();
    CLI::App* cmd =
        app.add_subcommand("scen", "run every problem of a MovingAI scenario (.scen) file");
    cmd->add_option("scen", args->scen, "the .scen file")->required();
    cmd->add_option("--map", args->map,
                    "the map file (default: the map each line names, found beside the .scen)");
    cmd->add_flag("--check-optimal", args->check_optimal,
                  "exit 1 when an optimal planner misses a scenario's optimal length by more "
                  "than half a unit of its last printed digit");
    cmd->add_option("--limit", args->limit, "run only the first N problems (0 = all)")
        ->check(integer_at_least(0));
    cmd->add_option("--bucket", args->bucket, "run only the problems of this bucket (>= 0)")
        ->check(integer_at_least(0));
    cmd->add_flag("--quiet", args->quiet, "print only the summary line");
    cmd->add_flag("--cold", args->cold,
                  "plan each problem as a one-shot query, without the per-map tables a planner "
                  "builds once for repeated queries (jps's jump distances)");
    cmd->add_option("--max-cells", args->max_cells, "refuse maps with more cells than this")
        ->check(integer_at_least(1));
    args->options.add_planner_options(*cmd, "astar");
    args->options.add_motion_options(*cmd);
    cmd->callback([args, &exit_code] { exit_code = run_scen(*args); });
}

}  // namespace saco::cli
