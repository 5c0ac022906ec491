// Exact shortest-path fields (Dial's buckets of width 1) against A*, their pruned and
// radius-limited forms, and the seeded far-apart problems built on them.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "saco/map/far_apart.hpp"
#include "saco/planners/registry.hpp"
#include "search/bucket_dijkstra.hpp"
#include "search/padded_grid.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

const MotionModel kMotions[] = {
    {Connectivity::Eight, CornerRule::NoCornerCutting},
    {Connectivity::Eight, CornerRule::AllowIfOneSideFree},
    {Connectivity::Eight, CornerRule::Allow},
    {Connectivity::Four, CornerRule::NoCornerCutting},
};

TEST(ShortestDistances, EqualAStarOnRandomMapsUnderEveryMotionModel) {
    auto astar = make_planner("astar");
    int compared = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const Grid g = test::random_grid(23, 17, 0.3, seed);
        for (const MotionModel& motion : kMotions) {
            const std::vector<double> d = shortest_distances(g, {0, 0}, motion);
            for (int y = 0; y < g.height(); y += 3) {
                for (int x = 0; x < g.width(); x += 2) {
                    const Cell c{x, y};
                    if (!g.is_free(c)) {
                        EXPECT_TRUE(std::isinf(d[static_cast<std::size_t>(y) * g.width() + x]));
                        continue;
                    }
                    const PlanResult r = astar->plan(Problem{g, {0, 0}, c, motion}, {});
                    const double got = d[static_cast<std::size_t>(y) * g.width() + x];
                    if (r.solved()) {
                        EXPECT_NEAR(got, r.cost, 1e-9) << seed << " " << c.x << "," << c.y;
                        ++compared;
                    } else {
                        EXPECT_TRUE(std::isinf(got)) << seed << " " << c.x << "," << c.y;
                    }
                }
            }
        }
    }
    EXPECT_GT(compared, 500);  // the maps are not all walls
}

TEST(ShortestDistances, BlockedSourceReachesNothing) {
    const Grid g = test::grid_from_rows({"#.", ".."});
    const auto d = shortest_distances(g, {0, 0}, {});
    for (const double v : d) EXPECT_TRUE(std::isinf(v));
}

// A padded grid with its move masks and direction offsets, as the planners search it.
struct Searchable {
    detail::PaddedGrid pg;
    std::vector<std::uint8_t> masks;
    std::array<std::int32_t, 8> off{};
    explicit Searchable(const Grid& g) {
        pg.assign(g);
        pg.compute_moves({}, masks);
        for (int d = 0; d < 8; ++d) off[static_cast<std::size_t>(d)] = pg.offset(d);
    }
    auto moves() const {
        return [this](std::int32_t u) { return masks[static_cast<std::size_t>(u)]; };
    }
};

// The corridor search: pruned by g + h <= L with the exact distance to the goal as h, it reaches
// exactly the cells with d_start + d_goal <= L, each with its exact label.
TEST(BucketDijkstra, PrunedSearchIsExactOnTheCorridor) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const Searchable sg(test::random_grid(31, 29, 0.25, seed));
        const auto& pg = sg.pg;
        const auto& masks = sg.masks;
        const auto& off = sg.off;
        const auto moves = sg.moves();
        detail::BucketDijkstra<double> search;
        std::vector<double> from_goal, from_start, full_start, pruned;
        const std::int32_t s = pg.index({0, 0}), t = pg.index({30, 28});
        search.run(from_goal, masks.size(), t, moves, off);
        if (std::isinf(from_goal[static_cast<std::size_t>(s)])) continue;
        search.run(full_start, masks.size(), s, moves, off);
        const double limit = from_goal[static_cast<std::size_t>(s)] * 1.1;
        search.run(pruned, masks.size(), s, moves, off, search.kRadiusNone, -1, 0.0,
                   [&](std::int32_t v, double label) {
                       return label + from_goal[static_cast<std::size_t>(v)] <= limit;
                   });
        for (std::size_t i = 0; i < masks.size(); ++i) {
            const bool inside = full_start[i] + from_goal[i] <= limit;
            if (inside) {
                EXPECT_DOUBLE_EQ(pruned[i], full_start[i]) << seed << " " << i;
            } else {
                EXPECT_TRUE(std::isinf(pruned[i])) << seed << " " << i;
            }
        }
    }
}

TEST(BucketDijkstra, RadiusFromTheTargetKeepsOnlySettledLabels) {
    const Searchable sg(Grid(40, 5));
    const auto& pg = sg.pg;
    detail::BucketDijkstra<float> search;
    std::vector<float> dist;
    // Target 10 cells away, slack 0.5: labels up to 15 are kept, farther ones are +inf.
    search.run(dist, sg.masks.size(), pg.index({0, 2}), sg.moves(), sg.off, search.kRadiusNone,
               pg.index({10, 2}), 0.5);
    EXPECT_FLOAT_EQ(dist[static_cast<std::size_t>(pg.index({10, 2}))], 10.0f);
    EXPECT_FLOAT_EQ(dist[static_cast<std::size_t>(pg.index({15, 2}))], 15.0f);
    EXPECT_TRUE(std::isinf(dist[static_cast<std::size_t>(pg.index({17, 2}))]));
    EXPECT_TRUE(std::isinf(dist[static_cast<std::size_t>(pg.index({39, 2}))]));
}

// A search that stops early leaves cells listed twice in the buckets it did not reach (a label
// and its improvement); all of them must end +inf, without converting +inf to an integer
// (UBSan in the sanitizer pass; found by fuzz_plan).
TEST(BucketDijkstra, EarlyStopLeavesEveryUnsettledCellInfinite) {
    const Searchable sg(Grid(30, 30));
    detail::BucketDijkstra<float> search;
    std::vector<float> dist;
    search.run(dist, sg.masks.size(), sg.pg.index({0, 0}), sg.moves(), sg.off, search.kRadiusNone,
               sg.pg.index({1, 1}), 0.0);
    int finite = 0;
    for (int y = 0; y < 30; ++y) {
        for (int x = 0; x < 30; ++x) {
            const float d = dist[static_cast<std::size_t>(sg.pg.index({x, y}))];
            if (std::isfinite(d)) {
                EXPECT_LT(d, 2.0f) << x << "," << y;  // settled in buckets 0 and 1 only
                ++finite;
            }
        }
    }
    EXPECT_EQ(finite, 4);  // (0,0), (1,0), (0,1), (1,1)
}

TEST(FarApart, SeededProblemsAreFarApartWithExactOptima) {
    const Grid g = test::random_grid(60, 40, 0.25, 5);
    const auto a = far_apart_problems(g, {}, 6, 42);
    const auto b = far_apart_problems(g, {}, 6, 42);
    const auto c = far_apart_problems(g, {}, 6, 43);
    ASSERT_EQ(a.size(), 6u);
    bool differ = false;
    auto astar = make_planner("astar");
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].start, b[i].start);
        EXPECT_EQ(a[i].goal, b[i].goal);
        differ = differ || !(a[i].start == c[i].start) || !(a[i].goal == c[i].goal);
        const PlanResult r = astar->plan(Problem{g, a[i].start, a[i].goal}, {});
        ASSERT_TRUE(r.solved());
        EXPECT_NEAR(r.cost, a[i].optimal_length, 1e-9);
        // At least 0.7 of the largest distance from the start.
        const auto d = shortest_distances(g, a[i].start, {});
        double top = 0.0;
        for (const double v : d) {
            if (std::isfinite(v)) top = std::max(top, v);
        }
        EXPECT_GE(a[i].optimal_length, 0.7 * top - 1e-9);
    }
    EXPECT_TRUE(differ);  // another seed, other problems
}

TEST(FarApart, NothingToSampleOnAMapWithoutTwoConnectedCells) {
    EXPECT_TRUE(far_apart_problems(test::grid_from_rows({".#", "#."}), {}, 3, 1).empty());
    EXPECT_TRUE(far_apart_problems(test::grid_from_rows({"##"}), {}, 3, 1).empty());
}

}  // namespace
}  // namespace saco
