#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/params.hpp"
#include "saco/planners/planner.hpp"

namespace saco {

struct PlannerInfo {
    std::string name;
    std::string summary;
    bool optimal = false;     ///< returns shortest paths (checked by `saco scen --check-optimal`)
    bool stochastic = false;  ///< results depend on the seed
    std::vector<ParamSpec> params;
    std::function<std::unique_ptr<Planner>(const ParamValues&)> make;
};

/// Every planner saco has, in a fixed order.
const std::vector<PlannerInfo>& planner_registry();
/// Throws ConfigError listing the known names.
const PlannerInfo& find_planner(std::string_view name);
/// Resolves `overrides` against the planner's table (ConfigError on unknown keys, bad values).
std::unique_ptr<Planner> make_planner(std::string_view name, const ParamOverrides& overrides = {});

}  // namespace saco

namespace saco {
/// Appends the ant colony planners (aco, iaco, saco); defined with the colony engine.
void register_colony_planners(std::vector<PlannerInfo>& registry);
}  // namespace saco
