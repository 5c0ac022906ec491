#include "saco/experiment/request.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <utility>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/movingai.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/planners/registry.hpp"

namespace saco::experiment {
namespace {

using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

constexpr std::int64_t kMaxRuns = 10'000'000;
constexpr std::int64_t kMaxRequestBytes = 16 << 20;

/// Collects every violation of a request so one error lists them all.
struct Errors {
    std::vector<std::string> list;
    void add(std::string what) { list.push_back(std::move(what)); }
};

std::string type_name(const Json& v) { return v.type_name(); }

/// The value as written, for labels and messages ("2", "0.5", "adjusted").
std::string value_text(const Json& v) {
    if (v.is_string()) return v.get<std::string>();
    return v.dump();
}

/// Checks that `obj` is an object with only keys from `allowed`; reports each unknown key.
void check_keys(const Json& obj, const std::string& where,
                std::initializer_list<const char*> allowed, Errors& errors) {
    if (!obj.is_object()) {  // found by fuzz_bench_request: key() throws on other types
        errors.add(where + " must be an object, not " + type_name(obj));
        return;
    }
    for (auto it = obj.begin(); it != obj.end(); ++it) {
        bool ok = false;
        std::string valid;
        for (const char* a : allowed) {
            if (it.key() == a) ok = true;
            valid += (valid.empty() ? "" : ", ") + std::string(a);
        }
        if (!ok) errors.add(where + ": unknown key '" + it.key() + "' (valid: " + valid + ")");
    }
}

std::optional<double> get_number(const Json& obj, const char* key, const std::string& where,
                                 Errors& errors) {
    if (!obj.contains(key)) return std::nullopt;
    const Json& v = obj[key];
    if (!v.is_number()) {
        errors.add(where + "." + key + " must be a number, not " + type_name(v));
        return std::nullopt;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
        errors.add(where + "." + key + " must be finite");
        return std::nullopt;
    }
    return d;
}

std::optional<std::int64_t> get_integer(const Json& obj, const char* key, const std::string& where,
                                        Errors& errors) {
    if (!obj.contains(key)) return std::nullopt;
    const Json& v = obj[key];
    if (!v.is_number_integer()) {
        errors.add(where + "." + key + " must be an integer, not " +
                   (v.is_number() ? value_text(v) : type_name(v)));
        return std::nullopt;
    }
    if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(INT64_MAX)) {
        errors.add(where + "." + key + " is too large");
        return std::nullopt;
    }
    return v.get<std::int64_t>();
}

std::optional<std::string> get_string(const Json& obj, const char* key, const std::string& where,
                                      Errors& errors) {
    if (!obj.contains(key)) return std::nullopt;
    const Json& v = obj[key];
    if (!v.is_string()) {
        errors.add(where + "." + key + " must be a string, not " + type_name(v));
        return std::nullopt;
    }
    return v.get<std::string>();
}

std::optional<bool> get_bool(const Json& obj, const char* key, const std::string& where,
                             Errors& errors) {
    if (!obj.contains(key)) return std::nullopt;
    const Json& v = obj[key];
    if (!v.is_boolean()) {
        errors.add(where + "." + key + " must be true or false, not " + type_name(v));
        return std::nullopt;
    }
    return v.get<bool>();
}

/// A parameter value as the text resolve_params parses.
std::optional<std::string> param_text(const Json& v) {
    if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
    if (v.is_number_integer()) return v.dump();
    if (v.is_number_float()) {
        char buf[64];
        saco::format_c(buf, sizeof buf, "%.17g", v.get<double>());
        return std::string(buf);
    }
    if (v.is_string()) return v.get<std::string>();
    return std::nullopt;
}

std::string resolve_path(const std::string& given, const std::string& request_file) {
    if (given.empty() || fs::path(given).is_absolute() || request_file.empty()) return given;
    const fs::path base = fs::path(request_file).parent_path();
    return base.empty() ? given : (base / given).lexically_normal().string();
}

/// Where a resolved path is opened from: relative paths from RequestFiles::working_dir.
std::string open_path(const std::string& resolved, const RequestFiles& files) {
    if (files.working_dir.empty() || resolved.empty() || fs::path(resolved).is_absolute()) {
        return resolved;
    }
    return (fs::path(files.working_dir) / resolved).lexically_normal().string();
}

// --- planners ------------------------------------------------------------------------------------

void parse_planners(const Json& list, Request& req, Errors& errors) {
    if (!list.is_array() || list.empty()) {
        errors.add("planners must be a non-empty list of {\"planner\": NAME, ...}");
        return;
    }
    std::set<std::string> labels;
    for (std::size_t i = 0; i < list.size(); ++i) {
        Json p = list[i];
        std::string where = "planners[" + std::to_string(i) + "]";
        if (p.is_string()) p = Json{{"planner", p}};  // shorthand: "astar"
        if (!p.is_object()) {
            errors.add(where + " must be a planner name or an object, not " + type_name(p));
            continue;
        }
        check_keys(p, where, {"planner", "label", "params", "sweep"}, errors);
        const auto name = get_string(p, "planner", where, errors);
        if (!name) {
            if (!p.contains("planner")) errors.add(where + ": missing \"planner\" (a name)");
            continue;
        }
        where += " (" + *name + ")";
        const PlannerInfo* info = nullptr;
        try {
            info = &find_planner(*name);
        } catch (const Error& e) {
            errors.add(where + ": " + e.what());
            continue;
        }
        ParamOverrides base;
        if (p.contains("params")) {
            const Json& params = p["params"];
            if (!params.is_object()) {
                errors.add(where + ".params must be an object {\"key\": value}");
                continue;
            }
            for (auto it = params.begin(); it != params.end(); ++it) {
                const auto text = param_text(it.value());
                if (!text) {
                    errors.add(where + ".params." + it.key() +
                               " must be a number, true/false or a name, not " +
                               type_name(it.value()));
                    continue;
                }
                base.emplace_back(it.key(), *text);
            }
        }
        // Sweep: the cartesian product of the listed values, in the order written.
        std::vector<std::pair<ParamOverrides, std::string>> variants{{base, ""}};
        if (p.contains("sweep") && p["sweep"].is_object()) {
            // Refuse an oversized product before building any of it (n lists of k values
            // would otherwise take k^n steps and as much memory).
            double product = 1.0;
            for (auto it = p["sweep"].begin(); it != p["sweep"].end(); ++it) {
                if (it.value().is_array()) product *= double(it.value().size());
            }
            if (double(req.planners.size()) + product > double(kMaxPlannerConfigs)) {
                errors.add(where + ".sweep: the request would have more than " +
                           std::to_string(kMaxPlannerConfigs) + " planner configurations");
                continue;
            }
        }
        if (p.contains("sweep")) {
            const Json& sweep = p["sweep"];
            if (!sweep.is_object() || sweep.empty()) {
                errors.add(where + ".sweep must be an object {\"key\": [values...]}");
                continue;
            }
            bool ok = true;
            for (auto it = sweep.begin(); it != sweep.end(); ++it) {
                if (!it.value().is_array() || it.value().empty()) {
                    errors.add(where + ".sweep." + it.key() + " must be a non-empty list");
                    ok = false;
                    continue;
                }
                std::vector<std::pair<ParamOverrides, std::string>> next;
                for (const auto& [ov, suffix] : variants) {
                    for (const Json& v : it.value()) {
                        const auto text = param_text(v);
                        if (!text) {
                            errors.add(where + ".sweep." + it.key() + ": bad value " + v.dump());
                            ok = false;
                            continue;
                        }
                        ParamOverrides o = ov;
                        o.emplace_back(it.key(), *text);
                        next.emplace_back(std::move(o), suffix + (suffix.empty() ? "" : " ") +
                                                            it.key() + "=" + value_text(v));
                    }
                }
                variants = std::move(next);
            }
            if (!ok) continue;
        }
        const std::string label = p.contains("label") && p["label"].is_string()
                                      ? p["label"].get<std::string>()
                                      : info->name;
        if (p.contains("label") && !p["label"].is_string()) {
            errors.add(where + ".label must be a string");
        }
        for (const auto& [ov, suffix] : variants) {
            PlannerConfig cfg;
            cfg.planner = info->name;
            cfg.label = suffix.empty() ? label : label + " " + suffix;
            cfg.overrides = ov;
            cfg.stochastic = info->traits.stochastic;
            cfg.iterative = info->traits.iterative;
            cfg.pheromone = info->traits.pheromone;
            try {
                cfg.params = resolve_params(info->name, info->params, ov);
                info->make(cfg.params);  // configuration checks of the planner itself
            } catch (const Error& e) {
                errors.add(where + ": " + e.what());
                continue;
            }
            if (cfg.label.empty()) errors.add(where + ": the label is empty");
            if (!labels.insert(cfg.label).second) {
                errors.add(where + ": duplicate planner label '" + cfg.label +
                           "' (give each configuration its own \"label\")");
                continue;
            }
            req.planners.push_back(std::move(cfg));
        }
    }
}

// --- maps and problems ---------------------------------------------------------------------------

std::optional<Cell> parse_cell_value(const Json& v, const std::string& where, Errors& errors) {
    if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_number_integer()) {
        const auto x = v[0].get<std::int64_t>(), y = v[1].get<std::int64_t>();
        if (x < INT32_MIN || x > INT32_MAX || y < INT32_MIN || y > INT32_MAX) {
            errors.add(where + " is out of range");
            return std::nullopt;
        }
        return Cell{static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)};
    }
    if (v.is_string()) {
        try {
            return parse_cell(v.get<std::string>(), where);
        } catch (const Error& e) {
            errors.add(e.what());
            return std::nullopt;
        }
    }
    errors.add(where + " must be [x, y] (0-based column, row) or \"x,y\", not " + v.dump());
    return std::nullopt;
}

void check_endpoints(const MapSpec& m, const ProblemSpec& p, const std::string& where,
                     Errors& errors) {
    for (const auto& [cell, what] : {std::pair{p.start, "start"}, std::pair{p.goal, "goal"}}) {
        const std::string why = describe_endpoint_problem(*m.map, cell, what);
        if (!why.empty()) errors.add(where + ": " + why);
    }
}

void parse_problems(const Json& list, MapSpec& m, const std::string& map_where,
                    const std::string& request_file, const RequestFiles& files,
                    const MotionModel& motion, Errors& errors) {
    const Grid& grid = m.map->grid;
    std::set<std::string> ids;
    const auto add = [&](ProblemSpec p, const std::string& where) {
        if (!ids.insert(p.id).second) {
            errors.add(where + ": duplicate problem id '" + p.id + "'");
            return;
        }
        check_endpoints(m, p, where, errors);
        m.problems.push_back(std::move(p));
    };
    if (!list.is_array() || list.empty()) {
        errors.add(map_where + ".problems must be a non-empty list");
        return;
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Json& e = list[i];
        const std::string where = map_where + ".problems[" + std::to_string(i) + "]";
        if (e.is_string()) {
            if (e.get<std::string>() != "corners") {
                errors.add(where + ": unknown problem '" + e.get<std::string>() +
                           "' (valid: \"corners\", {\"start\", \"goal\"}, "
                           "{\"start_index\", \"goal_index\"}, {\"scen\"})");
                continue;
            }
            ProblemSpec p;
            p.id = "corners";
            p.start = {0, 0};
            p.goal = {grid.width() - 1, grid.height() - 1};
            add(std::move(p), where + " (corners: top-left to bottom-right)");
            continue;
        }
        if (!e.is_object()) {
            errors.add(where + " must be \"corners\" or an object, not " + type_name(e));
            continue;
        }
        check_keys(e, where,
                   {"id", "start", "goal", "start_index", "goal_index", "scen", "bucket", "buckets",
                    "limit", "far_apart", "seed", "min_fraction"},
                   errors);
        const auto id = get_string(e, "id", where, errors);
        if (e.contains("far_apart")) {
            // Seeded problems between far-apart cells, with exact optimal lengths.
            const auto count = get_integer(e, "far_apart", where, errors);
            const auto seed = get_integer(e, "seed", where, errors);
            const auto fraction = get_number(e, "min_fraction", where, errors);
            if (!count) continue;
            if (*count < 1 || *count > 10000) {
                errors.add(where + ".far_apart must be in [1, 10000]");
                continue;
            }
            if (seed && *seed < 0) errors.add(where + ".seed must be >= 0");
            if (fraction && !(*fraction > 0.0 && *fraction <= 1.0))
                errors.add(where + ".min_fraction must be in (0, 1]");
            const auto sampled = far_apart_problems(
                grid, motion, static_cast<int>(*count),
                static_cast<std::uint64_t>(seed && *seed >= 0 ? *seed : 1),
                fraction && *fraction > 0.0 && *fraction <= 1.0 ? *fraction : 0.7);
            if (sampled.empty()) {
                errors.add(where + ": the map has no two connected free cells to sample from");
                continue;
            }
            const std::string stem = id ? *id : "far";
            for (std::size_t k = 0; k < sampled.size(); ++k) {
                ProblemSpec p;
                p.id = stem + ":" + std::to_string(k + 1);
                p.start = sampled[k].start;
                p.goal = sampled[k].goal;
                p.optimal_length = sampled[k].optimal_length;
                add(std::move(p), where + " (far_apart problem " + std::to_string(k + 1) + ")");
            }
            continue;
        }
        if (e.contains("scen")) {
            const auto scen_given = get_string(e, "scen", where, errors);
            if (!scen_given) continue;
            std::set<std::int64_t> buckets;
            if (const auto b = get_integer(e, "bucket", where, errors)) buckets.insert(*b);
            if (e.contains("buckets")) {
                const Json& bl = e["buckets"];
                if (!bl.is_array() || bl.empty()) {
                    errors.add(where + ".buckets must be a non-empty list of integers");
                } else {
                    for (const Json& b : bl) {
                        if (!b.is_number_integer()) {
                            errors.add(where + ".buckets: " + b.dump() + " is not an integer");
                        } else {
                            buckets.insert(b.get<std::int64_t>());
                        }
                    }
                }
            }
            const auto limit = get_integer(e, "limit", where, errors);
            if (limit && *limit < 1) errors.add(where + ".limit must be >= 1");
            const std::string scen = resolve_path(*scen_given, request_file);
            std::vector<ScenProblem> problems;
            try {
                const std::string opened = open_path(scen, files);
                problems = files.read_scen ? files.read_scen(opened) : read_scen(opened);
            } catch (const Error& err) {
                errors.add(where + ": " + err.what());
                continue;
            }
            const std::string stem = id ? *id : fs::path(scen).filename().string();
            std::size_t taken = 0;
            for (const ScenProblem& sp : problems) {
                if (!buckets.empty() && !buckets.count(sp.bucket)) continue;
                if (limit && static_cast<std::int64_t>(taken) >= *limit) break;
                if (sp.map_width != grid.width() || sp.map_height != grid.height()) {
                    errors.add(scen + ":" + std::to_string(sp.line) + ": the problem is for a " +
                               std::to_string(sp.map_width) + "x" + std::to_string(sp.map_height) +
                               " map but '" + m.file_given + "' is " +
                               std::to_string(grid.width()) + "x" + std::to_string(grid.height()));
                    break;
                }
                ProblemSpec p;
                p.id = stem + ":" + std::to_string(sp.line);
                p.start = sp.start;
                p.goal = sp.goal;
                p.optimal_length = sp.optimal_length;
                p.bucket = sp.bucket;
                add(std::move(p), scen + ":" + std::to_string(sp.line));
                ++taken;
            }
            if (taken == 0) {
                errors.add(where + ": no problem of '" + *scen_given + "' is in the bucket filter");
            }
            continue;
        }
        ProblemSpec p;
        std::optional<Cell> start, goal;
        const bool has_cell_start = e.contains("start"), has_cell_goal = e.contains("goal");
        const bool has_index_start = e.contains("start_index"),
                   has_index_goal = e.contains("goal_index");
        if (has_cell_start && has_index_start) errors.add(where + ": give start or start_index");
        if (has_cell_goal && has_index_goal) errors.add(where + ": give goal or goal_index");
        if (has_cell_start) start = parse_cell_value(e["start"], where + ".start", errors);
        if (has_cell_goal) goal = parse_cell_value(e["goal"], where + ".goal", errors);
        const auto index_cell = [&](const char* key) -> std::optional<Cell> {
            const auto idx = get_integer(e, key, where, errors);
            if (!idx) return std::nullopt;
            if (*idx < 1 || *idx > grid.size()) {
                errors.add(where + "." + key + " " + std::to_string(*idx) +
                           " is outside the map (valid: 1.." + std::to_string(grid.size()) + ")");
                return std::nullopt;
            }
            return from_paper_index(*idx, grid.width());
        };
        if (has_index_start) start = index_cell("start_index");
        if (has_index_goal) goal = index_cell("goal_index");
        if (!(has_cell_start || has_index_start) || !(has_cell_goal || has_index_goal)) {
            errors.add(where +
                       ": a problem needs a start and a goal (\"start\": [x, y] or "
                       "\"start_index\": i, the same for the goal), or \"scen\"");
            continue;
        }
        if (!start || !goal) continue;
        p.start = *start;
        p.goal = *goal;
        const auto xy = [](Cell c) { return std::to_string(c.x) + "," + std::to_string(c.y); };
        p.id = id ? *id : xy(p.start) + "-" + xy(p.goal);
        add(std::move(p), where);
    }
}

void parse_maps(const Json& list, Request& req, const RequestFiles& files, Errors& errors) {
    if (!list.is_array() || list.empty()) {
        errors.add("maps must be a non-empty list of {\"file\": PATH, \"problems\": [...]}");
        return;
    }
    // max_memory covers the maps held together and every planner on each: each map's reader
    // checks it from the header, with the maps read before it held.
    std::vector<std::pair<std::string, std::unique_ptr<Planner>>> sizers;
    for (const auto& cfg : req.planners)
        sizers.emplace_back(cfg.label, find_planner(cfg.planner).make(cfg.params));
    PlanContext sizing;
    sizing.threads = req.planner_threads;
    sizing.limits = req.limits;
    double held = 0.0;
    std::set<std::string> labels;
    for (std::size_t i = 0; i < list.size(); ++i) {
        const Json& e = list[i];
        std::string where = "maps[" + std::to_string(i) + "]";
        if (!e.is_object()) {
            errors.add(where + " must be an object {\"file\": PATH, ...}, not " + type_name(e));
            continue;
        }
        check_keys(e, where,
                   {"file", "label", "format", "inflate", "inflation_rule", "unknown", "max_cells",
                    "strict", "problems"},
                   errors);
        const auto file = get_string(e, "file", where, errors);
        if (!file) {
            if (!e.contains("file")) errors.add(where + ": missing \"file\" (a map file)");
            continue;
        }
        MapSpec m;
        m.file_given = *file;
        m.file = resolve_path(*file, req.file);
        m.label = fs::path(*file).stem().string();
        if (const auto label = get_string(e, "label", where, errors)) m.label = *label;
        where += " (" + m.label + ")";
        try {
            if (const auto f = get_string(e, "format", where, errors)) {
                m.options.read.format = parse_map_format(*f);
            }
            if (const auto inflate = get_number(e, "inflate", where, errors)) {
                if (*inflate < 0) throw ConfigError("inflate must be >= 0 cells");
                m.options.inflate = *inflate;
            }
            if (const auto rule = get_string(e, "inflation_rule", where, errors)) {
                if (*rule != "overlap" && *rule != "centre") {
                    throw ConfigError("inflation_rule must be overlap or centre, not '" + *rule +
                                      "'");
                }
                m.options.rule = *rule == "centre" ? InflationRule::Centre : InflationRule::Overlap;
            }
            if (const auto u = get_string(e, "unknown", where, errors)) {
                if (*u != "blocked" && *u != "free") {
                    throw ConfigError("unknown must be blocked or free, not '" + *u + "'");
                }
                m.options.read.unknown_is_blocked = *u == "blocked";
            }
            if (const auto mc = get_integer(e, "max_cells", where, errors)) {
                if (*mc < 1) throw ConfigError("max_cells must be >= 1");
                m.options.read.max_cells = *mc;
            }
            if (const auto st = get_bool(e, "strict", where, errors)) m.options.read.strict = *st;
        } catch (const Error& err) {
            errors.add(where + ": " + err.what());
            continue;
        }
        if (!labels.insert(m.label).second) {
            errors.add(where + ": duplicate map label '" + m.label + "' (give it a \"label\")");
            continue;
        }
        RunMemoryPlan memory;
        memory.held_bytes = held;
        memory.planner = [&sizers, &sizing, &req, label = m.label](std::int64_t w, std::int64_t h,
                                                                   std::int64_t free) {
            double most = 0.0;
            for (const auto& [name, planner] : sizers) {
                const PlanShape shape{w, h, free, req.motion, req.constraints};
                const double bytes = planner->memory_estimate(shape, sizing);
                try {
                    check_memory(planner->name(), bytes, sizing.limits);
                    planner->check_shape(shape, sizing);
                } catch (const LimitError& err) {
                    throw LimitError("planner '" + name + "' on map '" + label +
                                     "': " + err.what());
                }
                most = std::max(most, bytes);
            }
            return most;
        };
        m.options.read.memory = run_memory_budget(req.limits.max_memory_bytes, std::move(memory));
        try {
            const std::string opened = open_path(m.file, files);
            m.map = std::make_shared<const PlanningMap>(files.load_map
                                                            ? files.load_map(opened, m.options)
                                                            : load_planning_map(opened, m.options));
        } catch (const Error& err) {
            errors.add(where + ": " + err.what());
            continue;
        }
        held += kLoadedMapBytesPerCell * static_cast<double>(m.map->grid.size());
        parse_problems(e.contains("problems") ? e["problems"] : Json::array({"corners"}), m, where,
                       req.file, files, req.motion, errors);
        req.maps.push_back(std::move(m));
    }
}

// --- seeds and the rest
// ----------------------------------------------------------------------------

void parse_seeds(const Json& v, Request& req, Errors& errors) {
    if (v.is_array()) {
        if (v.empty()) {
            errors.add("seeds must not be empty");
            return;
        }
        std::set<std::uint64_t> seen;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const Json& s = v[i];
            if (!s.is_number_integer() ||
                (s.is_number_integer() && !s.is_number_unsigned() && s.get<std::int64_t>() < 0)) {
                errors.add("seeds[" + std::to_string(i) + "] must be an integer >= 0, not " +
                           s.dump());
                continue;
            }
            const auto seed = s.get<std::uint64_t>();
            if (!seen.insert(seed).second) {
                errors.add("seeds[" + std::to_string(i) + "]: seed " + std::to_string(seed) +
                           " is listed twice");
                continue;
            }
            req.seeds.push_back(seed);
        }
        return;
    }
    if (v.is_object()) {
        check_keys(v, "seeds", {"base", "count"}, errors);
        const auto base = get_integer(v, "base", "seeds", errors);
        const auto count = get_integer(v, "count", "seeds", errors);
        if (!count) {
            if (!v.contains("count")) errors.add("seeds needs \"count\" (and optionally \"base\")");
            return;
        }
        if (*count < 1 || *count > 1'000'000) {
            errors.add("seeds.count must be in [1, 1000000]");
            return;
        }
        const std::int64_t b = base.value_or(1);
        if (b < 0) {
            errors.add("seeds.base must be >= 0");
            return;
        }
        for (std::int64_t k = 0; k < *count; ++k) req.seeds.push_back(std::uint64_t(b + k));
        return;
    }
    if (v.is_number_integer()) {
        // Shorthand: "seeds": 20 = {"base": 1, "count": 20}.
        parse_seeds(Json{{"count", v}}, req, errors);
        return;
    }
    errors.add("seeds must be a list of integers [1, 2, ...] or {\"base\": B, \"count\": N}, not " +
               v.dump());
}

void parse_motion(const Json& v, Request& req, Errors& errors) {
    if (!v.is_object()) {
        errors.add("motion must be an object");
        return;
    }
    check_keys(v, "motion", {"connectivity", "corner", "max_turn_deg", "max_length"}, errors);
    if (const auto c = get_integer(v, "connectivity", "motion", errors)) {
        if (*c != 4 && *c != 8) errors.add("motion.connectivity must be 4 or 8");
        req.motion.connectivity = *c == 4 ? Connectivity::Four : Connectivity::Eight;
    }
    if (const auto corner = get_string(v, "corner", "motion", errors)) {
        try {
            req.motion.corner = parse_corner_rule(*corner);
        } catch (const Error& e) {
            errors.add(std::string("motion.corner: ") + e.what());
        }
    }
    if (const auto t = get_number(v, "max_turn_deg", "motion", errors)) {
        if (*t < 0 || *t > 180) errors.add("motion.max_turn_deg must be in [0, 180]");
        req.constraints.max_turn_deg = *t;
    }
    if (const auto l = get_number(v, "max_length", "motion", errors)) {
        if (*l < 0) errors.add("motion.max_length must be >= 0 (0 = no limit)");
        if (*l > 0) req.constraints.max_length = *l;
    }
}

void parse_outputs(const Json& v, Request& req, Errors& errors) {
    if (!v.is_object()) {
        errors.add("outputs must be an object");
        return;
    }
    check_keys(v, "outputs",
               {"pictures", "formats", "heat_map", "ompl", "picture_run", "max_path_pictures"},
               errors);
    OutputOptions& o = req.outputs;
    if (const auto b = get_bool(v, "pictures", "outputs", errors)) o.pictures = *b;
    if (const auto b = get_bool(v, "heat_map", "outputs", errors)) o.heat_map = *b;
    if (const auto b = get_bool(v, "ompl", "outputs", errors)) o.ompl = *b;
    if (const auto s = get_string(v, "picture_run", "outputs", errors)) {
        if (*s != "best" && *s != "median") {
            errors.add("outputs.picture_run must be best or median, not '" + *s + "'");
        }
        o.picture_run = *s;
    }
    if (const auto n = get_integer(v, "max_path_pictures", "outputs", errors)) {
        if (*n < 0 || *n > 1000) errors.add("outputs.max_path_pictures must be in [0, 1000]");
        o.max_path_pictures = static_cast<int>(*n);
    }
    if (v.contains("formats")) {
        const Json& f = v["formats"];
        o.png = o.svg = false;
        if (!f.is_array()) errors.add("outputs.formats must be a list of \"png\", \"svg\"");
        for (const Json& x : f.is_array() ? f : Json::array()) {
            if (x == "png") {
                o.png = true;
            } else if (x == "svg") {
                o.svg = true;
            } else {
                errors.add("outputs.formats: unknown format " + x.dump() + " (valid: png, svg)");
            }
        }
    }
}

void parse_published(const Json& v, Request& req, Errors& errors) {
    const auto one = [&](const Json& p, const std::string& where) {
        if (!p.is_object()) {
            errors.add(where + " must be an object {\"source\", \"rows\"}");
            return;
        }
        check_keys(p, where, {"source", "map", "note", "rows"}, errors);
        Published pub;
        pub.source = get_string(p, "source", where, errors).value_or("");
        pub.map = get_string(p, "map", where, errors).value_or("");
        pub.note = get_string(p, "note", where, errors).value_or("");
        if (p.contains("rows")) {
            const Json& rows = p["rows"];
            if (!rows.is_object()) {
                errors.add(where + ".rows must be an object {\"LABEL\": {\"length\": ...}}");
                return;
            }
            for (auto it = rows.begin(); it != rows.end(); ++it) {
                const std::string rw = where + ".rows." + it.key();
                if (!it.value().is_object()) {
                    errors.add(rw + " must be an object");
                    continue;
                }
                check_keys(it.value(), rw,
                           {"length", "inflection_points", "turn_deg", "runtime_s", "iterations",
                            "fitness"},
                           errors);
                PublishedRow row;
                row.label = it.key();
                row.length = get_number(it.value(), "length", rw, errors);
                row.inflection_points = get_number(it.value(), "inflection_points", rw, errors);
                row.turn_deg = get_number(it.value(), "turn_deg", rw, errors);
                row.runtime_s = get_number(it.value(), "runtime_s", rw, errors);
                row.iterations = get_number(it.value(), "iterations", rw, errors);
                row.fitness = get_number(it.value(), "fitness", rw, errors);
                pub.rows.push_back(std::move(row));
            }
        }
        req.published.push_back(std::move(pub));
    };
    if (v.is_array()) {
        for (std::size_t i = 0; i < v.size(); ++i)
            one(v[i], "published[" + std::to_string(i) + "]");
    } else {
        one(v, "published");
    }
}

/// Every planner configuration on every map within the request's resource limits, so that a
/// bench is refused before its first run rather than stopped in the middle. The estimates
/// depend on the map and the configuration, not on the problem: the first one stands for all.
void check_limits(const Request& req, Errors& errors) {
    PlanContext ctx;
    ctx.threads = req.planner_threads;
    ctx.limits = req.limits;
    for (const auto& cfg : req.planners) {
        const auto planner = find_planner(cfg.planner).make(cfg.params);
        for (const auto& m : req.maps) {
            if (m.problems.empty()) continue;
            const Problem p{m.map->grid, m.problems[0].start, m.problems[0].goal, req.motion,
                            req.constraints};
            try {
                planner->check_limits(p, ctx);
            } catch (const LimitError& e) {
                errors.add("planner '" + cfg.label + "' on map '" + m.label + "': " + e.what());
            }
        }
    }
}

}  // namespace

Request parse_request(std::string_view text, const std::string& file, const RequestFiles& files) {
    const std::string name = file.empty() ? "request" : printable_path(file);
    if (static_cast<std::int64_t>(text.size()) > kMaxRequestBytes) {
        throw LimitError(name + ": a request is at most " + std::to_string(kMaxRequestBytes >> 20) +
                         " MiB");
    }
    // Bounded: depth (dump() and the copies below recurse per level) and values.
    Json doc = parse_ordered_json(text, name);
    if (!doc.is_object()) throw ParseError(name, 0, "a request must be a JSON object");

    Request req;
    req.file = file;
    req.echo = parse_json(doc.dump(), name);
    req.text = std::string(text);
    Errors errors;
    check_keys(doc, "request",
               {"schema_version", "name", "description", "planners", "maps", "seeds", "threads",
                "planner_threads", "time_budget", "warmup", "max_memory", "max_work", "smoothing",
                "motion", "reference", "sort_by", "fitness", "outputs", "published"},
               errors);
    if (const auto v = get_integer(doc, "schema_version", "request", errors)) {
        if (*v != kRequestSchemaVersion) {
            errors.add("schema_version " + std::to_string(*v) +
                       " is not supported (valid: " + std::to_string(kRequestSchemaVersion) + ")");
        }
    }
    req.name =
        get_string(doc, "name", "request", errors)
            .value_or(file.empty() || file == "-" ? "experiment" : fs::path(file).stem().string());
    req.description = get_string(doc, "description", "request", errors).value_or("");
    if (doc.contains("motion")) parse_motion(doc["motion"], req, errors);
    if (doc.contains("planners")) {
        parse_planners(doc["planners"], req, errors);
    } else {
        errors.add("missing \"planners\": a list of {\"planner\": NAME, \"params\": {...}}");
    }
    // The memory and work limits and the planners' threads are needed while the maps are read
    // (their readers check the limits from each map's header); a bad value is reported below.
    if (doc.contains("max_memory") && doc["max_memory"].is_number() && doc["max_memory"] > 0)
        req.limits.max_memory_bytes = memory_limit_bytes(doc["max_memory"].get<double>());
    if (doc.contains("max_work") && doc["max_work"].is_number() && doc["max_work"] > 0)
        req.limits.max_work = doc["max_work"].get<double>();
    if (doc.contains("planner_threads") && doc["planner_threads"].is_number_integer() &&
        doc["planner_threads"] >= 1 && doc["planner_threads"] <= 256)
        req.planner_threads = doc["planner_threads"].get<int>();
    if (doc.contains("maps")) {
        parse_maps(doc["maps"], req, files, errors);
    } else {
        errors.add("missing \"maps\": a list of {\"file\": PATH, \"problems\": [...]}");
    }
    if (doc.contains("seeds")) {
        parse_seeds(doc["seeds"], req, errors);
    } else {
        req.seeds = {1};
    }
    if (const auto t = get_integer(doc, "threads", "request", errors)) {
        if (*t < 0 || *t > 256) errors.add("threads must be in [0, 256] (0 = all cores)");
        req.threads = static_cast<int>(*t);
    }
    if (const auto t = get_integer(doc, "planner_threads", "request", errors)) {
        if (*t < 1 || *t > 256) errors.add("planner_threads must be in [1, 256]");
        req.planner_threads = static_cast<int>(*t);
    }
    if (const auto b = get_number(doc, "time_budget", "request", errors)) {
        if (*b < 0) errors.add("time_budget must be >= 0 seconds (0 = none)");
        req.time_budget = *b;
    }
    if (const auto w = get_bool(doc, "warmup", "request", errors)) req.warmup = *w;
    if (const auto m = get_number(doc, "max_memory", "request", errors)) {
        if (!(*m > 0)) errors.add("max_memory must be > 0 MiB");
        req.limits.max_memory_bytes = memory_limit_bytes(*m);
    }
    if (const auto w = get_number(doc, "max_work", "request", errors)) {
        if (!(*w > 0)) errors.add("max_work must be > 0");
        req.limits.max_work = *w;
    }
    if (const auto s = get_string(doc, "smoothing", "request", errors)) {
        try {
            req.smoothing = parse_smooth_mode(*s);
        } catch (const Error& e) {
            errors.add(std::string("smoothing: ") + e.what());
        }
    }
    if (const auto r = get_string(doc, "reference", "request", errors)) req.reference = *r;
    if (const auto s = get_string(doc, "sort_by", "request", errors)) {
        if (*s != "fitness" && *s != "length" && *s != "request") {
            errors.add("sort_by must be request, fitness or length, not '" + *s + "'");
        }
        req.sort_by = *s == "request" ? "" : *s;
    }
    if (doc.contains("fitness")) {
        const Json& f = doc["fitness"];
        check_keys(f, "fitness", {"w_length", "w_turn"}, errors);
        if (const auto w = get_number(f, "w_length", "fitness", errors)) req.weights.w_length = *w;
        if (const auto w = get_number(f, "w_turn", "fitness", errors)) req.weights.w_turn = *w;
    }
    if (doc.contains("outputs")) parse_outputs(doc["outputs"], req, errors);
    if (doc.contains("published")) parse_published(doc["published"], req, errors);

    if (req.reference) {
        bool found = false;
        for (const auto& p : req.planners) found = found || p.label == *req.reference;
        if (!found && !req.planners.empty()) {
            std::string labels;
            for (const auto& p : req.planners) labels += (labels.empty() ? "" : ", ") + p.label;
            errors.add("reference '" + *req.reference +
                       "' is not a planner label (labels: " + labels + ")");
        }
    } else {
        // Default: the one saco configuration, if there is exactly one.
        int n = 0;
        for (const auto& p : req.planners) n += p.planner == "saco";
        if (n == 1) {
            for (const auto& p : req.planners) {
                if (p.planner == "saco") req.reference = p.label;
            }
        }
    }
    if (errors.list.empty()) {
        std::int64_t problems = 0;
        for (const auto& m : req.maps) problems += static_cast<std::int64_t>(m.problems.size());
        const double runs =
            double(req.planners.size()) * double(problems) * double(req.seeds.size());
        if (runs > double(kMaxRuns)) {
            errors.add("the request expands to " + std::to_string(static_cast<long long>(runs)) +
                       " runs (limit " + std::to_string(kMaxRuns) + ")");
        }
    }
    if (errors.list.empty()) check_limits(req, errors);
    if (!errors.list.empty()) {
        std::string all;
        for (const auto& e : errors.list) all += (all.empty() ? "" : "; ") + e;
        throw ConfigError(name + ": " + all);
    }
    return req;
}

Request read_request(const std::string& path) {
    const std::string text = read_file_limited(path, kMaxRequestBytes);
    return parse_request(text, path);
}

std::vector<RunSpec> expand_runs(const Request& request) {
    std::vector<RunSpec> runs;
    for (std::size_t p = 0; p < request.planners.size(); ++p) {
        for (std::size_t m = 0; m < request.maps.size(); ++m) {
            for (std::size_t q = 0; q < request.maps[m].problems.size(); ++q) {
                for (std::uint64_t seed : request.seeds) {
                    RunSpec r;
                    r.index = runs.size();
                    r.planner = p;
                    r.map = m;
                    r.problem = q;
                    r.seed = seed;
                    runs.push_back(r);
                }
            }
        }
    }
    return runs;
}

}  // namespace saco::experiment
