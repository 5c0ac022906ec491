#include "saco/metrics/path_metrics.hpp"

#include <algorithm>
#include <cmath>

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

/// For a move from a cell centre to a neighbouring one sampled at s = 1..n: the last sample in
/// a's cell when every later one is in b's, else -1 (not such a move, or the check failed).
template <class At>
int grid_move_split(Point a, Point b, int n, const At& at) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const auto unit = [](double d) { return d == 0.0 || d == 1.0 || d == -1.0; };
    if (!unit(dx) || !unit(dy) || (dx == 0.0 && dy == 0.0) || a.x != std::trunc(a.x) ||
        a.y != std::trunc(a.y) || !(std::abs(a.x) < 0x1p30) || !(std::abs(a.y) < 0x1p30))
        return -1;
    const Cell ca = at(0), cb = at(n);
    int split = (n - 1) / 2;  // t = 0.5 is the border: 4 of 10 samples on an axis, 7 of 15 diagonal
    while (split > 0 && !(at(split) == ca)) --split;
    while (split < n && at(split + 1) == ca) ++split;
    if (split < n && !(at(split + 1) == cb)) return -1;
    if (split > 0 && !(at(split) == ca)) return -1;
    return split;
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
            // A move between neighbouring cell centres (every step of a grid path) passes
            // through two cells: the samples up to `split` fall in a's, the rest in b's. Each
            // coordinate of the samples is monotone in s (t = s/n, then a correctly rounded
            // add and floor), so checking split and split + 1 proves it for all of them, and the
            // samples are visited as one by one, bit for bit, without computing each.
            if (const int split = grid_move_split(a, b, samples, at); split >= 0) {
                const Cell ca = at(0), cb = at(samples);
                for (int s = 1; s <= split; ++s) visit_cell(ca, step);
                for (int s = split + 1; s <= samples; ++s) visit_cell(cb, step);
                continue;
            }
            for (int s = 1; s <= samples; ++s) visit_cell(at(s), step);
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
