// saco._saco's Map: a map file or a numpy array prepared once (load_map, map_from_array), its
// grids as read-only arrays, its frame and the metre helpers, and its pickling.

#include "map.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "saco/core/error.hpp"
#include "saco/setup/plan_request.hpp"

namespace saco::python {
namespace {

/// The map options load_map and Map(array) share, as a plan request: checked as saco plan's
/// are, with the same messages.
PlanRequest map_request(std::optional<double> inflate, std::optional<std::string> inflation_rule,
                        std::optional<double> resolution, std::optional<std::vector<double>> origin,
                        std::optional<double> max_cells, std::optional<double> robot_radius) {
    PlanRequest r;
    r.spelling = OptionSpelling::Key;
    r.inflate = inflate;
    r.inflation_rule = std::move(inflation_rule);
    r.resolution = resolution;
    r.origin = std::move(origin);
    r.robot_radius = robot_radius;
    if (max_cells) r.max_cells = *max_cells;
    return r;
}

std::shared_ptr<Map> load_map(const std::string& path, std::optional<double> inflate,
                              const std::string& format, const std::string& unknown, bool strict,
                              std::optional<double> max_cells,
                              std::optional<std::string> inflation_rule,
                              std::optional<double> resolution,
                              std::optional<std::vector<double>> origin,
                              std::optional<double> robot_radius) {
    PlanRequest r =
        map_request(inflate, inflation_rule, resolution, origin, max_cells, robot_radius);
    r.map = path;
    r.format = format;
    r.unknown = unknown;
    r.strict = strict;
    const PlanningMapOptions o = check_plan_request(r).map_options;
    auto m = std::make_shared<Map>();
    m->unknown_blocked = o.read.unknown_is_blocked;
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
    const PlanningMapOptions checked =
        check_plan_request(
            map_request(inflate, inflation_rule, resolution, origin, max_cells, robot_radius))
            .map_options;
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
    map.robot_radius = robot_radius;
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
// the file (a worker may not have it); the planner pool starts empty.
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
        grid_bytes(map.grid.data()), grid_bytes(map.unknown), warnings,
        map.robot_radius ? py::object(py::float_(*map.robot_radius)) : py::object(py::none()),
        m.unknown_blocked);
}

std::shared_ptr<Map> map_from_state(const py::tuple& state) {
    const char* bad = "not the state of a pickled saco.Map (made by another saco version?)";
    // 12 items: a state pickled before the robot radius and the unknown rule travelled.
    if ((state.size() != 12 && state.size() != 14) || !py::isinstance<py::int_>(state[0]) ||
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
        if (state.size() == 14) {
            if (!state[12].is_none()) map.robot_radius = state[12].cast<double>();
            m->unknown_blocked = state[13].cast<bool>();
        }
    } catch (const py::cast_error&) {
        throw ConfigError(bad);
    }
    validate(map.frame);
    return m;
}

}  // namespace

MapClass bind_map(py::module_& m) {
    MapClass cls(m, "Map");
    cls.def_property_readonly("width", [](const Map& p) { return p.map.grid.width(); })
        .def_property_readonly("height", [](const Map& p) { return p.map.grid.height(); })
        .def_property_readonly("file", [](const Map& p) { return path_str(p.map.file); })
        .def_property_readonly("format", [](const Map& p) { return p.map.format; })
        .def_property_readonly("inflate", [](const Map& p) { return p.map.inflate; })
        .def_property_readonly("frame",
                               [](const Map& p) {
                                   const MapFrame& f = p.map.frame;
                                   py::dict d;
                                   d["name"] = f.name;
                                   d["resolution"] = f.resolution;
                                   d["origin"] =
                                       py::make_tuple(f.origin_x, f.origin_y, f.origin_yaw);
                                   return d;
                               })
        .def_property_readonly("warnings",
                               [](const Map& p) {
                                   py::list out;
                                   for (const auto& w : p.map.warnings) out.append(text_str(w));
                                   return out;
                               })
        .def_property_readonly("grid",
                               [](const py::object& self) {
                                   return grid_view(self, self.cast<const Map&>().map.grid);
                               })
        .def_property_readonly("original",
                               [](const py::object& self) {
                                   return grid_view(self, self.cast<const Map&>().map.original);
                               })
        .def("world_to_cell", &world_to_cell, py::arg("x"), py::arg("y"))
        .def("cell_to_world", &cell_to_world, py::arg("x"), py::arg("y"))
        // Not py::pickle: its __setstate__ protocol crashes pickle protocols 0 and 1. The
        // reconstructor is the package's Python function (a pybind11 function does not
        // pickle by reference).
        .def("__reduce__",
             [](const py::object& self) {
                 return py::make_tuple(py::module_::import("saco").attr("_native_map_from_state"),
                                       py::make_tuple(map_state(self.cast<const Map&>())));
             })
        .def("is_free",
             [](const Map& p, long long x, long long y) {
                 return x >= INT32_MIN && x <= INT32_MAX && y >= INT32_MIN && y <= INT32_MAX &&
                        p.map.grid.is_free(
                            {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
             })
        .def("cached_planners", [](Map& p) {
            std::lock_guard lock(p.mutex);
            std::size_t n = 0;
            for (const auto& [k, pool] : p.idle) n += pool.size();
            return n;
        });
    m.def("load_map", &load_map, py::arg("path"), py::arg("inflate"), py::arg("format"),
          py::arg("unknown"), py::arg("strict"), py::arg("max_cells"), py::arg("inflation_rule"),
          py::arg("resolution"), py::arg("origin"), py::arg("robot_radius"));
    m.def("map_from_array", &map_from_array, py::arg("array"), py::arg("inflate"),
          py::arg("inflation_rule"), py::arg("resolution"), py::arg("origin"), py::arg("max_cells"),
          py::arg("robot_radius"));
    m.def("_map_from_state", &map_from_state, py::arg("state"));
    return cls;
}

}  // namespace saco::python
