#include "saco/setup/plan_request.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/frame.hpp"
#include "saco/core/suggest.hpp"
#include "saco/io/json_reader.hpp"

namespace saco {
namespace {

using nlohmann::json;

// --- checking a request -------------------------------------------------------------------

/// Messages name the option as the asking front-end spells it.
struct Namer {
    OptionSpelling spelling;
    std::string operator()(std::string_view key) const { return option_name(key, spelling); }
};

std::string g6(double v) {
    char buf[32];
    saco::format_c(buf, sizeof buf, "%.6g", v);
    return buf;
}

void require_finite(double v, const std::string& name, const char* what) {
    if (!std::isfinite(v)) throw ConfigError(name + " must be " + what);
}

/// A finite number >= 0 (> 0 when `positive`), `what` describing it ("a margin >= 0 cells").
void check_number(double v, const std::string& name, bool positive, const char* what) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : v < 0.0))
        throw ConfigError(name + " " + g6(v) + " must be " + what);
}

MapFrame checked_frame(const PlanRequest& r, const Namer& name) {
    MapFrame f;
    if (r.resolution) {
        check_number(*r.resolution, name("resolution"), true,
                     "a finite number > 0 (map units per cell)");
        f.resolution = *r.resolution;
    }
    if (r.origin) {
        const std::vector<double>& o = *r.origin;
        if (o.size() != 2 && o.size() != 3)
            throw ConfigError(name("origin") + " must be X,Y or X,Y,YAW");
        require_finite(o[0], name("origin"), "X,Y[,YAW] of finite numbers");
        require_finite(o[1], name("origin"), "X,Y[,YAW] of finite numbers");
        f.origin_x = o[0];
        f.origin_y = o[1];
        if (o.size() == 3) f.origin_yaw = o[2];
        if (const std::string p = yaw_problem(f.origin_yaw); !p.empty())
            throw ConfigError(name("origin") + ": " + p);
    }
    validate(f);
    return f;
}

// --- running it ---------------------------------------------------------------------------

/// Free in the map as read, blocked after inflation (and not unknown).
bool in_margin(const PlanningMap& map, Cell c) {
    return map.complete && map.grid.in_bounds(c) && map.original.is_free(c) &&
           !map.grid.is_free(c) && !map.is_unknown(c) &&
           (map.costs.empty() || map.costs.at(c) != kLethalCost);
}

/// The words of plan_on_map's messages: points and lengths in the units the request used.
struct EndpointWords {
    const PlanningMap& map;
    const EndpointHandling& h;

    /// A cell: "(3,4)", or its centre in map units "(1.25, 2.5)".
    std::string place(Cell c) const {
        if (!h.map_frame) return to_string(c);
        return point(cell_to_world(map.frame, map.height(), c));
    }
    static std::string point(Point p) {
        char text[80];
        saco::format_c(text, sizeof text, "(%.6g, %.6g)", p.x, p.y);
        return text;
    }
    /// "start (3,4)", or the point as given in map units.
    std::string endpoint(Cell c, bool goal) const {
        const std::string what = goal ? "goal " : "start ";
        const std::optional<Point>& given = goal ? h.goal_point : h.start_point;
        if (h.map_frame && given) return what + point(*given);
        return what + place(c);
    }
    /// "1.414 cells", or "0.0707 map units".
    std::string length(double cells) const {
        char text[64];
        if (h.map_frame) {
            saco::format_c(text, sizeof text, "%.4g map units", cells * map.frame.resolution);
        } else {
            saco::format_c(text, sizeof text, "%.4g %s", cells, cells == 1.0 ? "cell" : "cells");
        }
        return text;
    }
    /// Weighed costs make the way out the cheapest by the objective, not the shortest.
    static std::string way(const Problem& problem) {
        return weighs_costs(problem) ? "cheapest" : "shortest";
    }
    std::string escape(const EndpointEscape& e, const Problem& problem) const {
        const EscapeRoute& r = e.route;
        if (e.direct) {
            return endpoint(problem.start, false) + " is inside the inflation margin of an " +
                   "obstacle: the path reaches the " + endpoint(problem.goal, true) +
                   " without leaving it, " + length(r.length) +
                   " through cells free in the map as read";
        }
        if (e.goal) {
            return endpoint(problem.goal, true) + " is inside the inflation margin of an " +
                   "obstacle: planned to " + place(r.exit(true)) + ", the end of its " +
                   way(problem) + " way in through cells free in the map as read (" +
                   length(r.length) + ")";
        }
        return endpoint(problem.start, false) + " is inside the inflation margin of an " +
               "obstacle: planned from " + place(r.exit(false)) + ", the end of its " +
               way(problem) + " way out through cells free in the map as read (" +
               length(r.length) + ")";
    }
};

/// The pheromone field of `view` downsampled to at most `size` cells a side (block maxima).
json pheromone_json(const IterationView& view, const Grid& grid, int size) {
    const std::int64_t w = grid.width(), h = grid.height();
    const std::int64_t block = std::max<std::int64_t>(1, (std::max(w, h) + size - 1) / size);
    const std::int64_t ow = (w + block - 1) / block, oh = (h + block - 1) / block;
    std::vector<double> values(static_cast<std::size_t>(ow * oh), 0.0);
    for (std::int64_t y = 0; y < h; ++y) {
        for (std::int64_t x = 0; x < w; ++x) {
            double& v = values[static_cast<std::size_t>((y / block) * ow + x / block)];
            v = std::max(
                v, view.pheromone({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)}));
        }
    }
    double m = 0.0;
    json out_values = json::array();
    for (double v : values) {
        m = std::max(m, v);
        out_values.push_back(json_number(v));
    }
    return {
        {"width", ow}, {"height", oh}, {"max", json_number(m)}, {"values", std::move(out_values)}};
}

/// Refuses a trace that would hold too many numbers, before the run.
void check_trace_size(const PlanSetup& setup, const Grid& grid) {
    const PlanTraceOptions& t = *setup.request.trace;
    const double total = setup.params.values().count("iterations")
                             ? static_cast<double>(setup.params.integer("iterations"))
                             : 1.0;
    const double frames = std::floor(total / static_cast<double>(t.every)) + 1.0;
    const std::int64_t side = std::max(grid.width(), grid.height());
    const double cells =
        std::pow(std::min<double>(t.pheromone_size, static_cast<double>(side)), 2.0);
    const double per_frame = cells + 2.0 * (grid.width() + grid.height());
    if (frames * per_frame > kMaxTraceValues) {
        char text[256];
        saco::format_c(text, sizeof text,
                       "%s: the trace would hold %.0f frames of about %.0f numbers, over the "
                       "limit of %.0f; raise trace.every or lower trace.pheromone_size",
                       option_name("trace", setup.request.spelling).c_str(), frames, per_frame,
                       kMaxTraceValues);
        throw LimitError(text);
    }
}

}  // namespace

std::string option_name(std::string_view key, OptionSpelling spelling) {
    std::string out(key);
    if (spelling == OptionSpelling::Key) return out;
    std::replace(out.begin(), out.end(), '_', '-');
    return "--" + out;
}

PlanContext PlanSetup::context(const StopCondition* stop) const {
    PlanContext c;
    c.seed = request.seed;
    c.threads = static_cast<int>(request.threads);
    c.limits = limits;
    c.stop = stop;
    c.warm = warm;
    return c;
}

PlanSetup check_plan_request(const PlanRequest& r) {
    const Namer name{r.spelling};
    PlanSetup s;
    s.request = r;
    // The map's reading and preparation.
    PlanningMapOptions& o = s.map_options;
    o.read.format = parse_map_format(r.format);
    if (r.unknown != "blocked" && r.unknown != "free")
        throw ConfigError(name("unknown") + " '" + r.unknown + "' is not one of blocked, free");
    o.read.unknown_is_blocked = r.unknown == "blocked";
    o.read.strict = r.strict;
    check_number(r.max_cells, name("max_cells"), true, "a finite number > 0 (cells)");
    o.read.max_cells = static_cast<std::int64_t>(std::min(r.max_cells, 9.0e18));
    if (r.inflate) {
        check_number(*r.inflate, name("inflate"), false, "a finite margin >= 0 cells");
        o.inflate = r.inflate;
    }
    if (r.inflation_rule) o.rule = parse_inflation_rule(*r.inflation_rule);
    if (r.inflate && r.robot_radius)
        throw ConfigError("give the margin either as " + name("inflate") + " (cells) or as " +
                          name("robot_radius") + " (map units), not both");
    if (r.resolution || r.origin) o.frame = checked_frame(r, name);
    if (r.robot_radius) {
        check_number(*r.robot_radius, name("robot_radius"), false,
                     "a finite distance >= 0 (map units)");
        o.robot_radius = r.robot_radius;
    }
    // The cost layer.
    if (r.inflation_radius && r.costmap)
        throw ConfigError("give the costs either as " + name("inflation_radius") + " or as " +
                          name("costmap") + ", not both");
    if (r.cost_layer_given && (r.inflation_radius || r.costmap))
        throw ConfigError("give the costs either as costs, as " + name("inflation_radius") +
                          " or as " + name("costmap") + ", not more than one");
    if (r.cost_scaling_factor && !r.inflation_radius)
        throw ConfigError(name("cost_scaling_factor") + " needs " + name("inflation_radius"));
    if (r.inflation_radius) {
        check_number(*r.inflation_radius, name("inflation_radius"), false,
                     "a finite distance >= 0 (map units)");
        CostInflation c;
        c.inflation_radius = *r.inflation_radius;
        c.cost_scaling_factor = r.cost_scaling_factor.value_or(kNav2CostScalingFactor);
        check_number(c.cost_scaling_factor, name("cost_scaling_factor"), false,
                     "a finite number >= 0 (per map unit)");
        o.cost_inflation = c;
    }
    if (r.costmap) {
        if (r.costmap->empty()) throw ConfigError(name("costmap") + " needs a file");
        o.costmap = *r.costmap;
    }
    check_number(r.cost_travel_multiplier, name("cost_travel_multiplier"), false,
                 "a finite number >= 0 (0 = binary planning)");
    if (r.cost_travel_multiplier > 0.0 && !r.inflation_radius && !r.costmap && !r.cost_layer_given)
        throw ConfigError(name("cost_travel_multiplier") + " needs a cost layer: " +
                          name("inflation_radius") + " or " + name("costmap"));
    // The endpoints.
    if (r.frame != "grid" && r.frame != "map")
        throw ConfigError(name("frame") + " '" + r.frame + "' is not one of grid, map");
    s.map_frame = r.frame == "map";
    if (const auto policy = find_enum_name(kInMarginNames, r.in_margin)) {
        s.in_margin = *policy;
    } else {
        throw ConfigError(name("in_margin") + " '" + r.in_margin + "' is not one of " +
                          enum_name_list(kInMarginNames));
    }
    for (const auto& [e, what] : {std::pair{&r.start, "start"}, std::pair{&r.goal, "goal"}}) {
        if (!*e) continue;
        if ((*e)->index) {
            if (s.map_frame)
                throw ConfigError(name(std::string(what) + "_index") + " is a grid index: with " +
                                  name("frame") + " map give " + name(what) + " X,Y in map units");
            continue;
        }
        const double x = (*e)->x, y = (*e)->y;
        if (!std::isfinite(x) || !std::isfinite(y))
            throw ConfigError(std::string(what) + " must be a point of finite numbers");
        if (!s.map_frame && (x != std::floor(x) || y != std::floor(y)))
            throw ConfigError(
                std::string(what) + " (" + g6(x) + ", " + g6(y) +
                ") is not a cell: give integers (0-based column, row), or map units with " +
                name("frame") + " map");
    }
    // The motion model and the limits.
    if (r.connectivity != 4 && r.connectivity != 8)
        throw ConfigError(name("connectivity") + " " + std::to_string(r.connectivity) +
                          " must be 4 or 8");
    s.motion.connectivity = r.connectivity == 4 ? Connectivity::Four : Connectivity::Eight;
    s.motion.corner = parse_corner_rule(r.corner);
    if (!std::isfinite(r.max_turn) || r.max_turn < 0.0 || r.max_turn > 180.0)
        throw ConfigError(name("max_turn") + " " + g6(r.max_turn) + " must be in [0, 180] degrees");
    s.constraints.max_turn_deg = r.max_turn;
    check_number(r.max_length, name("max_length"), false, "a finite length >= 0 (0 = no limit)");
    if (r.max_length > 0.0) s.constraints.max_length = r.max_length;
    // The planner and its run.
    s.info = &find_planner(r.planner);
    s.params = resolve_params(s.info->name, s.info->params, r.params);
    check_cost_support(s.info->name, s.info->traits.cost_aware, r.cost_travel_multiplier);
    if (r.threads < 1 || r.threads > 256)
        throw ConfigError(name("threads") + " " + std::to_string(r.threads) + " must be in 1..256");
    check_number(r.time_budget, name("time_budget"), false,
                 "a finite number of seconds >= 0 (0 = none)");
    check_number(r.max_memory, name("max_memory"), true, "a finite number of MiB > 0");
    check_number(r.max_work, name("max_work"), true, "a finite number > 0");
    s.limits.max_memory_bytes = memory_limit_bytes(r.max_memory);
    s.limits.max_work = r.max_work;
    // What comes back.
    s.smoothing = parse_smooth_mode(r.smooth);
    check_number(r.waypoint_spacing, name("waypoint_spacing"), false,
                 "a finite distance >= 0 (map units)");
    if (r.trace) {
        if (r.trace->every < 1 || r.trace->every > 10000000)
            throw ConfigError(name("trace") + ".every must be in 1..10000000");
        if (r.trace->pheromone_size < 1 || r.trace->pheromone_size > kMaxTracePheromoneSize)
            throw ConfigError(name("trace") + ".pheromone_size must be in 1.." +
                              std::to_string(kMaxTracePheromoneSize));
    }
    return s;
}

PlanningMap prepare_plan_map(const PlanSetup& setup, const Planner& planner,
                             const StopCondition* stop, const std::string& image_folder) {
    PlanningMapOptions o = setup.map_options;
    o.stop = stop;
    o.read.stop = stop;
    o.read.image_folder = image_folder;
    // The whole run's memory limit: the readers check it from the map's header.
    RunMemoryPlan memory;
    memory.planner =
        planner_memory(planner, setup.context(nullptr), setup.motion, setup.constraints);
    memory.picture_px = setup.request.picture_px;
    memory.cost_layer = has_cost_layer(o);
    o.read.memory = run_memory_budget(setup.limits.max_memory_bytes, memory);
    return load_planning_map(setup.request.map, o);
}

Problem plan_problem(const PlanSetup& setup, const PlanningMap& map) {
    const PlanRequest& r = setup.request;
    const auto endpoint = [&](const std::optional<EndpointInput>& e, Cell fallback,
                              const char* what) -> Cell {
        if (!e) return fallback;
        if (e->index) return resolve_endpoint(std::nullopt, e->index, map.grid, fallback, what);
        if (setup.map_frame) return world_endpoint(map, Point{e->x, e->y}, what);
        // Beyond 32 bits: outside every map, said as for any cell outside this one.
        const auto clamp = [](double v) {
            return static_cast<std::int32_t>(std::clamp<double>(v, INT32_MIN, INT32_MAX));
        };
        return Cell{clamp(e->x), clamp(e->y)};
    };
    const Cell start = endpoint(r.start, Cell{0, 0}, "start");
    const Cell goal = endpoint(r.goal, Cell{map.width() - 1, map.height() - 1}, "goal");
    Constraints limits = setup.constraints;
    // max_length is in map units in the map frame.
    if (setup.map_frame && std::isfinite(limits.max_length))
        limits.max_length /= map.frame.resolution;
    Problem problem{map.grid, start, goal, setup.motion, limits};
    if (!map.costs.empty()) {
        problem.costs = &map.costs;
        problem.cost_travel_multiplier = r.cost_travel_multiplier;
    }
    return problem;
}

PlanReport plan_on_map(const PlanningMap& map, Planner& planner, const Problem& problem,
                       const PlanContext& context, SmoothMode smoothing,
                       const EndpointHandling& endpoints) {
    PlanReport report;
    report.smoothing = smoothing;
    const StopCondition* stop = context.stop;
    if (stop != nullptr && stop->has_fired()) {
        // The budget ran out while the map was read and prepared: the planner does not start.
        // An endpoint outside the map or on an obstacle is still an input error.
        const Problem as_read{map.original, problem.start, problem.goal, problem.motion,
                              problem.constraints};
        report.result.status = PlanStatus::Solved;  // the endpoints as far as they can be checked
        if (map.complete) {
            report.result.status = check_endpoints(as_read);
        } else if (map.width() > 0) {
            // A read cut short knows the map's size at most (its obstacles were not read).
            for (const auto& [c, what] :
                 {std::pair{problem.start, "start"}, std::pair{problem.goal, "goal"}}) {
                const std::string text = describe_endpoint_problem(map, c, what);
                if (!text.empty()) throw ConfigError(text);
            }
        }
        if (report.result.status == PlanStatus::Solved) {
            if (map.complete) planner.check_limits(as_read, context);
            report.result = stopped_in_setup(PlanResult{}, context, steady_seconds());
            // The time the command took until then.
            report.result.stats.runtime_ms = report.result.stats.setup_ms = stop->elapsed() * 1e3;
            report.result.seed = context.seed;
            report.result.diagnosis =
                map.complete ? "the time budget ended while the map was prepared, before the "
                               "planner started; a longer time budget would help"
                             : "the time budget ended while the map was read, before the "
                               "planner started; a longer time budget would help";
        }
    } else {
        RunOptions options;
        options.smoothing = smoothing;
        // The clearance of the path's cells alone: a query costs what it touches.
        options.clearance_from = &map.original;
        // The smoothed path keeps the margin from the obstacles as read, in exact distance.
        options.keep = {&map.original, map.inflate};
        options.near_distance = near_distance_cells(map);
        if (endpoints.in_margin == InMargin::Escape) options.escape_through = &map.original;
        report = run_planner(planner, problem, context, options);
    }
    report.result.stats.load_ms = map.load_ms;
    const EndpointWords words{map, endpoints};
    // Endpoint errors are input errors: reported as such.
    for (const auto& [status, c, goal] :
         {std::tuple{PlanStatus::InvalidStart, problem.start, false},
          std::tuple{PlanStatus::InvalidGoal, problem.goal, true}}) {
        if (report.result.status != status) continue;
        std::string text = describe_named_endpoint_problem(map, c, words.endpoint(c, goal));
        if (in_margin(map, c)) {
            const std::string option = option_name("in_margin", endpoints.spelling);
            text +=
                " (refused by " + option + " refuse; " + option + " escape lets the path leave it)";
        }
        throw ConfigError(text);
    }
    for (const EndpointEscape& e : report.escapes) {
        if (e.route.found()) {
            report.warnings.push_back(words.escape(e, problem));
        } else {
            // No way out of the margin: the diagnosis names the point as it was given.
            const Cell c = e.goal ? problem.goal : problem.start;
            report.result.diagnosis = words.endpoint(c, e.goal) + " " + std::string(kNoWayOut);
        }
    }
    return report;
}

PlanOutcome run_plan_request(const PlanSetup& setup, const PlanningMap& map, Planner& planner,
                             const StopCondition* stop) {
    const PlanRequest& r = setup.request;
    const Problem problem = plan_problem(setup, map);
    if (r.waypoint_spacing > 0.0) {
        // No path is shorter than the straight line: a spacing that gives too many waypoints
        // along it is refused before planning (the path itself is checked once known).
        const double line = std::hypot(double(problem.goal.x) - problem.start.x,
                                       double(problem.goal.y) - problem.start.y) *
                            map.frame.resolution;
        check_output_waypoints(line / r.waypoint_spacing, line, r.waypoint_spacing,
                               setup.limits.max_memory_bytes, true);
    }
    PlanContext context = setup.context(stop);
    PlanOutcome out;
    // The trace follows the iterations of an iterative planner (its traits).
    IterationObserver observer;
    const bool traced = r.trace && setup.info->traits.iterative;
    if (traced) {
        check_trace_size(setup, map.grid);
        out.iterations = json::array();
        observer.every = r.trace->every;
        observer.on_iteration = [&out, &map,
                                 size = r.trace->pheromone_size](const IterationView& v) {
            json path = json::array();
            for (Cell c : *v.best_path) path.push_back(to_json(c));
            out.iterations.push_back({{"iteration", v.iteration},
                                      {"best_path", std::move(path)},
                                      {"best_length", json_number(v.best_length)},
                                      {"pheromone", pheromone_json(v, map.grid, size)}});
        };
        context.observer = &observer;
    }
    EndpointHandling endpoints;
    endpoints.in_margin = setup.in_margin;
    endpoints.map_frame = setup.map_frame;
    endpoints.spelling = r.spelling;
    if (setup.map_frame) {
        if (r.start && !r.start->index) endpoints.start_point = Point{r.start->x, r.start->y};
        if (r.goal && !r.goal->index) endpoints.goal_point = Point{r.goal->x, r.goal->y};
    }
    out.report = plan_on_map(map, planner, problem, context, setup.smoothing, endpoints);
    out.cost_travel_multiplier = problem.cost_travel_multiplier;
    out.start = problem.start;
    out.goal = problem.goal;
    out.motion = problem.motion;
    out.constraints = problem.constraints;
    RunDescription& run = out.run;
    run.planner = setup.info->name;
    run.params = setup.params;
    run.seed = r.seed;
    run.threads = static_cast<int>(r.threads);
    run.map_file = map.file;
    run.map_format = map.format;
    run.inflate = map.inflate;
    run.frame = map.frame;
    run.waypoint_spacing = r.waypoint_spacing;
    run.max_memory_bytes = setup.limits.max_memory_bytes;
    if (!map.complete) {
        run.map_width = map.width();
        run.map_height = map.height();
    }
    return out;
}

json plan_document(const PlanOutcome& outcome, const PlanningMap& map) {
    return plan_document_parts(outcome, map).tree();
}

PlanDocument plan_document_parts(const PlanOutcome& outcome, const PlanningMap& map) {
    PlanDocument parts = plan_parts(outcome.run, outcome.problem(map.grid), outcome.report);
    json& doc = parts.head;
    if (!outcome.iterations.is_null()) doc["iterations"] = outcome.iterations;
    if (map.costs.empty()) {
        doc["costs"] = nullptr;
    } else {
        const std::optional<CostInflation>& c = map.cost_inflation;
        const auto value = [&c](double CostInflation::*field) {
            return c ? json_number((*c).*field) : json(nullptr);
        };
        const char* source = c ? "inflation" : map.costmap.empty() ? "array" : "costmap";
        doc["costs"] = {
            {"source", source},
            {"inflation_radius", value(&CostInflation::inflation_radius)},
            {"cost_scaling_factor", value(&CostInflation::cost_scaling_factor)},
            {"inscribed_radius", value(&CostInflation::inscribed_radius)},
            {"costmap", map.costmap.empty() ? json(nullptr) : json(printable_path(map.costmap))},
            {"cost_travel_multiplier", json_number(outcome.cost_travel_multiplier)}};
    }
    return parts;
}

PlanRequest plan_request_from_json(const json& body) {
    // Types here, in the JSON reader's words; values in check_plan_request's, as for the CLI.
    JsonDocument doc("plan request");
    const JsonReader top(body, doc);
    top.object();
    static const std::vector<std::string> kKeys = {"map",
                                                   "format",
                                                   "unknown",
                                                   "strict",
                                                   "max_cells",
                                                   "inflate",
                                                   "inflation_rule",
                                                   "resolution",
                                                   "origin",
                                                   "robot_radius",
                                                   "frame",
                                                   "start",
                                                   "goal",
                                                   "start_index",
                                                   "goal_index",
                                                   "in_margin",
                                                   "connectivity",
                                                   "corner",
                                                   "max_turn",
                                                   "max_turn_deg",
                                                   "max_length",
                                                   "planner",
                                                   "params",
                                                   "seed",
                                                   "threads",
                                                   "time_budget",
                                                   "max_memory",
                                                   "max_work",
                                                   "smooth",
                                                   "waypoint_spacing",
                                                   "trace",
                                                   "inflation_radius",
                                                   "cost_scaling_factor",
                                                   "cost_travel_multiplier",
                                                   "costmap"};
    top.check_keys(kKeys);
    if (top.has("max_turn") && top.has("max_turn_deg"))
        top.fail("give 'max_turn' or its old name 'max_turn_deg', not both");
    PlanRequest r;
    r.spelling = OptionSpelling::Key;
    r.map = *top.required("map").string();
    const auto text = [&](const char* key, std::string& out) {
        if (auto v = top.at(key).string()) out = *v;
    };
    const auto number = [&](const char* key, double& out) {
        if (auto v = top.at(key).number()) out = *v;
    };
    const auto optional_number = [&](const char* key, std::optional<double>& out) {
        if (auto v = top.at(key).number()) out = *v;
    };
    const auto whole = [&](const char* key, long long& out) {
        if (auto v = top.at(key).integer()) out = *v;
    };
    text("format", r.format);
    text("unknown", r.unknown);
    if (auto v = top.at("strict").boolean()) r.strict = *v;
    number("max_cells", r.max_cells);
    optional_number("inflate", r.inflate);
    if (auto v = top.at("inflation_rule").string()) r.inflation_rule = *v;
    optional_number("resolution", r.resolution);
    if (top.has("origin")) {
        const JsonReader o = top.at("origin");
        if (o.size() == 3) {
            r.origin = o.numbers(3, JsonRange::any(), "[x, y] or [x, y, yaw]");
        } else {
            r.origin = o.numbers(2, JsonRange::any(), "[x, y] or [x, y, yaw]");
        }
    }
    optional_number("robot_radius", r.robot_radius);
    optional_number("inflation_radius", r.inflation_radius);
    optional_number("cost_scaling_factor", r.cost_scaling_factor);
    if (auto v = top.at("costmap").string()) r.costmap = *v;
    number("cost_travel_multiplier", r.cost_travel_multiplier);
    text("frame", r.frame);
    text("in_margin", r.in_margin);
    for (const char* what : {"start", "goal"}) {
        std::optional<EndpointInput>& e = std::string_view(what) == "start" ? r.start : r.goal;
        const std::string index_key = std::string(what) + "_index";
        if (top.has(what) && top.has(index_key))
            throw ConfigError("give the " + std::string(what) +
                              " either as X,Y or as an index, not both");
        if (top.has(what)) {
            if (auto p = top.at(what).numbers(2, JsonRange::any(), "a point [x, y]"))
                e = EndpointInput::cell((*p)[0], (*p)[1]);
        } else if (auto i = top.at(index_key).integer()) {
            e = EndpointInput::paper_index(*i);
        }
    }
    whole("connectivity", r.connectivity);
    text("corner", r.corner);
    number("max_turn", r.max_turn);
    number("max_turn_deg", r.max_turn);
    number("max_length", r.max_length);
    text("planner", r.planner);
    for (const auto& [key, value] : top.at("params").members("an object of KEY: VALUE")) {
        if (auto t = value.scalar_text()) r.params.emplace_back(key, *t);
    }
    if (auto v = top.at("seed").uint64(0, std::numeric_limits<std::uint64_t>::max(),
                                       DecimalText::Accepted))
        r.seed = *v;
    whole("threads", r.threads);
    number("time_budget", r.time_budget);
    number("max_memory", r.max_memory);
    number("max_work", r.max_work);
    text("smooth", r.smooth);
    number("waypoint_spacing", r.waypoint_spacing);
    if (top.has("trace")) {
        const JsonReader t = top.at("trace");
        t.check_keys({"every", "pheromone_size"});
        PlanTraceOptions trace;
        if (auto v = t.at("every").integer(1, 10000000))
            trace.every = static_cast<std::uint64_t>(*v);
        if (auto v = t.at("pheromone_size").integer(1, kMaxTracePheromoneSize))
            trace.pheromone_size = static_cast<int>(*v);
        r.trace = trace;
    }
    return r;
}

}  // namespace saco
