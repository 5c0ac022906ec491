#include "saco/planners/registry.hpp"

namespace saco {

// The colony planners register here (aco, iaco, saco).
void register_colony_planners(std::vector<PlannerInfo>& /*registry*/) {}

}  // namespace saco
