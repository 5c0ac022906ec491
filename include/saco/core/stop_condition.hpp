#pragma once
// A composable termination condition (time budget, cancellation) polled by planners every few
// thousand steps, and by the set-up before their first step (map inflation, clearance field,
// padded grids, cost-to-go fields, tables) through WorkPoll. Iteration and stagnation limits are
// planner parameters checked by the planner.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

namespace saco {

class StopCondition {
  public:
    /// Seconds on a monotonic clock; replaceable so tests can drive time deterministically.
    using Clock = std::function<double()>;

    StopCondition();
    StopCondition(const StopCondition& other);
    StopCondition& operator=(const StopCondition& other);

    /// Stops once `seconds` have passed since arm() (or construction). Infinity = no budget.
    StopCondition& set_time_budget(double seconds);
    /// Stops once *flag becomes true. The flag must outlive the condition.
    StopCondition& set_cancel_flag(const std::atomic<bool>* flag);
    StopCondition& set_clock(Clock clock);
    /// Restarts the budget from now (and forgets that it was reached).
    void arm();

    double time_budget() const { return budget_s_; }
    double elapsed() const { return now() - start_s_; }
    bool time_expired() const { return budget_s_ < kNoBudget && elapsed() >= budget_s_; }
    bool cancelled() const {
        return cancel_ != nullptr && cancel_->load(std::memory_order_relaxed);
    }
    /// Once true, stays true until arm() without reading the clock again, so a set-up phase
    /// cut short and its caller agree, and a fake clock counts polls exactly.
    bool reached() const {
        if (fired_.load(std::memory_order_relaxed)) return true;
        if (!cancelled() && !time_expired()) return false;
        fired_.store(true, std::memory_order_relaxed);
        return true;
    }
    /// True once reached() has returned true; reads no clock.
    bool has_fired() const { return fired_.load(std::memory_order_relaxed); }

    static constexpr double kNoBudget = std::numeric_limits<double>::infinity();

  private:
    double now() const;

    Clock clock_;
    double start_s_ = 0.0;
    double budget_s_ = kNoBudget;
    const std::atomic<bool>* cancel_ = nullptr;
    mutable std::atomic<bool> fired_{false};
};

/// Polls a StopCondition from an O(cells) loop: call it with the work done since the last call
/// (cells, settled nodes); it reads the clock at the first call and then once per `every` units
/// (16 Ki by default: a fraction of a millisecond of any set-up loop, a few ms when the machine
/// is loaded), and costs a compare when there is no condition. True once the condition is reached
/// (the phase then returns early and its caller checks stop->has_fired()).
class WorkPoll {
  public:
    static constexpr std::int64_t kEvery = std::int64_t{1} << 14;
    explicit WorkPoll(const StopCondition* stop, std::int64_t every = kEvery)
        : stop_(stop), every_(every) {}
    bool operator()(std::int64_t work = 1) {
        if (stop_ == nullptr) return false;
        if (stop_->has_fired()) return true;
        left_ -= work;
        if (left_ > 0) return false;
        left_ = every_;
        return stop_->reached();
    }
    bool fired() const { return stop_ != nullptr && stop_->has_fired(); }

  private:
    const StopCondition* stop_;
    std::int64_t every_;
    std::int64_t left_ = 1;  // the first call polls: an expired budget stops before any work
};

/// v.assign(n, value), a chunk at a time between polls: the first touch of a big table's pages
/// costs page faults (microseconds each), too much to leave unpolled on a large map. False when
/// the poll fired (v is then incomplete).
template <class T>
bool assign_polled(std::vector<T>& v, std::size_t n, const T& value, WorkPoll& poll) {
    constexpr auto kChunk = static_cast<std::size_t>(WorkPoll::kEvery);
    v.clear();
    v.reserve(n);
    while (v.size() < n) {
        if (poll(static_cast<std::int64_t>(kChunk))) return false;
        v.resize(std::min(n, v.size() + kChunk), value);
    }
    return true;
}

/// Seconds since an arbitrary epoch on std::chrono::steady_clock.
double steady_seconds();

}  // namespace saco
