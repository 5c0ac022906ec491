// saco._saco's Map, shared by the map's bindings (map.cpp) and Map.plan (plan.cpp).

#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "saco/planners/planner.hpp"
#include "saco/setup/planning_map.hpp"

namespace saco::python {

/// A prepared map: its inflated grid and clearance field, and the planner objects that ran on it
/// (idle ones per configuration, reused so repeated queries allocate and set up nothing).
struct Map : std::enable_shared_from_this<Map> {
    PlanningMap map;
    std::mutex mutex;
    std::map<std::string, std::vector<std::unique_ptr<Planner>>> idle;
};

}  // namespace saco::python
