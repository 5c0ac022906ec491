// saco-paper and the parts of the paper's procedure it adds to the engine (initial path, local
// update, per-iteration straightening), the engine-feature switch, Eq. 24's readings, and the
// symmetry of the ants' choices (greedy ties broken at random).

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "saco/core/params.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using aco::Colony;
using aco::ColonyConfig;

ParamValues resolved(const std::string& planner, const ParamOverrides& o = {}) {
    const PlannerInfo& info = find_planner(planner);
    return resolve_params(info.name, info.params, o);
}

bool is_walk(const Grid& g, const std::vector<Cell>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (g.is_blocked(p[i])) return false;
        if (i > 0 && direction_between(p[i - 1], p[i]) < 0) return false;
    }
    return true;
}

TEST(SacoPaper, IsRegisteredWithThePapersProcedure) {
    const ColonyConfig c = aco::saco_config(resolved("saco-paper"));
    EXPECT_EQ(c.ants, 40);
    EXPECT_EQ(c.iterations, 60);
    EXPECT_EQ(c.alpha, 2);
    EXPECT_EQ(c.beta, 7);
    EXPECT_EQ(c.rho, 0.5);
    EXPECT_EQ(c.q, 1);
    EXPECT_EQ(c.epsilon, 2);
    EXPECT_EQ(c.gamma, 3);
    EXPECT_EQ(c.q0, 0.0);
    EXPECT_EQ(c.rule, aco::PheromoneRule::Adjusted);
    EXPECT_EQ(c.depositors, aco::Depositors::AllSuccessful);
    EXPECT_EQ(c.fitness, aco::FitnessRule::Normalised);
    EXPECT_EQ(c.goal_distance, aco::GoalDistance::Euclidean);
    EXPECT_EQ(c.goal_form, aco::GoalForm::Absolute);
    EXPECT_TRUE(c.pocket_rule);
    EXPECT_FALSE(c.backtrack);
    EXPECT_FALSE(c.prune_dead_ends);
    EXPECT_LT(c.corridor, 0);
    EXPECT_GT(c.local_xi, 0);
    EXPECT_TRUE(c.initial_path);
    EXPECT_TRUE(c.iteration_smoothing);
    EXPECT_EQ(c.stagnation, 0);
    // saco is the engineered default, and says so.
    const ColonyConfig s = aco::saco_config(resolved("saco"));
    EXPECT_EQ(s.rule, aco::PheromoneRule::Classic);
    EXPECT_TRUE(s.backtrack);
    EXPECT_NE(find_planner("saco").summary.find("not the paper's"), std::string::npos);
}

TEST(EngineSwitch, TurnsTheFeatureSetOnAndOffAndGivenKeysWin) {
    for (const char* planner : {"aco", "iaco", "saco-paper"}) {
        const ColonyConfig off = aco::saco_config(resolved("saco-paper"));
        EXPECT_FALSE(off.backtrack);
        const ParamValues on = resolved(planner, {{"engine", "1"}});
        EXPECT_EQ(on.real("backtrack"), 1) << planner;
        EXPECT_EQ(on.real("prune"), 1) << planner;
        EXPECT_EQ(on.choice("goal"), "field") << planner;
        EXPECT_EQ(on.choice("goal_form"), "detour") << planner;
        EXPECT_EQ(on.real("corridor"), 0.05) << planner;
        // Order does not matter; a key given beside the switch keeps its value.
        const ParamValues mixed = resolved(planner, {{"backtrack", "0"}, {"engine", "1"}});
        EXPECT_EQ(mixed.real("backtrack"), 0) << planner;
        EXPECT_EQ(mixed.real("prune"), 1) << planner;
    }
    // aco and iaco get a goal term to be guided by.
    EXPECT_EQ(resolved("aco", {{"engine", "1"}}).real("lambda"), 12);
    EXPECT_EQ(resolved("iaco", {{"engine", "1"}}).real("omega2"), 12);
    EXPECT_EQ(resolved("iaco").real("omega2"), 0);
    // saco has them on by default; engine=0 is the paper's procedure on saco's parameters.
    const ParamValues s = resolved("saco", {{"engine", "0"}});
    EXPECT_EQ(s.real("backtrack"), 0);
    EXPECT_EQ(s.choice("goal"), "euclid");
    EXPECT_EQ(s.real("corridor"), -1);
    EXPECT_EQ(resolved("saco").real("engine"), 1);
}

TEST(Eq24, PrintedFormFavoursTurnsBelowOneOverCandidatesPlusOne) {
    // zeta = 0.2: a turn outweighs going straight for L_j <= 3 (zeta < 1 / (L_j + 1)).
    for (int n = 1; n <= 8; ++n) {
        const double straight = aco::phi_safety(true, n, 1.0, 0.2);
        const double turn = aco::phi_safety(false, n, 1.0, 0.2);
        EXPECT_EQ(turn > straight, n <= 3) << n;
        EXPECT_LE(aco::phi_safety(false, n, 1.0, 0.2, true), straight) << n;
    }
    // The reading reaches the ants: coming from the west under a 45-degree turn limit a cell has
    // 3 candidates (E, NE, SE); with zeta = 0.2 and every other term neutral, printed Eq. 24
    // makes each turn heavier than going straight, straight-max does not.
    const Grid open = test::grid_from_rows({".....", ".....", "....."});
    for (const char* phi : {"printed", "straight-max"}) {
        const ColonyConfig c = aco::saco_config(resolved(
            "saco-paper",
            {{"zeta", "0.2"}, {"phi", phi}, {"gamma", "0"}, {"beta", "0"}, {"pocket", "0"}}));
        Colony colony(c);
        Problem p{open, {0, 1}, {4, 1}};
        p.constraints.max_turn_deg = 45.0;
        colony.prepare(p);
        const auto w = colony.transition_weights({2, 1}, 0);  // previous move E
        ASSERT_GT(w[0], 0.0);
        ASSERT_GT(w[7], 0.0);
        if (std::string(phi) == "printed") {
            EXPECT_GT(w[7], w[0]);  // NE over straight on
            EXPECT_GT(w[1], w[0]);  // SE
        } else {
            EXPECT_GE(w[0], w[7]);
            EXPECT_GE(w[0], w[1]);
        }
    }
}

TEST(Straighten, ShortensAndNeverBreaksTheWalk) {
    const Grid g = test::grid_from_rows({
        "........",
        "........",
        "...##...",
        "........",
    });
    ColonyConfig c = aco::saco_config(resolved("saco-paper"));
    Colony colony(c);
    const Problem p{g, {0, 0}, {7, 3}};
    colony.prepare(p);
    // A staircase with detours: (0,0) E E S E S ... to (7,3).
    const std::vector<Cell> zigzag = {{0, 0}, {1, 0}, {2, 0}, {2, 1}, {3, 1}, {4, 1},
                                      {5, 1}, {5, 2}, {6, 2}, {6, 3}, {7, 3}};
    const std::vector<Cell> s = colony.straighten(zigzag);
    ASSERT_TRUE(is_walk(g, s));
    EXPECT_EQ(s.front(), p.start);
    EXPECT_EQ(s.back(), p.goal);
    const PathMetrics before = compute_metrics(std::span<const Cell>(zigzag));
    const PathMetrics after = compute_metrics(std::span<const Cell>(s));
    EXPECT_LT(after.length, before.length - 0.5);
    EXPECT_LE(after.inflection_points, before.inflection_points);
    std::set<std::pair<int, int>> seen;
    for (Cell q : s) EXPECT_TRUE(seen.insert({q.x, q.y}).second);  // simple
    // An optimal straight path is left alone.
    const std::vector<Cell> line = {{0, 0}, {1, 1}, {2, 1}, {3, 1}, {4, 1}, {5, 1}, {6, 2}, {7, 3}};
    const std::vector<Cell> kept = colony.straighten(line);
    EXPECT_NEAR(compute_metrics(std::span<const Cell>(kept)).length,
                compute_metrics(std::span<const Cell>(line)).length, 1e-9);
}

TEST(LocalUpdate, MovesTheEdgesWalkedTowardsTau0) {
    const Grid g = test::grid_from_rows({"....", "....", "...."});
    ColonyConfig c = aco::saco_config(resolved("saco-paper", {{"xi", "0.25"}}));
    Colony colony(c);
    const Problem p{g, {0, 0}, {3, 2}};
    colony.prepare(p);
    colony.set_pheromone({0, 0}, 0, 3.0);  // E from the start
    colony.set_pheromone({1, 0}, 1, 1.0);  // SE from (1,0)
    colony.local_update({{0, 0}, {1, 0}, {2, 1}});
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 0.75 * 3.0 + 0.25 * c.tau0);
    EXPECT_DOUBLE_EQ(colony.pheromone({1, 0}, 1), 0.75 * 1.0 + 0.25 * c.tau0);
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), c.tau0);  // not walked
}

TEST(SacoPaper, DeterministicAtAnyThreadCountAndEachStepMatters) {
    const Grid g = test::random_grid(24, 24, 0.2, 5);
    const Problem p{g, {0, 0}, {23, 23}};
    const auto plan = [&](const ParamOverrides& o, int threads, std::uint64_t seed) {
        auto pl = make_planner("saco-paper", o);
        PlanContext ctx;
        ctx.seed = seed;
        ctx.threads = threads;
        return pl->plan(p, ctx);
    };
    const PlanResult a = plan({}, 1, 3);
    const PlanResult b = plan({}, 2, 3);
    ASSERT_EQ(a.status, PlanStatus::Solved);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.stats.ant_steps, b.stats.ant_steps);
    // Each procedure step changes what runs (the same seed, another result).
    for (const ParamOverrides& o : std::vector<ParamOverrides>{
             {{"xi", "0"}}, {{"initial_path", "0"}}, {{"iter_smooth", "0"}}}) {
        const PlanResult r = plan(o, 1, 3);
        EXPECT_TRUE(r.path != a.path || r.stats.ant_steps != a.stats.ant_steps) << o[0].first;
    }
}

TEST(SacoPaper, InitialPathIsDrawnBeforeTheFirstIteration) {
    // On an open map every ant reaches the goal: the initial path exists, costs one extra ant
    // and is the best from iteration 0 unless iteration 1 beats it.
    const Grid g = test::grid_from_rows({"......", "......", "......", "......"});
    const Problem p{g, {0, 0}, {5, 3}};
    PlanContext ctx;
    ctx.seed = 4;
    const ParamOverrides one = {{"iterations", "1"}, {"ants", "1"}};
    const PlanResult with = make_planner("saco-paper", one)->plan(p, ctx);
    ParamOverrides off = one;
    off.emplace_back("initial_path", "0");
    const PlanResult without = make_planner("saco-paper", off)->plan(p, ctx);
    ASSERT_TRUE(with.solved());
    ASSERT_TRUE(without.solved());
    EXPECT_GT(with.stats.ant_steps, without.stats.ant_steps);
    ASSERT_TRUE(with.stats.best_found_at_iteration.has_value());
    EXPECT_LE(*with.stats.best_found_at_iteration, 1u);
    EXPECT_EQ(*without.stats.best_found_at_iteration, 1u);
}

// On a map symmetric about the vertical line through start and goal, the two routes around the
// block are mirror images: neither side may be favoured by the order of the directions.
TEST(Symmetry, MirrorRoutesSplitEvenly) {
    std::vector<std::string> rows;
    for (int y = 0; y < 15; ++y) {
        std::string r(21, '.');
        if (y >= 4 && y <= 10)
            for (int x = 5; x <= 15; ++x) r[static_cast<std::size_t>(x)] = '#';
        rows.push_back(r);
    }
    const Grid g = test::grid_from_rows(rows);
    const Problem p{g, {10, 0}, {10, 14}};
    // q0 = 1 makes every move greedy: ties decide everything.
    for (const auto& [planner, o] : std::vector<std::pair<std::string, ParamOverrides>>{
             {"iaco", {}}, {"saco", {}}, {"saco", {{"q0", "1"}}}, {"saco-paper", {}}}) {
        int left = 0, right = 0;
        auto pl = make_planner(planner, o);
        for (std::uint64_t seed = 1; seed <= 40; ++seed) {
            PlanContext ctx;
            ctx.seed = seed;
            const PlanResult r = pl->plan(p, ctx);
            ASSERT_EQ(r.status, PlanStatus::Solved) << planner << " seed " << seed;
            for (Cell c : r.path) {
                if (c.y == 7) {
                    (c.x < 10 ? left : right) += 1;
                    break;
                }
            }
        }
        EXPECT_EQ(left + right, 40) << planner;
        EXPECT_GE(left, 12) << planner << (o.empty() ? "" : " q0=1") << ": " << left << " left, "
                            << right << " right";
        EXPECT_GE(right, 12) << planner << (o.empty() ? "" : " q0=1") << ": " << left << " left, "
                             << right << " right";
    }
}

}  // namespace
}  // namespace saco
