#include "saco/io/json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <type_traits>

#include "saco/io/json_text.hpp"
#include "saco/io/version.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {

using nlohmann::json;

namespace {

/// nlohmann's DOM keeps no positions, so the parser reads through this iterator, which counts
/// lines as it goes: errors and parse events then know their line.
struct LineCounter {
    std::int64_t line = 1;       // line of the next character
    std::int64_t last_line = 1;  // line of the last character read
};

class CountingIterator {
  public:
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    CountingIterator(const char* p, LineCounter* counter) : p_(p), counter_(counter) {}
    reference operator*() const { return *p_; }
    CountingIterator& operator++() {
        counter_->last_line = counter_->line;
        if (*p_ == '\n') ++counter_->line;
        ++p_;
        return *this;
    }
    CountingIterator operator++(int) {
        CountingIterator old = *this;
        ++*this;
        return old;
    }
    friend bool operator==(const CountingIterator& a, const CountingIterator& b) {
        return a.p_ == b.p_;
    }

  private:
    const char* p_;
    LineCounter* counter_;
};

/// "[json.exception.parse_error.101] parse error at line 1, column 2: msg" -> "msg".
std::string strip_json_prefix(std::string msg) {
    if (!msg.empty() && msg.front() == '[') {
        const auto end = msg.find("] ");
        if (end != std::string::npos) msg.erase(0, end + 2);
    }
    if (msg.rfind("parse error", 0) == 0) {
        const auto colon = msg.find(": ");
        if (colon != std::string::npos) msg.erase(0, colon + 2);
    }
    return msg;
}

template <class Json>
Json parse_bounded(std::string_view text, const std::string& name, const JsonLimits& limits,
                   const JsonFilter* filter, std::int64_t first_line) {
    LineCounter counter{first_line, first_line};
    int depth = 0;
    std::int64_t values = 0;
    const auto count_value = [&] {
        if (++values > limits.max_values) {
            throw LimitError(name + ":" + std::to_string(counter.last_line) +
                             ": JSON document has more than " + std::to_string(limits.max_values) +
                             " values (the limit for this kind of file)");
        }
    };
    // The depth is checked as each object or array opens, before the parser goes deeper: the
    // DOM never holds more than max_depth levels, so nothing downstream recurses further.
    const auto cb = [&](int d, JsonEvent event, Json& parsed) -> bool {
        switch (event) {
            case JsonEvent::object_start:
            case JsonEvent::array_start:
                if (++depth > limits.max_depth) {
                    throw JsonParseError(
                        name, counter.last_line,
                        "JSON nested deeper than " + std::to_string(limits.max_depth) + " levels");
                }
                count_value();
                break;
            case JsonEvent::object_end:
            case JsonEvent::array_end:
                --depth;
                break;
            case JsonEvent::value:
                count_value();
                break;
            case JsonEvent::key:
                break;
        }
        if constexpr (std::is_same_v<Json, json>) {
            if (filter != nullptr && *filter) return (*filter)(d, event, parsed, counter.last_line);
        }
        return true;
    };
    try {
        return Json::parse(CountingIterator(text.data(), &counter),
                           CountingIterator(text.data() + text.size(), &counter), cb,
                           /*allow_exceptions=*/true, /*ignore_comments=*/false);
    } catch (const json::parse_error& e) {
        // e.byte is the 1-based index of the character the parser failed on.
        const std::size_t end = std::min(e.byte > 0 ? e.byte - 1 : 0, text.size());
        const auto line =
            first_line +
            std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n');
        throw JsonParseError(name, line, "invalid JSON: " + strip_json_prefix(e.what()));
    } catch (const json::exception& e) {
        // A number out of double's range ("number overflow parsing '1e999'"): no position comes
        // with it, but the parser has just read the number.
        throw JsonParseError(name, counter.last_line,
                             "invalid JSON: " + strip_json_prefix(e.what()));
    }
}

}  // namespace

json parse_json(std::string_view text, const std::string& name, const JsonLimits& limits,
                const JsonFilter& filter, std::int64_t first_line) {
    return parse_bounded<json>(text, name, limits, &filter, first_line);
}

nlohmann::ordered_json parse_ordered_json(std::string_view text, const std::string& name,
                                          const JsonLimits& limits) {
    return parse_bounded<nlohmann::ordered_json>(text, name, limits, nullptr, 1);
}

std::string dump_json(const json& doc, int indent) {
    return doc.dump(indent, ' ', false, json::error_handler_t::replace);
}

std::string dump_json(const nlohmann::ordered_json& doc, int indent) {
    return doc.dump(indent, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

json json_number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

json to_json(Cell c) { return json::array({c.x, c.y}); }

json to_json(Point p) { return json::array({json_number(p.x), json_number(p.y)}); }

json to_json(const PathMetrics& m) {
    return {{"length", json_number(m.length)},
            {"inflection_points", m.inflection_points},
            {"turn_deg", json_number(m.turn_deg)},
            {"max_turn_deg", json_number(m.max_turn_deg)},
            {"min_clearance", m.min_clearance ? json_number(*m.min_clearance) : json(nullptr)},
            {"mean_clearance", m.mean_clearance ? json_number(*m.mean_clearance) : json(nullptr)},
            {"path_cost", m.path_cost ? json_number(*m.path_cost) : json(nullptr)},
            {"near_distance", m.near_length ? json_number(m.near_distance) : json(nullptr)},
            {"near_length", m.near_length ? json_number(*m.near_length) : json(nullptr)}};
}

json to_json(const SearchStats& s) {
    json out = {{"runtime_ms", json_number(s.runtime_ms)},
                {"setup_ms", json_number(s.setup_ms)},
                {"load_ms", json_number(s.load_ms)},
                {"smooth_ms", json_number(s.smooth_ms)},
                {"metrics_ms", json_number(s.metrics_ms)},
                {"region_cells", s.region_cells},
                {"expansions", s.expansions},
                {"generated", s.generated},
                {"iterations", s.iterations},
                {"ant_steps", s.ant_steps},
                {"dead_end_ants", s.dead_end_ants},
                {"best_found_at_iteration",
                 s.best_found_at_iteration ? json(*s.best_found_at_iteration) : json(nullptr)}};
    // Only a query that built per-map tables (a warm map's first) has them.
    if (s.precompute_bytes > 0) {
        out["precompute_ms"] = json_number(s.precompute_ms);
        out["precompute_bytes"] = s.precompute_bytes;
    }
    return out;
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

std::int64_t max_output_waypoints(std::int64_t max_memory_bytes) {
    const double by_memory = std::floor(static_cast<double>(max_memory_bytes) / kWaypointBytes);
    return by_memory < static_cast<double>(kMaxWaypoints) ? static_cast<std::int64_t>(by_memory)
                                                          : kMaxWaypoints;
}

void check_output_waypoints(double count, double length, double spacing,
                            std::int64_t max_memory_bytes, bool at_least) {
    const std::int64_t limit = max_output_waypoints(max_memory_bytes);
    if (!(count > static_cast<double>(limit))) return;
    char buf[512];
    const auto number = [](double v) {
        char b[64];
        std::snprintf(b, sizeof b, v < 1e12 ? "%.0f" : "%.3g", v);
        return std::string(b);
    };
    std::string text;
    std::snprintf(buf, sizeof buf,
                  "--waypoint-spacing %g: %s %s waypoints along %s%.4g map units%s", spacing,
                  at_least ? "at least" : "about", number(count).c_str(),
                  at_least ? "the " : "the path's ", length, at_least ? " from start to goal" : "");
    text = buf;
    if (limit < kMaxWaypoints) {
        std::snprintf(buf, sizeof buf,
                      ", over the limit of %lld waypoints (--max-memory %g MiB at %g bytes a "
                      "waypoint)",
                      static_cast<long long>(limit),
                      static_cast<double>(max_memory_bytes) / (1024.0 * 1024.0), kWaypointBytes);
    } else {
        std::snprintf(buf, sizeof buf, ", over the limit of %lld waypoints a run writes",
                      static_cast<long long>(limit));
    }
    text += buf;
    if (limit > 2 && length > 0.0) {
        // Rounded up, so the spacing suggested is enough.
        std::snprintf(buf, sizeof buf, "; give a spacing of at least %.3g",
                      length / static_cast<double>(limit - 2) * 1.001);
        text += buf;
    }
    throw LimitError(text);
}

std::vector<Point> output_waypoints(const RunDescription& run, const PlanReport& report) {
    std::vector<Point> pts = report.smoothing == SmoothMode::None || report.waypoints.empty()
                                 ? to_points(report.result.path)
                                 : report.waypoints;
    if (run.waypoint_spacing > 0.0) {
        const double spacing = run.waypoint_spacing / run.frame.resolution;  // in cells
        double length = 0.0;                                                 // in cells
        for (std::size_t i = 1; i < pts.size(); ++i)
            length += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);
        check_output_waypoints(resampled_size_bound(pts, spacing), length * run.frame.resolution,
                               run.waypoint_spacing, run.max_memory_bytes, false);
        pts = resample_polyline(pts, spacing);
    }
    return pts;
}

json metrics_json(const PathMetrics& m, double resolution) {
    json j = to_json(m);
    j["length_m"] = json_number(m.length * resolution);
    j["min_clearance_m"] =
        m.min_clearance ? json_number(*m.min_clearance * resolution) : json(nullptr);
    j["mean_clearance_m"] =
        m.mean_clearance ? json_number(*m.mean_clearance * resolution) : json(nullptr);
    j["path_cost_m"] = m.path_cost ? json_number(*m.path_cost * resolution) : json(nullptr);
    j["near_distance_m"] =
        m.near_length ? json_number(m.near_distance * resolution) : json(nullptr);
    j["near_length_m"] = m.near_length ? json_number(*m.near_length * resolution) : json(nullptr);
    return j;
}

namespace {
/// The map's size as the run description or the grid gives it; null when neither knows it (a
/// read cut short before the map's header).
json map_size(std::int32_t given, std::int32_t grid) {
    if (given > 0) return given;
    return grid > 0 ? json(grid) : json(nullptr);
}
}  // namespace

PlanDocument plan_parts(const RunDescription& run, const Problem& problem,
                        const PlanReport& report) {
    const PlanResult& r = report.result;
    PlanDocument out;
    json& doc = out.head;
    doc["schema_version"] = kJsonSchemaVersion;
    doc["saco_version"] = std::string(version());
    doc["planner"] = run.planner;
    doc["params"] = params_json(run.params);
    doc["seed"] = run.seed;
    doc["threads"] = run.threads;
    doc["map"] = {{"file", run.map_file},
                  {"format", run.map_format},
                  {"width", map_size(run.map_width, problem.grid.width())},
                  {"height", map_size(run.map_height, problem.grid.height())},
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
    doc["warnings"] = report.warnings;
    out.path = r.path;
    const std::int32_t h = problem.grid.height();
    out.path_map.reserve(r.path.size());
    for (Cell c : r.path) out.path_map.push_back(cell_to_world(run.frame, h, c));
    doc["metrics"] =
        report.metrics ? metrics_json(*report.metrics, run.frame.resolution) : json(nullptr);
    doc["cost"] = r.solved() ? json_number(r.cost) : json(nullptr);
    doc["smoothing"] = std::string(to_string(report.smoothing));
    out.has_waypoints = report.smoothing != SmoothMode::None && r.solved();
    if (out.has_waypoints) out.waypoints = report.waypoints;
    out.has_waypoints_map =
        r.solved() && (report.smoothing != SmoothMode::None || run.waypoint_spacing > 0.0);
    if (out.has_waypoints_map)
        out.waypoints_map = map_poses(run.frame, h, output_waypoints(run, report));
    if (run.waypoint_spacing > 0.0) doc["waypoint_spacing_m"] = json_number(run.waypoint_spacing);
    doc["smoothed_metrics"] = report.smoothed_metrics
                                  ? metrics_json(*report.smoothed_metrics, run.frame.resolution)
                                  : json(nullptr);
    doc["stats"] = to_json(r.stats);
    out.trace = r.trace;
    return out;
}

json PlanDocument::tree() const {
    json doc = head;
    json p = json::array();
    for (Cell c : path) p.push_back(to_json(c));
    doc["path"] = std::move(p);
    json pm = json::array();
    for (Point w : path_map) pm.push_back({json_number(w.x), json_number(w.y)});
    doc["path_map"] = std::move(pm);
    if (has_waypoints) {
        json wp = json::array();
        for (Point q : waypoints) wp.push_back(to_json(q));
        doc["waypoints"] = std::move(wp);
    } else {
        doc["waypoints"] = nullptr;
    }
    if (has_waypoints_map) {
        json wm = json::array();
        for (const MapPose& q : waypoints_map)
            wm.push_back({json_number(q.x), json_number(q.y), json_number(q.yaw)});
        doc["waypoints_map"] = std::move(wm);
    } else {
        doc["waypoints_map"] = nullptr;
    }
    json t = json::array();
    for (const auto& tp : trace) t.push_back(to_json(tp));
    doc["trace"] = std::move(t);
    return doc;
}

namespace {

/// The large members, in the order of a json object's keys (std::less on the names).
enum class Large { Path, PathMap, Trace, Waypoints, WaypointsMap };
struct LargeMember {
    std::string_view name;
    Large which;
};
constexpr LargeMember kLarge[] = {{"path", Large::Path},
                                  {"path_map", Large::PathMap},
                                  {"trace", Large::Trace},
                                  {"waypoints", Large::Waypoints},
                                  {"waypoints_map", Large::WaypointsMap}};

/// Two points a row, as to_json(Point) and path_map's rows; three for poses.
void write_points(JsonTextWriter& w, const std::vector<Point>& points) {
    w.begin_array();
    for (const Point p : points) {
        const double xy[2] = {p.x, p.y};
        w.row(xy, 2);
    }
    w.end_array();
}

void write_large(JsonTextWriter& w, const PlanDocument& d, Large which) {
    switch (which) {
        case Large::Path:
            w.begin_array();
            for (const Cell c : d.path) {
                const std::int32_t xy[2] = {c.x, c.y};
                w.row(xy, 2);
            }
            w.end_array();
            break;
        case Large::PathMap:
            write_points(w, d.path_map);
            break;
        case Large::Waypoints:
            if (d.has_waypoints) {
                write_points(w, d.waypoints);
            } else {
                w.null();
            }
            break;
        case Large::WaypointsMap:
            if (!d.has_waypoints_map) {
                w.null();
                break;
            }
            w.begin_array();
            for (const MapPose& p : d.waypoints_map) {
                const double pose[3] = {p.x, p.y, p.yaw};
                w.row(pose, 3);
            }
            w.end_array();
            break;
        case Large::Trace:
            // A point is small and to_json(TracePoint) names its members: one tree each.
            w.begin_array();
            for (const TracePoint& t : d.trace) w.value(to_json(t));
            w.end_array();
            break;
    }
}

}  // namespace

std::string PlanDocument::text(int indent) const {
    std::string out;
    // About 20 bytes a number at indent 1: one reservation for the whole document.
    const std::size_t numbers = 2 * path.size() + 2 * path_map.size() + 2 * waypoints.size() +
                                3 * waypoints_map.size() + 6 * trace.size();
    out.reserve(4096 + 24 * numbers);
    JsonTextWriter w(out, indent);
    w.begin_object();
    // The head's members and the large ones merged in key order, as the tree holds them.
    std::size_t next = 0;
    // The large members before `key` (all that are left without one).
    const auto large_before = [&](const std::string_view* key) {
        for (; next < std::size(kLarge) && (key == nullptr || kLarge[next].name < *key); ++next) {
            w.key(kLarge[next].name);
            write_large(w, *this, kLarge[next].which);
        }
    };
    for (const auto& [key, value] : head.items()) {
        const std::string_view k = key;
        large_before(&k);
        w.key(k);
        w.value(value);
    }
    large_before(nullptr);
    w.end_object();
    return out;
}

json plan_json(const RunDescription& run, const Problem& problem, const PlanReport& report) {
    return plan_parts(run, problem, report).tree();
}

}  // namespace saco
