// prune_path against its first form, kept here as the oracle: a walk (segment_is_free) for every
// candidate shortcut. The pruning that refuses candidates crossing a wall cell found before must
// give the same waypoints, bit for bit, on random maps (every corner rule, turn limits, kept
// clearances) and on the bundled maps. Its integer parts are checked against their oracles too:
// the walk between centres against segment_is_free, the wall test against the first form's
// cell test.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <tuple>

#include "saco/core/rng.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/map/inflation.hpp"
#include "saco/map/segment_clearance.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/smoothing/smoothing.hpp"
#include "smoothing/centre_walk.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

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

/// prune_path as it was: every candidate walked.
std::vector<Point> oracle_prune(const Problem& problem, std::span<const Cell> path,
                                const KeepClearance& keep) {
    std::vector<Point> raw = to_points(path);
    const std::size_t n = raw.size();
    if (n <= 2) return raw;
    const double limit = problem.constraints.max_turn_deg;
    const bool constrained = !(limit >= 180.0);
    std::vector<double> allowed(n, 180.0);
    if (constrained) {
        for (std::size_t i = 1; i + 1 < n; ++i) {
            allowed[i] = std::max(limit, turn_angle_deg(raw[i - 1], raw[i], raw[i + 1])) + 1e-9;
        }
    }
    std::vector<Point> kept{raw[0]};
    std::size_t k = 0;
    std::size_t prev = n;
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
            if (segment_is_free(problem.grid, raw[k], raw[j], problem.motion) &&
                (!keep.active() ||
                 segment_keeps_clearance(*keep.obstacles, raw[k], raw[j], keep.radius)))
                break;
        }
        kept.push_back(raw[j]);
        prev = k;
        k = j;
    }
    std::vector<Point> pruned = compress(std::move(kept));
    std::vector<Point> base = compress(std::move(raw));
    if (inflections(pruned) > inflections(base)) return base;
    return pruned;
}

void expect_same(const Problem& problem, std::span<const Cell> path, const KeepClearance& keep,
                 const std::string& what) {
    const std::vector<Point> want = oracle_prune(problem, path, keep);
    const std::vector<Point> got = prune_path(problem, path, keep);
    ASSERT_EQ(got.size(), want.size()) << what;
    for (std::size_t i = 0; i < got.size(); ++i) {
        ASSERT_EQ(got[i].x, want[i].x) << what << " waypoint " << i;
        ASSERT_EQ(got[i].y, want[i].y) << what << " waypoint " << i;
    }
}

TEST(PruneOracle, RandomMapsEveryCornerRuleAndTurnLimit) {
    auto astar = make_planner("astar");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 600; ++seed) {
        Rng rng(seed);
        const int w = 10 + static_cast<int>(rng.below(60));
        const int h = 10 + static_cast<int>(rng.below(60));
        const double density = 0.05 + 0.3 * rng.uniform01();
        const Grid read = test::random_grid(w, h, density, seed);
        MotionModel motion;
        motion.corner = static_cast<CornerRule>(seed % 3);
        if (seed % 7 == 0) motion.connectivity = Connectivity::Four;
        Constraints limits;
        if (seed % 4 == 1) limits.max_turn_deg = seed % 8 == 1 ? 45.0 : 90.0;
        const Problem problem{read, {0, 0}, {w - 1, h - 1}, motion, limits};
        const PlanResult r = astar->plan(problem, {});
        // Any path of steps (the planner's, or a walk of random steps) is pruned the same way.
        std::vector<Cell> path = r.path;
        if (!r.solved()) {
            Cell c{0, 0};
            path = {c};
            for (int s = 0; s < 80; ++s) {
                const int dir = static_cast<int>(rng.below(8));
                const Cell next = step(c, dir);
                if (!read.in_bounds(next)) continue;
                path.push_back(c = next);
            }
        } else {
            ++solved;
        }
        const std::string what = "seed " + std::to_string(seed);
        expect_same(problem, path, {}, what);
        expect_same(problem, path, {&read, 0.3 + 0.1 * static_cast<double>(seed % 10)},
                    what + " keeping a clearance");
    }
    EXPECT_GT(solved, 200);
}

TEST(PruneOracle, BundledMaps) {
    auto astar = make_planner("astar");
    for (const char* file :
         {"synthetic/office.yaml", "movingai/arena2.map", "movingai/den312d.map",
          "movingai/maze512-1-0.map", "movingai/random512-20-0.map", "ros/depot.yaml"}) {
        const Grid read = read_map(test::map_path(file)).grid;
        const Grid grid = inflate(read, 1.0, InflationRule::Centre);
        for (const Grid* g : {&read, &grid}) {
            for (const SampledProblem& q : far_apart_problems(*g, {}, 3, 26)) {
                const Problem problem{*g, q.start, q.goal};
                const PlanResult r = astar->plan(problem, {});
                ASSERT_TRUE(r.solved()) << file;
                const std::string what = std::string(file) + " " + to_string(q.start);
                expect_same(problem, r.path, {}, what);
                if (g == &grid) expect_same(problem, r.path, {&read, 1.0}, what + " keeping 1");
            }
        }
    }
}

/// The first form's wall test: the closed segment p-q meets the open square of cell c
/// (Liang-Barsky in doubled coordinates).
bool oracle_crosses_cell(Cell p, Cell q, Cell c) {
    const long long px = 2LL * p.x, py = 2LL * p.y;
    const long long dx = 2LL * (q.x - p.x), dy = 2LL * (q.y - p.y);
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
        Frac a{centre - 1 - o, d}, b{centre + 1 - o, d};
        if (d < 0) {
            a = {o - (centre + 1), -d};
            b = {o - (centre - 1), -d};
        }
        if (!less(a, lo)) lo = a;
        if (!less(hi, b)) hi = b;
    }
    return less(lo, hi);
}

bool oracle_crosses_block(Cell p, Cell q, const detail::CellBlock& b) {
    for (std::int32_t y = b.lo.y; y <= b.hi.y; ++y)
        for (std::int32_t x = b.lo.x; x <= b.hi.x; ++x)
            if (oracle_crosses_cell(p, q, {x, y})) return true;
    return false;
}

TEST(PruneOracle, WallTestEqualsTheCellTestAndItsMarginHolds) {
    Rng rng(2626);
    const auto coord = [&rng](int span) {
        return static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(span))) - span / 2;
    };
    int crossed = 0, moved = 0;
    for (int i = 0; i < 200000; ++i) {
        const int span = i % 3 == 0 ? 8 : 40;
        const Cell p{coord(span), coord(span)}, q{coord(span), coord(span)};
        detail::CellBlock b{{coord(span), coord(span)}, {}};
        // A cell, a run along a row or a column, or a rectangle.
        const int kind = i % 4;
        b.hi = {b.lo.x + (kind == 1 || kind == 3 ? static_cast<std::int32_t>(rng.below(6)) : 0),
                b.lo.y + (kind == 2 || kind == 3 ? static_cast<std::int32_t>(rng.below(6)) : 0)};
        const detail::DoubledBlock d = detail::doubled(b);
        const bool want = oracle_crosses_block(p, q, b);
        std::int64_t more = -1;
        ASSERT_EQ(detail::crosses_block(p, q, d, &more), want)
            << to_string(p) << "-" << to_string(q) << " block " << to_string(b.lo) << ".."
            << to_string(b.hi);
        ASSERT_EQ(detail::crosses_block(p, q, d), want);
        if (!want) continue;
        ++crossed;
        ASSERT_GE(more, 0);
        // Every end reached by that many king's moves still crosses.
        Cell r = q;
        for (std::int64_t s = 0; s < std::min<std::int64_t>(more, 60); ++s) {
            r = {r.x + static_cast<std::int32_t>(rng.below(3)) - 1,
                 r.y + static_cast<std::int32_t>(rng.below(3)) - 1};
            ASSERT_TRUE(oracle_crosses_block(p, r, b))
                << to_string(p) << "-" << to_string(q) << " moved to " << to_string(r) << " after "
                << s + 1 << " of " << more;
            ++moved;
        }
    }
    EXPECT_GT(crossed, 10000);
    EXPECT_GT(moved, 10000);
}

TEST(PruneOracle, CentreWalkEqualsSegmentIsFree) {
    int blocked_walks = 0;
    for (std::uint64_t seed = 1; seed <= 300; ++seed) {
        Rng rng(seed);
        const int w = 1 + static_cast<int>(rng.below(40));
        const int h = 1 + static_cast<int>(rng.below(40));
        const Grid g = test::random_grid(w, h, 0.05 + 0.5 * rng.uniform01(), seed);
        MotionModel motion;
        motion.corner = static_cast<CornerRule>(seed % 3);
        if (seed % 5 == 0) motion.connectivity = Connectivity::Four;
        for (int i = 0; i < 400; ++i) {
            const Cell a{static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(w))),
                         static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(h)))};
            Cell b{static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(w))),
                   static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(h)))};
            if (i % 4 == 0) {  // through grid corners: a diagonal of equal steps
                const std::int32_t k =
                    std::min(w, h) > 1 ? static_cast<std::int32_t>(
                                             rng.below(static_cast<std::uint64_t>(std::min(w, h))))
                                       : 0;
                b = {std::min(a.x + k, w - 1), std::min(a.y + k, h - 1)};
            }
            Cell blocked{-1, -1};
            const bool got = detail::centre_walk_is_free(g, a, b, motion, &blocked);
            ASSERT_EQ(got, segment_is_free(g, centre(a), centre(b), motion))
                << "seed " << seed << " " << to_string(a) << "-" << to_string(b);
            if (!got && blocked.x >= 0) {
                ++blocked_walks;
                ASSERT_TRUE(g.is_blocked(blocked));
                ASSERT_TRUE(oracle_crosses_cell(a, b, blocked));
            }
        }
    }
    EXPECT_GT(blocked_walks, 10000);
}

TEST(PruneOracle, PathsWithJumps) {
    // Cells that are not a king's move apart: no candidate is refused for a neighbour's margin.
    for (std::uint64_t seed = 1; seed <= 200; ++seed) {
        Rng rng(seed);
        const int w = 10 + static_cast<int>(rng.below(40));
        const int h = 10 + static_cast<int>(rng.below(40));
        const Grid g = test::random_grid(w, h, 0.05 + 0.3 * rng.uniform01(), seed);
        std::vector<Cell> path;
        for (int s = 0; s < 60; ++s)
            path.push_back({static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(w))),
                            static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(h)))});
        const Problem problem{g, path.front(), path.back()};
        expect_same(problem, path, {}, "seed " + std::to_string(seed));
    }
}

}  // namespace
}  // namespace saco
