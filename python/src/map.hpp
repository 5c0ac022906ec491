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

/// A prepared map: its inflated grid, and the planner objects that ran on it
/// (idle ones per configuration, reused so repeated queries allocate and set up nothing).
struct Map : std::enable_shared_from_this<Map> {
    PlanningMap map;
    /// Cells the map marks unknown are obstacles (load_map's unknown="blocked"): so are cells
    /// of cost 255 of a plan's cost layer.
    bool unknown_blocked = true;
    std::mutex mutex;
    std::map<std::string, std::vector<std::unique_ptr<Planner>>> idle;
    /// The map with a plan's cost layer (costmap= or inflation_radius=), by its settings; a few
    /// kept (guarded by `mutex`), the oldest dropped first.
    std::vector<std::pair<std::string, std::shared_ptr<const PlanningMap>>> costed;
};

}  // namespace saco::python
