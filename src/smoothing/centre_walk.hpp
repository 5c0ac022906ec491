#pragma once
// Segments between cell centres, exactly in integers: the grid walk of segment_is_free and the
// test that a segment enters a block of cells, for prune_path's candidate shortcuts.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>

#include "saco/core/cell.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"

namespace saco::detail {

/// A rectangle of cells lo..hi (inclusive), all blocked where used as a witness.
struct CellBlock {
    Cell lo, hi;
};

/// Largest width and height for which centre_walk_is_free and crosses_block stay in 64-bit
/// integers.
inline constexpr std::int32_t kCentreWalkMaxSide = std::int32_t{1} << 28;

/// A block in doubled coordinates, where centres and cell sides are integers: its centre
/// (lo + hi) and its half-extents (hi - lo + 1) on each axis.
struct DoubledBlock {
    std::int64_t cx, cy, hx, hy;
};

inline DoubledBlock doubled(const CellBlock& b) {
    return {std::int64_t{b.lo.x} + b.hi.x, std::int64_t{b.lo.y} + b.hi.y,
            std::int64_t{b.hi.x} - b.lo.x + 1, std::int64_t{b.hi.y} - b.lo.y + 1};
}

/// True when the closed segment p-q between cell centres meets the open square of a cell of
/// `b`. Then every walk of p-q enters a cell of b: a point inside one square is in no other
/// cell, and a point on the side shared by two cells of b is crossed into both (a segment
/// between centres never runs along a cell side). The test of the separating axes: x, y and
/// the segment's normal. When true and `more` is given, *more is a number of further ends q'
/// for which p-q' crosses b too, each q' a king's move from the one before (how far q can move
/// before a margin runs out). Coordinates below kCentreWalkMaxSide.
inline bool crosses_block(Cell p, Cell q, const DoubledBlock& b, std::int64_t* more = nullptr) {
    const std::int64_t px = 2 * std::int64_t{p.x}, py = 2 * std::int64_t{p.y};
    const std::int64_t qx = 2 * std::int64_t{q.x}, qy = 2 * std::int64_t{q.y};
    // The closed extent of the segment against the open extent of the block, on each axis. An
    // axis where p is inside holds for every q; otherwise q keeps it for (margin - 1) / 2 moves.
    std::int64_t steps = std::numeric_limits<std::int64_t>::max();
    const auto axis = [&steps](std::int64_t pv, std::int64_t qv, std::int64_t c, std::int64_t h) {
        if (pv <= c - h) {
            if (qv <= c - h) return false;
            steps = std::min(steps, (qv - (c - h) - 1) / 2);
        } else if (pv >= c + h) {
            if (qv >= c + h) return false;
            steps = std::min(steps, (c + h - qv - 1) / 2);
        }
        return true;
    };
    if (!axis(px, qx, b.cx, b.hx) || !axis(py, qy, b.cy, b.hy)) return false;
    const std::int64_t dx = qx - px, dy = qy - py;
    if (dx != 0 || dy != 0) {
        // On the normal, the segment is one value f and the block the open interval around its
        // centre's value of half-width |dy| hx + |dx| hy. A move of q changes d by at most 2 on
        // each axis: f by at most 2 (|cx - px| + |cy - py|), the half-width by 2 (hx + hy).
        const std::int64_t ex = b.cx - px, ey = b.cy - py;
        const std::int64_t margin =
            std::abs(dy) * b.hx + std::abs(dx) * b.hy - std::abs(dx * ey - dy * ex);
        if (margin <= 0) return false;
        if (more != nullptr)
            steps =
                std::min(steps, (margin - 1) / (2 * (std::abs(ex) + std::abs(ey) + b.hx + b.hy)));
    }
    // (a point: inside on both axes, the normal says nothing)
    if (more != nullptr) *more = steps;
    return true;
}

/// segment_is_free(grid, centre(a), centre(b), motion) for two cells of the grid (each below
/// kCentreWalkMaxSide on both axes), by the same walk in integers: the crossings are compared
/// by (2i + 1) |dy| against (2j + 1) |dx| after i vertical and j horizontal grid lines, which is
/// what the floating-point walk computes exactly for centres. When a blocked cell ends the
/// walk, *blocked (given) is set to it.
bool centre_walk_is_free(const Grid& grid, Cell a, Cell b, const MotionModel& motion,
                         Cell* blocked);

}  // namespace saco::detail
