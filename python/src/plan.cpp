// saco._saco's planning: Map.plan's keywords as a plan request (saco plan's options), the plan
// run on the map's idle planners with Ctrl-C working, the typed Result and its pickling, and the
// planner registry.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "map.hpp"
#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/planner_json.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"

namespace saco::python {
namespace {

/// A plan's outcome, typed: attributes are converted from it on access, and the whole document
/// (to_dict, to_json) is built once, on the first demand. An unpickled Result has no map: it
/// answers from the document it was pickled with.
struct Result {
    std::shared_ptr<const Map> map;
    /// The map planned on: map->map, or a copy with the plan's cost layer.
    std::shared_ptr<const PlanningMap> planning;
    PlanOutcome outcome;
    mutable std::optional<nlohmann::json> doc;

    const nlohmann::json& document() const {
        if (!doc) doc = plan_document(outcome, *planning);
        return *doc;
    }
    const PlanResult& result() const { return outcome.report.result; }
    /// dump_json(document(), indent); without the document built, written straight from the
    /// outcome's numbers (the same bytes, without building the path's values).
    std::string text(int indent) const {
        if (doc || !map) return dump_json(document(), indent);
        return plan_document_parts(outcome, *planning).text(indent);
    }
};

/// One key of the result document, without building the rest of it.
nlohmann::json part(const Result& r, std::string_view key) {
    using nlohmann::json;
    if (!r.map) return r.doc->at(std::string(key));
    const PlanResult& p = r.result();
    const PlanReport& report = r.outcome.report;
    const double resolution = r.outcome.run.frame.resolution;
    if (key == "status") return std::string(to_string(p.status));
    if (key == "stop_reason") return std::string(to_string(p.stop_reason));
    if (key == "diagnosis") return p.diagnosis.empty() ? json(nullptr) : json(p.diagnosis);
    if (key == "warnings") return report.warnings;
    if (key == "planner") return r.outcome.run.planner;
    if (key == "params") return params_json(r.outcome.run.params);
    if (key == "seed") return r.outcome.run.seed;
    if (key == "threads") return r.outcome.run.threads;
    if (key == "cost") return p.solved() ? json_number(p.cost) : json(nullptr);
    if (key == "metrics")
        return report.metrics ? metrics_json(*report.metrics, resolution) : json(nullptr);
    if (key == "smoothed_metrics")
        return report.smoothed_metrics ? metrics_json(*report.smoothed_metrics, resolution)
                                       : json(nullptr);
    if (key == "stats") return to_json(p.stats);
    if (key == "iterations") return r.outcome.iterations;
    return r.document().at(std::string(key));
}

py::object member(const Result& r, const char* key) { return to_python(part(r, key)); }

std::string config_key(const std::string& planner, const ParamValues& params) {
    std::string key = planner;
    for (const auto& [k, v] : params.values()) key += "\n" + k + "=" + real_text(v);
    return key;
}

// --- the plan request: Map.plan's keywords are saco plan's options ------------------------------

/// (x, y): integers (cells) or, in the map frame, numbers.
EndpointInput to_point(const py::handle& v, const char* key) {
    const auto problem = [&] {
        return ConfigError(std::string(key) + " must be a pair (x, y) of numbers, not " +
                           std::string(py::repr(v)));
    };
    if (py::isinstance<py::str>(v) || !py::hasattr(v, "__len__") || py::len(v) != 2)
        throw problem();
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(v);
    double xy[2];
    for (int i = 0; i < 2; ++i) {
        const py::object c = seq[static_cast<std::size_t>(i)];
        if (py::isinstance<py::bool_>(c)) throw problem();
        if (py::hasattr(c, "__index__")) {
            // Beyond 2^53 a double rounds: such a cell is outside every map anyway.
            xy[i] = static_cast<double>(
                std::clamp<long long>(to_integer(c, key), -(1LL << 53), 1LL << 53));
        } else if (py::isinstance<py::float_>(c) || py::hasattr(c, "__float__")) {
            xy[i] = py::float_(c);
        } else {
            throw problem();
        }
    }
    return EndpointInput::cell(xy[0], xy[1]);
}

/// The request of Map.plan(**options): each key is a PlanRequest field (saco plan's option).
PlanRequest to_request(const py::dict& options) {
    PlanRequest r;
    r.spelling = OptionSpelling::Key;
    for (const auto& [k, v] : options) {
        const std::string key = k.cast<std::string>();
        if (v.is_none()) continue;
        const char* name = key.c_str();
        if (key == "start" || key == "goal") {
            (key == "start" ? r.start : r.goal) = to_point(v, name);
        } else if (key == "start_index" || key == "goal_index") {
            std::optional<EndpointInput>& e = key == "start_index" ? r.start : r.goal;
            const std::string what = key.substr(0, key.find('_'));
            if (e)
                throw ConfigError("give the " + what + " either as X,Y or as an index, not both");
            e = EndpointInput::paper_index(to_integer(v, name));
        } else if (key == "frame") {
            r.frame = to_text(v, name);
        } else if (key == "in_margin") {
            r.in_margin = to_text(v, name);
        } else if (key == "connectivity") {
            r.connectivity = to_integer(v, name);
        } else if (key == "corner") {
            r.corner = to_text(v, name);
        } else if (key == "max_turn") {
            r.max_turn = to_number(v, name);
        } else if (key == "max_length") {
            r.max_length = to_number(v, name);
        } else if (key == "planner") {
            r.planner = to_text(v, name);
        } else if (key == "params") {
            r.params = to_overrides(py::reinterpret_borrow<py::object>(v));
        } else if (key == "seed") {
            r.seed = to_seed(py::reinterpret_borrow<py::object>(v));
        } else if (key == "threads") {
            r.threads = to_integer(v, name);
        } else if (key == "time_budget") {
            r.time_budget = to_number(v, name);
        } else if (key == "max_memory") {
            r.max_memory = to_number(v, name);
        } else if (key == "max_work") {
            r.max_work = to_number(v, name);
        } else if (key == "smooth") {
            r.smooth = to_text(v, name);
        } else if (key == "waypoint_spacing") {
            r.waypoint_spacing = to_number(v, name);
        } else if (key == "inflation_radius") {
            r.inflation_radius = to_number(v, name);
        } else if (key == "cost_scaling_factor") {
            r.cost_scaling_factor = to_number(v, name);
        } else if (key == "cost_travel_multiplier") {
            r.cost_travel_multiplier = to_number(v, name);
        } else if (key == "costmap") {
            // A file name: str or the bytes of os.fsencode (any file name reaches its file).
            if (!py::isinstance<py::str>(v) && !py::isinstance<py::bytes>(v))
                throw ConfigError("costmap must be a file name, not " + std::string(py::repr(v)));
            r.costmap = v.cast<std::string>();
        } else if (key == "trace") {
            PlanTraceOptions t;
            if (!py::isinstance<py::dict>(v))
                throw ConfigError("trace must be a dict {every, pheromone_size}");
            for (const auto& [tk, tv] : v.cast<py::dict>()) {
                const std::string sub = tk.cast<std::string>();
                if (sub == "every") {
                    t.every = static_cast<std::uint64_t>(
                        std::max<long long>(0, to_integer(tv, "trace.every")));
                } else if (sub == "pheromone_size") {
                    t.pheromone_size = static_cast<int>(
                        std::clamp<long long>(to_integer(tv, "trace.pheromone_size"), 0, 1 << 20));
                } else {
                    throw ConfigError("unknown key 'trace." + sub +
                                      "' (valid: every, pheromone_size)");
                }
            }
            r.trace = t;
        } else {
            throw ConfigError("unknown plan option '" + key + "'");
        }
    }
    return r;
}

/// costs=: a uint8 array of the map's shape (rows = height) as a cost layer; ConfigError (a
/// ValueError) naming what is wrong otherwise.
CostLayer cost_array(const Map& m, const py::handle& object) {
    if (!py::isinstance<py::array>(object))
        throw ConfigError("costs must be a numpy uint8 array of the map's shape (" +
                          std::to_string(m.map.grid.height()) + ", " +
                          std::to_string(m.map.grid.width()) + "), not " +
                          std::string(py::str(py::type::of(object).attr("__name__"))));
    const py::array array = py::reinterpret_borrow<py::array>(object);
    const std::string shape = py::str(array.attr("shape"));
    if (!array.dtype().is(py::dtype::of<std::uint8_t>()) || array.ndim() != 2 ||
        array.shape(0) != m.map.grid.height() || array.shape(1) != m.map.grid.width())
        throw ConfigError("costs must be a numpy uint8 array of the map's shape (" +
                          std::to_string(m.map.grid.height()) + ", " +
                          std::to_string(m.map.grid.width()) + "), not " +
                          std::string(py::str(array.dtype())) + " of shape " + shape);
    // C order, whatever the strides (a transposed or sliced view).
    const auto c =
        py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!c) throw py::error_already_set();
    std::vector<std::uint8_t> values(c.data(), c.data() + c.size());
    return CostLayer(m.map.grid.width(), m.map.grid.height(), std::move(values));
}

/// What makes two cost layers of one map differ (costmap= or inflation_radius=), as text.
std::string cost_key(const PlanningMapOptions& o) {
    std::string key = o.costmap + "\n";
    if (o.cost_inflation)
        key += real_text(o.cost_inflation->inflation_radius) + " " +
               real_text(o.cost_inflation->cost_scaling_factor);
    return key;
}

constexpr std::size_t kCostedMapsKept = 4;

/// The map a plan runs on: the Map's own, or a copy with the plan's cost layer (costs=, or
/// costmap= / inflation_radius=, kept for the next plan with the same settings). Built under
/// `stop`: a layer cut short leaves an incomplete map, which plans nothing and is not kept.
std::shared_ptr<const PlanningMap> planning_map(Map& m, const PlanSetup& setup,
                                                std::optional<CostLayer> costs,
                                                const StopCondition* stop) {
    const std::shared_ptr<Map> self = m.shared_from_this();
    if (costs) {
        auto copy = std::make_shared<PlanningMap>(m.map);
        set_cost_layer(*copy, std::move(*costs), m.unknown_blocked);
        return copy;
    }
    PlanningMapOptions o = setup.map_options;
    if (o.costmap.empty() && !o.cost_inflation)
        return std::shared_ptr<const PlanningMap>(self, &m.map);  // shares the Map's life
    const std::string key = cost_key(o);
    {
        std::lock_guard lock(m.mutex);
        for (const auto& [k, map] : m.costed)
            if (k == key) return map;
    }
    o.stop = stop;
    o.read.stop = stop;
    o.read.unknown_is_blocked = m.unknown_blocked;
    o.read.memory = run_memory_budget(setup.limits.max_memory_bytes, RunMemoryPlan{});
    auto copy = std::make_shared<PlanningMap>(m.map);
    add_cost_layer(*copy, o);
    if (copy->complete) {
        std::lock_guard lock(m.mutex);
        m.costed.emplace_back(key, copy);
        if (m.costed.size() > kCostedMapsKept) m.costed.erase(m.costed.begin());
    }
    return copy;
}

Result plan(Map& m, const py::dict& options) {
    // costs= is an array, not a request field: the layer is set on a copy of the map.
    py::dict fields;
    std::optional<CostLayer> costs;
    for (const auto& [k, v] : options) {
        if (k.cast<std::string>() == "costs") {
            if (!v.is_none()) costs = cost_array(m, v);
        } else {
            fields[k] = v;
        }
    }
    PlanRequest request = to_request(fields);
    request.cost_layer_given = costs.has_value();
    PlanSetup setup = check_plan_request(request);
    // The Map's planner objects are reused over its plans: a warm map (jps's jump table built
    // once, on the first plan).
    setup.warm = true;
    const std::string key = config_key(setup.info->name, setup.params);
    std::atomic<bool> cancel{false};
    Result r;
    r.map = m.shared_from_this();
    r.outcome = interruptible(cancel, [&]() -> PlanOutcome {
        std::unique_ptr<Planner> planner;
        {
            std::lock_guard lock(m.mutex);
            auto& pool = m.idle[key];
            if (!pool.empty()) {
                planner = std::move(pool.back());
                pool.pop_back();
            }
        }
        if (!planner) planner = setup.make_planner();
        // Back to the pool whatever happens (a LimitError leaves the object reusable).
        struct Return {
            Map& m;
            const std::string& key;
            std::unique_ptr<Planner>& planner;
            ~Return() {
                std::lock_guard lock(m.mutex);
                m.idle[key].push_back(std::move(planner));
            }
        } give_back{m, key, planner};
        StopCondition stop;
        if (setup.request.time_budget > 0) stop.set_time_budget(setup.request.time_budget);
        stop.set_cancel_flag(&cancel);
        r.planning = planning_map(m, setup, std::move(costs), &stop);
        return run_plan_request(setup, *r.planning, *planner, &stop);
    });
    return r;
}

/// The state of a pickled Result: its document.
std::string result_state(const Result& r) { return r.text(-1); }

Result result_from_state(const std::string& text) {
    Result r;
    r.doc = parse_json(text, "pickled saco.Result");
    PlanResult& p = r.outcome.report.result;
    for (const auto& c : r.doc->at("path"))
        p.path.push_back({c.at(0).get<std::int32_t>(), c.at(1).get<std::int32_t>()});
    if (r.doc->at("waypoints").is_array())
        for (const auto& w : r.doc->at("waypoints"))
            r.outcome.report.waypoints.push_back({w.at(0).get<double>(), w.at(1).get<double>()});
    return r;
}

}  // namespace

void bind_plan(py::module_& m, MapClass& map_class) {
    // Bound before Result: Map.plan's docstring keeps the signature it has always had (naming
    // Result's C++ type).
    map_class.def("plan", &plan, py::arg("options"));

    py::class_<Result>(
        m, "Result",
        "The outcome of one plan: typed, with the document of saco plan --json on demand.")
        .def_property_readonly(
            "status", [](const Result& r) { return member(r, "status"); },
            "solved, no_path or not_found: the CLI's strings")
        .def_property_readonly(
            "stop_reason", [](const Result& r) { return member(r, "stop_reason"); },
            "why the planner stopped")
        .def_property_readonly(
            "diagnosis", [](const Result& r) { return member(r, "diagnosis"); },
            "what was found wrong when no path was found (None when solved)")
        .def_property_readonly(
            "warnings", [](const Result& r) { return member(r, "warnings"); },
            "what the run tells the user (a start or goal that left the inflation margin), as "
            "saco plan prints them")
        .def_property_readonly(
            "planner", [](const Result& r) { return member(r, "planner"); }, "the planner's name")
        .def_property_readonly(
            "params", [](const Result& r) { return member(r, "params"); },
            "the planner's parameters, every one resolved")
        .def_property_readonly(
            "seed", [](const Result& r) { return member(r, "seed"); }, "the seed")
        .def_property_readonly(
            "threads", [](const Result& r) { return member(r, "threads"); },
            "the threads the planner ran on")
        .def_property_readonly(
            "cost", [](const Result& r) { return member(r, "cost"); },
            "the path's cost (None without a path)")
        .def_property_readonly(
            "metrics", [](const Result& r) { return member(r, "metrics"); },
            "the grid path's metrics (length, turns, min_clearance, mean_clearance, path_cost "
            "with a cost layer...), None without a path")
        .def_property_readonly(
            "smoothed_metrics", [](const Result& r) { return member(r, "smoothed_metrics"); },
            "the smoothed path's metrics, None without smoothing or path")
        .def_property_readonly(
            "costs", [](const Result& r) { return member(r, "costs"); },
            "the cost layer's source and settings (saco plan --json's \"costs\"), None without "
            "one")
        .def_property_readonly(
            "stats", [](const Result& r) { return member(r, "stats"); },
            "the planner's counters and times (runtime_ms...)")
        .def_property_readonly(
            "trace", [](const Result& r) { return member(r, "trace"); },
            "a colony's per-iteration convergence")
        .def_property_readonly(
            "iterations", [](const Result& r) { return member(r, "iterations"); },
            "with trace=: the best path and pheromone every K iterations, else None")
        .def_property_readonly(
            "solved", [](const Result& r) { return part(r, "status") == "solved"; },
            "status == \"solved\"")
        .def_property_readonly(
            "path",
            [](const Result& r) {
                const std::vector<Cell>& path = r.result().path;
                py::array_t<std::int32_t> out(
                    {static_cast<py::ssize_t>(path.size()), py::ssize_t{2}});
                auto v = out.mutable_unchecked<2>();
                for (std::size_t i = 0; i < path.size(); ++i) {
                    v(i, 0) = path[i].x;
                    v(i, 1) = path[i].y;
                }
                return out;
            },
            "N x 2 [x, y] cells")
        .def_property_readonly(
            "waypoints",
            [](const Result& r) {
                // The smoothed waypoints of a solved plan, else none.
                static const std::vector<Point> kNone;
                const std::vector<Point>& wp =
                    r.result().solved() || !r.map ? r.outcome.report.waypoints : kNone;
                py::array_t<double> out({static_cast<py::ssize_t>(wp.size()), py::ssize_t{2}});
                auto v = out.mutable_unchecked<2>();
                for (std::size_t i = 0; i < wp.size(); ++i) {
                    v(i, 0) = wp[i].x;
                    v(i, 1) = wp[i].y;
                }
                return out;
            },
            "N x 2, the smoothed path (empty without smoothing or path)")
        .def("__repr__",
             [](const Result& r) {
                 const nlohmann::json metrics = part(r, "metrics");
                 std::string text = "<saco.Result " + part(r, "planner").get<std::string>() + " " +
                                    part(r, "status").get<std::string>() + ", " +
                                    std::to_string(r.result().path.size()) + " cells";
                 if (metrics.is_object())
                     text += ", length " + real_text(metrics["length"].get<double>());
                 return text + ">";
             })
        .def(
            "to_dict", [](const Result& r) { return to_python(r.document()); },
            "The document of saco plan --json as a dict.")
        // The bytes `saco plan --json FILE` writes.
        .def(
            "to_json", [](const Result& r) { return r.text(1) + "\n"; },
            "The bytes saco plan --json FILE writes.")
        .def(py::pickle([](const Result& r) { return result_state(r); },
                        [](const std::string& state) { return result_from_state(state); }));

    m.def(
        "planners",
        [](std::optional<std::string> name) {
            std::vector<const PlannerInfo*> list;
            if (name) {
                list.push_back(&find_planner(*name));
            } else {
                for (const auto& info : planner_registry()) list.push_back(&info);
            }
            return to_python(planners_json(list));
        },
        py::arg("name") = py::none());
}

}  // namespace saco::python
