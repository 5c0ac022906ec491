// saco's defaults on maps and seeds that tuning never touched (bench/tuning/tuning_set.json):
// the median raw length over 10 seeds within 5% of the optimum on every problem. The maps: the
// peers' 51x31 map and the Dragon Age arena2 (bundled, never tuned on), and random maps made here
// from seeds no experiment used; run seeds 2001-2010.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "saco/io/map_io.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void expect_near_optimal(const Grid& g, const std::string& what, int problems,
                         std::uint64_t problem_seed) {
    const auto sampled = far_apart_problems(g, MotionModel{}, problems, problem_seed);
    ASSERT_EQ(static_cast<int>(sampled.size()), problems) << what;
    auto saco = make_planner("saco");
    for (const SampledProblem& sp : sampled) {
        const Problem p{g, sp.start, sp.goal};
        std::vector<double> ratio;
        for (std::uint64_t seed = 2001; seed <= 2010; ++seed) {
            PlanContext c;
            c.seed = seed;
            const PlanResult r = saco->plan(p, c);
            // A failed run counts as infinitely long: it is never dropped from the median.
            ratio.push_back(r.solved() ? compute_metrics(std::span<const Cell>(r.path)).length /
                                             sp.optimal_length
                                       : 1e300);
        }
        EXPECT_LE(median(ratio), 1.05)
            << what << " (" << sp.start.x << "," << sp.start.y << ") -> (" << sp.goal.x << ","
            << sp.goal.y << "), optimum " << sp.optimal_length;
    }
}

TEST(HeldOut, SacoWithinFivePercentOnBundledMapsNeverTuned) {
    for (const char* map : {"peers/pmp51x31.map", "movingai/arena2.map"})
        expect_near_optimal(read_map(test::map_path(map)).grid, map, 3, 77);
}

TEST(HeldOut, SacoWithinFivePercentOnNewRandomMaps) {
    for (std::uint64_t s = 9001; s <= 9004; ++s) {
        const Grid g = test::random_grid(64, 48, 0.2 + 0.03 * static_cast<double>(s - 9001), s);
        expect_near_optimal(g, "random map seed " + std::to_string(s), 2, s);
    }
}

}  // namespace
}  // namespace saco
