#pragma once
// What the grid searches (A*, jps, turn-astar) share around their search loops: the set-up of
// their workspace, and the poll of their stop condition.

#include <cstdint>
#include <memory>
#include <optional>

#include "saco/core/stop_condition.hpp"
#include "saco/planners/plan_result.hpp"
#include "saco/planners/planner.hpp"

namespace saco::detail {

/// The set-up of a grid search's plan() once open_plan and its own fallbacks are past: the limits
/// checked (LimitError), the workspace made on the first call and prepared for this map and
/// motion, polled by `poll`. Null when the stop condition cut the set-up short.
template <class Workspace>
Workspace* prepare_workspace(const Planner& planner, std::unique_ptr<Workspace>& ws,
                             const Problem& problem, const PlanContext& context, WorkPoll& poll) {
    planner.check_limits(problem, context);
    if (!ws) ws = std::make_unique<Workspace>();
    return ws->prepare(problem.grid, problem.motion, poll) ? ws.get() : nullptr;
}

/// The poll of the stop condition: at the first expansion, so an expired budget stops before any
/// work, then once every `every` expansions.
class SearchPoll {
  public:
    SearchPoll(const StopCondition* stop, std::uint32_t every) : stop_(stop), every_(every) {}
    /// Called once per expansion: why the search must stop, or nothing.
    std::optional<StopReason> operator()() {
        if (--left_ != 0) return std::nullopt;
        left_ = every_;
        if (stop_ == nullptr || !stop_->reached()) return std::nullopt;
        return stop_->cancelled() ? StopReason::Cancelled : StopReason::TimeBudget;
    }

  private:
    const StopCondition* stop_;
    std::uint32_t every_;
    std::uint32_t left_ = 1;
};

}  // namespace saco::detail
