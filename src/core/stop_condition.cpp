#include "saco/core/stop_condition.hpp"

#include <cmath>

#include "saco/core/error.hpp"

namespace saco {

double steady_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

StopCondition::StopCondition() { arm(); }

StopCondition::StopCondition(const StopCondition& other)
    : clock_(other.clock_),
      start_s_(other.start_s_),
      budget_s_(other.budget_s_),
      cancel_(other.cancel_),
      fired_(other.has_fired()) {}

StopCondition& StopCondition::operator=(const StopCondition& other) {
    clock_ = other.clock_;
    start_s_ = other.start_s_;
    budget_s_ = other.budget_s_;
    cancel_ = other.cancel_;
    fired_.store(other.has_fired(), std::memory_order_relaxed);
    return *this;
}

StopCondition& StopCondition::set_time_budget(double seconds) {
    if (std::isnan(seconds) || seconds < 0) throw ConfigError("time budget must be >= 0 seconds");
    budget_s_ = seconds;
    return *this;
}

StopCondition& StopCondition::set_cancel_flag(const std::atomic<bool>* flag) {
    cancel_ = flag;
    return *this;
}

StopCondition& StopCondition::set_clock(Clock clock) {
    clock_ = std::move(clock);
    arm();
    return *this;
}

void StopCondition::arm() {
    start_s_ = now();
    fired_.store(false, std::memory_order_relaxed);
}

double StopCondition::now() const { return clock_ ? clock_() : steady_seconds(); }

}  // namespace saco
