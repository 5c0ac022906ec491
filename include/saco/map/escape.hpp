#pragma once
// The way out of the inflation margin for a start or goal that lies inside it (free in the map
// as read, blocked after inflation), as Navigation2's planners tolerate a robot parked near a
// wall: the cheapest route through cells free in the map as read to the nearest cell free
// after inflation, from where the planner takes over.

#include <functional>
#include <optional>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"

namespace saco {

/// The cost of one move of an escape route, in the direction of travel: from `from` into `to`,
/// a move of `length` cells (1 or sqrt 2). Must be >= 0 and finite for a move to be taken (a
/// move of infinite cost is never taken). Empty: the length, every cell of the margin alike
/// (the binary margin). A cost layer would give, e.g., length x (1 + w x cost(to) / 252).
using EscapeMoveCost = std::function<double(Cell from, Cell to, double length)>;

struct EscapeRoute {
    /// The route in the direction of travel: from the endpoint out (a start) or from the exit
    /// in (a goal), both ends included. Empty when no cell free after inflation is reachable.
    std::vector<Cell> cells;
    double length = 0.0;  ///< cells
    double cost = 0.0;    ///< the sum of its moves' costs (the length when no cost is given)

    bool found() const { return !cells.empty(); }
    /// The cell where the route meets the planned path: its last cell for a start's way out,
    /// its first for a goal's way in.
    Cell exit(bool way_in) const { return way_in ? cells.front() : cells.back(); }
};

/// The cheapest escape from `endpoint`: Dijkstra over the cells free in `passable` (the map as
/// read), with the moves `motion` allows on it (its corner rule judged on `passable`), to the
/// first cell free in `planning` (the inflated map), or to `also` when given (the other
/// endpoint, when it lies in the same part of the margin). Ties are broken by the cells'
/// row-major index, so the route is the same on every run. `way_in`: the route is a goal's way
/// in, travelled towards `endpoint` (costs are asked in that direction; `cells` ends at the
/// endpoint). An endpoint already free in `planning` gives itself alone. Memory and time grow
/// with the cells reached before the exit (the part of the margin around the endpoint); the
/// per-cell tables take pages of the map's size only where written.
EscapeRoute escape_route(const Grid& passable, const Grid& planning, Cell endpoint,
                         const MotionModel& motion, const EscapeMoveCost& cost = {},
                         std::optional<Cell> also = std::nullopt, bool way_in = false);

}  // namespace saco
