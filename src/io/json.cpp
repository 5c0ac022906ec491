#include "saco/io/json.hpp"

#include <cmath>

#include "saco/io/version.hpp"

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
    doc["metrics"] = report.metrics ? to_json(*report.metrics) : json(nullptr);
    doc["cost"] = r.solved() ? json_number(r.cost) : json(nullptr);
    doc["smoothing"] = std::string(to_string(report.smoothing));
    if (report.smoothing == SmoothMode::None || !r.solved()) {
        doc["waypoints"] = nullptr;
    } else {
        json wp = json::array();
        for (Point p : report.waypoints) wp.push_back(to_json(p));
        doc["waypoints"] = std::move(wp);
    }
    doc["smoothed_metrics"] =
        report.smoothed_metrics ? to_json(*report.smoothed_metrics) : json(nullptr);
    doc["stats"] = to_json(r.stats);
    json trace = json::array();
    for (const auto& t : r.trace) trace.push_back(to_json(t));
    doc["trace"] = std::move(trace);
    return doc;
}

}  // namespace saco
