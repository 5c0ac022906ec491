// The paper's equations on hand-computed cases: one-step probabilities (Eqs. 12, 24-28), one
// pheromone update (Eqs. 15-17, 20-21), one fitness normalisation (Eqs. 18-19, 22-23), the IACO
// schedule (Table 2) and the dead-end rules (Eq. 26).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco::aco {
namespace {

using test::probabilities;

TEST(AcoEquations, DeterministicPowerIsExactForIntegers) {
    EXPECT_EQ(det_pow(1.5, 7), 1.5 * 1.5 * 1.5 * 1.5 * 1.5 * 1.5 * 1.5);
    EXPECT_EQ(det_pow(2.0, -3), 0.125);
    EXPECT_EQ(det_pow(3.0, 0), 1.0);
    EXPECT_NEAR(det_pow(2.0, 0.5), std::sqrt(2.0), 1e-15);
}

TEST(AcoEquations, TurningHeuristicEq27) {
    for (int u = 0; u <= 4; ++u) {
        const double theta = u * kPi / 4.0;
        EXPECT_NEAR(mu_turn(u), std::exp(1.0 - theta / kPi), 1e-15) << u;
    }
}

TEST(AcoEquations, SafetyHeuristicEq24) {
    EXPECT_DOUBLE_EQ(phi_safety(true, 5, 2.0, 0.3), 0.6);
    EXPECT_DOUBLE_EQ(phi_safety(false, 5, 2.0, 0.3), 0.7 * 2.0 / 5.0);
}

TEST(AcoEquations, GoalHeuristicEq25) {
    EXPECT_DOUBLE_EQ(eta_goal(kSqrt2, 3.0, 1.0, 2.0), 1.0 / (kSqrt2 + 6.0));
    EXPECT_DOUBLE_EQ(eta_distance(2.0), 0.5);
}

TEST(AcoEquations, IacoScheduleTable2) {
    // q0(k) = 0.1 + 2 (k - 0.45 T)^2 / T^2.
    EXPECT_NEAR(q0_iaco(27, 60), 0.1, 1e-15);               // k = 0.45 T
    EXPECT_NEAR(q0_iaco(60, 60), 0.1 + 2 * 0.3025, 1e-12);  // 0.705
    EXPECT_NEAR(q0_iaco(1, 60), 0.1 + 2 * (1 - 27.0) * (1 - 27.0) / 3600.0, 1e-12);
    EXPECT_EQ(q0_iaco(60, 60, 0.9, 2.0), 1.0);  // clamped
}

TEST(AcoEquations, ClassicUpdateEq15) {
    // tau = (1 - rho) tau + sum Q / L_k.
    EXPECT_DOUBLE_EQ(classic_update(1.0, deposit(1.0, 10.0), 0.5, 1e-12), 0.6);
    EXPECT_DOUBLE_EQ(classic_update(1e-12, 0.0, 0.5, 1e-6), 1e-6);  // floor
}

TEST(AcoEquations, AdjustedUpdateEq20And21) {
    // tau* = (4 - 0.5) / 2 = 1.75; tau' = 0.5 * 2 + 0.5 * (0.5 + 1.75) = 2.125.
    EXPECT_DOUBLE_EQ(adjusted_update(2.0, 0.5, 0.5, 1e-3, 4.0), 2.125);
    // No deposit: tau' = 0.5 * 2 + 0.5 * 4 / 2 = 2 = sqrt(tau_max), the fixed point.
    EXPECT_DOUBLE_EQ(adjusted_update(2.0, 0.0, 0.5, 1e-3, 4.0), 2.0);
    // dtau > tau_max makes tau* negative: the result stays in [tau_min, tau_max].
    EXPECT_DOUBLE_EQ(adjusted_update(0.01, 100.0, 0.5, 1e-3, 4.0), 1e-3);
    EXPECT_DOUBLE_EQ(adjusted_update(3.9, 100.0, 0.5, 1e-3, 4.0), 4.0);
}

TEST(AcoEquations, FitnessNormalisationEq22And23) {
    FitnessBounds b;
    b.add(28.0, 180.0);
    b.add(32.0, 360.0);
    const FitnessWeights w{2.0, 1.0, 10000.0};
    // K(30) = 0.5, K(270) = 0.5: fit = 2 * 0.5 + 1 * 0.5.
    EXPECT_DOUBLE_EQ(paper_fitness(true, 30.0, 270.0, b, w), 1.5);
    EXPECT_DOUBLE_EQ(paper_fitness(true, 28.0, 180.0, b, w), 0.0);
    EXPECT_DOUBLE_EQ(paper_fitness(false, 30.0, 270.0, b, w), 10000.0);  // Eqs. 18-19
    FitnessBounds one;
    one.add(28.0, 180.0);
    EXPECT_DOUBLE_EQ(normalise(28.0, 28.0, 28.0), 0.0);  // max == min
    EXPECT_DOUBLE_EQ(paper_fitness(true, 28.0, 180.0, one, w), 0.0);
}

TEST(AcoEquations, WalkShapeEq7And9) {
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 1}, {2, 2}, {1, 3}};
    const WalkShape s = walk_shape(path);
    EXPECT_DOUBLE_EQ(s.length, 2.0 + 2.0 * kSqrt2);
    EXPECT_DOUBLE_EQ(s.turn_deg, 45.0 + 45.0 + 45.0);
}

TEST(AcoEquations, ClassicOneStepProbabilitiesEq12) {
    // From (0,0) of an open 2x2 grid: east and south (d = 1) and the diagonal (d = sqrt 2).
    // With tau0 = 1, beta = 7: weights 1, 1, 2^-3.5.
    const Grid g = test::grid_from_rows({"..", ".."});
    Colony colony(ColonyConfig{});
    colony.prepare(Problem{g, {0, 0}, {1, 1}});
    const auto p = probabilities(colony.transition_weights({0, 0}, -1));
    const double diag = std::pow(2.0, -3.5);
    EXPECT_NEAR(p[0], 1.0 / (2.0 + diag), 1e-15);   // east
    EXPECT_NEAR(p[2], 1.0 / (2.0 + diag), 1e-15);   // south
    EXPECT_NEAR(p[1], diag / (2.0 + diag), 1e-15);  // south-east
    EXPECT_NEAR(p[1], 0.042324, 1e-6);
    for (int d : {3, 4, 5, 6, 7}) EXPECT_EQ(p[d], 0.0);
}

TEST(AcoEquations, SacoOneStepProbabilitiesEq28) {
    // Centre of an open 3x3 grid, previous move east, goal at (2,2), tau on the east edge 3.
    ColonyConfig c;
    c.alpha = 2;
    c.beta = 7;
    c.gamma = 3;
    c.epsilon = 2;
    c.w_d = 1;
    c.lambda = 2;
    c.r = 1;
    c.zeta = 0.3;
    c.tau0 = 2;
    c.tau_max = 4;
    c.rule = PheromoneRule::Adjusted;
    const Grid g = test::grid_from_rows({"...", "...", "..."});
    Colony colony(c);
    colony.prepare(Problem{g, {0, 1}, {2, 2}});
    colony.set_pheromone({1, 1}, 0, 3.0);
    const auto w = colony.transition_weights({1, 1}, 0);
    // Eq. 5 unconstrained: all 8 moves are candidates (the taboo list is not applied here).
    const int n = 8;
    std::array<double, 8> expected{};
    for (int d = 0; d < 8; ++d) {
        const Cell j = step({1, 1}, d);
        const double d_je = std::hypot(j.x - 2, j.y - 2);
        const double eta = 1.0 / (step_length(d) + 2.0 * d_je);
        const double tau = d == 0 ? 3.0 : 2.0;
        const double mu = std::exp(1.0 - turn_units(0, d) / 4.0);
        const double phi = d == 0 ? 0.3 : 0.7 / n;
        expected[d] = tau * tau * std::pow(eta, 7) * std::pow(mu, 3) * phi * phi;
    }
    const auto p = probabilities(w);
    const auto q = probabilities(expected);
    for (int d = 0; d < 8; ++d) EXPECT_NEAR(p[d], q[d], 1e-12) << d;
}

TEST(AcoEquations, TurnLimitEq5RefusesSharpTurns) {
    Problem p{test::grid_from_rows({"...", "...", "..."}), {0, 1}, {2, 2}};
    p.constraints.max_turn_deg = 45;
    Colony colony(ColonyConfig{});
    colony.prepare(p);
    const auto w = colony.transition_weights({1, 1}, 0);  // heading east
    EXPECT_GT(w[0], 0.0);
    EXPECT_GT(w[1], 0.0);
    EXPECT_GT(w[7], 0.0);
    for (int d : {2, 3, 4, 5, 6}) EXPECT_EQ(w[d], 0.0) << d;
}

TEST(AcoEquations, ClassicPheromoneUpdateOfOnePath) {
    const Grid g = test::grid_from_rows({"...", "..."});
    Colony colony(ColonyConfig{});  // tau0 = 1, rho = 0.5, Q = 1
    colony.prepare(Problem{g, {0, 0}, {2, 0}});
    colony.update_pheromone({{{0, 0}, {1, 0}, {2, 0}}});  // L = 2: deposit 0.5 per edge
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 1.0);
    EXPECT_DOUBLE_EQ(colony.pheromone({1, 0}, 0), 1.0);
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), 0.5);  // evaporated only
    EXPECT_DOUBLE_EQ(colony.pheromone({1, 0}, 4), 0.5);  // directed: the reverse edge too
}

TEST(AcoEquations, AdjustedPheromoneUpdateOfOnePath) {
    ColonyConfig c;
    c.rule = PheromoneRule::Adjusted;
    c.tau0 = 2.0;
    c.tau_max = 4.0;
    c.tau_min = 1e-3;
    const Grid g = test::grid_from_rows({"...", "..."});
    Colony colony(c);
    colony.prepare(Problem{g, {0, 0}, {2, 0}});
    colony.update_pheromone({{{0, 0}, {1, 0}, {2, 0}}, {{0, 0}, {1, 0}, {2, 0}}});
    // Two ants of length 2: dtau = 1; tau' = 0.5 * 2 + 0.5 * (1 + (4 - 1) / 2) = 2.25.
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 2.25);
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), 2.0);
}

// The sweep visits only edges that can still change; one at the floor must come back to life
// with a deposit, and an edge set by hand must evaporate like any other.
TEST(AcoEquations, EdgesAtTheFloorReturnWithADeposit) {
    ColonyConfig c;  // classic rule, rho = 0.5, Q = 1
    c.tau0 = 1.0;
    c.tau_min = 0.25;
    const Grid g = test::grid_from_rows({"...", "..."});
    Colony colony(c);
    colony.prepare(Problem{g, {0, 0}, {2, 0}});
    for (int i = 0; i < 4; ++i) colony.update_pheromone({});  // 1 -> 0.5 -> 0.25 (floor)
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 0.25);
    colony.update_pheromone({{{0, 0}, {1, 0}, {2, 0}}});  // L = 2: +0.5
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 0.625);
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), 0.25);
    colony.update_pheromone({});
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 0.3125);  // evaporates again
    colony.set_pheromone({0, 0}, 2, 2.0);
    colony.update_pheromone({});
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), 1.0);
    const auto w = colony.transition_weights({0, 0}, -1);
    EXPECT_GT(w[2], w[0]);  // the cached weight follows tau (alpha = 2: 1 against 0.098)
}

TEST(AcoEquations, OctileDepositScaleEq17) {
    // q_scale = octile: dtau = Q d* / L, d* = octile distance start-goal = 2 here.
    ColonyConfig c;
    c.deposit_scale = DepositScale::Octile;
    const Grid g = test::grid_from_rows({"...", "..."});
    Colony colony(c);  // tau0 = 1, rho = 0.5, Q = 1
    colony.prepare(Problem{g, {0, 0}, {2, 0}});
    colony.update_pheromone({{{0, 0}, {1, 0}, {2, 0}}});  // L = 2: deposit 1 per edge
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 1.5);
    EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), 0.5);
}

TEST(AcoEquations, BacktrackingAntsLeaveDeadEnds) {
    // A 2-wide dead end (x = 0..1, y = 2..3) beside the start; the way on is east along row 0
    // and down the right column. Ants without backtracking that enter the dead end fail; with
    // backtracking every ant reaches the goal on a simple path (no cell twice).
    const Grid g = test::grid_from_rows({
        "......",
        "..###.",
        "..###.",
        "..###.",
        "######",
    });
    const Problem p{g, {0, 0}, {5, 3}};
    ColonyConfig c;
    c.beta = 0;  // no goal pull: a plain random walk enters the dead end often
    int failed_without = 0;
    for (const bool backtrack : {false, true}) {
        c.backtrack = backtrack;
        Colony colony(c);
        colony.prepare(p);
        for (int ant = 0; ant < 200; ++ant) {
            std::vector<Cell> path;
            const std::int64_t moves = colony.construct_one(7, 1, ant, &path);
            ASSERT_FALSE(path.empty());
            EXPECT_GE(moves, static_cast<std::int64_t>(path.size()) - 1);
            std::vector<Cell> sorted = path;
            std::sort(sorted.begin(), sorted.end(),
                      [](Cell a, Cell b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
            EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
            const bool reached = path.back() == p.goal;
            if (backtrack) {
                EXPECT_TRUE(reached) << ant;
            } else if (!reached) {
                ++failed_without;
            }
        }
    }
    EXPECT_GT(failed_without, 0);
}

TEST(AcoEquations, PocketRuleEq26) {
    // (1,0) is a pocket: from (1,1) the straight move north enters a cell whose other three
    // side neighbours are blocked (the map edge counts as blocked).
    const Grid g = test::grid_from_rows({
        "#.#",
        "...",
        "...",
    });
    ColonyConfig c;
    c.pocket_rule = true;
    Colony with(c);
    with.prepare(Problem{g, {0, 1}, {2, 2}});
    EXPECT_EQ(with.transition_weights({1, 1}, 0)[6], 0.0);
    // Diagonal pocket: (2,2) entered from (1,1) has both continuations off the map; it is the
    // goal, so it is never refused; (0,2) is refused.
    EXPECT_GT(with.transition_weights({1, 1}, 0)[1], 0.0);
    EXPECT_EQ(with.transition_weights({1, 1}, 0)[3], 0.0);
    Colony without(ColonyConfig{});
    without.prepare(Problem{g, {0, 1}, {2, 2}});
    EXPECT_GT(without.transition_weights({1, 1}, 0)[6], 0.0);
    EXPECT_GT(without.transition_weights({1, 1}, 0)[3], 0.0);
}

TEST(AcoEquations, PruningRemovesDeadEndBranches) {
    // A corridor from (0,0) to (6,0) with a side branch down at x = 3.
    const Grid g = test::grid_from_rows({
        ".......",
        "###.###",
        "###.###",
    });
    ColonyConfig c;
    c.prune_dead_ends = true;
    Colony colony(c);
    colony.prepare(Problem{g, {0, 0}, {6, 0}});
    EXPECT_EQ(colony.transition_weights({3, 0}, 0)[2], 0.0);  // south into the branch
    EXPECT_GT(colony.transition_weights({3, 0}, 0)[0], 0.0);
    std::vector<Cell> path;
    for (int ant = 0; ant < 20; ++ant) {
        colony.construct_one(7, 1, ant, &path);
        EXPECT_EQ(path.size(), 7u);
        EXPECT_EQ(path.back(), (Cell{6, 0}));
    }
}

TEST(AcoEquations, BadConfigurationThrows) {
    ColonyConfig c;
    c.w_d = 0;
    c.lambda = 0;
    EXPECT_THROW(Colony{c}, ConfigError);
    EXPECT_THROW(make_planner("iaco", {{"omega1", "0"}}), ConfigError);
    EXPECT_THROW(make_planner("saco", {{"zeta", "1.5"}}), ConfigError);
    EXPECT_THROW(make_planner("saco", {{"tau0", "10"}}), ConfigError);  // above tau_max = 4
}

}  // namespace
}  // namespace saco::aco
