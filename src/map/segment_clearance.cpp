#include "saco/map/segment_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace saco {
namespace {

double point_square_distance(double px, double py, double cx, double cy) {
    const double dx = std::max(0.0, std::abs(px - cx) - 0.5);
    const double dy = std::max(0.0, std::abs(py - cy) - 0.5);
    return std::hypot(dx, dy);
}

double point_segment_distance(Point a, Point b, double px, double py) {
    const double vx = b.x - a.x, vy = b.y - a.y;
    const double len2 = vx * vx + vy * vy;
    double t = len2 > 0.0 ? ((px - a.x) * vx + (py - a.y) * vy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return std::hypot(a.x + t * vx - px, a.y + t * vy - py);
}

/// True when the closed segment a-b meets the closed square of the cell centred at (cx, cy)
/// (Liang-Barsky clipping).
bool meets_square(Point a, Point b, double cx, double cy) {
    double lo = 0.0, hi = 1.0;
    const auto clip = [&](double p0, double d, double low, double high) {
        if (d == 0.0) return p0 >= low && p0 <= high;
        double t0 = (low - p0) / d, t1 = (high - p0) / d;
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
        return lo <= hi;
    };
    return clip(a.x, b.x - a.x, cx - 0.5, cx + 0.5) && clip(a.y, b.y - a.y, cy - 0.5, cy + 0.5);
}

/// Clamps a finite or infinite double into [lo, hi] before converting it.
std::int32_t clamp_index(double v, std::int32_t lo, std::int32_t hi) {
    if (!(v > lo)) return lo;
    if (!(v < hi)) return hi;
    return static_cast<std::int32_t>(v);
}

/// min(limit, distance from a-b to the nearest blocked cell), returning as soon as a distance
/// below `stop_below` is seen. Only cells whose square can come within `limit` of the segment
/// are read: per row, the part of the segment within `limit` of the row's strip, widened by
/// `limit` and a cell for rounding.
double scan(const Grid& grid, Point a, Point b, double limit, double stop_below) {
    double best = limit;
    const std::int32_t w = grid.width(), h = grid.height();
    if (!(limit > 0.0) || w == 0 || h == 0) return best;
    const std::uint8_t* blocked = grid.data().data();
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double reach = limit + 0.5;  // from a cell's centre to its square, plus the limit
    const std::int32_t y0 = clamp_index(std::floor(std::min(a.y, b.y) - reach) - 1.0, 0, h - 1);
    const std::int32_t y1 = clamp_index(std::ceil(std::max(a.y, b.y) + reach) + 1.0, 0, h - 1);
    for (std::int32_t y = y0; y <= y1; ++y) {
        double xl = std::min(a.x, b.x), xr = std::max(a.x, b.x);
        if (dy != 0.0) {
            double t0 = (y - reach - a.y) / dy, t1 = (y + reach - a.y) / dy;
            if (t0 > t1) std::swap(t0, t1);
            t0 = std::max(t0, 0.0);
            t1 = std::min(t1, 1.0);
            if (t0 > t1) continue;
            xl = std::min(a.x + t0 * dx, a.x + t1 * dx);
            xr = std::max(a.x + t0 * dx, a.x + t1 * dx);
        } else if (std::abs(a.y - y) > reach + 1.0) {
            continue;
        }
        const std::int32_t x0 = clamp_index(std::floor(xl - reach) - 1.0, 0, w - 1);
        const std::int32_t x1 = clamp_index(std::ceil(xr + reach) + 1.0, 0, w - 1);
        const std::uint8_t* row =
            blocked + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (std::int32_t x = x0; x <= x1; ++x) {
            if (row[x] == 0) continue;
            const double d = segment_square_distance(a, b, Cell{x, y});
            if (d < best) {
                best = d;
                if (best < stop_below) return best;
            }
        }
    }
    return best;
}

}  // namespace

double segment_square_distance(Point a, Point b, Cell c) {
    const double cx = c.x, cy = c.y;
    if (meets_square(a, b, cx, cy)) return 0.0;
    // Apart, a segment and a square are closest at an end of the segment or at a corner of the
    // square (two convex polygons: a vertex of one against the other).
    double d =
        std::min(point_square_distance(a.x, a.y, cx, cy), point_square_distance(b.x, b.y, cx, cy));
    for (const double ox : {-0.5, 0.5})
        for (const double oy : {-0.5, 0.5})
            d = std::min(d, point_segment_distance(a, b, cx + ox, cy + oy));
    return d;
}

double segment_obstacle_distance(const Grid& grid, Point a, Point b, double limit) {
    return scan(grid, a, b, limit, -1.0);
}

bool segment_keeps_clearance(const Grid& grid, Point a, Point b, double radius) {
    if (!(radius > 0.0)) return true;
    const double need = radius - 1e-9;
    return scan(grid, a, b, radius, need) >= need;
}

double polyline_obstacle_distance(const Grid& grid, std::span<const Point> points, double limit) {
    double best = limit;
    if (points.size() == 1) return scan(grid, points[0], points[0], limit, -1.0);
    for (std::size_t i = 1; i < points.size(); ++i)
        best = std::min(best, scan(grid, points[i - 1], points[i], best, -1.0));
    return best;
}

}  // namespace saco
