#include "saco/smoothing/smoothing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <utility>

#include "centre_walk.hpp"
#include "saco/core/error.hpp"
#include "saco/map/segment_clearance.hpp"
#include "saco/metrics/path_metrics.hpp"

namespace saco {
namespace {

bool corner_passable(const Grid& grid, Cell side_a, Cell side_b, const MotionModel& motion) {
    const CornerRule rule =
        motion.connectivity == Connectivity::Four ? CornerRule::NoCornerCutting : motion.corner;
    return corner_allows(rule, grid.is_free(side_a), grid.is_free(side_b));
}

double distance(Point a, Point b) { return std::hypot(b.x - a.x, b.y - a.y); }

/// A segment smoothing may add: free cells only, and the clearance kept. The exact clearance
/// is asked only of segments the grid walk passed (it reads a band of cells around them).
bool segment_ok(const Problem& problem, Point a, Point b, const KeepClearance& keep) {
    if (!segment_is_free(problem.grid, a, b, problem.motion)) return false;
    return !keep.active() || segment_keeps_clearance(*keep.obstacles, a, b, keep.radius);
}

/// Drops repeated points and vertices where the path goes straight on.
std::vector<Point> compress(std::vector<Point> pts) {
    std::vector<Point> out;
    out.reserve(pts.size());
    for (Point p : pts) {
        if (!out.empty() && out.back() == p) continue;
        while (out.size() >= 2 &&
               turn_angle_deg(out[out.size() - 2], out.back(), p) <= kStraightToleranceDeg) {
            out.pop_back();
        }
        out.push_back(p);
    }
    return out;
}

int inflections(const std::vector<Point>& pts) {
    return compute_metrics(std::span<const Point>(pts)).inflection_points;
}

bool integral(Point p) {
    return std::abs(p.x) < 1e9 && std::abs(p.y) < 1e9 && p.x == std::floor(p.x) &&
           p.y == std::floor(p.y);
}

/// Appends samples of the piece s-e of the waypoint segment p-q, excluding s and including e.
/// When p and q are cell centres, the grid corners the segment passes exactly through are added
/// as exact samples: a chord between two rounded samples would miss such a corner by a rounding
/// error and could graze a cell beside it that the segment itself only touches at the corner.
void sample_piece(Point p, Point q, Point s, Point e, double step, std::vector<Point>& out) {
    const double len = distance(s, e);
    if (len == 0.0) return;
    std::vector<std::pair<double, Point>> corners;  // (fraction of s-e, exact corner)
    if (integral(p) && integral(q)) {
        const auto dx = static_cast<long long>(q.x - p.x), dy = static_cast<long long>(q.y - p.y);
        const long long g = std::gcd(dx, dy);
        // Corners are at t = (2j+1) / 2g when both reduced steps are odd.
        if (dx != 0 && dy != 0 && (dx / g) % 2 != 0 && (dy / g) % 2 != 0) {
            const double fdx = static_cast<double>(dx), fdy = static_cast<double>(dy);
            const double d2 = fdx * fdx + fdy * fdy;
            const double ts = ((s.x - p.x) * fdx + (s.y - p.y) * fdy) / d2;
            const double te = ((e.x - p.x) * fdx + (e.y - p.y) * fdy) / d2;
            for (long long j = 0; j < std::abs(g); ++j) {
                const double t =
                    static_cast<double>(2 * j + 1) / static_cast<double>(2 * std::abs(g));
                if (!(t > std::min(ts, te) + 1e-9 && t < std::max(ts, te) - 1e-9)) continue;
                const double k = static_cast<double>(2 * j + 1) * 0.5;
                corners.push_back({(t - ts) / (te - ts),
                                   {p.x + k * static_cast<double>(dx / std::abs(g)),
                                    p.y + k * static_cast<double>(dy / std::abs(g))}});
            }
            std::sort(corners.begin(), corners.end(),
                      [](const auto& a, const auto& b) { return a.first < b.first; });
        }
    }
    const auto n = static_cast<std::int64_t>(std::max(1.0, std::ceil(len / step)));
    std::size_t c = 0;
    for (std::int64_t k = 1; k < n; ++k) {
        const double u = static_cast<double>(k) / static_cast<double>(n);
        while (c < corners.size() && corners[c].first <= u) out.push_back(corners[c++].second);
        // A sample next to an exact corner adds nothing but a skewed sliver of a chord.
        const bool near_corner = (c > 0 && u - corners[c - 1].first < 1e-6) ||
                                 (c < corners.size() && corners[c].first - u < 1e-6);
        if (!near_corner) out.push_back({s.x + u * (e.x - s.x), s.y + u * (e.y - s.y)});
    }
    while (c < corners.size()) out.push_back(corners[c++].second);
    out.push_back(e);
}

/// Samples of the quadratic Bezier a-p-b (control point p), excluding a, including b.
std::vector<Point> sample_bezier(Point a, Point p, Point b, double step) {
    // |B'(t)| <= 2 max(|pa|, |pb|), so this many samples keep every chord within `step`.
    const double speed = 2.0 * std::max(distance(a, p), distance(p, b));
    const auto n = static_cast<std::int64_t>(std::max(2.0, std::ceil(speed / step)));
    std::vector<Point> out;
    out.reserve(static_cast<std::size_t>(n));
    for (std::int64_t k = 1; k < n; ++k) {
        const double t = static_cast<double>(k) / static_cast<double>(n), u = 1.0 - t;
        out.push_back({u * u * a.x + 2.0 * u * t * p.x + t * t * b.x,
                       u * u * a.y + 2.0 * u * t * p.y + t * t * b.y});
    }
    out.push_back(b);
    return out;
}

}  // namespace

bool segment_is_free(const Grid& grid, Point a, Point b, const MotionModel& motion) {
    const double w = grid.width(), h = grid.height();
    const auto inside = [&](Point p) {
        return p.x > -0.5 && p.x < w - 0.5 && p.y > -0.5 && p.y < h - 0.5;  // false for NaN
    };
    if (!inside(a) || !inside(b)) return false;
    // Shift so that cell (x, y) is [x, x+1] x [y, y+1]: grid lines at integers. All coordinates
    // are now in (0, w) x (0, h), so the conversions below are in range.
    const double px = a.x + 0.5, py = a.y + 0.5, qx = b.x + 0.5, qy = b.y + 0.5;
    const double dx = qx - px, dy = qy - py;
    const auto free = [&](double cx, double cy) {
        return grid.is_free({static_cast<std::int32_t>(cx), static_cast<std::int32_t>(cy)});
    };

    if (dx == 0.0 || dy == 0.0) {
        // Axis-parallel (or a point): every cell of the closed extent, widened infinitesimally
        // along the direction of travel; on a border line that is both sides.
        const double x0 = std::ceil(std::min(px, qx)) - 1.0, x1 = std::floor(std::max(px, qx));
        const double y0 = std::ceil(std::min(py, qy)) - 1.0, y1 = std::floor(std::max(py, qy));
        for (double y = y0; y <= y1; ++y) {
            for (double x = x0; x <= x1; ++x) {
                if (!free(x, y)) return false;
            }
        }
        return true;
    }

    // Grid walk over t in [0, 1] widened infinitesimally at both ends. nx, ny: distance along
    // each axis from p to the next grid line ahead; the next crossing is at t = nx / |dx| (resp.
    // ny / |dy|), and comparing nx |dy| with ny |dx| decides which comes first, exactly when the
    // endpoints are cell centres (half-integers after the shift).
    const int sx = dx > 0.0 ? 1 : -1, sy = dy > 0.0 ? 1 : -1;
    std::int32_t cx = static_cast<std::int32_t>(dx > 0.0 ? std::ceil(px) - 1.0 : std::floor(px));
    std::int32_t cy = static_cast<std::int32_t>(dy > 0.0 ? std::ceil(py) - 1.0 : std::floor(py));
    if (!grid.is_free({cx, cy})) return false;
    const double adx = std::abs(dx), ady = std::abs(dy);
    double nx = dx > 0.0 ? (cx + 1.0) - px : px - cx;
    double ny = dy > 0.0 ? (cy + 1.0) - py : py - cy;
    while (true) {
        const bool x_in = nx <= adx, y_in = ny <= ady;  // crossing at t <= 1
        if (!x_in && !y_in) return true;
        const double order = nx * ady - ny * adx;  // < 0: the vertical line comes first
        if (x_in && (!y_in || order < 0.0)) {
            cx += sx;
            nx += 1.0;
        } else if (y_in && (!x_in || order > 0.0)) {
            cy += sy;
            ny += 1.0;
        } else {
            // Through a grid corner: the two cells beside it fall under the corner rule.
            if (!corner_passable(grid, {cx + sx, cy}, {cx, cy + sy}, motion)) return false;
            cx += sx;
            cy += sy;
            nx += 1.0;
            ny += 1.0;
        }
        if (!grid.is_free({cx, cy})) return false;
    }
}

std::vector<Point> prune_path(const Problem& problem, std::span<const Cell> path,
                              const KeepClearance& keep) {
    std::vector<Point> raw = to_points(path);
    const std::size_t n = raw.size();
    if (n <= 2) return raw;

    // Eq. 5: a kept vertex may turn up to max_turn_deg, or as much as the raw path turned there.
    const double limit = problem.constraints.max_turn_deg;
    const bool constrained = !(limit >= 180.0);
    std::vector<double> allowed(n, 180.0);
    if (constrained) {
        for (std::size_t i = 1; i + 1 < n; ++i) {
            allowed[i] = std::max(limit, turn_angle_deg(raw[i - 1], raw[i], raw[i + 1])) + 1e-9;
        }
    }

    // Greedy string pulling. A candidate j must also leave the raw step j -> j+1 within j's
    // turn limit, so the raw step is always a feasible continuation and no backtracking is
    // needed; the raw step k -> k+1 itself is always accepted.
    std::vector<Point> kept{raw[0]};
    std::size_t k = 0;
    std::size_t prev = n;  // none
    // Walls found by recent walks: the runs of blocked cells, along the row and along the
    // column, through the cell that ended a walk. The candidates from one vertex fan out over
    // neighbouring cells, so most of the refused ones cross a wall already found: a candidate
    // crossing one of these is refused without a walk (the walk would enter a cell of it), and
    // so are the candidates before it that the crossing's margins leave inside the wall's
    // shadow (when the path moves a king's move a step). The wall that refused the last
    // candidate is asked first.
    const Grid& grid = problem.grid;
    const bool exact =
        grid.width() < detail::kCentreWalkMaxSide && grid.height() < detail::kCentreWalkMaxSide;
    bool king_steps = true;
    for (std::size_t i = 1; i < n && king_steps; ++i)
        king_steps =
            std::abs(path[i].x - path[i - 1].x) <= 1 && std::abs(path[i].y - path[i - 1].y) <= 1;
    constexpr std::size_t kWalls = 8;
    constexpr std::int32_t kWallReach = 512;  // cells each way from the one found
    std::array<detail::DoubledBlock, kWalls> walls{};
    std::size_t wall_count = 0;
    const auto add_wall = [&](const detail::CellBlock& b) {
        std::copy_backward(
            walls.begin(),
            walls.begin() + static_cast<std::ptrdiff_t>(std::min(wall_count, kWalls - 1)),
            walls.begin() + static_cast<std::ptrdiff_t>(std::min(wall_count + 1, kWalls)));
        walls[0] = detail::doubled(b);
        wall_count = std::min(wall_count + 1, kWalls);
    };
    const auto add_walls = [&](Cell c) {
        detail::CellBlock row{c, c}, column{c, c};
        while (row.lo.x > 0 && c.x - row.lo.x < kWallReach && grid.is_blocked({row.lo.x - 1, c.y}))
            --row.lo.x;
        while (row.hi.x + 1 < grid.width() && row.hi.x - c.x < kWallReach &&
               grid.is_blocked({row.hi.x + 1, c.y}))
            ++row.hi.x;
        while (column.lo.y > 0 && c.y - column.lo.y < kWallReach &&
               grid.is_blocked({c.x, column.lo.y - 1}))
            --column.lo.y;
        while (column.hi.y + 1 < grid.height() && column.hi.y - c.y < kWallReach &&
               grid.is_blocked({c.x, column.hi.y + 1}))
            ++column.hi.y;
        // A run of one cell lies in the other run.
        if (column.lo.y != column.hi.y || row.lo.x == row.hi.x) add_wall(column);
        if (row.lo.x != row.hi.x) add_wall(row);
    };
    // Whether from-to is a shortcut; when not, *skip = how many candidates after `to` (to - 1,
    // to - 2, ...) are not either.
    const auto visible = [&](std::size_t from, std::size_t to, std::size_t* skip) {
        *skip = 0;
        if (!exact) return segment_ok(problem, raw[from], raw[to], keep);
        if (!grid.in_bounds(path[from]) || !grid.in_bounds(path[to])) return false;
        for (std::size_t w = 0; w < wall_count; ++w) {
            std::int64_t more = 0;
            if (detail::crosses_block(path[from], path[to], walls[w],
                                      king_steps ? &more : nullptr)) {
                if (w > 0) std::swap(walls[0], walls[w]);
                *skip = static_cast<std::size_t>(
                    std::min<std::int64_t>(more, static_cast<std::int64_t>(to)));
                return false;
            }
        }
        Cell blocked{-1, -1};
        if (!detail::centre_walk_is_free(grid, path[from], path[to], problem.motion, &blocked)) {
            if (blocked.x >= 0) add_walls(blocked);
            return false;
        }
        return !keep.active() ||
               segment_keeps_clearance(*keep.obstacles, raw[from], raw[to], keep.radius);
    };
    while (k + 1 < n) {
        std::size_t j = n - 1;
        for (; j > k + 1; --j) {
            if (constrained) {
                if (prev < n && !(turn_angle_deg(raw[prev], raw[k], raw[j]) <= allowed[k])) {
                    continue;
                }
                if (j + 1 < n && !(turn_angle_deg(raw[k], raw[j], raw[j + 1]) <= allowed[j])) {
                    continue;
                }
            }
            std::size_t skip = 0;
            if (visible(k, j, &skip)) break;
            j -= std::min(skip, j - (k + 2));  // the loop's step then leaves k + 1 at the least
        }
        kept.push_back(raw[j]);
        prev = k;
        k = j;
    }

    std::vector<Point> pruned = compress(std::move(kept));
    std::vector<Point> base = compress(std::move(raw));
    // Shortcuts can turn a straight raw vertex into a corner; never report more turns than the
    // raw path (its compressed form has the same length, turns and turn angles).
    if (inflections(pruned) > inflections(base)) return base;
    return pruned;
}

std::vector<Point> smooth_curve(const Problem& problem, std::span<const Point> waypoints,
                                const CurveOptions& options, const KeepClearance& keep) {
    if (!(std::isfinite(options.sample_step) && options.sample_step > 0.0)) {
        throw ConfigError("curve sample_step must be finite and > 0");
    }
    if (!(options.corner_fraction >= 0.0 && options.corner_fraction <= 1.0)) {
        throw ConfigError("curve corner_fraction must be in [0, 1]");
    }
    std::vector<Point> pts;
    double length = 0.0;
    for (Point p : waypoints) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
            throw ConfigError("curve waypoints must be finite");
        }
        if (!pts.empty() && pts.back() == p) continue;
        if (!pts.empty()) length += distance(pts.back(), p);
        pts.push_back(p);
    }
    if (pts.size() <= 1) return pts;
    // Corners sample at most twice as densely as the straight pieces.
    if (!(2.0 * length / options.sample_step + 4.0 * static_cast<double>(pts.size()) <= 1e8)) {
        throw LimitError("curve would need more than 10^8 samples (raise sample_step)");
    }

    const double step = options.sample_step;
    std::vector<Point> out{pts.front()};
    Point cursor = pts.front();
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
        const Point p = pts[i], before = pts[i - 1], after = pts[i + 1];
        Point a = p, b = p;
        std::vector<Point> corner;
        if (turn_angle_deg(before, p, after) > kStraightToleranceDeg) {
            double f = options.corner_fraction;
            for (int attempt = 0; attempt < 4 && f > 0.0; ++attempt, f *= 0.5) {
                const Point ta{p.x + (before.x - p.x) * 0.5 * f, p.y + (before.y - p.y) * 0.5 * f};
                const Point tb{p.x + (after.x - p.x) * 0.5 * f, p.y + (after.y - p.y) * 0.5 * f};
                std::vector<Point> samples = sample_bezier(ta, p, tb, step);
                bool ok = true;
                Point last = ta;
                for (Point s : samples) {
                    if (!segment_ok(problem, last, s, keep)) {
                        ok = false;
                        break;
                    }
                    last = s;
                }
                if (ok) {
                    a = ta;
                    b = tb;
                    corner = std::move(samples);
                    break;
                }
            }
        }
        sample_piece(before, p, cursor, a, step, out);
        if (corner.empty()) {
            if (!(out.back() == p)) out.push_back(p);  // sharp polyline corner
        } else {
            out.insert(out.end(), corner.begin(), corner.end());
        }
        cursor = b;
    }
    sample_piece(pts[pts.size() - 2], pts.back(), cursor, pts.back(), step, out);
    out.back() = pts.back();
    return out;
}

std::string_view to_string(SmoothMode mode) { return enum_name(kSmoothModeNames, mode, "none"); }

SmoothMode parse_smooth_mode(std::string_view text) {
    return parse_enum_name(kSmoothModeNames, text, "smoothing mode");
}

std::vector<Point> smooth(const Problem& problem, std::span<const Cell> path, SmoothMode mode,
                          const CurveOptions& options, const KeepClearance& keep) {
    switch (mode) {
        case SmoothMode::None:
            return to_points(path);
        case SmoothMode::Prune:
            return prune_path(problem, path, keep);
        case SmoothMode::Curve: {
            const std::vector<Point> waypoints = prune_path(problem, path, keep);
            return smooth_curve(problem, waypoints, options, keep);
        }
    }
    return to_points(path);
}

std::vector<Point> resample_polyline(std::span<const Point> points, double spacing) {
    std::vector<Point> out;
    if (points.empty()) return out;
    out.push_back(points.front());
    if (!(spacing > 0.0) || points.size() < 2) return {points.begin(), points.end()};
    double carry = 0.0;  // arc length since the last emitted point
    for (std::size_t i = 1; i < points.size(); ++i) {
        const Point a = points[i - 1], b = points[i];
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        if (len == 0.0) continue;
        const double first = spacing - carry;  // distance along this segment of the next point
        // Counted, not accumulated: `at += spacing` stalls for ever once spacing is below at's
        // ulp; first + k * spacing grows with k and passes len after about len / spacing points.
        double at = first;
        for (std::int64_t k = 1; at < len - 1e-12; ++k) {
            const double t = at / len;
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
            at = first + static_cast<double>(k) * spacing;
        }
        carry = len - (at - spacing);
    }
    const Point last = points.back();
    if (!(out.back() == last)) out.push_back(last);
    return out;
}

double resampled_size_bound(std::span<const Point> points, double spacing) {
    if (!(spacing > 0.0) || points.size() < 2) return static_cast<double>(points.size());
    double length = 0.0;
    for (std::size_t i = 1; i < points.size(); ++i)
        length += std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
    // One point every `spacing` of arc length (the carry spans segments), plus both ends.
    return std::min(length / spacing, 1e300) + 2.0;
}

}  // namespace saco
