#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include <unistd.h>

#include "commands.hpp"
#include "options.hpp"
#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/json.hpp"
#include "saco/io/path_export.hpp"
#include "saco/io/plot.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"

namespace saco::cli {
namespace {

struct PlanArgs {
    RequestOptions options;
    std::string json_file, png_file, svg_file;
    std::string path_out;
    int picture_size = 1600;
    bool print_indices = false;
    bool fsync = false;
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
    if (m.mean_clearance) {
        std::snprintf(buf, sizeof buf, ", mean clearance %.2f", *m.mean_clearance);
        text += buf;
    }
    if (m.path_cost) {
        std::snprintf(buf, sizeof buf, ", path cost %.4f", *m.path_cost);
        text += buf;
    }
    if (m.near_length) {
        std::snprintf(buf, sizeof buf, ", near obstacles %.4f (within %.4g)", *m.near_length,
                      m.near_distance);
        text += buf;
    }
    return text;
}

void print_summary(const PlanArgs& a, const PlanRequest& request, const PlanningMap& map,
                   const Problem& problem, const PlanReport& report) {
    const PlanResult& r = report.result;
    const int w = map.width();
    std::printf("planner %s, seed %llu, map %s (%dx%d, %s", request.planner.c_str(),
                static_cast<unsigned long long>(request.seed), map.file.c_str(), w, map.height(),
                map.format.c_str());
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
    if (request.frame == "map") {
        const MapFrame& f = map.frame;
        const Point s = cell_to_world(f, map.height(), problem.start);
        const Point g = cell_to_world(f, map.height(), problem.goal);
        std::printf(
            "map frame: resolution %g, origin (%g, %g, %g); start (%g, %g) -> goal (%g, %g)",
            f.resolution, f.origin_x, f.origin_y, f.origin_yaw, s.x, s.y, g.x, g.y);
        if (report.metrics) {
            std::printf("; length %.4f", report.metrics->length * f.resolution);
            if (report.metrics->min_clearance)
                std::printf(", min clearance %.3f", *report.metrics->min_clearance * f.resolution);
            if (report.metrics->mean_clearance)
                std::printf(", mean clearance %.3f",
                            *report.metrics->mean_clearance * f.resolution);
            if (report.metrics->path_cost)
                std::printf(", path cost %.4f", *report.metrics->path_cost * f.resolution);
            if (report.metrics->near_length)
                std::printf(", near obstacles %.4f (within %.4g)",
                            *report.metrics->near_length * f.resolution,
                            report.metrics->near_distance * f.resolution);
        }
        std::printf(" (map units)\n");
    }
    if (a.print_indices && r.solved()) {
        std::printf("path indices:");
        for (Cell c : r.path) std::printf(" %lld", static_cast<long long>(to_paper_index(c, w)));
        std::printf("\n");
    }
}

/// False when there is no map to draw (its read was cut short by the time budget).
bool write_pictures(const PlanArgs& a, const PlanRequest& request, const PlanningMap& map,
                    const Problem& problem, const PlanReport& report) {
    if (a.png_file.empty() && a.svg_file.empty()) return true;
    if (!map.complete) {
        std::fprintf(stderr, "warning: no picture: the time budget ended while the map was read\n");
        return false;
    }
    MapPicture pic;
    pic.grid = &map.grid;
    pic.original = &map.original;
    if (!map.costs.empty()) pic.costs = &map.costs;
    pic.start = problem.start;
    pic.goal = problem.goal;
    pic.max_px = a.picture_size;
    if (map.frame_given) pic.frame = map.frame;
    if (!map.unknown.empty()) pic.unknown = &map.unknown;
    std::ostringstream title;
    title << request.planner << "  seed " << request.seed;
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
        raw.label = request.planner + " (grid path)";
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
    return true;
}

/// Refuses an empty file name ("--json ''"), which would otherwise mean "not given".
CLI::Validator output_file() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            return text.empty() ? "the file name is empty (name a file, or '-' for stdout)" : "";
        },
        "FILE");
}

/// Checks every output now, so an unwritable destination is refused before planning; opens
/// nothing (a FIFO's reader sees nothing yet). True when one of them goes to stdout.
bool check_outputs(const PlanArgs& a) {
    const std::pair<const char*, const std::string*> outputs[] = {{"--json", &a.json_file},
                                                                  {"--png", &a.png_file},
                                                                  {"--svg", &a.svg_file},
                                                                  {"--path-out", &a.path_out}};
    std::string on_stdout;
    for (const auto& [option, file] : outputs) {
        if (file->empty()) continue;
        check_output(*file);
        if (!is_stdout(*file)) continue;
        if (!on_stdout.empty()) {
            throw ConfigError(on_stdout + " and " + option +
                              " both go to stdout; only one output can be '-'");
        }
        on_stdout = option;
    }
    // Two options on one file would silently keep only the one written last.
    std::vector<NamedOutput> given;
    for (const auto& [option, file] : outputs) {
        if (!file->empty()) given.push_back({option, *file});
    }
    check_distinct_outputs(given);
    if (on_stdout == "--png" && ::isatty(STDOUT_FILENO)) {
        throw ConfigError(
            "--png '-': a PNG is binary and stdout is a terminal; redirect stdout "
            "or name a file");
    }
    return !on_stdout.empty();
}

int run_plan(const PlanArgs& a) {
    PlanRequest request = a.options.request();
    if (!a.png_file.empty() || !a.svg_file.empty()) request.picture_px = a.picture_size;
    // Everything that can be checked before the map is read or the planner runs.
    const PlanSetup setup = check_plan_request(request);
    // With an output on stdout, the summary is not printed (it would mix into that output).
    const bool to_stdout = check_outputs(a);
    const bool path_out = !a.path_out.empty();
    const PathFileFormat path_format =
        path_out ? path_file_format(a.path_out) : PathFileFormat::Csv;

    // The budget covers the whole command: reading and preparing the map counts against it.
    StopCondition stop;
    if (request.time_budget > 0) stop.set_time_budget(request.time_budget);
    auto planner = setup.make_planner();
    const PlanningMap map = prepare_plan_map(setup, *planner, &stop);
    for (const std::string& w : map.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const Problem problem = plan_problem(setup, map);
    // Endpoint errors are input errors (ConfigError): nothing is written.
    const PlanOutcome outcome = run_plan_request(setup, map, *planner, &stop);
    const PlanReport& report = outcome.report;
    for (const std::string& w : report.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    // Its large arrays apart: their text is written straight from the numbers.
    const PlanDocument parts = plan_document_parts(outcome, map);
    const nlohmann::json& doc = parts.head;
    const bool drawn = write_pictures(a, request, map, problem, report);
    if (path_out) {
        // Without a path, an empty path: a file from an earlier run must not pass for this one.
        nlohmann::json props = {{"planner", outcome.run.planner},
                                {"seed", outcome.run.seed},
                                {"status", doc["status"]},
                                {"metrics", doc["metrics"]},
                                {"smoothed_metrics", doc["smoothed_metrics"]},
                                {"smoothing", doc["smoothing"]}};
        write_path_file(a.path_out, path_format, map.frame.name,
                        report.result.solved() ? map_poses(map.frame, map.grid.height(),
                                                           output_waypoints(outcome.run, report))
                                               : std::vector<MapPose>{},
                        props);
    }
    if (!a.json_file.empty()) {
        std::string text = parts.text(1);
        text.push_back('\n');
        write_file(a.json_file, text);
    }
    if (!to_stdout) {
        print_summary(a, request, map, problem, report);
        if (drawn && !a.png_file.empty()) std::printf("wrote %s\n", a.png_file.c_str());
        if (drawn && !a.svg_file.empty()) std::printf("wrote %s\n", a.svg_file.c_str());
        if (!a.json_file.empty()) std::printf("wrote %s\n", a.json_file.c_str());
        if (path_out && a.path_out != "-") {
            std::printf("wrote %s%s\n", a.path_out.c_str(),
                        report.result.solved() ? "" : " (no path: an empty path)");
        }
        flush_stdout();
    }

    return report.result.solved() ? kExitFound : kExitNoPath;
}

}  // namespace

void add_plan_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<PlanArgs>();
    CLI::App* cmd = app.add_subcommand("plan", "plan a path on a map and report its metrics");
    args->options
        .add_map_file(*cmd,
                      "map file: 0/1 matrix text, MovingAI .map, ROS .yaml (+ image), .pgm, .png, "
                      "or a .json scene of obstacles; '-' reads a map from standard input (format "
                      "by content or --format)")
        ->required();
    args->options.add_endpoint_options(*cmd);
    args->options.add_planner_options(*cmd, "saco");
    args->options.add_map_options(*cmd);
    args->options.add_motion_options(*cmd);
    args->options.add_result_options(*cmd);
    cmd->add_option("--json", args->json_file,
                    "write the result as JSON to FILE ('-' = stdout; a file is replaced "
                    "atomically, a link followed, a FIFO or device written through)")
        ->check(output_file());
    cmd->add_option("--png", args->png_file,
                    "draw the map and the path into a PNG file ('-' = stdout, refused when "
                    "stdout is a terminal)")
        ->check(output_file());
    cmd->add_option("--svg", args->svg_file,
                    "draw the map and the path into an SVG file ('-' = stdout)")
        ->check(output_file());
    cmd->add_option("--picture-size", args->picture_size,
                    "longest side of the --png/--svg picture in pixels; large maps get smaller "
                    "cells (below a pixel: a pixel shows an obstacle if any of its cells is one)")
        ->check(CLI::Range(64, 16384))
        ->capture_default_str();
    cmd->add_option("--path-out", args->path_out,
                    "write the path in the map frame to FILE: .csv (x,y,yaw), .geojson (a "
                    "LineString Feature with the metrics), .yaml (nav_msgs/Path as ros2 topic "
                    "echo prints it); the smoothed waypoints, else the grid path's cells; "
                    "without a path, an empty path (no rows, a null geometry, no poses)")
        ->check(output_file());
    cmd->add_flag("--indices", args->print_indices, "print the path as the paper's cell indices");
    cmd->add_flag("--fsync", args->fsync,
                  "wait until each output file is on the disk before it replaces its target "
                  "(safe from a system crash too; without it the replace is still atomic for "
                  "any failure of saco)");
    cmd->callback([args, &exit_code] {
        set_sync_outputs(args->fsync);
        exit_code = run_plan(*args);
    });
}

}  // namespace saco::cli
