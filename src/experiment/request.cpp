#include "saco/experiment/request.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <set>
#include <tuple>
#include <utility>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/experiment/summary.hpp"
#include "saco/io/json.hpp"
#include "saco/io/json_reader.hpp"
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

using Reader = OrderedJsonReader;

/// cost_travel_multiplier, as `saco plan --cost-travel-multiplier` takes it.
const JsonRange kMultiplierRange = JsonRange::at_least(0.0);
/// A number as %g writes it ("0.5", "10").
std::string g6(double v) {
    char text[32];
    saco::format_c(text, sizeof text, "%g", v);
    return text;
}

/// "in_margin", in kInMarginNames' order (escape, refuse).
const std::vector<std::string> kInMarginChoices = {"escape", "refuse"};

/// The value as written, for labels ("2", "0.5", "adjusted").
std::string value_text(const Reader& v) {
    if (v.is_string()) return v.json().get<std::string>();
    return v.json().dump();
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

/// True when reading `what` reported something: the part that failed is then left out, so that
/// it does not cause problems of its own.
struct ProblemCount {
    const JsonDocument& doc;
    std::size_t before = doc.problems().size();
    bool grew() const { return doc.problems().size() > before; }
};

// --- planners ------------------------------------------------------------------------------------

void parse_planners(const Reader& list, Request& req) {
    std::set<std::string> labels;
    for (const Reader& entry : list.elements(1, "a non-empty list of {\"planner\": NAME, ...}")) {
        Json shorthand;  // "astar" is {"planner": "astar"}
        Reader p = entry;
        if (entry.is_string()) {
            shorthand = Json{{"planner", entry.json()}};
            p = Reader(shorthand, entry.document(), entry.path());
        }
        if (!p.object("a planner name or an object")) continue;
        p.check_keys({"planner", "label", "params", "sweep", "cost_travel_multiplier"});
        const auto name = p.required("planner").string();
        if (!name) continue;
        const Reader named = p.noted(*name);
        const PlannerInfo* info = nullptr;
        try {
            info = &find_planner(*name);
        } catch (const Error& e) {
            p.at("planner").fail(e.what());
            continue;
        }
        ParamOverrides base;
        const Reader params = named.at("params");
        if (params.present() && !params.object("an object {\"key\": value}")) continue;
        for (const auto& [key, value] : params.members()) {
            if (const auto text = value.scalar_text()) base.emplace_back(key, *text);
        }
        // Smac 2D's cost_travel_multiplier: not a parameter of the planner's table but of the
        // problem (docs/bench.md), so a sweep over it labels its configurations "W=...".
        const Reader entry_w = named.at("cost_travel_multiplier");
        double base_w = 0.0;
        if (entry_w.present()) {
            const auto w = entry_w.number(kMultiplierRange);
            if (!w) continue;
            base_w = *w;
        }
        struct Variant {
            ParamOverrides overrides;
            std::string suffix;
            double w = 0.0;
        };
        std::vector<Variant> variants{{base, "", base_w}};
        if (const Reader sweep = named.at("sweep"); sweep.present()) {
            if (!sweep.object("an object {\"key\": [values...]}")) continue;
            if (sweep.size() == 0) {
                sweep.fail_expected("a non-empty object {\"key\": [values...]}");
                continue;
            }
            // Refuse an oversized product before building any of it (n lists of k values
            // would otherwise take k^n steps and as much memory).
            double product = 1.0;
            for (const auto& [key, values] : sweep.members()) {
                if (values.is_array()) product *= double(values.size());
            }
            if (double(req.planners.size()) + product > double(kMaxPlannerConfigs)) {
                sweep.fail("the request would have more than " +
                           std::to_string(kMaxPlannerConfigs) + " planner configurations");
                continue;
            }
            if (entry_w.present() && sweep.has("cost_travel_multiplier")) {
                entry_w.fail("give cost_travel_multiplier or sweep it, not both");
                continue;
            }
            bool ok = true;
            for (const auto& [key, values] : sweep.members()) {
                const bool multiplier = key == "cost_travel_multiplier";
                // parameter text, label text, W
                std::vector<std::tuple<std::string, std::string, double>> texts;
                for (const Reader& v : values.elements(1, "a non-empty list")) {
                    if (multiplier) {
                        const auto w = v.number(kMultiplierRange);
                        if (w) texts.emplace_back("", value_text(v), *w);
                        ok = ok && w;
                        continue;
                    }
                    const auto text = v.scalar_text();
                    if (text) texts.emplace_back(*text, value_text(v), 0.0);
                    ok = ok && text;
                }
                if (texts.empty()) ok = false;
                std::vector<Variant> next;
                for (const Variant& var : variants) {
                    for (const auto& [text, shown, w] : texts) {
                        Variant o = var;
                        if (multiplier) {
                            o.w = w;
                        } else {
                            o.overrides.emplace_back(key, text);
                        }
                        o.suffix += (o.suffix.empty() ? "" : " ") +
                                    (multiplier ? std::string("W") : key) + "=" + shown;
                        next.push_back(std::move(o));
                    }
                }
                variants = std::move(next);
            }
            if (!ok) continue;
        }
        const std::string label = named.at("label").string().value_or(info->name);
        for (const Variant& var : variants) {
            PlannerConfig cfg;
            cfg.planner = info->name;
            cfg.label = var.suffix.empty() ? label : label + " " + var.suffix;
            cfg.entry_label = label;
            cfg.overrides = var.overrides;
            cfg.cost_travel_multiplier = var.w;
            cfg.stochastic = info->traits.stochastic;
            cfg.iterative = info->traits.iterative;
            cfg.pheromone = info->traits.pheromone;
            cfg.cost_aware = info->traits.cost_aware;
            try {
                cfg.params = resolve_params(info->name, info->params, var.overrides);
                info->make(cfg.params);  // configuration checks of the planner itself
            } catch (const Error& e) {
                named.fail(e.what());
                continue;
            }
            if (cfg.label.empty()) named.fail("the label is empty");
            if (!labels.insert(cfg.label).second) {
                named.fail("duplicate planner label '" + cfg.label +
                           "' (give each configuration its own \"label\")");
                continue;
            }
            req.planners.push_back(std::move(cfg));
        }
    }
}

// --- maps and problems ---------------------------------------------------------------------------

std::optional<Cell> parse_cell_value(const Reader& v) {
    if (v.is_array()) return v.cell();
    if (v.is_string()) {
        try {
            return parse_cell(v.json().get<std::string>(), "cell");
        } catch (const Error&) {
            // reported below in the reader's words
        }
    }
    v.fail_expected("a cell [x, y] (0-based column, row) or \"x,y\"");
    return std::nullopt;
}

/// Free in the map as read, blocked for the planners (by the margin or the cost layer's
/// inscribed cells): a start or goal there can escape.
bool inside_margin(const PlanningMap& map, Cell c) {
    return map.complete && map.grid.in_bounds(c) && !map.is_unknown(c) && map.original.is_free(c) &&
           map.grid.is_blocked(c);
}

void parse_problems(const Reader& list, MapSpec& m, const std::string& request_file,
                    const RequestFiles& files, const MotionModel& motion, InMargin in_margin) {
    const Grid& grid = m.map->grid;
    std::set<std::string> ids;
    const auto add = [&](ProblemSpec p, const Reader& at) {
        if (!ids.insert(p.id).second) {
            at.fail("duplicate problem id '" + p.id + "'");
            return;
        }
        for (const auto& [cell, what] : {std::pair{p.start, "start"}, std::pair{p.goal, "goal"}}) {
            // Inside the margin: the run leaves it by its shortest way out (warned in the run's
            // record), unless the request refuses it.
            if (in_margin == InMargin::Escape && inside_margin(*m.map, cell)) continue;
            std::string why = describe_endpoint_problem(*m.map, cell, what);
            if (!why.empty() && inside_margin(*m.map, cell)) {
                why += " (refused by \"in_margin\": \"refuse\"; \"escape\" lets the path leave it)";
            }
            if (!why.empty()) at.fail(why);
        }
        m.problems.push_back(std::move(p));
    };
    for (const Reader& e : list.elements(1, "a non-empty list")) {
        if (e.is_string()) {
            if (e.json() != "corners") {
                e.fail_expected(
                    "\"corners\", {\"start\", \"goal\"}, {\"start_index\", \"goal_index\"}, "
                    "{\"far_apart\": N} or {\"scen\": FILE}");
                continue;
            }
            ProblemSpec p;
            p.id = "corners";
            p.start = {0, 0};
            p.goal = {grid.width() - 1, grid.height() - 1};
            add(std::move(p), e.noted("corners: top-left to bottom-right"));
            continue;
        }
        if (!e.object("\"corners\" or an object")) continue;
        e.check_keys({"id", "start", "goal", "start_index", "goal_index", "scen", "bucket",
                      "buckets", "limit", "far_apart", "seed", "min_fraction"});
        const auto id = e.at("id").string();
        if (e.has("far_apart")) {
            // Seeded problems between far-apart cells, with exact optimal lengths.
            const auto count = e.at("far_apart").integer(1, 10000);
            const auto seed = e.at("seed").uint64();
            const auto fraction = e.at("min_fraction").number({0.0, 1.0, true, false});
            if (!count) continue;
            const auto sampled = far_apart_problems(grid, motion, static_cast<int>(*count),
                                                    seed.value_or(1), fraction.value_or(0.7));
            if (sampled.empty()) {
                e.fail("the map has no two connected free cells to sample from");
                continue;
            }
            const std::string stem = id ? *id : "far";
            for (std::size_t k = 0; k < sampled.size(); ++k) {
                ProblemSpec p;
                p.id = stem + ":" + std::to_string(k + 1);
                p.start = sampled[k].start;
                p.goal = sampled[k].goal;
                p.optimal_length = sampled[k].optimal_length;
                add(std::move(p), e.noted("far_apart problem " + std::to_string(k + 1)));
            }
            continue;
        }
        if (e.has("scen")) {
            const auto scen_given = e.at("scen").string();
            if (!scen_given) continue;
            std::set<std::int64_t> buckets;
            if (const auto b = e.at("bucket").integer()) buckets.insert(*b);
            for (const Reader& b : e.at("buckets").elements(1, "a non-empty list of integers")) {
                if (const auto n = b.integer()) buckets.insert(*n);
            }
            const auto limit = e.at("limit").integer(1);
            const std::string scen = resolve_path(*scen_given, request_file);
            std::vector<ScenProblem> problems;
            try {
                const std::string opened = open_path(scen, files);
                problems = files.read_scen ? files.read_scen(opened) : read_scen(opened);
            } catch (const Error& err) {
                e.at("scen").fail(err.what());
                continue;
            }
            const std::string stem = id ? *id : fs::path(scen).filename().string();
            std::size_t taken = 0;
            for (const ScenProblem& sp : problems) {
                if (!buckets.empty() && !buckets.count(sp.bucket)) continue;
                if (limit && static_cast<std::int64_t>(taken) >= *limit) break;
                const Reader at = e.noted(scen + ":" + std::to_string(sp.line));
                if (sp.map_width != grid.width() || sp.map_height != grid.height()) {
                    at.fail("the problem is for a " + std::to_string(sp.map_width) + "x" +
                            std::to_string(sp.map_height) + " map but '" + m.file_given + "' is " +
                            std::to_string(grid.width()) + "x" + std::to_string(grid.height()));
                    break;
                }
                ProblemSpec p;
                p.id = stem + ":" + std::to_string(sp.line);
                p.start = sp.start;
                p.goal = sp.goal;
                p.optimal_length = sp.optimal_length;
                p.bucket = sp.bucket;
                add(std::move(p), at);
                ++taken;
            }
            if (taken == 0) e.fail("no problem of '" + *scen_given + "' is in the bucket filter");
            continue;
        }
        ProblemSpec p;
        std::optional<Cell> start, goal;
        const bool has_cell_start = e.has("start"), has_cell_goal = e.has("goal");
        const bool has_index_start = e.has("start_index"), has_index_goal = e.has("goal_index");
        if (has_cell_start && has_index_start) e.fail("give start or start_index");
        if (has_cell_goal && has_index_goal) e.fail("give goal or goal_index");
        if (has_cell_start) start = parse_cell_value(e.at("start"));
        if (has_cell_goal) goal = parse_cell_value(e.at("goal"));
        const auto index_cell = [&](const char* key) -> std::optional<Cell> {
            const auto idx = e.at(key).integer(1, grid.size());
            if (!idx) return std::nullopt;
            return from_paper_index(*idx, grid.width());
        };
        if (has_index_start) start = index_cell("start_index");
        if (has_index_goal) goal = index_cell("goal_index");
        if (!(has_cell_start || has_index_start) || !(has_cell_goal || has_index_goal)) {
            e.fail(
                "a problem needs a start and a goal (\"start\": [x, y] or \"start_index\": i, the "
                "same for the goal), or \"scen\"");
            continue;
        }
        if (!start || !goal) continue;
        p.start = *start;
        p.goal = *goal;
        const auto xy = [](Cell c) { return std::to_string(c.x) + "," + std::to_string(c.y); };
        p.id = id ? *id : xy(p.start) + "-" + xy(p.goal);
        add(std::move(p), e);
    }
}

/// How a map is prepared: what "map_defaults" gives every map, each map entry over it.
struct MapSettings {
    std::optional<double> inflate;       ///< cells
    std::optional<double> robot_radius;  ///< map units; the margin and the inscribed radius
    std::optional<InflationRule> rule;
    std::optional<bool> unknown_is_blocked;
    std::optional<double> inflation_radius;     ///< Nav2's inflation layer, map units
    std::optional<double> cost_scaling_factor;  ///< per map unit
    std::optional<std::string> costmap;         ///< a cost image, as resolved
};

/// The map settings `e` gives, over those in `s`. A margin given one way (inflate, robot_radius)
/// replaces a default given the other way, and so does a cost layer (inflation_radius, costmap).
void read_map_settings(const Reader& e, MapSettings& s, const std::string& request_file) {
    if (e.has("inflate") && e.has("robot_radius")) {
        e.at("robot_radius")
            .fail(
                "give the margin either as inflate (cells) or as robot_radius (map units), not "
                "both");
    }
    if (const auto v = e.at("inflate").number(JsonRange::at_least(0.0))) {
        s.inflate = *v;
        s.robot_radius.reset();
    }
    if (const auto v = e.at("robot_radius").number(JsonRange::at_least(0.0))) {
        s.robot_radius = *v;
        s.inflate.reset();
    }
    if (const auto rule = e.at("inflation_rule").one_of({"overlap", "centre"}))
        s.rule = *rule == 1 ? InflationRule::Centre : InflationRule::Overlap;
    if (const auto u = e.at("unknown").one_of({"blocked", "free"})) s.unknown_is_blocked = *u == 0;
    if (e.has("inflation_radius") && e.has("costmap")) {
        e.at("costmap").fail(
            "give the costs either as inflation_radius (an inflation layer) or as costmap (a cost "
            "image), not both");
    }
    if (const auto v = e.at("inflation_radius").number(JsonRange::at_least(0.0))) {
        s.inflation_radius = *v;
        s.costmap.reset();
    }
    if (const auto v = e.at("cost_scaling_factor").number(JsonRange::at_least(0.0)))
        s.cost_scaling_factor = *v;
    if (const Reader c = e.at("costmap"); c.present()) {
        if (const auto file = c.string()) {
            if (file->empty()) {
                c.fail_expected("a cost image's path (PGM or PNG of Nav2 costs)");
            } else {
                s.costmap = resolve_path(*file, request_file);
                s.inflation_radius.reset();
                s.cost_scaling_factor.reset();
            }
        }
    }
    if (e.has("cost_scaling_factor") && !s.inflation_radius && !e.has("costmap")) {
        e.at("cost_scaling_factor")
            .fail("needs inflation_radius (Nav2's inflation layer) beside it or in map_defaults");
    }
}

void apply_map_settings(const MapSettings& s, const RequestFiles& files, PlanningMapOptions& o) {
    o.inflate = s.inflate;
    o.robot_radius = s.robot_radius;
    o.rule = s.rule;
    if (s.unknown_is_blocked) o.read.unknown_is_blocked = *s.unknown_is_blocked;
    if (s.inflation_radius) {
        CostInflation c;
        c.inflation_radius = *s.inflation_radius;
        c.cost_scaling_factor = s.cost_scaling_factor.value_or(kNav2CostScalingFactor);
        o.cost_inflation = c;
    }
    if (s.costmap) o.costmap = open_path(*s.costmap, files);
}

void parse_maps(const Reader& list, Request& req, const RequestFiles& files,
                const MapSettings& defaults) {
    const auto entries =
        list.elements(1, "a non-empty list of {\"file\": PATH, \"problems\": [...]}");
    if (entries.empty()) return;
    // max_memory covers the maps held together and every planner on each: each map's reader
    // checks it from the header, with the maps read before it held.
    std::vector<std::pair<std::string, std::unique_ptr<Planner>>> sizers;
    for (const auto& cfg : req.planners)
        sizers.emplace_back(cfg.label, find_planner(cfg.planner).make(cfg.params));
    PlanContext sizing;
    sizing.threads = req.planner_threads;
    sizing.limits = req.limits;
    sizing.warm = true;  // the runs plan on warm maps (runner.cpp): their tables count
    double held = 0.0;
    std::set<std::string> labels;
    for (const Reader& e : entries) {
        if (!e.object("an object {\"file\": PATH, ...}")) continue;
        e.check_keys({"file", "label", "group", "format", "inflate", "inflation_rule", "unknown",
                      "robot_radius", "inflation_radius", "cost_scaling_factor", "costmap",
                      "max_cells", "strict", "params", "problems"});
        const auto file = e.required("file").string();
        if (!file) continue;
        MapSpec m;
        m.file_given = *file;
        m.file = resolve_path(*file, req.file);
        m.label = e.at("label").string().value_or(fs::path(*file).stem().string());
        m.group = e.at("group").string().value_or(m.label);
        const Reader em = e.noted(m.label);
        const ProblemCount problems{e.document()};
        if (const auto f = em.at("format").parsed(parse_map_format)) m.options.read.format = *f;
        MapSettings settings = defaults;
        read_map_settings(em, settings, req.file);
        apply_map_settings(settings, files, m.options);
        if (const auto mc = em.at("max_cells").integer(1)) m.options.read.max_cells = *mc;
        if (const auto st = em.at("strict").boolean()) m.options.read.strict = *st;
        if (const Reader params = em.at("params"); params.present()) {
            if (!params.object("an object {\"key\": value}")) continue;
            for (const auto& [key, value] : params.members()) {
                if (const auto text = value.scalar_text()) m.params.emplace_back(key, *text);
            }
            m.planner_params.resize(req.planners.size());
            std::set<std::string> used;
            for (std::size_t p = 0; p < req.planners.size(); ++p) {
                const PlannerConfig& cfg = req.planners[p];
                const PlannerInfo& info = find_planner(cfg.planner);
                ParamOverrides ov = cfg.overrides;
                bool touched = false;
                for (const auto& kv : m.params) {
                    const bool has =
                        std::any_of(info.params.begin(), info.params.end(),
                                    [&kv](const ParamSpec& s) { return s.key == kv.first; });
                    if (!has) continue;
                    ov.push_back(kv);
                    used.insert(kv.first);
                    touched = true;
                }
                if (!touched) continue;
                try {
                    m.planner_params[p] = resolve_params(info.name, info.params, ov);
                    info.make(*m.planner_params[p]);
                } catch (const Error& err) {
                    params.fail("planner '" + cfg.label + "': " + err.what());
                }
            }
            for (const auto& [key, value] : m.params) {
                if (!used.count(key)) params.at(key).fail("no planner of the request has it");
            }
        }
        if (problems.grew()) continue;
        if (!labels.insert(m.label).second) {
            em.fail("duplicate map label '" + m.label + "' (give it a \"label\")");
            continue;
        }
        RunMemoryPlan memory;
        memory.held_bytes = held;
        memory.cost_layer = has_cost_layer(m.options);
        // A map with its own planner params is sized with the planners it runs.
        auto own_sizers =
            std::make_shared<std::vector<std::pair<std::string, std::unique_ptr<Planner>>>>();
        for (std::size_t p = 0; p < m.planner_params.size(); ++p) {
            const PlannerConfig& cfg = req.planners[p];
            own_sizers->emplace_back(
                cfg.label, find_planner(cfg.planner)
                               .make(m.planner_params[p] ? *m.planner_params[p] : cfg.params));
        }
        memory.planner = [&sizers, own_sizers, &sizing, &req, label = m.label](
                             std::int64_t w, std::int64_t h, std::int64_t free) {
            double most = 0.0;
            for (const auto& [name, planner] : own_sizers->empty() ? sizers : *own_sizers) {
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
            em.at("file").fail(err.what());
            continue;
        }
        held += kLoadedMapBytesPerCell * static_cast<double>(m.map->grid.size());
        const Json corners = Json::array({"corners"});  // the default: one problem
        parse_problems(em.has("problems")
                           ? em.at("problems")
                           : Reader(corners, e.document(), em.path() + ".problems").noted(m.label),
                       m, req.file, files, req.motion, req.in_margin);
        req.maps.push_back(std::move(m));
    }
}

// --- seeds and the rest --------------------------------------------------------------------------

void parse_seeds(const Reader& v, Request& req) {
    if (v.is_array()) {
        std::set<std::uint64_t> seen;
        for (const Reader& s : v.elements(1, "a non-empty list of integers")) {
            const auto seed = s.uint64();
            if (!seed) continue;
            if (!seen.insert(*seed).second) {
                s.fail("seed " + std::to_string(*seed) + " is listed twice");
                continue;
            }
            req.seeds.push_back(*seed);
        }
        return;
    }
    if (v.is_object()) {
        v.check_keys({"base", "count"});
        const auto count = v.required("count").integer(1, 1'000'000);
        if (!count) return;
        // The last seed, base + count - 1, is at most 2^64-1.
        const auto base = v.at("base").uint64(
            0, std::numeric_limits<std::uint64_t>::max() - std::uint64_t(*count - 1));
        if (v.has("base") && !base) return;
        const std::uint64_t b = base.value_or(1);
        for (std::int64_t k = 0; k < *count; ++k) req.seeds.push_back(b + std::uint64_t(k));
        return;
    }
    if (v.json().is_number_integer()) {
        // Shorthand: "seeds": 20 = {"base": 1, "count": 20}.
        const auto count = v.integer(1, 1'000'000);
        for (std::int64_t k = 0; count && k < *count; ++k)
            req.seeds.push_back(std::uint64_t(k + 1));
        return;
    }
    v.fail_expected("a list of integers [1, 2, ...], {\"base\": B, \"count\": N} or a count N");
}

void parse_motion(const Reader& v, Request& req) {
    if (!v.check_keys({"connectivity", "corner", "max_turn_deg", "max_length"})) {
        if (!v.is_object()) return;
    }
    const Reader connectivity = v.at("connectivity");
    if (const auto c = connectivity.integer()) {
        if (*c != 4 && *c != 8) connectivity.fail_expected("4 or 8");
        req.motion.connectivity = *c == 4 ? Connectivity::Four : Connectivity::Eight;
    }
    if (const auto corner = v.at("corner").parsed(parse_corner_rule)) req.motion.corner = *corner;
    if (const auto t = v.at("max_turn_deg").number(JsonRange::between(0.0, 180.0)))
        req.constraints.max_turn_deg = *t;
    if (const auto l = v.at("max_length").number(JsonRange::at_least(0.0))) {
        if (*l > 0) req.constraints.max_length = *l;  // 0: no limit
    }
}

void parse_outputs(const Reader& v, Request& req) {
    if (!v.check_keys(
            {"pictures", "formats", "heat_map", "ompl", "picture_run", "max_path_pictures"})) {
        if (!v.is_object()) return;
    }
    OutputOptions& o = req.outputs;
    if (const auto b = v.at("pictures").boolean()) o.pictures = *b;
    if (const auto b = v.at("heat_map").boolean()) o.heat_map = *b;
    if (const auto b = v.at("ompl").boolean()) o.ompl = *b;
    static const std::vector<std::string> kPictureRuns = {"best", "median"};
    if (const auto s = v.at("picture_run").one_of(kPictureRuns)) o.picture_run = kPictureRuns[*s];
    if (const auto n = v.at("max_path_pictures").integer(0, 1000))
        o.max_path_pictures = static_cast<int>(*n);
    if (v.has("formats")) {
        o.png = o.svg = false;
        for (const Reader& x : v.at("formats").elements(0, "a list of \"png\", \"svg\"")) {
            if (const auto f = x.one_of({"png", "svg"})) (*f == 0 ? o.png : o.svg) = true;
        }
    }
}

void parse_published(const Reader& v, Request& req) {
    const auto one = [&](const Reader& p) {
        if (!p.object("an object {\"source\", \"rows\"}")) return;
        p.check_keys({"source", "map", "note", "rows"});
        Published pub;
        pub.source = p.at("source").string().value_or("");
        pub.map = p.at("map").string().value_or("");
        pub.note = p.at("note").string().value_or("");
        const Reader rows = p.at("rows");
        if (rows.present() && !rows.object("an object {\"LABEL\": {\"length\": ...}}")) return;
        for (const auto& [label, r] : rows.members()) {
            if (!r.check_keys({"length", "inflection_points", "turn_deg", "runtime_s", "iterations",
                               "fitness"}) &&
                !r.is_object()) {
                continue;
            }
            PublishedRow row;
            row.label = label;
            row.length = r.at("length").number();
            row.inflection_points = r.at("inflection_points").number();
            row.turn_deg = r.at("turn_deg").number();
            row.runtime_s = r.at("runtime_s").number();
            row.iterations = r.at("iterations").number();
            row.fitness = r.at("fitness").number();
            pub.rows.push_back(std::move(row));
        }
        req.published.push_back(std::move(pub));
    };
    if (v.is_array()) {
        for (const Reader& p : v.elements()) one(p);
    } else {
        one(v);
    }
}

/// The names of the metrics a claim may name (summary.hpp's kClaimMetrics).
const std::vector<std::string>& claim_metric_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> out;
        for (const Metric m : kClaimMetrics) out.emplace_back(metric_key(m));
        return out;
    }();
    return names;
}

void parse_claims(const Reader& v, Request& req) {
    std::string labels;
    for (const auto& p : req.planners) labels += (labels.empty() ? "" : ", ") + p.label;
    const auto planner = [&](const Reader& r) -> std::optional<std::size_t> {
        const auto label = r.string();
        if (!label) return std::nullopt;
        for (std::size_t i = 0; i < req.planners.size(); ++i) {
            if (req.planners[i].label == *label) return i;
        }
        if (!req.planners.empty()) r.fail_expected("a planner label (" + labels + ")");
        return std::nullopt;
    };
    for (const Reader& c : v.elements(0,
                                      "a list of {\"claim\", \"planner\", \"baseline\", "
                                      "\"metric\"}")) {
        if (!c.object("an object {\"claim\", \"planner\", \"baseline\", \"metric\"}")) continue;
        c.check_keys({"claim", "planner", "baseline", "metric"});
        ClaimSpec spec;
        const auto text = c.required("claim").string();
        const auto a = planner(c.required("planner"));
        const auto b = planner(c.required("baseline"));
        const auto m = c.required("metric").one_of(claim_metric_names());
        if (!text || !a || !b || !m) continue;
        if (*a == *b) {
            c.at("baseline").fail("a claim compares two different planners");
            continue;
        }
        spec.claim = *text;
        spec.planner = *a;
        spec.baseline = *b;
        spec.metric = claim_metric_names()[*m];
        req.claims.push_back(std::move(spec));
    }
}

/// Every planner configuration on every map within the request's resource limits, so that a
/// bench is refused before its first run rather than stopped in the middle. The estimates
/// depend on the map and the configuration, not on the problem: the first one stands for all.
void check_limits(const Request& req, JsonDocument& doc) {
    PlanContext ctx;
    ctx.threads = req.planner_threads;
    ctx.limits = req.limits;
    ctx.warm = true;
    for (std::size_t pi = 0; pi < req.planners.size(); ++pi) {
        const PlannerConfig& cfg = req.planners[pi];
        const auto own = find_planner(cfg.planner).make(cfg.params);
        for (std::size_t mi = 0; mi < req.maps.size(); ++mi) {
            const MapSpec& m = req.maps[mi];
            if (m.problems.empty()) continue;
            std::unique_ptr<Planner> on_map;
            if (pi < m.planner_params.size() && m.planner_params[pi])
                on_map = find_planner(cfg.planner).make(*m.planner_params[pi]);
            Planner* planner = on_map ? on_map.get() : own.get();
            const Problem p{m.map->grid, m.problems[0].start, m.problems[0].goal, req.motion,
                            req.constraints};
            try {
                planner->check_limits(p, ctx);
            } catch (const LimitError& e) {
                doc.report("", "planner '" + cfg.label + "' on map '" + m.label + "': " + e.what());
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
    Json parsed = parse_ordered_json(text, name);
    if (!parsed.is_object()) throw ParseError(name, 0, "a request must be a JSON object");

    Request req;
    req.file = file;
    req.echo = parse_json(parsed.dump(), name);
    req.text = std::string(text);
    // Every problem of the request is listed in one error.
    JsonDocument problems(file.empty() ? "bench request" : "bench request " + name,
                          JsonDocument::Mode::Collect);
    const Reader doc(parsed, problems);
    doc.check_keys({"schema_version", "name",        "description",     "planners",    "maps",
                    "seeds",          "threads",     "planner_threads", "time_budget", "warmup",
                    "max_memory",     "max_work",    "smoothing",       "motion",      "reference",
                    "sort_by",        "fitness",     "outputs",         "published",   "claims",
                    "in_margin",      "map_defaults"});
    const Reader schema = doc.at("schema_version");
    if (const auto v = schema.integer()) {
        if (*v != kRequestSchemaVersion)
            schema.fail_expected(std::to_string(kRequestSchemaVersion));
    }
    req.name = doc.at("name").string().value_or(
        file.empty() || file == "-" ? "experiment" : fs::path(file).stem().string());
    req.description = doc.at("description").string().value_or("");
    if (doc.has("motion")) parse_motion(doc.at("motion"), req);
    if (const Reader planners = doc.required("planners"); planners.present()) {
        parse_planners(planners, req);
    }
    // The memory and work limits and the planners' threads are needed while the maps are read
    // (their readers check the limits from each map's header); a bad value is reported below.
    if (parsed.contains("max_memory") && parsed["max_memory"].is_number() &&
        parsed["max_memory"] > 0)
        req.limits.max_memory_bytes = memory_limit_bytes(parsed["max_memory"].get<double>());
    if (parsed.contains("max_work") && parsed["max_work"].is_number() && parsed["max_work"] > 0)
        req.limits.max_work = parsed["max_work"].get<double>();
    if (parsed.contains("planner_threads") && parsed["planner_threads"].is_number_integer() &&
        parsed["planner_threads"] >= 1 && parsed["planner_threads"] <= 256)
        req.planner_threads = parsed["planner_threads"].get<int>();
    // Before the maps: whether a problem inside the margin is refused as they are read.
    if (const auto policy = doc.at("in_margin").one_of(kInMarginChoices))
        req.in_margin = *policy == 0 ? InMargin::Escape : InMargin::Refuse;
    MapSettings defaults;
    if (const Reader d = doc.at("map_defaults"); d.present()) {
        if (d.check_keys({"inflate", "inflation_rule", "unknown", "robot_radius",
                          "inflation_radius", "cost_scaling_factor"})) {
            read_map_settings(d, defaults, req.file);
        }
    }
    if (const Reader maps = doc.required("maps"); maps.present())
        parse_maps(maps, req, files, defaults);
    // W > 0 weighs a cost layer: a map without one would silently plan binary.
    for (const PlannerConfig& cfg : req.planners) {
        if (!(cfg.cost_travel_multiplier > 0.0)) continue;
        for (const MapSpec& m : req.maps) {
            if (m.map && m.map->complete && m.map->costs.empty()) {
                doc.fail("planner '" + cfg.label + "' has cost_travel_multiplier " +
                         g6(cfg.cost_travel_multiplier) + " but map '" + m.label +
                         "' has no cost layer (give it inflation_radius or costmap)");
            }
        }
    }
    if (doc.has("seeds")) {
        parse_seeds(doc.at("seeds"), req);
    } else {
        req.seeds = {1};
    }
    if (const auto t = doc.at("threads").integer(0, 256)) req.threads = static_cast<int>(*t);
    if (const auto t = doc.at("planner_threads").integer(1, 256))
        req.planner_threads = static_cast<int>(*t);
    if (const auto b = doc.at("time_budget").number(JsonRange::at_least(0.0))) req.time_budget = *b;
    if (const auto w = doc.at("warmup").boolean()) req.warmup = *w;
    if (const auto m = doc.at("max_memory").number(JsonRange::above(0.0)))
        req.limits.max_memory_bytes = memory_limit_bytes(*m);
    if (const auto w = doc.at("max_work").number(JsonRange::above(0.0))) req.limits.max_work = *w;
    if (const auto s = doc.at("smoothing").parsed(parse_smooth_mode)) req.smoothing = *s;
    if (const auto r = doc.at("reference").string()) req.reference = *r;
    static const std::vector<std::string> kSortBy = {"request", "fitness", "length"};
    if (const auto s = doc.at("sort_by").one_of(kSortBy)) req.sort_by = *s == 0 ? "" : kSortBy[*s];
    if (const Reader f = doc.at("fitness"); f.check_keys({"w_length", "w_turn"})) {
        if (const auto w = f.at("w_length").number()) req.weights.w_length = *w;
        if (const auto w = f.at("w_turn").number()) req.weights.w_turn = *w;
    }
    if (doc.has("outputs")) parse_outputs(doc.at("outputs"), req);
    if (doc.has("published")) parse_published(doc.at("published"), req);
    if (doc.has("claims")) parse_claims(doc.at("claims"), req);

    if (req.reference) {
        bool found = false;
        for (const auto& p : req.planners) found = found || p.label == *req.reference;
        if (!found && !req.planners.empty()) {
            std::string labels;
            for (const auto& p : req.planners) labels += (labels.empty() ? "" : ", ") + p.label;
            doc.at("reference").fail_expected("a planner label (" + labels + ")");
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
    if (!problems.has_problems()) {
        std::int64_t count = 0;
        for (const auto& m : req.maps) count += static_cast<std::int64_t>(m.problems.size());
        const double runs = double(req.planners.size()) * double(count) * double(req.seeds.size());
        if (runs > double(kMaxRuns)) {
            doc.fail("the request expands to " + std::to_string(static_cast<long long>(runs)) +
                     " runs (limit " + std::to_string(kMaxRuns) + ")");
        }
    }
    if (!problems.has_problems()) check_limits(req, problems);
    problems.raise_if_any();
    return req;
}

const ParamValues& planner_params(const Request& request, std::size_t planner, std::size_t map) {
    const MapSpec& m = request.maps[map];
    if (planner < m.planner_params.size() && m.planner_params[planner])
        return *m.planner_params[planner];
    return request.planners[planner].params;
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
