#pragma once

#include <limits>

#include "saco/core/cost_layer.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"

namespace saco {

/// Vehicle constraints of the paper's model.
struct Constraints {
    /// Eq. 5: largest allowed turn between consecutive moves, degrees (180 = unconstrained).
    double max_turn_deg = 180.0;
    /// Eq. 4: range limit L_max in cells; a longer path is infeasible.
    double max_length = std::numeric_limits<double>::infinity();
};

/// One planning query. The grid is referenced, not owned: it must outlive the problem.
struct Problem {
    const Grid& grid;
    Cell start;
    Cell goal;
    MotionModel motion{};
    Constraints constraints{};
    /// Per-cell costs beside the grid (null: none), referenced like the grid; same size. The
    /// grid should block the cells of cost 253 and 254 (the setup layer does); a cost-aware
    /// search never enters them either way, and an endpoint on one is invalid.
    const CostLayer* costs = nullptr;
    /// Smac 2D's cost_travel_multiplier W: a move of length l into a cell of cost c costs
    /// l * (1 + W * c / 252). 0: every free cell costs the same (binary planning). A planner
    /// whose traits do not declare cost_aware refuses W > 0 (check_cost_aware).
    double cost_travel_multiplier = 0.0;
};

/// True when the problem's objective weighs cell costs (a cost layer and W > 0).
inline bool weighs_costs(const Problem& problem) {
    return problem.costs != nullptr && problem.cost_travel_multiplier > 0.0;
}

}  // namespace saco
