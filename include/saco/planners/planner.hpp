#pragma once

#include <cstdint>
#include <string_view>

#include "saco/core/problem.hpp"
#include "saco/planners/plan_result.hpp"
#include "saco/planners/stop_condition.hpp"

namespace saco {

/// Working memory a planner may take for one plan() call, estimated before it allocates.
inline constexpr std::int64_t kDefaultMaxPlannerMemory = std::int64_t{4} << 30;  // 4 GiB
/// Colony planners: the cap on ants x iterations x map cells (an upper bound on their work).
inline constexpr double kDefaultMaxWork = 1e12;

/// Caps every planner checks before it allocates or starts; exceeding one is a LimitError that
/// names the figures, never an exhausted machine.
struct ResourceLimits {
    std::int64_t max_memory_bytes = kDefaultMaxPlannerMemory;
    double max_work = kDefaultMaxWork;
};

/// Run settings that vary from run to run of one configured planner.
struct PlanContext {
    std::uint64_t seed = 1;
    int threads = 1;  ///< worker threads for planners that parallelise; results never depend on it
    const StopCondition* stop = nullptr;  ///< null = no time budget, no cancellation
    ResourceLimits limits;
};

/// The one interface of every planner. A planner object may keep scratch memory between calls
/// (so repeated queries on one map allocate nothing), hence plan() is not const and one object
/// must not be used from two threads at once.
class Planner {
  public:
    virtual ~Planner() = default;
    virtual std::string_view name() const = 0;
    virtual PlanResult plan(const Problem& problem, const PlanContext& context) = 0;
    /// LimitError when plan(problem, context) would exceed context.limits (its working-memory
    /// estimate, and for colony planners their work), so a caller can refuse a batch of runs
    /// before the first one starts. plan() makes the same check before it allocates.
    virtual void check_limits(const Problem& problem, const PlanContext& context) const = 0;
};

/// A memory limit given in MiB (the CLI's --max-memory, a request's max_memory) in bytes; from
/// 2^42 MiB on, no limit.
std::int64_t memory_limit_bytes(double mib);

/// InvalidStart / InvalidGoal when the endpoint is outside the map or blocked, Solved otherwise.
PlanStatus check_endpoints(const Problem& problem);

/// LimitError when `bytes` (a planner's estimate of its working memory) exceeds the limit.
void check_memory(std::string_view planner, double bytes, const ResourceLimits& limits);

}  // namespace saco
