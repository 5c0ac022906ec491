// The private header of saco._saco's sources: pybind11, and the bind_* function of each file,
// which module.cpp's PYBIND11_MODULE calls in turn.

#pragma once

#include <pybind11/pybind11.h>

#include <memory>

namespace py = pybind11;

namespace saco::python {

struct Map;  // map.hpp
using MapClass = py::class_<Map, std::shared_ptr<Map>>;

/// saco.Error and its subclasses, and the translation of the library's exceptions into them
/// (errors.cpp).
void bind_errors(py::module_& m);

/// Map (without plan), load_map, map_from_array, _map_from_state (map.cpp).
MapClass bind_map(py::module_& m);

/// Map.plan, Result, planners (plan.cpp).
void bind_plan(py::module_& m, MapClass& map_class);

/// bench, _BenchSession, _open_bench_session, _run_runs (bench.cpp).
void bind_bench(py::module_& m);

}  // namespace saco::python
