// prune_path against its first form, kept here as the oracle: a walk (segment_is_free) for every
// candidate shortcut. The pruning that refuses candidates crossing a wall cell found before must
// give the same waypoints, bit for bit, on random maps (every corner rule, turn limits, kept
// clearances) and on the bundled maps.

#include <gtest/gtest.h>

#include <string>

#include "saco/core/rng.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/map/inflation.hpp"
#include "saco/map/segment_clearance.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/smoothing/smoothing.hpp"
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

}  // namespace
}  // namespace saco
