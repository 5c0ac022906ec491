#pragma once
// The planner registry as JSON (schema_version 1): what `saco planners --json` prints and
// saco.planners() returns in Python, from the same tables that drive --param.

#include <vector>

#include <nlohmann/json.hpp>

#include "saco/planners/registry.hpp"

namespace saco {

/// One planner: {name, summary, optimal, stochastic, params: [{key, type, default_value,
/// default_text, min, max, range_text, choices, description, implies_on, implies_off}]}.
/// Values are typed by their parameter (int, number, bool, choice name); an infinite bound is
/// null.
nlohmann::json planner_json(const PlannerInfo& info);

/// {schema_version, planners: [planner_json, ...]} of `planners` in the order given.
nlohmann::json planners_json(const std::vector<const PlannerInfo*>& planners);

}  // namespace saco
