#pragma once
// turn-astar: exact search over (cell, heading) states for the smoothest short path.

#include <memory>
#include <span>
#include <string>

#include "saco/planners/planner.hpp"

namespace saco {

struct TurnCostWeights {
    double w_turn = 1.0;   ///< cost per radian of turning
    double w_count = 0.0;  ///< cost per turn (inflection point)
};

/// The objective turn-astar minimises, evaluated on any grid path:
/// length + w_turn * total turning angle (radians) + w_count * number of turns.
double turn_objective(std::span<const Cell> path, const TurnCostWeights& weights);

/// A* over (cell, heading) states. Moves that turn more than the problem's max_turn_deg are
/// refused; reversals (180 degrees) are never taken. The heuristic (octile distance plus the
/// cost of one 45-degree turn when the goal is off the current heading's ray) is consistent,
/// so the result is optimal for turn_objective.
class TurnAStar final : public Planner {
  public:
    explicit TurnAStar(TurnCostWeights weights);
    ~TurnAStar() override;
    std::string_view name() const override { return "turn-astar"; }
    PlanResult plan(const Problem& problem, const PlanContext& context) override;
    void check_limits(const Problem& problem, const PlanContext& context) const override;
    double memory_estimate(const PlanShape& shape, const PlanContext& context) const override;

  private:
    struct Workspace;
    TurnCostWeights weights_;
    std::unique_ptr<Workspace> ws_;
};

}  // namespace saco
