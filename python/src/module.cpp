// saco._saco: the pybind11 bindings of the saco library. Conversion only: maps, plans, the
// planner registry and benches are the library's (the same calls `saco plan`, `saco planners
// --json` and `saco bench` make); the package saco (python/saco/__init__.py) wraps this module.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <future>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/experiment/bench_lock.hpp"
#include "saco/experiment/report.hpp"
#include "saco/experiment/request.hpp"
#include "saco/experiment/runner.hpp"
#include "saco/io/json.hpp"
#include "saco/io/planner_json.hpp"
#include "saco/io/version.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"

namespace py = pybind11;

namespace saco::python {
namespace {

// --- errors: one Python class per saco exception, raised with the CLI's one-line message -------

PyObject* g_error = nullptr;
PyObject* g_config_error = nullptr;
PyObject* g_parse_error = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_limit_error = nullptr;
PyObject* g_folder_in_use_error = nullptr;

/// A new exception class saco.NAME deriving from `bases` (a class or a tuple of classes).
PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
    const std::string qualified = std::string("saco.") + name;
    PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
    if (cls == nullptr) throw py::error_already_set();
    m.attr(name) = py::handle(cls);
    return cls;
}

/// A file name as os.fsdecode gives it (surrogateescape): passed back, it names the same file.
py::str path_str(const std::string& s) {
    PyObject* o = PyUnicode_DecodeFSDefaultAndSize(s.data(), static_cast<Py_ssize_t>(s.size()));
    if (o == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

/// Text of a document or message: a byte that is not UTF-8 as U+FFFD, as dump_json writes it.
py::str text_str(const std::string& s) {
    PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace");
    if (o == nullptr) throw py::error_already_set();
    return py::reinterpret_steal<py::str>(o);
}

/// Raises `cls(message)` with extra attributes.
void raise(PyObject* cls, const char* message,
           const std::vector<std::pair<const char*, py::object>>& attrs = {}) {
    PyObject* text =
        PyUnicode_DecodeUTF8(message, static_cast<Py_ssize_t>(std::strlen(message)), "replace");
    if (text == nullptr) return;  // the call set its own error
    py::object inst =
        py::reinterpret_steal<py::object>(PyObject_CallFunctionObjArgs(cls, text, nullptr));
    Py_DECREF(text);
    if (!inst) return;  // the call set its own error
    for (const auto& [key, value] : attrs) inst.attr(key) = value;
    PyErr_SetObject(cls, inst.ptr());
}

void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const ParseError& e) {
        raise(g_parse_error, e.what(),
              {{"file", path_str(e.file())}, {"line", py::int_(e.line())}});
    } catch (const ConfigError& e) {
        raise(g_config_error, e.what());
    } catch (const IoError& e) {
        raise(g_io_error, e.what());
    } catch (const LimitError& e) {
        raise(g_limit_error, e.what());
    } catch (const experiment::FolderInUseError& e) {
        raise(g_folder_in_use_error, e.what(), {{"holder", py::int_(e.holder())}});
    } catch (const Error& e) {
        raise(g_error, e.what());
    }
}

// --- conversions -------------------------------------------------------------------------------

py::object to_python(const nlohmann::json& j) {
    switch (j.type()) {
        case nlohmann::json::value_t::null:
        case nlohmann::json::value_t::discarded:
            return py::none();
        case nlohmann::json::value_t::boolean:
            return py::bool_(j.get<bool>());
        case nlohmann::json::value_t::number_integer:
            return py::int_(j.get<std::int64_t>());
        case nlohmann::json::value_t::number_unsigned:
            return py::int_(j.get<std::uint64_t>());
        case nlohmann::json::value_t::number_float:
            return py::float_(j.get<double>());
        case nlohmann::json::value_t::string:
            return text_str(j.get_ref<const std::string&>());
        case nlohmann::json::value_t::array: {
            py::list out;
            for (const auto& v : j) out.append(to_python(v));
            return out;
        }
        case nlohmann::json::value_t::object: {
            py::dict out;
            for (const auto& [k, v] : j.items()) out[text_str(k)] = to_python(v);
            return out;
        }
        case nlohmann::json::value_t::binary:
            break;
    }
    return py::none();
}

std::string real_text(double v) {
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.17g", v);
    return buf;
}

/// {key: value} as the CLI's --param KEY=VALUE list: bools as true/false, numbers exactly,
/// choice names as given.
ParamOverrides to_overrides(const py::object& params) {
    ParamOverrides out;
    if (params.is_none()) return out;
    if (!py::isinstance<py::dict>(params))
        throw ConfigError("params must be a dict {name: value}, not " +
                          std::string(py::str(py::type::of(params).attr("__name__"))));
    for (const auto& [k, v] : params.cast<py::dict>()) {
        if (!py::isinstance<py::str>(k)) throw ConfigError("params keys must be strings");
        const std::string key = k.cast<std::string>();
        std::string text;
        if (py::isinstance<py::bool_>(v)) {
            text = v.cast<bool>() ? "true" : "false";
        } else if (py::isinstance<py::int_>(v) || py::hasattr(v, "__index__")) {
            text = py::str(py::int_(py::reinterpret_borrow<py::object>(v)));
        } else if (py::isinstance<py::float_>(v) || py::hasattr(v, "__float__")) {
            const double d = py::float_(py::reinterpret_borrow<py::object>(v));
            if (!std::isfinite(d)) throw ConfigError("params '" + key + "' must be finite");
            text = real_text(d);
        } else if (py::isinstance<py::str>(v)) {
            text = v.cast<std::string>();
        } else {
            throw ConfigError("params '" + key + "': a number, a bool or a choice name, not " +
                              std::string(py::str(py::type::of(v).attr("__name__"))));
        }
        out.emplace_back(key, text);
    }
    return out;
}

std::uint64_t to_seed(const py::object& seed) {
    const char* message = "seed must be an integer in [0, 18446744073709551615]";
    if (py::isinstance<py::bool_>(seed) || !py::hasattr(seed, "__index__"))
        throw ConfigError(message);
    const py::int_ i = py::reinterpret_borrow<py::object>(seed);
    const unsigned long long v = PyLong_AsUnsignedLongLong(i.ptr());
    if (PyErr_Occurred()) {
        PyErr_Clear();
        throw ConfigError(message);
    }
    return v;
}

/// The cancel flag of the work running under on_interrupt (null: none) and the SIGINT handler
/// it replaced (Python's), which it calls in turn.
std::atomic<std::atomic<bool>*> g_interrupt_cancel{nullptr};
struct sigaction g_python_sigint;

extern "C" void on_interrupt(int sig, siginfo_t* info, void* context) {
    if (std::atomic<bool>* cancel = g_interrupt_cancel.load()) cancel->store(true);
    // Python's handler trips its flag: KeyboardInterrupt is raised once the GIL is back.
    if ((g_python_sigint.sa_flags & SA_SIGINFO) != 0) {
        g_python_sigint.sa_sigaction(sig, info, context);
    } else if (g_python_sigint.sa_handler != SIG_DFL && g_python_sigint.sa_handler != SIG_IGN) {
        g_python_sigint.sa_handler(sig);
    }
}

/// Runs `work` with the GIL released, on this thread (a query costs no thread hand-off). From
/// the main thread, Ctrl-C still works: while the work runs, a SIGINT handler sets `cancel` (the
/// work's StopCondition or bench sees it) before handing the signal to Python's handler, and
/// KeyboardInterrupt is raised when the work returns.
template <class Work>
auto interruptible(std::atomic<bool>& cancel, Work work) -> decltype(work()) {
    const bool main_thread = PyGILState_Check() && _PyOS_IsMainThread();
    struct sigaction python {};
    bool hooked = false;
    if (main_thread && g_interrupt_cancel.load() == nullptr &&
        ::sigaction(SIGINT, nullptr, &python) == 0 && python.sa_handler != SIG_IGN &&
        python.sa_handler != SIG_DFL) {
        g_python_sigint = python;
        g_interrupt_cancel.store(&cancel);
        struct sigaction ours {};
        ours.sa_sigaction = on_interrupt;
        ours.sa_flags = SA_SIGINFO | SA_ONSTACK;
        sigemptyset(&ours.sa_mask);
        hooked = ::sigaction(SIGINT, &ours, nullptr) == 0;
        if (!hooked) g_interrupt_cancel.store(nullptr);
    }
    struct Unhook {
        bool on;
        const struct sigaction& python;
        ~Unhook() {
            if (!on) return;
            ::sigaction(SIGINT, &python, nullptr);
            g_interrupt_cancel.store(nullptr);
        }
    };
    std::optional<decltype(work())> out;
    {
        const Unhook unhook{hooked, python};
        py::gil_scoped_release release;
        out.emplace(work());
    }
    if (hooked && PyErr_CheckSignals() != 0) throw py::error_already_set();
    return std::move(*out);
}

// --- maps --------------------------------------------------------------------------------------

/// A prepared map: its inflated grid and clearance field, and the planner objects that ran on it
/// (idle ones per configuration, reused so repeated queries allocate and set up nothing).
struct Map : std::enable_shared_from_this<Map> {
    PlanningMap map;
    std::mutex mutex;
    std::map<std::string, std::vector<std::unique_ptr<Planner>>> idle;
};

std::shared_ptr<Map> load_map(const std::string& path, std::optional<double> inflate,
                              const std::string& format, const std::string& unknown, bool strict,
                              std::optional<double> max_cells,
                              std::optional<std::string> inflation_rule,
                              std::optional<double> resolution,
                              std::optional<std::vector<double>> origin,
                              std::optional<double> robot_radius) {
    // Checked as saco plan's map options are, with the same messages.
    PlanRequest r;
    r.spelling = OptionSpelling::Key;
    r.map = path;
    r.format = format;
    r.unknown = unknown;
    r.strict = strict;
    if (max_cells) r.max_cells = *max_cells;
    r.inflate = inflate;
    r.inflation_rule = inflation_rule;
    r.resolution = resolution;
    r.origin = origin;
    r.robot_radius = robot_radius;
    const PlanningMapOptions o = check_plan_request(r).map_options;
    auto m = std::make_shared<Map>();
    py::gil_scoped_release release;
    m->map = load_planning_map(path, o);
    return m;
}

/// A 2-D array (rows = y, columns = x; non-zero = blocked) of any bool, integer or real dtype,
/// in any memory layout; NaN is non-zero, hence blocked.
std::shared_ptr<Map> map_from_array(const py::object& object, std::optional<double> inflate,
                                    const std::string& inflation_rule,
                                    std::optional<double> resolution,
                                    std::optional<std::vector<double>> origin,
                                    std::optional<double> max_cells,
                                    std::optional<double> robot_radius) {
    const py::module_ np = py::module_::import("numpy");
    const py::array array = np.attr("asarray")(object);
    const char kind = array.dtype().kind();
    if (kind != 'b' && kind != 'i' && kind != 'u' && kind != 'f') {
        throw ConfigError("map array has dtype " + std::string(py::str(array.dtype())) +
                          ": give bool, integer or real cells (0 = free, non-zero = blocked)");
    }
    if (array.ndim() != 2) {
        throw ConfigError("map array must be 2-D (rows = y, columns = x), not " +
                          std::to_string(array.ndim()) + "-D of shape " +
                          std::string(py::str(array.attr("shape"))));
    }
    const py::ssize_t rows = array.shape(0), cols = array.shape(1);
    if (rows == 0 || cols == 0)
        throw ConfigError("map array is empty (shape " + std::string(py::str(array.attr("shape"))) +
                          ")");
    // Checked as saco plan's map options are, with the same messages.
    PlanRequest r;
    r.spelling = OptionSpelling::Key;
    r.inflate = inflate;
    r.inflation_rule = inflation_rule;
    r.resolution = resolution;
    r.origin = origin;
    r.robot_radius = robot_radius;
    if (max_cells) r.max_cells = *max_cells;
    const PlanningMapOptions checked = check_plan_request(r).map_options;
    // As load_planning_map says it for a file.
    if (inflate && robot_radius)
        throw ConfigError(
            "give the margin either as --inflate (cells) or as --robot-radius (map units), not "
            "both");
    const InflationRule rule = checked.rule.value_or(InflationRule::Overlap);
    const std::optional<MapFrame> frame = checked.frame;
    check_grid_size(cols, rows, checked.read.max_cells);
    // One byte per cell, C order, whatever the input's dtype and strides.
    const auto blocked =
        py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(
            np.attr("not_equal")(array, 0));
    if (!blocked) throw py::error_already_set();
    auto m = std::make_shared<Map>();
    PlanningMap& map = m->map;
    map.file = "<array>";
    map.format = "array";
    if (frame) {
        map.frame = *frame;
        map.frame_given = true;
    }
    // A radius in map units is radius / resolution cells, as load_planning_map has it.
    map.inflate = robot_radius ? *robot_radius / map.frame.resolution : inflate.value_or(0.0);
    map.original = Grid(static_cast<std::int32_t>(cols), static_cast<std::int32_t>(rows));
    const std::uint8_t* cells = blocked.data();
    {
        py::gil_scoped_release release;
        for (std::int32_t y = 0; y < rows; ++y) {
            for (std::int32_t x = 0; x < cols; ++x) {
                if (cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols) +
                          static_cast<std::size_t>(x)] != 0)
                    map.original.set_blocked({x, y});
            }
        }
        // As load_planning_map does after reading a file.
        map.grid =
            map.inflate > 0.0 ? saco::inflate(map.original, map.inflate, rule) : map.original;
        map.clearance = DistanceField(map.original);
    }
    return m;
}

/// A read-only (height, width) uint8 view of one of the map's grids; `owner` (the Python Map)
/// stays alive as long as the view. A map never changes once made, so no copy is needed, and a
/// write raises instead of being silently lost.
py::array grid_view(const py::object& owner, const Grid& g) {
    const auto w = static_cast<py::ssize_t>(g.width());
    const auto h = static_cast<py::ssize_t>(g.height());
    py::array out(py::dtype::of<std::uint8_t>(), {h, w}, {w, py::ssize_t{1}}, g.data().data(),
                  owner);
    out.attr("setflags")(py::arg("write") = false);
    return out;
}

/// Cell (x, y) of map point (wx, wy) in the map frame (Costmap2D's worldToMap); the error of
/// `saco plan --frame map --start X,Y` for a point outside the map.
py::tuple world_to_cell(const Map& m, double wx, double wy) {
    const Cell c = world_endpoint(m.map, Point{wx, wy}, "point");
    return py::make_tuple(c.x, c.y);
}

/// The centre of cell (x, y) in the map frame; ConfigError (the library's message for an
/// endpoint outside the map) for a cell outside it.
py::tuple cell_to_world(const Map& m, long long x, long long y) {
    const PlanningMap& map = m.map;
    if (x < 0 || y < 0 || x >= map.width() || y >= map.height()) {
        // Beyond 32 bits: said as "outside the map" with the coordinates as given.
        if (x < INT32_MIN || x > INT32_MAX || y < INT32_MIN || y > INT32_MAX)
            throw ConfigError("cell (" + std::to_string(x) + ", " + std::to_string(y) +
                              ") is outside the map");
        const Cell c{static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)};
        throw ConfigError(describe_endpoint_problem(map, c, "cell"));
    }
    const Point p = saco::cell_to_world(
        map.frame, map.height(), Cell{static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
    return py::make_tuple(p.x, p.y);
}

// Pickling (a Map sent to Dask workers): the prepared grids, the mask and the frame travel, not
// the file (a worker may not have it); the clearance field is recomputed from the grid as read
// (a pure function of it), the planner pool starts empty.
constexpr int kMapPickleVersion = 1;

py::bytes grid_bytes(const std::vector<std::uint8_t>& cells) {
    return py::bytes(reinterpret_cast<const char*>(cells.data()), cells.size());
}

py::tuple map_state(const Map& m) {
    const PlanningMap& map = m.map;
    const MapFrame& f = map.frame;
    py::list warnings;
    for (const auto& w : map.warnings) warnings.append(py::bytes(w));
    return py::make_tuple(
        kMapPickleVersion, py::bytes(map.file), map.format, map.inflate,
        py::make_tuple(f.name, f.resolution, f.origin_x, f.origin_y, f.origin_yaw), map.frame_given,
        map.original.width(), map.original.height(), grid_bytes(map.original.data()),
        grid_bytes(map.grid.data()), grid_bytes(map.unknown), warnings);
}

std::shared_ptr<Map> map_from_state(const py::tuple& state) {
    const char* bad = "not the state of a pickled saco.Map (made by another saco version?)";
    if (state.size() != 12 || !py::isinstance<py::int_>(state[0]) ||
        state[0].cast<int>() != kMapPickleVersion)
        throw ConfigError(bad);
    auto m = std::make_shared<Map>();
    PlanningMap& map = m->map;
    try {
        map.file = state[1].cast<std::string>();
        map.format = state[2].cast<std::string>();
        map.inflate = state[3].cast<double>();
        const auto frame = state[4].cast<std::tuple<std::string, double, double, double, double>>();
        std::tie(map.frame.name, map.frame.resolution, map.frame.origin_x, map.frame.origin_y,
                 map.frame.origin_yaw) = frame;
        map.frame_given = state[5].cast<bool>();
        const auto width = state[6].cast<std::int32_t>();
        const auto height = state[7].cast<std::int32_t>();
        auto cells = [&](int i) {
            const std::string b = state[static_cast<std::size_t>(i)].cast<std::string>();
            return std::vector<std::uint8_t>(b.begin(), b.end());
        };
        const std::int64_t size = std::int64_t{width} * height;
        std::vector<std::uint8_t> original = cells(8), grid = cells(9), unknown = cells(10);
        if (width < 1 || height < 1 || static_cast<std::int64_t>(original.size()) != size ||
            static_cast<std::int64_t>(grid.size()) != size ||
            (!unknown.empty() && static_cast<std::int64_t>(unknown.size()) != size))
            throw ConfigError(bad);
        map.original = Grid(width, height, std::move(original));
        map.grid = Grid(width, height, std::move(grid));
        map.unknown = std::move(unknown);
        for (const auto& w : state[11].cast<py::list>())
            map.warnings.push_back(w.cast<std::string>());
    } catch (const py::cast_error&) {
        throw ConfigError(bad);
    }
    validate(map.frame);
    py::gil_scoped_release release;
    map.clearance = DistanceField(map.original);
    return m;
}

// --- planning ----------------------------------------------------------------------------------

/// A plan's outcome, typed: attributes are converted from it on access, and the whole document
/// (to_dict, to_json) is built once, on the first demand. An unpickled Result has no map: it
/// answers from the document it was pickled with.
struct Result {
    std::shared_ptr<const Map> map;
    PlanOutcome outcome;
    mutable std::optional<nlohmann::json> doc;

    const nlohmann::json& document() const {
        if (!doc) doc = plan_document(outcome, map->map);
        return *doc;
    }
    const PlanResult& result() const { return outcome.report.result; }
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

std::string type_name(const py::handle& v) { return py::str(py::type::of(v).attr("__name__")); }

double to_number(const py::handle& v, const char* key) {
    if (py::isinstance<py::bool_>(v) ||
        !(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
          py::hasattr(v, "__float__")))
        throw ConfigError(std::string(key) + " must be a number, not " + type_name(v));
    return py::float_(py::reinterpret_borrow<py::object>(v));
}

long long to_integer(const py::handle& v, const char* key) {
    if (py::isinstance<py::bool_>(v) || !py::hasattr(v, "__index__"))
        throw ConfigError(std::string(key) + " must be an integer, not " + type_name(v));
    const py::int_ i = py::reinterpret_borrow<py::object>(v);
    int overflow = 0;
    const long long out = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (PyErr_Occurred()) throw py::error_already_set();
    // Beyond 64 bits: the nearest 64-bit value, which is out of every range the request checks.
    if (overflow != 0)
        return overflow > 0 ? std::numeric_limits<long long>::max()
                            : std::numeric_limits<long long>::min();
    return out;
}

std::string to_text(const py::handle& v, const char* key) {
    if (!py::isinstance<py::str>(v))
        throw ConfigError(std::string(key) + " must be a string, not " + type_name(v));
    return v.cast<std::string>();
}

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

Result plan(Map& m, const py::dict& options) {
    const PlanSetup setup = check_plan_request(to_request(options));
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
        return run_plan_request(setup, m.map, *planner, &stop);
    });
    return r;
}

/// The state of a pickled Result: its document.
std::string result_state(const Result& r) { return dump_json(r.document()); }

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

// --- bench -------------------------------------------------------------------------------------

/// A bench folder and its request, taken as `saco bench` takes them: the folder is locked
/// before a resumed bench reads it, a fresh one once the request is valid (a refused request
/// leaves nothing behind). request_object: a dict, a path, or None to resume.
struct OwnedBench {
    std::optional<experiment::BenchFolderLock> lock;
    std::optional<experiment::Request> request;
};

OwnedBench take_bench(const py::object& request_object, const std::string& out_dir, bool resume) {
    if (out_dir.empty()) throw ConfigError("out_dir is empty (name a folder)");
    if (out_dir == "-")
        throw ConfigError("out_dir cannot be '-': a bench writes a folder of files");
    OwnedBench b;
    if (resume) b.lock.emplace(out_dir, experiment::BenchFolderLock::Mode::Resume);
    if (request_object.is_none()) {
        if (!resume) throw ConfigError("bench needs a request (a file or a dict)");
        py::gil_scoped_release release;
        b.request = experiment::read_bench_request(out_dir);
    } else if (py::isinstance<py::dict>(request_object)) {
        // As a request read from stdin: relative map paths from the working folder.
        const std::string text = py::module_::import("json")
                                     .attr("dumps")(request_object, py::arg("indent") = 1)
                                     .cast<std::string>();
        py::gil_scoped_release release;
        b.request = experiment::parse_request(text, "-");
    } else {
        const std::string path =
            py::module_::import("os").attr("fspath")(request_object).cast<std::string>();
        py::gil_scoped_release release;
        b.request = experiment::read_request(path);
    }
    if (!resume) b.lock.emplace(out_dir, experiment::BenchFolderLock::Mode::Create);
    return b;
}

py::dict bench(const py::object& request_object, const std::string& out_dir,
               std::optional<int> threads, bool pictures, bool resume) {
    if (threads && (*threads < 1 || *threads > 256)) throw ConfigError("threads must be in 1..256");
    OwnedBench owned = take_bench(request_object, out_dir, resume);
    const experiment::Request* request = &*owned.request;
    std::atomic<bool> cancel{false};
    experiment::BenchOptions options;
    options.out_dir = out_dir;
    options.threads = threads.value_or(0);
    options.pictures = pictures;
    options.resume = resume;
    options.cancel = &cancel;
    const experiment::BenchResult result =
        interruptible(cancel, [&] { return experiment::run_bench(*request, options); });
    std::ostringstream md;
    experiment::write_summary_markdown(*request, result.summary, md);
    py::dict out;
    out["out_dir"] = path_str(out_dir);
    out["runs"] = result.records.size();
    out["planned_runs"] = result.planned_runs;
    out["resumed_runs"] = result.resumed_runs;
    out["complete"] = result.complete();
    out["wall_seconds"] = result.wall_seconds;
    out["threads"] = result.threads;
    py::list files;
    for (const auto& f : result.files) files.append(path_str(f));
    out["files"] = files;
    out["warning"] = result.warning.empty() ? py::object(py::none()) : text_str(result.warning);
    out["summary_markdown"] = text_str(md.str());
    return out;
}

// --- distributed benches (saco.distributed): a driver session and the workers' runs -----------

/// The bytes of a file (a bench folder's own files), IoError when it cannot be read.
std::string folder_file(const std::string& dir, const char* name) {
    // A request is at most 16 MiB (request.json), its header record about as much.
    return read_file_limited((std::filesystem::path(dir) / name).string(), std::int64_t{32} << 20);
}

/// A bench folder owned by one driver for its whole run: the folder lock, the request, the
/// runs its log still lacks. The runs themselves are computed elsewhere (run_runs, on Dask
/// workers) and appended to the log by the driver; finish() then summarises the folder exactly
/// as `saco bench --resume` does, so its outputs are those of a local bench.
struct BenchSession {
    std::string out_dir;
    std::optional<experiment::BenchFolderLock> lock;
    std::optional<experiment::Request> request;
    std::string text;          ///< the request as the folder keeps it (request.json)
    std::string request_file;  ///< header's request_file: anchors relative paths
    std::string working_dir;   ///< header's working_dir: where relative paths are opened
    std::vector<std::size_t> pending;
    std::size_t planned = 0;
    std::size_t resumed = 0;
};

std::shared_ptr<BenchSession> open_bench_session(const py::object& request_object,
                                                 const std::string& out_dir, bool resume) {
    OwnedBench owned = take_bench(request_object, out_dir, resume);
    auto s = std::make_shared<BenchSession>();
    s->out_dir = out_dir;
    s->lock = std::move(owned.lock);
    s->request = std::move(owned.request);
    {
        py::gil_scoped_release release;
        // A bench stopped before its first run: header.json, request.json and the runs log
        // (a resumed one cut back to its complete, distinct runs), all as `saco bench` has them.
        std::atomic<bool> stopped{true};
        experiment::BenchOptions options;
        options.out_dir = out_dir;
        options.resume = resume;
        options.pictures = false;
        options.cancel = &stopped;
        const experiment::BenchResult started = experiment::run_bench(*s->request, options);
        s->planned = started.planned_runs;
        s->resumed = started.resumed_runs;
        std::vector<bool> done(started.planned_runs, false);
        for (const auto& r : started.records) done[r.spec.index] = true;
        for (std::size_t i = 0; i < done.size(); ++i) {
            if (!done[i]) s->pending.push_back(i);
        }
        const nlohmann::json header =
            parse_json(folder_file(out_dir, "header.json"), out_dir + "/header.json");
        s->request_file = header.value("request_file", std::string());
        const nlohmann::json wd = header.value("working_dir", nlohmann::json());
        s->working_dir = wd.is_string() ? wd.get<std::string>() : std::string();
        s->text = folder_file(out_dir, "request.json");
    }
    return s;
}

py::dict finish_bench_session(BenchSession& s, bool pictures) {
    if (!s.lock) throw ConfigError("this bench session is closed");
    std::atomic<bool> cancel{false};
    experiment::BenchOptions options;
    options.out_dir = s.out_dir;
    options.resume = true;
    options.pictures = pictures;
    options.cancel = &cancel;
    // No run is left to run: this reads the log, summarises and draws, as a resume would.
    const experiment::BenchResult result =
        interruptible(cancel, [&] { return experiment::run_bench(*s.request, options); });
    std::ostringstream md;
    experiment::write_summary_markdown(*s.request, result.summary, md);
    s.lock.reset();
    py::dict out;
    out["out_dir"] = path_str(s.out_dir);
    out["runs"] = result.records.size();
    out["planned_runs"] = result.planned_runs;
    out["resumed_runs"] = s.resumed;
    out["complete"] = result.complete();
    py::list files;
    for (const auto& f : result.files) files.append(path_str(f));
    out["files"] = files;
    out["warning"] = result.warning.empty() ? py::object(py::none()) : text_str(result.warning);
    out["summary_markdown"] = text_str(md.str());
    return out;
}

/// Parsed requests a worker process keeps (their maps loaded and inflated once), by
/// (text, request_file, working_dir); a few, the oldest dropped first.
std::shared_ptr<const experiment::Request> cached_request(const std::string& text,
                                                          const std::string& request_file,
                                                          const std::string& working_dir) {
    using Key = std::tuple<std::string, std::string, std::string>;
    static std::mutex mutex;
    static std::vector<std::pair<Key, std::shared_ptr<const experiment::Request>>> cache;
    Key key{text, request_file, working_dir};
    {
        std::lock_guard lock(mutex);
        for (const auto& [k, r] : cache) {
            if (k == key) return r;
        }
    }
    experiment::RequestFiles files;
    files.working_dir = working_dir;
    auto parsed = std::make_shared<const experiment::Request>(
        experiment::parse_request(text, request_file, files));
    std::lock_guard lock(mutex);
    constexpr std::size_t kKept = 4;
    if (cache.size() >= kKept) cache.erase(cache.begin());
    cache.emplace_back(std::move(key), parsed);
    return parsed;
}

/// The runs log lines of the runs `indices` (canonical positions) of a request, computed here
/// on one thread: what `saco bench` writes for them.
std::vector<std::pair<std::size_t, std::string>> run_runs(const std::string& text,
                                                          const std::string& request_file,
                                                          const std::string& working_dir,
                                                          const std::vector<std::size_t>& indices) {
    py::gil_scoped_release release;
    const auto request = cached_request(text, request_file, working_dir);
    const std::vector<experiment::RunSpec> all = experiment::expand_runs(*request);
    std::vector<experiment::RunSpec> runs;
    runs.reserve(indices.size());
    for (const std::size_t i : indices) {
        if (i >= all.size())
            throw ConfigError("run " + std::to_string(i) + " is not a run of the request (it has " +
                              std::to_string(all.size()) + ")");
        runs.push_back(all[i]);
    }
    experiment::RunnerOptions options;
    options.threads = 1;
    const std::vector<experiment::RunRecord> records =
        experiment::run_experiment(*request, runs, options);
    std::vector<std::pair<std::size_t, std::string>> lines;
    lines.reserve(records.size());
    for (const auto& r : records)
        lines.emplace_back(r.spec.index, dump_json(run_json(*request, r)));
    return lines;
}

}  // namespace
}  // namespace saco::python

PYBIND11_MODULE(_saco, m) {
    using namespace saco;
    using namespace saco::python;
    m.doc() = "saco's C++ library: use the package saco, which wraps this module.";
    m.attr("__version__") = std::string(version());

    g_error = new_exception(m, "Error", PyExc_Exception, "Base of every error saco raises.");
    {
        // ConfigError is also a ValueError, IoError an OSError, LimitError a MemoryError-free
        // RuntimeError: code that catches the builtin classes keeps working.
        const py::tuple config_bases =
            py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
        g_config_error = new_exception(
            m, "ConfigError", config_bases.ptr(),
            "An unknown planner or parameter, an out-of-range value, a bad array or option.");
        const py::tuple io_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_OSError));
        g_io_error = new_exception(m, "IoError", io_bases.ptr(),
                                   "A file that cannot be opened, read or written.");
    }
    g_parse_error = new_exception(m, "ParseError", g_error,
                                  "A malformed input file; .file and .line say where (line 0: "
                                  "the whole file).");
    g_limit_error = new_exception(m, "LimitError", g_error,
                                  "A request above a resource limit (map cells, memory, work), "
                                  "refused before anything is allocated.");
    g_folder_in_use_error = new_exception(
        m, "FolderInUseError", g_error,
        "A bench folder another process is using; .holder is its pid (0 when unknown).");
    py::register_exception_translator(&translate);

    py::class_<python::Map, std::shared_ptr<python::Map>>(m, "Map")
        .def_property_readonly("width", [](const python::Map& p) { return p.map.grid.width(); })
        .def_property_readonly("height", [](const python::Map& p) { return p.map.grid.height(); })
        .def_property_readonly("file", [](const python::Map& p) { return path_str(p.map.file); })
        .def_property_readonly("format", [](const python::Map& p) { return p.map.format; })
        .def_property_readonly("inflate", [](const python::Map& p) { return p.map.inflate; })
        .def_property_readonly("frame",
                               [](const python::Map& p) {
                                   const MapFrame& f = p.map.frame;
                                   py::dict d;
                                   d["name"] = f.name;
                                   d["resolution"] = f.resolution;
                                   d["origin"] =
                                       py::make_tuple(f.origin_x, f.origin_y, f.origin_yaw);
                                   return d;
                               })
        .def_property_readonly("warnings",
                               [](const python::Map& p) {
                                   py::list out;
                                   for (const auto& w : p.map.warnings) out.append(text_str(w));
                                   return out;
                               })
        .def_property_readonly("grid",
                               [](const py::object& self) {
                                   return grid_view(self, self.cast<const python::Map&>().map.grid);
                               })
        .def_property_readonly("original",
                               [](const py::object& self) {
                                   return grid_view(self,
                                                    self.cast<const python::Map&>().map.original);
                               })
        .def("world_to_cell", &python::world_to_cell, py::arg("x"), py::arg("y"))
        .def("cell_to_world", &python::cell_to_world, py::arg("x"), py::arg("y"))
        // Not py::pickle: its __setstate__ protocol crashes pickle protocols 0 and 1. The
        // reconstructor is the package's Python function (a pybind11 function does not
        // pickle by reference).
        .def("__reduce__",
             [](const py::object& self) {
                 return py::make_tuple(py::module_::import("saco").attr("_native_map_from_state"),
                                       py::make_tuple(map_state(self.cast<const python::Map&>())));
             })
        .def("is_free",
             [](const python::Map& p, long long x, long long y) {
                 return x >= INT32_MIN && x <= INT32_MAX && y >= INT32_MIN && y <= INT32_MAX &&
                        p.map.grid.is_free(
                            {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
             })
        .def("cached_planners",
             [](python::Map& p) {
                 std::lock_guard lock(p.mutex);
                 std::size_t n = 0;
                 for (const auto& [k, pool] : p.idle) n += pool.size();
                 return n;
             })
        .def("plan", &python::plan, py::arg("options"));

    py::class_<python::Result>(
        m, "Result",
        "The outcome of one plan: typed, with the document of saco plan --json on demand.")
        .def_property_readonly(
            "status", [](const python::Result& r) { return member(r, "status"); },
            "solved, no_path or not_found: the CLI's strings")
        .def_property_readonly(
            "stop_reason", [](const python::Result& r) { return member(r, "stop_reason"); },
            "why the planner stopped")
        .def_property_readonly(
            "diagnosis", [](const python::Result& r) { return member(r, "diagnosis"); },
            "what was found wrong when no path was found (None when solved)")
        .def_property_readonly(
            "planner", [](const python::Result& r) { return member(r, "planner"); },
            "the planner's name")
        .def_property_readonly(
            "params", [](const python::Result& r) { return member(r, "params"); },
            "the planner's parameters, every one resolved")
        .def_property_readonly(
            "seed", [](const python::Result& r) { return member(r, "seed"); }, "the seed")
        .def_property_readonly(
            "threads", [](const python::Result& r) { return member(r, "threads"); },
            "the threads the planner ran on")
        .def_property_readonly(
            "cost", [](const python::Result& r) { return member(r, "cost"); },
            "the path's cost (None without a path)")
        .def_property_readonly(
            "metrics", [](const python::Result& r) { return member(r, "metrics"); },
            "the grid path's metrics (length, turns, clearance...), None without a path")
        .def_property_readonly(
            "smoothed_metrics",
            [](const python::Result& r) { return member(r, "smoothed_metrics"); },
            "the smoothed path's metrics, None without smoothing or path")
        .def_property_readonly(
            "stats", [](const python::Result& r) { return member(r, "stats"); },
            "the planner's counters and times (runtime_ms...)")
        .def_property_readonly(
            "trace", [](const python::Result& r) { return member(r, "trace"); },
            "a colony's per-iteration convergence")
        .def_property_readonly(
            "iterations", [](const python::Result& r) { return member(r, "iterations"); },
            "with trace=: the best path and pheromone every K iterations, else None")
        .def_property_readonly(
            "solved", [](const python::Result& r) { return part(r, "status") == "solved"; },
            "status == \"solved\"")
        .def_property_readonly(
            "path",
            [](const python::Result& r) {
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
            [](const python::Result& r) {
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
             [](const python::Result& r) {
                 const nlohmann::json metrics = part(r, "metrics");
                 std::string text = "<saco.Result " + part(r, "planner").get<std::string>() + " " +
                                    part(r, "status").get<std::string>() + ", " +
                                    std::to_string(r.result().path.size()) + " cells";
                 if (metrics.is_object())
                     text += ", length " + real_text(metrics["length"].get<double>());
                 return text + ">";
             })
        .def(
            "to_dict", [](const python::Result& r) { return to_python(r.document()); },
            "The document of saco plan --json as a dict.")
        // The bytes `saco plan --json FILE` writes.
        .def(
            "to_json", [](const python::Result& r) { return dump_json(r.document(), 1) + "\n"; },
            "The bytes saco plan --json FILE writes.")
        .def(py::pickle([](const python::Result& r) { return python::result_state(r); },
                        [](const std::string& state) { return python::result_from_state(state); }));

    m.def("load_map", &python::load_map, py::arg("path"), py::arg("inflate"), py::arg("format"),
          py::arg("unknown"), py::arg("strict"), py::arg("max_cells"), py::arg("inflation_rule"),
          py::arg("resolution"), py::arg("origin"), py::arg("robot_radius"));
    m.def("map_from_array", &python::map_from_array, py::arg("array"), py::arg("inflate"),
          py::arg("inflation_rule"), py::arg("resolution"), py::arg("origin"), py::arg("max_cells"),
          py::arg("robot_radius"));
    m.def("_map_from_state", &python::map_from_state, py::arg("state"));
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
    m.def("bench", &python::bench, py::arg("request"), py::arg("out_dir"), py::arg("threads"),
          py::arg("pictures"), py::arg("resume"));

    py::class_<python::BenchSession, std::shared_ptr<python::BenchSession>>(m, "_BenchSession")
        .def_readonly("out_dir", &python::BenchSession::out_dir)
        .def_readonly("text", &python::BenchSession::text)
        .def_readonly("request_file", &python::BenchSession::request_file)
        .def_readonly("working_dir", &python::BenchSession::working_dir)
        .def_readonly("pending", &python::BenchSession::pending)
        .def_readonly("planned", &python::BenchSession::planned)
        .def_readonly("resumed", &python::BenchSession::resumed)
        .def_property_readonly("closed",
                               [](const python::BenchSession& s) { return !s.lock.has_value(); })
        .def("finish", &python::finish_bench_session, py::arg("pictures"))
        .def("close", [](python::BenchSession& s) { s.lock.reset(); });
    m.def("_open_bench_session", &python::open_bench_session, py::arg("request"),
          py::arg("out_dir"), py::arg("resume"));
    m.def("_run_runs", &python::run_runs, py::arg("text"), py::arg("request_file"),
          py::arg("working_dir"), py::arg("indices"));
}
