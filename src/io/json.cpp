#include "saco/io/json.hpp"

#include <cmath>

#include "saco/io/version.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {

using nlohmann::json;

json json_number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json to_json(Cell c) { return json::array({c.x, c.y}); }

json to_json(Point p) { return json::array({json_number(p.x), json_number(p.y)}); }

json to_json(const PathMetrics& m) {
    return {{"length", json_number(m.length)},
            {"inflection_points", m.inflection_points},
            {"turn_deg", json_number(m.turn_deg)},
            {"max_turn_deg", json_number(m.max_turn_deg)},
            {"min_clearance", m.min_clearance ? json_number(*m.min_clearance) : json(nullptr)}};
}

json to_json(const SearchStats& s) {
    return {{"runtime_ms", json_number(s.runtime_ms)},
            {"setup_ms", json_number(s.setup_ms)},
            {"region_cells", s.region_cells},
            {"expansions", s.expansions},
            {"generated", s.generated},
            {"iterations", s.iterations},
            {"ant_steps", s.ant_steps},
            {"dead_end_ants", s.dead_end_ants},
            {"best_found_at_iteration",
             s.best_found_at_iteration ? json(*s.best_found_at_iteration) : json(nullptr)}};
}

json to_json(const TracePoint& t) {
    return {{"iteration", t.iteration},
            {"best_fitness", json_number(t.best_fitness)},
            {"mean_fitness", json_number(t.mean_fitness)},
            {"best_so_far_fitness", json_number(t.best_so_far_fitness)},
            {"best_length", t.best_length ? json_number(*t.best_length) : json(nullptr)},
            {"successful_ants", t.successful_ants}};
}

json params_json(const ParamValues& params) {
    json out = json::object();
    for (const auto& spec : params.specs()) {
        const double v = params.real(spec.key);
        switch (spec.type) {
            case ParamType::Int:
                out[spec.key] = static_cast<long long>(v);
                break;
            case ParamType::Bool:
                out[spec.key] = v != 0.0;
                break;
            case ParamType::Choice:
                out[spec.key] = params.choice(spec.key);
                break;
            case ParamType::Real:
                out[spec.key] = json_number(v);
                break;
        }
    }
    return out;
}

std::vector<MapPose> map_poses(const MapFrame& frame, std::int32_t height,
                               const std::vector<Point>& points) {
    std::vector<MapPose> out;
    out.reserve(points.size());
    double yaw = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        // The heading of the segment leaving the point; a repeated point keeps the last one.
        if (i + 1 < points.size() && !(points[i + 1] == points[i]))
            yaw = world_yaw(frame, points[i + 1].x - points[i].x, points[i + 1].y - points[i].y);
        const Point w = grid_to_world(frame, height, points[i]);
        out.push_back({w.x, w.y, yaw});
    }
    return out;
}

std::vector<Point> output_waypoints(const RunDescription& run, const PlanReport& report) {
    std::vector<Point> pts = report.smoothing == SmoothMode::None || report.waypoints.empty()
                                 ? to_points(report.result.path)
                                 : report.waypoints;
    if (run.waypoint_spacing > 0.0)
        pts = resample_polyline(pts, run.waypoint_spacing / run.frame.resolution);
    return pts;
}

namespace {
json metrics_json(const PathMetrics& m, double resolution) {
    json j = to_json(m);
    j["length_m"] = json_number(m.length * resolution);
    j["min_clearance_m"] =
        m.min_clearance ? json_number(*m.min_clearance * resolution) : json(nullptr);
    return j;
}
}  // namespace

json plan_json(const RunDescription& run, const Problem& problem, const PlanReport& report) {
    const PlanResult& r = report.result;
    json path = json::array();
    for (Cell c : r.path) path.push_back(to_json(c));
    json doc;
    doc["schema_version"] = kJsonSchemaVersion;
    doc["saco_version"] = std::string(version());
    doc["planner"] = run.planner;
    doc["params"] = params_json(run.params);
    doc["seed"] = run.seed;
    doc["threads"] = run.threads;
    doc["map"] = {{"file", run.map_file},
                  {"format", run.map_format},
                  {"width", problem.grid.width()},
                  {"height", problem.grid.height()},
                  {"inflate", json_number(run.inflate)}};
    doc["frame"] = {{"name", run.frame.name},
                    {"resolution", json_number(run.frame.resolution)},
                    {"origin",
                     {json_number(run.frame.origin_x), json_number(run.frame.origin_y),
                      json_number(run.frame.origin_yaw)}}};
    doc["motion"] = {{"connectivity", static_cast<int>(problem.motion.connectivity)},
                     {"corner", std::string(to_string(problem.motion.corner))}};
    doc["constraints"] = {{"max_turn_deg", json_number(problem.constraints.max_turn_deg)},
                          {"max_length", json_number(problem.constraints.max_length)}};
    doc["start"] = to_json(problem.start);
    doc["goal"] = to_json(problem.goal);
    doc["status"] = std::string(to_string(r.status));
    doc["stop_reason"] = std::string(to_string(r.stop_reason));
    doc["diagnosis"] = r.diagnosis.empty() ? json(nullptr) : json(r.diagnosis);
    doc["path"] = std::move(path);
    const std::int32_t h = problem.grid.height();
    json path_map = json::array();
    for (Cell c : r.path) {
        const Point w = cell_to_world(run.frame, h, c);
        path_map.push_back({json_number(w.x), json_number(w.y)});
    }
    doc["path_map"] = std::move(path_map);
    doc["metrics"] =
        report.metrics ? metrics_json(*report.metrics, run.frame.resolution) : json(nullptr);
    doc["cost"] = r.solved() ? json_number(r.cost) : json(nullptr);
    doc["smoothing"] = std::string(to_string(report.smoothing));
    if (report.smoothing == SmoothMode::None || !r.solved()) {
        doc["waypoints"] = nullptr;
    } else {
        json wp = json::array();
        for (Point p : report.waypoints) wp.push_back(to_json(p));
        doc["waypoints"] = std::move(wp);
    }
    if (!r.solved() || (report.smoothing == SmoothMode::None && run.waypoint_spacing <= 0.0)) {
        doc["waypoints_map"] = nullptr;
    } else {
        json wm = json::array();
        for (const MapPose& p : map_poses(run.frame, h, output_waypoints(run, report)))
            wm.push_back({json_number(p.x), json_number(p.y), json_number(p.yaw)});
        doc["waypoints_map"] = std::move(wm);
    }
    if (run.waypoint_spacing > 0.0) doc["waypoint_spacing_m"] = json_number(run.waypoint_spacing);
    doc["smoothed_metrics"] = report.smoothed_metrics
                                  ? metrics_json(*report.smoothed_metrics, run.frame.resolution)
                                  : json(nullptr);
    doc["stats"] = to_json(r.stats);
    json trace = json::array();
    for (const auto& t : r.trace) trace.push_back(to_json(t));
    doc["trace"] = std::move(trace);
    return doc;
}

}  // namespace saco
