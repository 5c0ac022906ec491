#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <numeric>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"

namespace saco::cli {
namespace {

struct ScenArgs {
    std::string scen;
    std::string map;
    bool check_optimal = false;
    long long limit = 0;
    long long bucket = -1;
    bool quiet = false;
    MotionOptions motion_options;
    PlannerOptions planner_options;
    long long max_cells = kDefaultMaxCells;
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_scen(const ScenArgs& a) {
    const PlannerInfo& info = find_planner(a.planner_options.planner);
    const ParamValues params =
        resolve_params(info.name, info.params, a.planner_options.overrides());
    const MotionModel motion = a.motion_options.motion();
    const Constraints constraints = a.motion_options.constraints();
    std::vector<ScenProblem> problems = read_scen(a.scen);
    if (a.bucket >= 0) {
        std::erase_if(problems, [&](const ScenProblem& p) { return p.bucket != a.bucket; });
    }
    if (a.limit > 0 && static_cast<long long>(problems.size()) > a.limit) {
        problems.resize(static_cast<std::size_t>(a.limit));
    }
    MapReadOptions read;
    read.max_cells = a.max_cells;
    std::map<std::string, Grid> maps;  // one scenario file may name several maps
    auto planner = info.make(params);
    std::vector<double> times;
    long long optimal = 0, suboptimal = 0, failed = 0;
    for (std::size_t i = 0; i < problems.size(); ++i) {
        const ScenProblem& p = problems[i];
        const std::string map_path = a.map.empty() ? resolve_scen_map(a.scen, p.map) : a.map;
        auto it = maps.find(map_path);
        if (it == maps.end()) it = maps.emplace(map_path, read_map(map_path, read).grid).first;
        const Grid& grid = it->second;
        if (grid.width() != p.map_width || grid.height() != p.map_height) {
            throw ParseError(a.scen, p.line,
                             "problem names a " + std::to_string(p.map_width) + "x" +
                                 std::to_string(p.map_height) + " map but '" + map_path + "' is " +
                                 std::to_string(grid.width()) + "x" +
                                 std::to_string(grid.height()));
        }
        const Problem problem{grid, p.start, p.goal, motion, constraints};
        StopCondition stop;
        if (a.planner_options.time_budget > 0) stop.set_time_budget(a.planner_options.time_budget);
        PlanContext ctx;
        ctx.seed = a.planner_options.seed;
        ctx.threads = a.planner_options.threads;
        ctx.stop = &stop;
        const PlanResult r = planner->plan(problem, ctx);
        times.push_back(r.stats.runtime_ms);
        const char* verdict = "failed";
        double length = 0.0;
        if (r.solved()) {
            length = compute_metrics(std::span<const Cell>(r.path)).length;
            if (scen_length_matches(length, p)) {
                verdict = "optimal";
                ++optimal;
            } else {
                verdict = "suboptimal";
                ++suboptimal;
            }
        } else {
            ++failed;
        }
        if (!a.quiet) {
            std::printf(
                "%zu\tbucket %d\t%d,%d -> %d,%d\toptimal %.*f\tlength %.*f\t%s\t%.3f ms\t%s\n",
                i + 1, p.bucket, p.start.x, p.start.y, p.goal.x, p.goal.y, p.optimal_decimals,
                p.optimal_length, p.optimal_decimals, length,
                std::string(to_string(r.status)).c_str(), r.stats.runtime_ms, verdict);
        }
    }
    const double mean =
        times.empty() ? 0.0 : std::accumulate(times.begin(), times.end(), 0.0) / times.size();
    std::printf(
        "summary\tplanner %s\tseed %llu\tproblems %zu\toptimal %lld\tsuboptimal %lld\tfailed "
        "%lld\tmean %.4f ms\tmedian %.4f ms\n",
        info.name.c_str(), static_cast<unsigned long long>(a.planner_options.seed), problems.size(),
        optimal, suboptimal, failed, mean, median(times));
    std::fflush(stdout);
    if (a.check_optimal && (suboptimal > 0 || failed > 0)) {
        if (info.optimal) {
            throw Error(info.name + ": " + std::to_string(suboptimal + failed) + " of " +
                        std::to_string(problems.size()) + " problems not solved optimally");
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
                  "exit 1 when an optimal planner misses a scenario's optimal length");
    cmd->add_option("--limit", args->limit, "run only the first N problems")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--bucket", args->bucket, "run only the problems of this bucket");
    cmd->add_flag("--quiet", args->quiet, "print only the summary line");
    cmd->add_option("--max-cells", args->max_cells, "refuse maps with more cells than this")
        ->check(CLI::PositiveNumber);
    args->planner_options.add_to(*cmd, "astar");
    args->motion_options.add_to(*cmd);
    cmd->callback([args, &exit_code] { exit_code = run_scen(*args); });
}

}  // namespace saco::cli
