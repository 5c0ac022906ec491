#pragma once
// A composable termination condition (time budget, cancellation) polled by planners every few
// thousand steps. Iteration and stagnation limits are planner parameters checked by the planner.

#include <atomic>
#include <chrono>
#include <functional>
#include <limits>

namespace saco {

class StopCondition {
  public:
    /// Seconds on a monotonic clock; replaceable so tests can drive time deterministically.
    using Clock = std::function<double()>;

    StopCondition();

    /// Stops once `seconds` have passed since arm() (or construction). Infinity = no budget.
    StopCondition& set_time_budget(double seconds);
    /// Stops once *flag becomes true. The flag must outlive the condition.
    StopCondition& set_cancel_flag(const std::atomic<bool>* flag);
    StopCondition& set_clock(Clock clock);
    /// Restarts the budget from now.
    void arm();

    double time_budget() const { return budget_s_; }
    double elapsed() const { return now() - start_s_; }
    bool time_expired() const { return budget_s_ < kNoBudget && elapsed() >= budget_s_; }
    bool cancelled() const {
        return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed);
    }
    bool reached() const { return cancelled() || time_expired(); }

    static constexpr double kNoBudget = std::numeric_limits<double>::infinity();

  private:
    double now() const;

    Clock clock_;
    double start_s_ = 0.0;
    double budget_s_ = kNoBudget;
    const std::atomic<bool>* cancel_ = nullptr;
};

/// Seconds since an arbitrary epoch on std::chrono::steady_clock.
double steady_seconds();

}  // namespace saco
