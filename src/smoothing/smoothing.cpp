#include "saco/smoothing/smoothing.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <string>
#include <tuple>
#include <utility>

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

/// segment_is_free; when a blocked cell ends the walk, *blocked (given) is that cell.
bool walk_is_free(const Grid& grid, Point a, Point b, const MotionModel& motion, Cell* blocked);

/// True when the closed segment p-q between cell centres meets the open square of cell c: then
/// every walk of p-q enters c (a point inside a cell's square is in no other cell), so when c
/// is blocked, p-q is not free. Exact: in doubled coordinates everything is an integer.
bool crosses_cell(Cell p, Cell q, Cell c) {
    const long long px = 2LL * p.x, py = 2LL * p.y;
    const long long dx = 2LL * (q.x - p.x), dy = 2LL * (q.y - p.y);
    // t in [0, 1] with lo < t < hi on each axis, lo and hi as fractions num / den (den > 0).
    struct Frac {
        long long num, den;
    };
    const auto less = [](Frac a, Frac b) { return a.num * b.den < b.num * a.den; };
    Frac lo{0, 1}, hi{1, 1};
    for (const auto& [o, d, centre] :
         {std::tuple{px, dx, 2LL * c.x}, std::tuple{py, dy, 2LL * c.y}}) {
        if (d == 0) {
            if (!(centre - 1 < o && o < centre + 1)) return false;
            continue;
        }
        // The square's open interval (centre - 1, centre + 1) along the axis, as t.
        Frac a{centre - 1 - o, d}, b{centre + 1 - o, d};
        if (d < 0) {
            a = {o - (centre + 1), -d};
            b = {o - (centre - 1), -d};
        }
        if (!less(a, lo)) lo = a;  // a >= lo: the bound is a (open)
        if (!less(hi, b)) hi = b;
    }
    // Non-empty: lo < hi (lo == hi only with both ends closed, t = 0 = 1: no segment).
    return less(lo, hi);
}

}  // namespace

bool segment_is_free(const Grid& grid, Point a, Point b, const MotionModel& motion) {
    return walk_is_free(grid, a, b, motion, nullptr);
}

namespace {
bool walk_is_free(const Grid& grid, Point a, Point b, const MotionModel& motion, Cell* blocked) {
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
                if (!free(x, y)) {
                    if (blocked != nullptr)
                        *blocked = {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)};
                    return false;
                }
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
    const auto stop_at = [blocked](Cell c) {
        if (blocked != nullptr) *blocked = c;
        return false;
    };
    if (!grid.is_free({cx, cy})) return stop_at({cx, cy});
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
        if (!grid.is_free({cx, cy})) return stop_at({cx, cy});
    }
}
}  // namespace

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
    // Blocked cells that ended recent walks. The candidates from one vertex fan out over
    // neighbouring cells, so most of the refused ones cross a wall cell already found: a
    // candidate crossing one of these is refused without a walk (the walk would enter it).
    constexpr std::size_t kWitnesses = 4;
    std::array<Cell, kWitnesses> witness{};
    std::size_t witnesses = 0, next_witness = 0;
    const auto visible = [&](std::size_t from, std::size_t to) {
        for (std::size_t w = 0; w < witnesses; ++w)
            if (crosses_cell(path[from], path[to], witness[w])) return false;
        Cell blocked{-1, -1};
        if (!walk_is_free(problem.grid, raw[from], raw[to], problem.motion, &blocked)) {
            if (blocked.x >= 0) {
                witness[next_witness] = blocked;
                next_witness = (next_witness + 1) % kWitnesses;
                witnesses = std::min(witnesses + 1, kWitnesses);
            }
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
            if (visible(k, j)) break;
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
