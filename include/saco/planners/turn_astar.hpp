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
/// The same with cell costs: each move's length weighed by cost_travel_factor of the cell it
/// enters (path_cost), the turn terms on top. A grid walk only (every step a move).
double turn_objective(std::span<const Cell> path, const TurnCostWeights& weights,
                      const CostLayer& costs, double multiplier);

/// How a search over (cell, heading) states honours the range limit (Eq. 4, max_length) when the
/// objective is not the length.
enum class RangeLimit {
    /// The optimum is checked against the limit: too long is not_found (turn-astar's rule).
    Check,
    /// With cell costs (W > 0): the least objective among the paths no longer than the limit,
    /// by a bi-criteria label search when the unconstrained optimum is too long; no_path proves
    /// that no path is short enough. Without costs as Check. GridSearch's rule.
    Exact,
};

/// A* over (cell, heading) states. Moves that turn more than the problem's max_turn_deg are
/// refused; reversals (180 degrees) are never taken. The heuristic (the larger of the exact
/// cost-to-go over the cells and the octile distance plus the cost of one 45-degree turn when
/// the goal is off the current heading's ray) is consistent, so the result is optimal for
/// turn_objective. With cell costs (a cost layer and W > 0) a move's length is weighed by
/// cost_travel_factor of the cell it enters, the turn weights on top: the objective is
/// sum of l (1 + W c / 252) + w_turn * turning + w_count * turns; the range limit stays one on
/// the geometric length.
class TurnAStar final : public Planner {
  public:
    explicit TurnAStar(TurnCostWeights weights, RangeLimit range = RangeLimit::Check);
    ~TurnAStar() override;
    std::string_view name() const override { return "turn-astar"; }
    PlanResult plan(const Problem& problem, const PlanContext& context) override;
    void check_limits(const Problem& problem, const PlanContext& context) const override;
    double memory_estimate(const PlanShape& shape, const PlanContext& context) const override;

  private:
    struct Workspace;
    template <bool Costed>
    PlanResult search(const Problem& problem, const PlanContext& context);
    TurnCostWeights weights_;
    RangeLimit range_;
    std::unique_ptr<Workspace> ws_;
};

}  // namespace saco
