#pragma once
// Path smoothing (the paper's procedure steps 5-6): line-of-sight pruning of the grid path, then
// an optional smooth curve for the vehicle to track. Points are in continuous grid coordinates:
// cell (x, y) is the square [x - 0.5, x + 0.5] x [y - 0.5, y + 0.5] centred at (x, y).

#include <span>
#include <string_view>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/enum_names.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"
#include "saco/core/problem.hpp"

namespace saco {

/// True when the closed segment a-b crosses only free cells:
/// - every cell whose open square the segment enters must be free;
/// - a segment running exactly along a cell border touches the cells on both sides: both must be
///   free (conservative);
/// - where the segment passes exactly through a grid corner, the motion model's corner rule
///   applies to the two cells beside the corner (NoCornerCutting: both free, AllowIfOneSideFree:
///   one, Allow: none). Under 4-connectivity corners always need both (a 4-connected vehicle
///   never passes between diagonal cells);
/// - an endpoint lying exactly on a border or corner is treated as if the segment went on an
///   infinitesimal distance beyond it (both ends), so a polyline cannot slip through a corner
///   between two of its own segments.
/// Points outside the map's open rectangle, or not finite, give false. Exact for endpoints on
/// cell centres (all arithmetic on half-integers); general points use the same walk in doubles.
/// Cost: O(cells crossed).
bool segment_is_free(const Grid& grid, Point a, Point b, const MotionModel& motion);

/// A clearance the smoothed path keeps besides crossing only free cells: every point of every
/// segment a shortcut or a curve adds is at least `radius` cells (exact Euclidean distance,
/// segment_keeps_clearance) from every blocked cell of `obstacles`. With the map as read and
/// the inflation margin, this keeps the vehicle's radius along the smoothed path: a segment
/// through cells free after a `centre` inflation can pass within the margin of an obstacle at
/// the cells' corners (an `overlap` inflation already keeps it: its free cells' squares are
/// the margin away). Raw path steps are not checked (they are the planner's). No obstacles or
/// radius <= 0: no such check.
struct KeepClearance {
    const Grid* obstacles = nullptr;
    double radius = 0.0;

    bool active() const { return obstacles != nullptr && radius > 0.0; }
};

/// Line-of-sight pruning (greedy string pulling): from each kept waypoint jump to the farthest
/// later path cell that is visible (segment_is_free) and keep it. Guarantees: the first and last
/// points are the path's first and last cells (start and goal); the result is never longer and
/// never has more inflection points than the raw path; every segment is free; no kept vertex
/// turns by more than problem.constraints.max_turn_deg (Eq. 5) unless the raw path already turned
/// more at that cell (a shortcut that would need a sharper turn is not taken). Raw path steps
/// are always accepted, so an invalid raw path degrades to its own vertices.
/// With `keep` active, a shortcut must also keep its clearance.
std::vector<Point> prune_path(const Problem& problem, std::span<const Cell> path,
                              const KeepClearance& keep = {});

struct CurveOptions {
    double sample_step = 0.1;      ///< distance between samples along the curve, cells (> 0)
    double corner_fraction = 0.5;  ///< share of each adjacent half-segment a corner uses, [0, 1]
};

/// A G1-continuous curve near the waypoints: each interior corner P is replaced by the quadratic
/// Bezier from A to B with control point P, where A and B lie corner_fraction of the way from P
/// to the midpoints of the adjacent segments (so neighbouring corners never overlap). Sampled
/// every sample_step; every sampled sub-segment of a corner is checked with segment_is_free, and
/// a colliding corner is retried with smaller fractions (1/2, 1/4, 1/8 of it) and finally kept
/// as the sharp polyline corner. The straight pieces are parts of the waypoint segments and are
/// free when those are. With `keep` active, the corner's sub-segments must also keep its
/// clearance. Endpoints are unchanged. Throws ConfigError for bad options, LimitError above
/// 10^8 samples.
std::vector<Point> smooth_curve(const Problem& problem, std::span<const Point> waypoints,
                                const CurveOptions& options = {}, const KeepClearance& keep = {});

enum class SmoothMode {
    None,   ///< the raw cell centres
    Prune,  ///< line-of-sight pruning
    Curve,  ///< pruning, then the sampled curve
};

inline constexpr EnumNames<SmoothMode, 3> kSmoothModeNames = {{
    {SmoothMode::None, "none"},
    {SmoothMode::Prune, "prune"},
    {SmoothMode::Curve, "curve"},
}};

std::string_view to_string(SmoothMode mode);
/// Parses "none", "prune" or "curve"; throws ConfigError listing the valid names.
SmoothMode parse_smooth_mode(std::string_view text);

/// The path in the requested form (see SmoothMode), keeping `keep`'s clearance.
std::vector<Point> smooth(const Problem& problem, std::span<const Cell> path, SmoothMode mode,
                          const CurveOptions& options = {}, const KeepClearance& keep = {});

/// The polyline `points` resampled at arc-length spacing `spacing` (> 0): the first point, a
/// point every `spacing` along the line, and the last point (closer than `spacing` to the one
/// before when the length is not a multiple). For a controller that wants evenly spaced
/// waypoints; the points lie on the segments, so the path's collision checks still hold.
std::vector<Point> resample_polyline(std::span<const Point> points, double spacing);

/// At most how many points resample_polyline(points, spacing) gives, from the polyline's length
/// alone: nothing is allocated, so a caller can refuse a count before the points are made.
/// `spacing` <= 0: points.size(). Finite for any spacing (at most 1e300).
double resampled_size_bound(std::span<const Point> points, double spacing);

}  // namespace saco
