// saco._saco: the pybind11 bindings of the saco library. Conversion only: maps, plans, the
// planner registry and benches are the library's (the same calls `saco plan`, `saco planners
// --json` and `saco bench` make); the package saco (python/saco/__init__.py) wraps this module.
// One file a concern: errors.cpp (exceptions), convert.cpp (values, parameters, seeds, Ctrl-C),
// map.cpp (Map), plan.cpp (Map.plan, Result, the registry), bench.cpp (benches).

#include <string>

#include "bindings.hpp"
#include "map.hpp"
#include "saco/io/version.hpp"

PYBIND11_MODULE(_saco, m) {
    using namespace saco::python;
    m.doc() = "saco's C++ library: use the package saco, which wraps this module.";
    m.attr("__version__") = std::string(saco::version());

    bind_errors(m);
    MapClass map_class = bind_map(m);
    bind_plan(m, map_class);
    bind_bench(m);
}
