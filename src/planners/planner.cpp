#include "saco/planners/planner.hpp"

namespace saco {

std::string_view to_string(PlanStatus status) {
    switch (status) {
        case PlanStatus::Solved:
            return "solved";
        case PlanStatus::NoPath:
            return "no_path";
        case PlanStatus::NotFound:
            return "not_found";
        case PlanStatus::InvalidStart:
            return "invalid_start";
        case PlanStatus::InvalidGoal:
            return "invalid_goal";
    }
    return "?";
}

std::string_view to_string(StopReason reason) {
    switch (reason) {
        case StopReason::Completed:
            return "completed";
        case StopReason::IterationLimit:
            return "iteration_limit";
        case StopReason::Stagnation:
            return "stagnation";
        case StopReason::TimeBudget:
            return "time_budget";
        case StopReason::Cancelled:
            return "cancelled";
    }
    return "?";
}

PlanStatus check_endpoints(const Problem& problem) {
    if (!problem.grid.is_free(problem.start)) return PlanStatus::InvalidStart;
    if (!problem.grid.is_free(problem.goal)) return PlanStatus::InvalidGoal;
    return PlanStatus::Solved;
}

}  // namespace saco
