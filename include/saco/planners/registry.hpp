#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/params.hpp"
#include "saco/planners/planner.hpp"

namespace saco {

/// What a planner is, declared where it is registered (the role of OMPL's PlannerSpecs). Every
/// front end (bench, its reports, the viewer, Python, the docs) reads these, never a planner's
/// name or type.
struct PlannerTraits {
    bool optimal = false;     ///< returns shortest paths (checked by `saco scen --check-optimal`)
    bool stochastic = false;  ///< results depend on the seed
    /// Runs in iterations: an iteration count and the iteration of its best path in its result,
    /// PlanContext::observer called per iteration (convergence curves, the viewer's player).
    bool iterative = false;
    /// Keeps a pheromone field after a run (Planner::cell_pheromone: bench heat maps).
    bool pheromone = false;
    bool threads = false;  ///< uses PlanContext::threads
    /// Minimises Problem::cost_travel_multiplier's objective (cell costs); others refuse W > 0.
    bool cost_aware = false;
};

struct PlannerInfo {
    std::string name;
    std::string summary;
    PlannerTraits traits;
    std::vector<ParamSpec> params;
    std::function<std::unique_ptr<Planner>(const ParamValues&)> make;
};

/// Every planner saco has, in a fixed order.
const std::vector<PlannerInfo>& planner_registry();
/// Throws ConfigError listing the known names.
const PlannerInfo& find_planner(std::string_view name);
/// Resolves `overrides` against the planner's table (ConfigError on unknown keys, bad values).
std::unique_ptr<Planner> make_planner(std::string_view name, const ParamOverrides& overrides = {});

/// The registered planners whose traits declare cost_aware, comma-separated.
std::string cost_aware_planner_names();
/// The one rule for cell costs: ConfigError naming the planners that take them when
/// `multiplier` (cost_travel_multiplier) is > 0 and `cost_aware` is false. Called by the front
/// ends with a planner's traits, and by every planner that is not cost-aware on its problem.
void check_cost_support(std::string_view planner, bool cost_aware, double multiplier);

}  // namespace saco

namespace saco {
/// Appends the ant colony planners (aco, iaco, saco, saco-paper); defined with the colony engine.
void register_colony_planners(std::vector<PlannerInfo>& registry);
}  // namespace saco
