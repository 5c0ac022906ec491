#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "options.hpp"
#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/json.hpp"
#include "saco/io/plot.hpp"
#include "saco/planners/registry.hpp"

namespace saco::cli {
namespace {

struct PlanArgs {
    std::string map;
    std::string start, goal;
    long long start_index = 0, goal_index = 0;
    MapOptions map_options;
    MotionOptions motion_options;
    PlannerOptions planner_options;
    std::string smooth = "prune";
    std::string json_file, png_file, svg_file;
    bool print_indices = false;
    CLI::Option* start_opt = nullptr;
    CLI::Option* goal_opt = nullptr;
    CLI::Option* start_index_opt = nullptr;
    CLI::Option* goal_index_opt = nullptr;
};

std::string format_metrics(const PathMetrics& m) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "length %.4f, %d inflection points, turning %.1f deg (max %.1f)",
                  m.length, m.inflection_points, m.turn_deg, m.max_turn_deg);
    std::string text = buf;
    if (m.min_clearance) {
        std::snprintf(buf, sizeof buf, ", min clearance %.2f", *m.min_clearance);
        text += buf;
    }
    return text;
}

void print_summary(const PlanArgs& a, const PlanningMap& map, const Problem& problem,
                   const PlanReport& report) {
    const PlanResult& r = report.result;
    const int w = map.grid.width();
    std::printf("planner %s, seed %llu, map %s (%dx%d, %s", a.planner_options.planner.c_str(),
                static_cast<unsigned long long>(a.planner_options.seed), map.file.c_str(), w,
                map.grid.height(), map.format.c_str());
    if (map.inflate > 0) std::printf(", inflated by %g", map.inflate);
    std::printf(")\n");
    std::printf("start %s [index %lld] -> goal %s [index %lld]\n", to_string(problem.start).c_str(),
                static_cast<long long>(to_paper_index(problem.start, w)),
                to_string(problem.goal).c_str(),
                static_cast<long long>(to_paper_index(problem.goal, w)));
    std::printf("status %s (%s), %.3f ms", std::string(to_string(r.status)).c_str(),
                std::string(to_string(r.stop_reason)).c_str(), r.stats.runtime_ms);
    if (r.stats.iterations > 0) {
        std::printf(", %llu iterations", static_cast<unsigned long long>(r.stats.iterations));
        if (r.stats.best_found_at_iteration) {
            std::printf(", best at iteration %llu",
                        static_cast<unsigned long long>(*r.stats.best_found_at_iteration));
        }
    } else {
        std::printf(", %llu expansions", static_cast<unsigned long long>(r.stats.expansions));
    }
    std::printf("\n");
    if (!r.diagnosis.empty()) std::printf("why: %s\n", r.diagnosis.c_str());
    if (report.metrics) std::printf("path: %s\n", format_metrics(*report.metrics).c_str());
    if (report.smoothed_metrics) {
        std::printf("smoothed (%s, %zu waypoints): %s\n",
                    std::string(to_string(report.smoothing)).c_str(), report.waypoints.size(),
                    format_metrics(*report.smoothed_metrics).c_str());
    }
    if (a.print_indices && r.solved()) {
        std::printf("path indices:");
        for (Cell c : r.path) std::printf(" %lld", static_cast<long long>(to_paper_index(c, w)));
        std::printf("\n");
    }
}

void write_pictures(const PlanArgs& a, const PlanningMap& map, const Problem& problem,
                    const PlanReport& report) {
    if (a.png_file.empty() && a.svg_file.empty()) return;
    MapPicture pic;
    pic.grid = &map.grid;
    pic.original = &map.original;
    pic.start = problem.start;
    pic.goal = problem.goal;
    std::ostringstream title;
    title << a.planner_options.planner << "  seed " << a.planner_options.seed;
    if (report.metrics) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "  length %.2f  turns %d", report.metrics->length,
                      report.metrics->inflection_points);
        title << buf;
    } else {
        title << "  " << to_string(report.result.status);
    }
    pic.title = title.str();
    if (report.result.solved()) {
        PathLayer raw;
        raw.label = a.planner_options.planner + " (grid path)";
        raw.points = to_points(report.result.path);
        raw.markers = report.result.path.size() <= 200;
        pic.paths.push_back(std::move(raw));
        if (!report.waypoints.empty()) {
            PathLayer smooth;
            smooth.label = "smoothed (" + std::string(to_string(report.smoothing)) + ")";
            smooth.points = report.waypoints;
            smooth.dashed = true;
            pic.paths.push_back(std::move(smooth));
        }
    }
    if (!a.png_file.empty()) write_map_png(pic, a.png_file);
    if (!a.svg_file.empty()) write_map_svg(pic, a.svg_file);
}

int run_plan(const PlanArgs& a) {
    // Validate everything that can be checked before the map is read or the planner runs.
    const PlannerInfo& info = find_planner(a.planner_options.planner);
    const ParamValues params =
        resolve_params(info.name, info.params, a.planner_options.overrides());
    const SmoothMode smooth_mode = parse_smooth_mode(a.smooth);
    const MotionModel motion = a.motion_options.motion();
    const Constraints constraints = a.motion_options.constraints();
    const PlanningMapOptions map_options = a.map_options.resolve();
    // Outputs are opened now so an unwritable destination is refused before planning.
    std::optional<AtomicOutput> json_out, png_check, svg_check;
    if (!a.json_file.empty() && a.json_file != "-") json_out.emplace(a.json_file);
    if (!a.png_file.empty()) png_check.emplace(a.png_file);
    if (!a.svg_file.empty()) svg_check.emplace(a.svg_file);

    const PlanningMap map = load_planning_map(a.map, map_options);
    const Cell start = resolve_endpoint(
        a.start_opt->count() ? std::optional<std::string>(a.start) : std::nullopt,
        a.start_index_opt->count() ? std::optional<long long>(a.start_index) : std::nullopt,
        map.grid, Cell{0, 0}, "start");
    const Cell goal = resolve_endpoint(
        a.goal_opt->count() ? std::optional<std::string>(a.goal) : std::nullopt,
        a.goal_index_opt->count() ? std::optional<long long>(a.goal_index) : std::nullopt, map.grid,
        Cell{map.grid.width() - 1, map.grid.height() - 1}, "goal");
    const Problem problem{map.grid, start, goal, motion, constraints};

    auto planner = info.make(params);
    StopCondition stop;
    if (a.planner_options.time_budget > 0) stop.set_time_budget(a.planner_options.time_budget);
    PlanContext context;
    context.seed = a.planner_options.seed;
    context.threads = a.planner_options.threads;
    context.limits = a.planner_options.limits();
    context.stop = &stop;
    stop.arm();
    const PlanReport report = run_planner(*planner, problem, context, smooth_mode, &map.clearance);
    // Endpoint errors are input errors: reported as such, and nothing is written.
    if (report.result.status == PlanStatus::InvalidStart) {
        throw ConfigError(describe_endpoint_problem(map, start, "start"));
    }
    if (report.result.status == PlanStatus::InvalidGoal) {
        throw ConfigError(describe_endpoint_problem(map, goal, "goal"));
    }

    RunDescription run;
    run.planner = info.name;
    run.params = params;
    run.seed = a.planner_options.seed;
    run.threads = a.planner_options.threads;
    run.map_file = map.file;
    run.map_format = map.format;
    run.inflate = map.inflate;
    const nlohmann::json doc = plan_json(run, problem, report);
    if (json_out) {
        std::ofstream f(json_out->temp_path(), std::ios::binary | std::ios::trunc);
        f << doc.dump(1) << "\n";
        f.flush();
        if (!f) throw IoError("cannot write '" + a.json_file + "': write failed");
        f.close();
    }
    // Pictures are drawn into their own temporary files; the reservations are released first.
    png_check.reset();
    svg_check.reset();
    write_pictures(a, map, problem, report);
    if (json_out) json_out->commit();
    if (a.json_file == "-") {
        std::cout << doc.dump(1) << "\n";
    } else {
        print_summary(a, map, problem, report);
        if (!a.png_file.empty()) std::printf("wrote %s\n", a.png_file.c_str());
        if (!a.svg_file.empty()) std::printf("wrote %s\n", a.svg_file.c_str());
        if (!a.json_file.empty()) std::printf("wrote %s\n", a.json_file.c_str());
    }

    return report.result.solved() ? kExitFound : kExitNoPath;
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<PlanArgs>();
    CLI::App* cmd = app.add_subcommand("plan", "plan a path on a map and report its metrics");
    cmd->add_option("map", args->map,
                    "map file: 0/1 matrix text, MovingAI .map, ROS .yaml (+ image), .pgm, .png, "
                    "or a .json scene of obstacles")
        ->required();
    args->start_opt =
        cmd->add_option("--start", args->start, "start cell X,Y (0-based column,row; default 0,0)");
    args->goal_opt =
        cmd->add_option("--goal", args->goal, "goal cell X,Y (default: the bottom-right cell)");
    args->start_index_opt = cmd->add_option("--start-index", args->start_index,
                                            "start as the paper's 1-based row-major index");
    args->goal_index_opt = cmd->add_option("--goal-index", args->goal_index,
                                           "goal as the paper's 1-based row-major index");
    args->planner_options.add_to(*cmd, "saco");
    args->map_options.add_to(*cmd);
    args->motion_options.add_to(*cmd);
    cmd->add_option("--smooth", args->smooth,
                    "smoothing of the best path: none, prune (line of sight), curve")
        ->capture_default_str();
    cmd->add_option("--json", args->json_file, "write the result as JSON to FILE ('-' = stdout)");
    cmd->add_option("--png", args->png_file, "draw the map and the path into a PNG file");
    cmd->add_option("--svg", args->svg_file, "draw the map and the path into an SVG file");
    cmd->add_flag("--indices", args->print_indices, "print the path as the paper's cell indices");
    cmd->callback([args, &exit_code] {
        args->planner_options.resolve();
        exit_code = run_plan(*args);
    });
}

}  // namespace saco::cli
