#pragma once
// The colony's procedure (the paper's Section 4, as docs/planners/saco-paper.md reads it) done
// again one step at a time through Colony's inspection hooks, for tests to hold Colony::run
// against. The hooks walk the ants (construct_one) and move the pheromone (set_pheromone,
// local_update, update_pheromone); everything else is written here a second time: step (1)'s
// draw and deposit, the order of the ants and their local updates, Eq. 22's running bounds,
// Eq. 23's fitness, the iteration best, step (5)'s candidate, the best so far, the depositors,
// the stagnation stop, the trace and the statistics.
//
// Scope: no step limit, no range limit (an ant that missed the goal dead-ended), Eq. 17's deposit
// as written (q_scale=one), no initial path under IACO's q0 schedule; the replay fails the
// calling test otherwise.

#include <cstdint>
#include <optional>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/plan_result.hpp"

namespace saco::test {

struct ColonyReplay {
    std::vector<TracePoint> trace;
    std::vector<Cell> path;  ///< the best so far at the end; empty when no ant reached the goal
    double cost = 0.0;       ///< its fitness under the final bounds (its length: classic)
    std::optional<std::uint64_t> best_found_at;
    std::uint64_t ant_steps = 0;
    std::uint64_t dead_end_ants = 0;
    std::uint64_t iterations = 0;
    StopReason stop_reason = StopReason::IterationLimit;
    std::vector<Cell>
        initial_path;  ///< step (1)'s path; empty when off or no draw reached the goal
};

/// Replays a run of `colony`'s configuration on `problem` with `seed`. The colony is prepared
/// afresh; afterwards its pheromone is the run's at the end (for the hooks to read).
ColonyReplay replay_colony(aco::Colony& colony, const Problem& problem, std::uint64_t seed);

/// Fails the calling test where `run` and `replay` differ (status, path, cost, statistics, every
/// trace point); `what` names the case in the messages.
void expect_run_matches_replay(const PlanResult& run, const ColonyReplay& replay,
                               const std::string& what);

}  // namespace saco::test
