// Random-map properties of the deterministic planners.

#include <gtest/gtest.h>

#include "saco/core/rng.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

struct Case {
    Connectivity conn;
    CornerRule corner;
};

class SearchProperties : public ::testing::TestWithParam<Case> {};

TEST_P(SearchProperties, AStarFamilyAgreesWithDijkstraAndPathsAreValid) {
    auto dijkstra = make_planner("dijkstra");
    auto astar = make_planner("astar");
    auto euclid = make_planner("astar-euclidean");
    auto cheb = make_planner("astar-chebyshev");
    auto manhattan = make_planner("astar-manhattan");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 150; ++seed) {
        const int w = 8 + static_cast<int>(seed % 40);
        const int h = 8 + static_cast<int>((seed * 7) % 30);
        const Grid g = test::random_grid(w, h, 0.1 + 0.3 * static_cast<double>(seed % 5) / 4, seed);
        const Problem p{g, {0, 0}, {w - 1, h - 1}, MotionModel{GetParam().conn, GetParam().corner}};
        const auto ref = dijkstra->plan(p, {});
        for (Planner* planner : {astar.get(), euclid.get(), cheb.get(), manhattan.get()}) {
            const auto r = planner->plan(p, {});
            ASSERT_EQ(r.status, ref.status) << planner->name() << " seed " << seed;
            if (!r.solved()) continue;
            const auto check = check_path(p, r.path);
            ASSERT_TRUE(check.ok) << planner->name() << " seed " << seed << ": " << check.problem;
            const double len = compute_metrics(std::span<const Cell>(r.path)).length;
            EXPECT_NEAR(len, r.cost, 1e-9);
            if (planner == manhattan.get()) {
                EXPECT_GE(len, ref.cost - 1e-9);  // inadmissible: never shorter than optimal
            } else {
                EXPECT_NEAR(len, ref.cost, 1e-9) << planner->name() << " seed " << seed;
            }
        }
        if (ref.solved()) {
            ++solved;
            EXPECT_TRUE(check_path(p, ref.path).ok);
        } else {
            EXPECT_EQ(ref.status, PlanStatus::NoPath);
        }
    }
    EXPECT_GT(solved, 50);  // the property is exercised on many solvable maps
}

// Jump point search prunes by rules that depend on the corner rule: on random maps of every
// density, from random starts to random goals, it must find exactly Dijkstra's length (and say
// NoPath exactly when Dijkstra does), with a valid grid walk.
TEST_P(SearchProperties, JumpPointSearchAgreesWithDijkstra) {
    auto dijkstra = make_planner("dijkstra");
    auto jps = make_planner("jps");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 1500; ++seed) {
        const int w = 5 + static_cast<int>(seed % 37);
        const int h = 5 + static_cast<int>((seed * 11) % 29);
        const Grid g =
            test::random_grid(w, h, 0.05 + 0.4 * static_cast<double>(seed % 9) / 8, seed);
        const auto pick = [&](std::uint64_t k) {
            const std::uint64_t r = mix64(seed * 1000 + k);
            return Cell{static_cast<std::int32_t>(r % static_cast<std::uint64_t>(w)),
                        static_cast<std::int32_t>((r >> 32) % static_cast<std::uint64_t>(h))};
        };
        for (std::uint64_t k = 0; k < 4; ++k) {
            const Cell s = k == 0 ? Cell{0, 0} : pick(2 * k);
            const Cell t = k == 0 ? Cell{w - 1, h - 1} : pick(2 * k + 1);
            if (!g.is_free(s) || !g.is_free(t)) continue;
            const Problem p{g, s, t, MotionModel{GetParam().conn, GetParam().corner}};
            const auto ref = dijkstra->plan(p, {});
            const auto r = jps->plan(p, {});
            ASSERT_EQ(r.status, ref.status) << "seed " << seed << " problem " << k;
            if (!r.solved()) continue;
            const auto check = check_path(p, r.path);
            ASSERT_TRUE(check.ok) << "seed " << seed << " problem " << k << ": " << check.problem;
            const double len = compute_metrics(std::span<const Cell>(r.path)).length;
            ASSERT_NEAR(len, ref.cost, 1e-9) << "seed " << seed << " problem " << k;
            EXPECT_NEAR(r.cost, ref.cost, 1e-9);
            ++solved;
        }
    }
    EXPECT_GT(solved, 1000);
}

// Long straight runs across word boundaries (jps scans 64 cells a word): wide, sparse maps.
TEST_P(SearchProperties, JumpPointSearchAgreesWithDijkstraOnWideSparseMaps) {
    auto dijkstra = make_planner("dijkstra");
    auto jps = make_planner("jps");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
        const int w = 120 + static_cast<int>(seed % 80);
        const int h = 60 + static_cast<int>((seed * 7) % 90);
        const Grid g =
            test::random_grid(w, h, 0.01 + 0.07 * static_cast<double>(seed % 4) / 3, seed);
        for (std::uint64_t k = 0; k < 6; ++k) {
            const std::uint64_t r = mix64(seed * 7919 + k);
            const Cell s{static_cast<std::int32_t>(r % 97),
                         static_cast<std::int32_t>((r >> 20) % h)};
            const Cell t{w - 1 - static_cast<std::int32_t>((r >> 40) % 97),
                         static_cast<std::int32_t>((r >> 8) % h)};
            if (!g.is_free(s) || !g.is_free(t)) continue;
            const Problem p{g, k % 2 ? t : s, k % 2 ? s : t,
                            MotionModel{GetParam().conn, GetParam().corner}};
            const auto ref = dijkstra->plan(p, {});
            const auto r2 = jps->plan(p, {});
            ASSERT_EQ(r2.status, ref.status) << "seed " << seed << " problem " << k;
            if (!r2.solved()) continue;
            ASSERT_TRUE(check_path(p, r2.path).ok) << "seed " << seed;
            ASSERT_NEAR(compute_metrics(std::span<const Cell>(r2.path)).length, ref.cost, 1e-9)
                << "seed " << seed << " problem " << k;
            ++solved;
        }
    }
    EXPECT_GT(solved, 400);
}

// Long vertical runs across word boundaries (jps scans columns 64 cells a word, transposed from
// the rows in 64 x 64 blocks): tall, sparse maps, start and goal at opposite ends.
TEST_P(SearchProperties, JumpPointSearchAgreesWithDijkstraOnTallSparseMaps) {
    auto dijkstra = make_planner("dijkstra");
    auto jps = make_planner("jps");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 120; ++seed) {
        const int w = 60 + static_cast<int>((seed * 7) % 90);
        const int h = 120 + static_cast<int>(seed % 80);
        const Grid g =
            test::random_grid(w, h, 0.01 + 0.07 * static_cast<double>(seed % 4) / 3, seed);
        for (std::uint64_t k = 0; k < 6; ++k) {
            const std::uint64_t r = mix64(seed * 6007 + k);
            const Cell s{static_cast<std::int32_t>((r >> 20) % w),
                         static_cast<std::int32_t>(r % 97)};
            const Cell t{static_cast<std::int32_t>((r >> 8) % w),
                         h - 1 - static_cast<std::int32_t>((r >> 40) % 97)};
            if (!g.is_free(s) || !g.is_free(t)) continue;
            const Problem p{g, k % 2 ? t : s, k % 2 ? s : t,
                            MotionModel{GetParam().conn, GetParam().corner}};
            const auto ref = dijkstra->plan(p, {});
            const auto r2 = jps->plan(p, {});
            ASSERT_EQ(r2.status, ref.status) << "seed " << seed << " problem " << k;
            if (!r2.solved()) continue;
            ASSERT_TRUE(check_path(p, r2.path).ok) << "seed " << seed;
            ASSERT_NEAR(compute_metrics(std::span<const Cell>(r2.path)).length, ref.cost, 1e-9)
                << "seed " << seed << " problem " << k;
            ++solved;
        }
    }
    EXPECT_GT(solved, 400);
}

TEST_P(SearchProperties, TurnAStarIsNeverWorseOnItsObjective) {
    auto astar = make_planner("astar");
    for (const TurnCostWeights w :
         {TurnCostWeights{1.0, 0.0}, TurnCostWeights{0.3, 0.5}, TurnCostWeights{0.0, 0.0}}) {
        TurnAStar turn(w);
        for (std::uint64_t seed = 1; seed <= 60; ++seed) {
            const int n = 10 + static_cast<int>(seed % 20);
            const Grid g = test::random_grid(n, n, 0.25, seed * 31);
            const Problem p{
                g, {0, 0}, {n - 1, n - 1}, MotionModel{GetParam().conn, GetParam().corner}};
            const auto ra = astar->plan(p, {});
            const auto rt = turn.plan(p, {});
            ASSERT_EQ(ra.solved(), rt.solved()) << "seed " << seed;
            if (!ra.solved()) continue;
            ASSERT_TRUE(check_path(p, rt.path).ok) << check_path(p, rt.path).problem;
            EXPECT_NEAR(turn_objective(rt.path, w), rt.cost, 1e-9);
            EXPECT_LE(rt.cost, turn_objective(ra.path, w) + 1e-9) << "seed " << seed;
            if (w.w_turn == 0.0 && w.w_count == 0.0) {
                EXPECT_NEAR(rt.cost, ra.cost, 1e-9);
            }
        }
    }
}

// An independent reference for Eq. 5: breadth-first search over (cell, heading of the last move)
// states, true when some walk from start to goal turns at most max_turn_deg at every vertex.
bool turn_limited_path_exists(const Problem& p) {
    const Grid& g = p.grid;
    const auto index = [&](Cell c, int heading) {  // heading 8 = no move yet
        return (static_cast<std::size_t>(c.y) * static_cast<std::size_t>(g.width()) +
                static_cast<std::size_t>(c.x)) *
                   9 +
               static_cast<std::size_t>(heading);
    };
    std::vector<char> seen(static_cast<std::size_t>(g.width()) * g.height() * 9, 0);
    std::vector<std::pair<Cell, int>> queue{{p.start, 8}};
    seen[index(p.start, 8)] = 1;
    for (std::size_t i = 0; i < queue.size(); ++i) {
        const auto [c, h] = queue[i];
        if (c == p.goal) return true;
        for (int d = 0; d < kNumDirections; ++d) {
            if (!p.motion.can_step(g, c, d)) continue;
            if (h != 8 && turn_units(h, d) * 45.0 > p.constraints.max_turn_deg + 1e-9) continue;
            const Cell n = step(c, d);
            if (seen[index(n, d)]) continue;
            seen[index(n, d)] = 1;
            queue.emplace_back(n, d);
        }
    }
    return false;
}

TEST_P(SearchProperties, TurnAStarHonoursMaxTurn) {
    TurnAStar turn({1.0, 0.0});
    int solved = 0, unsolved = 0;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        const Grid g = test::random_grid(20, 20, 0.2, seed * 13);
        for (double max_turn : {45.0, 90.0}) {
            Problem p{g, {0, 0}, {19, 19}, MotionModel{GetParam().conn, GetParam().corner}};
            p.constraints.max_turn_deg = max_turn;
            const bool exists = turn_limited_path_exists(p);
            const auto r = turn.plan(p, {});
            // turn-astar is exact under a turn limit: a path exactly when one exists.
            ASSERT_EQ(r.solved(), exists)
                << "seed " << seed << " max_turn " << max_turn << ": " << to_string(r.status);
            if (!exists) {
                EXPECT_EQ(r.status, PlanStatus::NoPath) << "seed " << seed;
                ++unsolved;
                continue;
            }
            ++solved;
            EXPECT_TRUE(check_path(p, r.path).ok) << check_path(p, r.path).problem;
            EXPECT_LE(compute_metrics(std::span<const Cell>(r.path)).max_turn_deg, max_turn + 1e-9);
        }
    }
    // Both outcomes occur, so both branches are checked (4-connected, 45 degrees: no turn at
    // all is allowed, only straight lines).
    EXPECT_GT(solved, 20);
    RecordProperty("unsolved", unsolved);
}

INSTANTIATE_TEST_SUITE_P(Motion, SearchProperties,
                         ::testing::Values(Case{Connectivity::Eight, CornerRule::NoCornerCutting},
                                           Case{Connectivity::Eight,
                                                CornerRule::AllowIfOneSideFree},
                                           Case{Connectivity::Eight, CornerRule::Allow},
                                           Case{Connectivity::Four, CornerRule::NoCornerCutting}),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                             const Case& c = param_info.param;
                             return std::string(c.conn == Connectivity::Four ? "four_" : "eight_") +
                                    std::string(c.corner == CornerRule::NoCornerCutting
                                                    ? "no_corner_cutting"
                                                : c.corner == CornerRule::Allow ? "allow"
                                                                                : "one_side");
                         });

}  // namespace
}  // namespace saco
