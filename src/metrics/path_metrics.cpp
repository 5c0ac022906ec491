#include "saco/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "saco/core/motion.hpp"

namespace saco {
namespace {

/// The cell a point on the path falls in (cell centres are at integer coordinates).
Cell sample_cell(Point p) {
    // floor by truncation: std::floor is a libm call or a long sequence without SSE4.1, and a
    // path's metrics take it twice per 0.1 cell.
    const auto down = [](double v) {
        if (!(std::abs(v) < 0x1p62)) return static_cast<std::int32_t>(std::floor(v));
        const auto t = static_cast<std::int64_t>(v);
        return static_cast<std::int32_t>(static_cast<double>(t) > v ? t - 1 : t);
    };
    return {down(p.x + 0.5), down(p.y + 0.5)};
}

/// The samples of segment a -> b at s = 1..n (t = s/n) fall in runs of one cell: each
/// coordinate is monotone in s (a correctly rounded division, add and floor). For the run that
/// starts at sample s in cell c: its last sample, and the next sample's cell when there is one.
/// Predicted from where the segment leaves the cell, then checked against at() and moved until
/// exact, so that two or three samples are computed a run instead of every one.
template <class At>
std::pair<int, Cell> run_end(Point a, Point b, int n, int s, Cell c, const At& at) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    // x + 0.5 stays in [c.x, c.x + 1) while x < c.x + 0.5 (moving right) or x >= c.x - 0.5.
    double leave = 2.0;
    if (dx > 0.0) leave = std::min(leave, (c.x + 0.5 - a.x) / dx);
    if (dx < 0.0) leave = std::min(leave, (c.x - 0.5 - a.x) / dx);
    if (dy > 0.0) leave = std::min(leave, (c.y + 0.5 - a.y) / dy);
    if (dy < 0.0) leave = std::min(leave, (c.y - 0.5 - a.y) / dy);
    const double guess = leave * n;
    int e = !(guess < n) ? n : std::max(s, static_cast<int>(guess));
    while (e > s && !(at(e) == c)) --e;
    for (;;) {
        if (e == n) return {e, c};
        const Cell next = at(e + 1);
        if (!(next == c)) return {e, next};
        ++e;
    }
}

}  // namespace

double turn_angle_deg(Point a, Point b, Point c) {
    const double ux = b.x - a.x, uy = b.y - a.y;
    const double vx = c.x - b.x, vy = c.y - b.y;
    // Eq. 8; atan2 of cross and dot is the same angle, numerically exact near 0 and 180.
    const double cross = ux * vy - uy * vx;
    const double dot = ux * vx + uy * vy;
    // Straight on, most vertices of a grid path: atan2(0, dot > 0) is 0 whatever the lengths
    // (and a zero length, which gives 0 below, has dot 0).
    if (cross == 0.0 && dot > 0.0) return 0.0;
    const double nu = std::hypot(ux, uy), nv = std::hypot(vx, vy);
    if (nu == 0.0 || nv == 0.0) return 0.0;
    return std::atan2(std::abs(cross), dot) * 180.0 / kPi;
}

std::vector<Point> to_points(std::span<const Cell> cells) {
    std::vector<Point> pts;
    pts.reserve(cells.size());
    for (Cell c : cells) pts.push_back(centre(c));
    return pts;
}

PathMetrics compute_metrics(std::span<const Point> input, ClearanceSource field,
                            double near_distance) {
    std::vector<Point> pts;
    pts.reserve(input.size());
    for (Point p : input) {
        if (pts.empty() || !(pts.back() == p)) pts.push_back(p);
    }
    PathMetrics m;
    for (std::size_t i = 1; i < pts.size(); ++i) {
        m.length += std::hypot(pts[i].x - pts[i - 1].x, pts[i].y - pts[i - 1].y);  // Eqs. 6-7
    }
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
        const double theta = turn_angle_deg(pts[i - 1], pts[i], pts[i + 1]);  // Eq. 8
        if (theta > kStraightToleranceDeg) {
            ++m.inflection_points;
            m.turn_deg += theta;  // Eq. 9
            m.max_turn_deg = std::max(m.max_turn_deg, theta);
        }
    }
    if (field.has_obstacles() && !pts.empty()) {
        // The minimum over samples every 0.1 cells of the cell each falls in. Squared distances
        // are exact integers and sqrt is monotone: the square root of the least one is the least
        // distance, bit for bit, and a sample in the cell just looked at is skipped.
        long long least = -1;
        Cell last{INT32_MIN, INT32_MIN};
        long long last_sq = -1;
        double last_root = 0.0;  // sqrt(last_sq): the same value for every sample in the cell
        bool last_near = false;
        double sum = 0.0;
        long long samples_seen = 0;
        const bool near_asked = near_distance > 0.0;
        const double near_sq = near_distance * near_distance;
        double near = 0.0;
        const auto visit_cell = [&](Cell c, double step) {
            if (!(c == last)) {
                last = c;
                last_sq = field.squared_at(c);
                if (last_sq >= 0 && (least < 0 || last_sq < least)) least = last_sq;
                last_root = last_sq >= 0 ? std::sqrt(static_cast<double>(last_sq)) : 0.0;
                last_near = static_cast<double>(last_sq) <= near_sq;
            }
            // The mean weighs every sample: each stands for 0.1 cell of the path or less.
            if (last_sq >= 0) {
                sum += last_root;
                ++samples_seen;
                if (last_near) near += step;
            }
        };
        visit_cell(sample_cell(pts.front()), 0.0);
        for (std::size_t i = 1; i < pts.size(); ++i) {
            const Point a = pts[i - 1], b = pts[i];
            const double len = std::hypot(b.x - a.x, b.y - a.y);
            const int samples = std::max(1, static_cast<int>(std::ceil(len / 0.1)));
            const double step = len / samples;
            const auto at = [&](int s) {
                const double t = static_cast<double>(s) / samples;
                return sample_cell({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
            };
            // Every sample visited in order, bit for bit as one by one, but computed only at
            // the ends of its cell's run.
            Cell c = at(1);
            for (int s = 1; s <= samples;) {
                const auto [e, next] = run_end(a, b, samples, s, c, at);
                for (; s <= e; ++s) visit_cell(c, step);
                c = next;
            }
        }
        if (least >= 0) m.min_clearance = std::sqrt(static_cast<double>(least));
        if (samples_seen > 0) m.mean_clearance = sum / static_cast<double>(samples_seen);
        if (near_asked) {
            m.near_distance = near_distance;
            m.near_length = near;
        }
    }
    return m;
}

PathMetrics compute_metrics(std::span<const Cell> cells, ClearanceSource field,
                            double near_distance) {
    const auto pts = to_points(cells);
    return compute_metrics(std::span<const Point>(pts), field, near_distance);
}

double path_cost(std::span<const Cell> cells, const CostLayer& costs, double multiplier) {
    double total = 0.0;
    for (std::size_t i = 1; i < cells.size(); ++i) {
        const bool diagonal = cells[i].x != cells[i - 1].x && cells[i].y != cells[i - 1].y;
        const double step = diagonal ? kSqrt2 : 1.0;
        total += step * cost_travel_factor(costs.at(cells[i]), multiplier);
    }
    return total;
}

PathCheck check_path(const Problem& problem, std::span<const Cell> path) {
    const auto fail = [](std::string why) { return PathCheck{false, std::move(why)}; };
    if (path.empty()) return fail("path is empty");
    if (!(path.front() == problem.start)) return fail("path does not begin at the start");
    if (!(path.back() == problem.goal)) return fail("path does not end at the goal");
    if (!problem.grid.is_free(path.front())) return fail("start cell is not free");
    int prev_dir = -1;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int dir = direction_between(path[i - 1], path[i]);
        const std::string where =
            "step " + std::to_string(i) + " " + to_string(path[i - 1]) + "->" + to_string(path[i]);
        if (dir < 0) return fail(where + " is not a move to an adjacent cell");
        if (!problem.grid.is_free(path[i])) return fail(where + " enters a blocked cell");
        if (!problem.motion.can_step(problem.grid, path[i - 1], dir)) {
            return fail(where + " breaks the motion model (connectivity or corner rule)");
        }
        if (prev_dir >= 0 &&
            turn_units(prev_dir, dir) * 45.0 > problem.constraints.max_turn_deg + 1e-9) {
            return fail(where + " turns more than max_turn_deg");
        }
        prev_dir = dir;
    }
    return {};
}

}  // namespace saco
