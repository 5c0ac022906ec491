#pragma once
// Exact clearance of segments and polylines: the Euclidean distance from a segment to the
// nearest blocked cell's square, in cells. A vehicle of radius r whose centre follows the
// segment touches no obstacle exactly when this distance is at least r (the cell-centre
// distance field of distance_field.hpp is a coarser measure: it reads cells, not points).
// Points are in continuous grid coordinates: cell (x, y) is the square
// [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5]. Cells outside the map are not obstacles, as for the
// inflation and the distance field.

#include <span>

#include "saco/core/cell.hpp"
#include "saco/core/grid.hpp"

namespace saco {

/// Distance from the closed segment a-b to the closed square of cell `c` (0 when they meet).
double segment_square_distance(Point a, Point b, Cell c);

/// The distance from the closed segment a-b to the nearest blocked cell of `grid`, when it is
/// below `limit`; `limit` otherwise (no blocked cell within it, or limit <= 0). Exact up to
/// rounding. Cost: the cells within `limit` of the segment (about its length times
/// 2 limit + 2).
double segment_obstacle_distance(const Grid& grid, Point a, Point b, double limit);

/// True when every point of the segment a-b is at least `radius` cells from every blocked cell
/// of `grid` (to within 1e-9 cells, so a segment exactly `radius` away keeps it). Always true
/// for radius <= 0. Stops at the first cell found closer.
bool segment_keeps_clearance(const Grid& grid, Point a, Point b, double radius);

/// The smallest segment_obstacle_distance over the polyline's segments (a single point: its
/// distance), at most `limit`; `limit` for an empty polyline.
double polyline_obstacle_distance(const Grid& grid, std::span<const Point> points, double limit);

}  // namespace saco
