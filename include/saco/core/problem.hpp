#pragma once

#include <limits>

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
};

}  // namespace saco
