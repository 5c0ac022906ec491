// Random-map properties of jps on a warm map (PlanContext::warm): its jumps come from a table of
// pre-computed jump distances, and it must find what the cold search finds.

#include <gtest/gtest.h>

#include "saco/core/rng.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

class WarmJps : public ::testing::TestWithParam<CornerRule> {};

PlanContext warm_context() {
    PlanContext c;
    c.warm = true;
    return c;
}

// Many queries on each map with one warm planner object (the table built once per map): the
// same status, path and expansions as a cold search, and Dijkstra's length.
void check_many_queries(CornerRule corner, std::uint64_t seeds, int min_w, int span_w, int min_h,
                        int span_h, double min_density, double span_density, int min_solved) {
    auto dijkstra = make_planner("dijkstra");
    auto cold = make_planner("jps");
    auto warm = make_planner("jps");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
        const int w = min_w + static_cast<int>(seed % static_cast<std::uint64_t>(span_w));
        const int h = min_h + static_cast<int>((seed * 11) % static_cast<std::uint64_t>(span_h));
        const Grid g = test::random_grid(
            w, h, min_density + span_density * static_cast<double>(seed % 9) / 8, seed);
        const auto pick = [&](std::uint64_t k) {
            const std::uint64_t r = mix64(seed * 1000 + k);
            return Cell{static_cast<std::int32_t>(r % static_cast<std::uint64_t>(w)),
                        static_cast<std::int32_t>((r >> 32) % static_cast<std::uint64_t>(h))};
        };
        bool built = false;
        for (std::uint64_t k = 0; k < 8; ++k) {
            const Cell s = k == 0 ? Cell{0, 0} : pick(2 * k);
            // Goals on the start's row, column and diagonals too: the table's jumps stop there.
            Cell t = k == 0 ? Cell{w - 1, h - 1} : pick(2 * k + 1);
            if (k == 1) t.y = s.y;
            if (k == 2) t.x = s.x;
            if (k == 3) {
                const int d = std::min(w - 1 - s.x, h - 1 - s.y);
                t = {s.x + d, s.y + d};
            }
            if (!g.is_free(s) || !g.is_free(t)) continue;
            const Problem p{g, s, t, MotionModel{Connectivity::Eight, corner}};
            const auto ref = dijkstra->plan(p, {});
            const auto rc = cold->plan(p, {});
            const auto rw = warm->plan(p, warm_context());
            ASSERT_EQ(rw.status, ref.status) << "seed " << seed << " problem " << k;
            ASSERT_EQ(rw.path, rc.path) << "seed " << seed << " problem " << k;
            EXPECT_EQ(rw.stats.expansions, rc.stats.expansions) << "seed " << seed;
            EXPECT_EQ(rw.stats.generated, rc.stats.generated) << "seed " << seed;
            // Built on the map's first query, reused by the others.
            EXPECT_EQ(rw.stats.precompute_bytes > 0, !built) << "seed " << seed;
            built = true;
            EXPECT_EQ(rc.stats.precompute_bytes, 0u);
            if (!rw.solved()) continue;
            ASSERT_TRUE(check_path(p, rw.path).ok) << "seed " << seed << " problem " << k;
            ASSERT_NEAR(compute_metrics(std::span<const Cell>(rw.path)).length, ref.cost, 1e-9)
                << "seed " << seed << " problem " << k;
            EXPECT_NEAR(rw.cost, ref.cost, 1e-9);
            ++solved;
        }
    }
    EXPECT_GT(solved, min_solved);
}

TEST_P(WarmJps, AgreesWithColdJpsAndDijkstra) {
    check_many_queries(GetParam(), 1200, 5, 37, 5, 29, 0.05, 0.4, 3000);
}

// Long jumps (and so the table's long entries) on wide, sparse maps.
TEST_P(WarmJps, AgreesWithColdJpsAndDijkstraOnWideSparseMaps) {
    check_many_queries(GetParam(), 80, 120, 80, 60, 90, 0.01, 0.07, 400);
}

INSTANTIATE_TEST_SUITE_P(CornerRules, WarmJps,
                         ::testing::Values(CornerRule::NoCornerCutting,
                                           CornerRule::AllowIfOneSideFree, CornerRule::Allow),
                         [](const ::testing::TestParamInfo<CornerRule>& rule) {
                             switch (rule.param) {
                                 case CornerRule::NoCornerCutting:
                                     return std::string("NoCornerCutting");
                                 case CornerRule::AllowIfOneSideFree:
                                     return std::string("AllowIfOneSideFree");
                                 case CornerRule::Allow:
                                     return std::string("Allow");
                             }
                             return std::string("unknown");
                         });

}  // namespace
}  // namespace saco
