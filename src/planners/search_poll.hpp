#pragma once
// The grid searches' poll of their stop condition (A*, jps, turn-astar): at the first expansion,
// so an expired budget stops before any work, then once every `every` expansions.

#include <cstdint>
#include <optional>

#include "saco/core/stop_condition.hpp"
#include "saco/planners/plan_result.hpp"

namespace saco::detail {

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
