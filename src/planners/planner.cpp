#include "saco/planners/planner.hpp"

#include <cstdio>
#include <limits>
#include <string>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"

namespace saco {

std::string_view to_string(PlanStatus status) { return enum_name(kPlanStatusNames, status); }

std::string_view to_string(StopReason reason) { return enum_name(kStopReasonNames, reason); }

PlanShape plan_shape(const Problem& problem, bool count_free) {
    const Grid& g = problem.grid;
    return {g.width(), g.height(), count_free ? g.size() - g.blocked_count() : 0, problem.motion,
            problem.constraints};
}

PlanStatus check_endpoints(const Problem& problem) {
    const auto enterable = [&problem](Cell c) {
        if (!problem.grid.is_free(c)) return false;
        const CostLayer* costs = problem.costs;
        return costs == nullptr || !costs->in_bounds(c) || !is_obstacle_cost(costs->at(c));
    };
    if (!enterable(problem.start)) return PlanStatus::InvalidStart;
    if (!enterable(problem.goal)) return PlanStatus::InvalidGoal;
    return PlanStatus::Solved;
}

bool open_plan(const Problem& problem, const PlanContext& context, PlanResult& result) {
    result.seed = context.seed;
    result.status = check_endpoints(problem);
    return result.status == PlanStatus::Solved;
}

PlanResult stopped_in_setup(PlanResult result, const PlanContext& context, double t0) {
    result.status = PlanStatus::NotFound;
    result.stop_reason = context.stop != nullptr && context.stop->cancelled()
                             ? StopReason::Cancelled
                             : StopReason::TimeBudget;
    result.path.clear();
    result.stats.setup_ms = result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

std::int64_t memory_limit_bytes(double mib) {
    // Above 2^62 bytes the limit is no limit; the cast stays defined.
    return mib >= 0x1p42 ? std::numeric_limits<std::int64_t>::max()
                         : static_cast<std::int64_t>(mib * 1024.0 * 1024.0);
}

void check_memory(std::string_view planner, double bytes, const ResourceLimits& limits) {
    if (bytes <= static_cast<double>(limits.max_memory_bytes)) return;
    constexpr double kMiB = 1024.0 * 1024.0;
    char text[160];
    saco::format_c(text, sizeof text,
                   ": needs about %.3g MiB of working memory, over the limit of %.3g MiB",
                   bytes / kMiB, static_cast<double>(limits.max_memory_bytes) / kMiB);
    throw LimitError(std::string(planner) + text + " (raise the max_memory limit)");
}

}  // namespace saco
