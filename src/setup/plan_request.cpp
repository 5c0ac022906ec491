#include "saco/setup/plan_request.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/suggest.hpp"
#include "saco/io/json.hpp"
#include "saco/planners/registry.hpp"

namespace saco {
namespace {

using nlohmann::json;

[[noreturn]] void bad(const std::string& key, const std::string& what) {
    throw ConfigError("plan request: '" + key + "' " + what);
}

const json& field(const json& j, const char* key) { return j.at(key); }

std::string text_of(const json& j, const std::string& key) {
    if (!j.is_string()) bad(key, "must be a string");
    return j.get<std::string>();
}

/// A finite number in [lo, hi].
double number_of(const json& j, const std::string& key, double lo, double hi) {
    if (!j.is_number()) bad(key, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi) {
        char range[96];
        saco::format_c(range, sizeof range, "must be a finite number in [%g, %g]", lo, hi);
        bad(key, range);
    }
    return v;
}

long long integer_of(const json& j, const std::string& key, long long lo, long long hi) {
    if (j.is_number_integer()) {
        if (j.is_number_unsigned() ? j.get<std::uint64_t>() <= static_cast<std::uint64_t>(hi)
                                   : true) {
            const long long v = j.is_number_unsigned()
                                    ? static_cast<long long>(j.get<std::uint64_t>())
                                    : j.get<long long>();
            if (v >= lo && v <= hi) return v;
        }
    }
    bad(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

Cell cell_of(const json& j, const std::string& key) {
    constexpr long long kMax = std::numeric_limits<std::int32_t>::max();
    if (!j.is_array() || j.size() != 2 || !j[0].is_number_integer() || !j[1].is_number_integer())
        bad(key, "must be a cell [x, y] of two integers");
    return {static_cast<std::int32_t>(integer_of(j[0], key, -kMax, kMax)),
            static_cast<std::int32_t>(integer_of(j[1], key, -kMax, kMax))};
}

std::uint64_t seed_of(const json& j) {
    if (j.is_number_unsigned()) return j.get<std::uint64_t>();
    if (j.is_string()) {
        const std::string t = j.get<std::string>();
        std::uint64_t v = 0;
        const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (!t.empty() && ec == std::errc() && ptr == t.data() + t.size()) return v;
    }
    bad("seed", "must be an integer in [0, 18446744073709551615]");
}

/// A parameter value as `--param KEY=VALUE` would give it.
std::string param_text(const json& j, const std::string& key) {
    if (j.is_boolean()) return j.get<bool>() ? "1" : "0";
    if (j.is_string()) return j.get<std::string>();
    if (j.is_number_integer())
        return j.is_number_unsigned() ? std::to_string(j.get<std::uint64_t>())
                                      : std::to_string(j.get<long long>());
    if (j.is_number()) {
        char buf[40];
        saco::format_c(buf, sizeof buf, "%.17g", j.get<double>());
        return buf;
    }
    bad("params." + key, "must be a number, a boolean or a string");
}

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

}  // namespace

PlanQuery plan_query_from_json(const json& request) {
    if (!request.is_object()) throw ConfigError("plan request: the body must be a JSON object");
    static const std::vector<std::string> kKeys = {
        "map",          "start",      "goal",        "planner",        "params",       "seed",
        "threads",      "smooth",     "inflate",     "inflation_rule", "connectivity", "corner",
        "max_turn_deg", "max_length", "time_budget", "trace"};
    for (const auto& [key, value] : request.items()) {
        if (std::find(kKeys.begin(), kKeys.end(), key) == kKeys.end()) {
            const std::string hint = did_you_mean(key, kKeys);
            throw ConfigError("plan request: unknown key '" + key + "'" +
                              (hint.empty() ? "" : ": " + hint));
        }
    }
    PlanQuery q;
    if (!request.contains("map")) throw ConfigError("plan request: 'map' is required");
    q.map = text_of(field(request, "map"), "map");
    if (request.contains("start")) q.start = cell_of(request["start"], "start");
    if (request.contains("goal")) q.goal = cell_of(request["goal"], "goal");
    if (request.contains("planner")) q.planner = text_of(request["planner"], "planner");
    if (request.contains("params")) {
        const json& p = request["params"];
        if (!p.is_object()) bad("params", "must be an object of KEY: VALUE");
        for (const auto& [key, value] : p.items())
            q.params.emplace_back(key, param_text(value, key));
    }
    if (request.contains("seed")) q.seed = seed_of(request["seed"]);
    if (request.contains("threads"))
        q.threads = static_cast<int>(integer_of(request["threads"], "threads", 1, 256));
    if (request.contains("smooth")) {
        q.smooth = text_of(request["smooth"], "smooth");
        (void)parse_smooth_mode(q.smooth);
    }
    if (request.contains("inflate")) q.inflate = number_of(request["inflate"], "inflate", 0.0, 1e9);
    if (request.contains("inflation_rule"))
        q.inflation_rule =
            parse_inflation_rule(text_of(request["inflation_rule"], "inflation_rule"));
    if (request.contains("connectivity")) {
        const long long c = integer_of(request["connectivity"], "connectivity", 4, 8);
        if (c != 4 && c != 8) bad("connectivity", "must be 4 or 8");
        q.motion.connectivity = c == 4 ? Connectivity::Four : Connectivity::Eight;
    }
    if (request.contains("corner"))
        q.motion.corner = parse_corner_rule(text_of(request["corner"], "corner"));
    if (request.contains("max_turn_deg"))
        q.constraints.max_turn_deg = number_of(request["max_turn_deg"], "max_turn_deg", 0, 180);
    if (request.contains("max_length")) {
        const double l = number_of(request["max_length"], "max_length", 0, 1e300);
        if (l > 0.0) q.constraints.max_length = l;
    }
    if (request.contains("time_budget"))
        q.time_budget = number_of(request["time_budget"], "time_budget", 0, 1e9);
    if (request.contains("trace")) {
        const json& t = request["trace"];
        if (!t.is_object()) bad("trace", "must be an object {\"every\": K, \"pheromone_size\": P}");
        PlanTraceOptions trace;
        for (const auto& [key, value] : t.items()) {
            if (key == "every") {
                trace.every =
                    static_cast<std::uint64_t>(integer_of(value, "trace.every", 1, 10000000));
            } else if (key == "pheromone_size") {
                trace.pheromone_size = static_cast<int>(
                    integer_of(value, "trace.pheromone_size", 1, kMaxTracePheromoneSize));
            } else {
                throw ConfigError("plan request: unknown key 'trace." + key +
                                  "' (valid: every, pheromone_size)");
            }
        }
        q.trace = trace;
    }
    return q;
}

PlanReport plan_on_map(const PlanningMap& map, Planner& planner, const Problem& problem,
                       const PlanContext& context, SmoothMode smoothing) {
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
        report = run_planner(planner, problem, context, smoothing, &map.clearance);
    }
    // Endpoint errors are input errors: reported as such.
    if (report.result.status == PlanStatus::InvalidStart)
        throw ConfigError(describe_endpoint_problem(map, problem.start, "start"));
    if (report.result.status == PlanStatus::InvalidGoal)
        throw ConfigError(describe_endpoint_problem(map, problem.goal, "goal"));
    return report;
}

json run_plan_query(const PlanningMap& map, const PlanQuery& query, const StopCondition* stop) {
    const PlannerInfo& info = find_planner(query.planner);
    const ParamValues params = resolve_params(info.name, info.params, query.params);
    const SmoothMode smooth_mode = parse_smooth_mode(query.smooth);
    auto planner = info.make(params);
    const auto endpoint = [&](const std::optional<Cell>& c, Cell fallback, const char* what) {
        return resolve_endpoint(
            c ? std::optional<std::string>(std::to_string(c->x) + "," + std::to_string(c->y))
              : std::nullopt,
            std::nullopt, map.grid, fallback, what);
    };
    const Cell start = endpoint(query.start, Cell{0, 0}, "start");
    const Cell goal =
        endpoint(query.goal, Cell{map.grid.width() - 1, map.grid.height() - 1}, "goal");
    const Problem problem{map.grid, start, goal, query.motion, query.constraints};

    PlanContext context;
    context.seed = query.seed;
    context.threads = query.threads;
    context.limits = query.limits;
    context.stop = stop;

    const bool iterative = info.traits.iterative;  // the trace follows its iterations
    json iterations = json::array();
    IterationObserver observer;
    if (query.trace && iterative) {
        const PlanTraceOptions& t = *query.trace;
        // Bounded before the run: frames x (the field + a path) numbers.
        const double total = params.values().count("iterations")
                                 ? static_cast<double>(params.integer("iterations"))
                                 : 1.0;
        const double frames = std::floor(total / static_cast<double>(t.every)) + 1.0;
        const std::int64_t side = std::max(map.grid.width(), map.grid.height());
        const double cells =
            std::pow(std::min<double>(t.pheromone_size, static_cast<double>(side)), 2.0);
        const double per_frame = cells + 2.0 * (map.grid.width() + map.grid.height());
        if (frames * per_frame > kMaxTraceValues) {
            char text[256];
            saco::format_c(text, sizeof text,
                           "plan request: the trace would hold %.0f frames of about %.0f numbers, "
                           "over the limit of %.0f; raise trace.every or lower "
                           "trace.pheromone_size",
                           frames, per_frame, kMaxTraceValues);
            throw LimitError(text);
        }
        observer.every = t.every;
        observer.on_iteration = [&](const IterationView& v) {
            json path = json::array();
            for (Cell c : *v.best_path) path.push_back(to_json(c));
            iterations.push_back({{"iteration", v.iteration},
                                  {"best_path", std::move(path)},
                                  {"best_length", json_number(v.best_length)},
                                  {"pheromone", pheromone_json(v, map.grid, t.pheromone_size)}});
        };
        context.observer = &observer;
    }
    const PlanReport report = plan_on_map(map, *planner, problem, context, smooth_mode);

    RunDescription run;
    run.planner = info.name;
    run.params = params;
    run.seed = query.seed;
    run.threads = query.threads;
    run.map_file = map.file;
    run.map_format = map.format;
    run.inflate = map.inflate;
    run.frame = map.frame;
    json doc = plan_json(run, problem, report);
    if (query.trace && iterative) doc["iterations"] = std::move(iterations);
    return doc;
}

}  // namespace saco
