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

// Eq. 22 inside the loop: K(PL) and K(Ptheta) are normalised with the running bounds over every
// successful path so far (this iteration's ants and the iterations' before), and the engine picks
// the best by those values. Two iterations of saco-paper's ants reproduced with construct_one
// (no initial path, local update or straightening: iteration 1 walks on tau0, iteration 2 after
// one global update), the bounds and the fitness worked out here, against the run's trace, path
// and cost. Iteration 2's own bounds differ from the running ones, so the readings part.
TEST(AcoEquations, FitnessBoundsInsideTheLoopEq22) {
    const Grid g = test::random_grid(10, 8, 0.15, 2);
    const Problem p{g, {0, 0}, {9, 7}};
    const PlannerInfo& info = find_planner("saco-paper");
    const ColonyConfig c = saco_config(resolve_params(info.name, info.params,
                                                      {{"ants", "8"},
                                                       {"iterations", "2"},
                                                       {"initial_path", "0"},
                                                       {"xi", "0"},
                                                       {"iter_smooth", "0"}}));
    constexpr std::uint64_t kSeed = 9;
    Colony colony(c);
    PlanContext ctx;
    ctx.seed = kSeed;
    const PlanResult r = colony.run(p, ctx);
    ASSERT_TRUE(r.solved());
    ASSERT_EQ(r.trace.size(), 2u);

    struct Walk {
        std::vector<Cell> path;
        double length = 0, turn = 0;
    };
    struct Bounds {
        double lo_l = 1e300, hi_l = -1e300, lo_t = 1e300, hi_t = -1e300;
        void add(const Walk& w) {
            lo_l = std::min(lo_l, w.length);
            hi_l = std::max(hi_l, w.length);
            lo_t = std::min(lo_t, w.turn);
            hi_t = std::max(hi_t, w.turn);
        }
        // Eq. 23 with Eq. 22's K: (x - min) / (max - min), 0 when max = min.
        double fit(const Walk& w, double w_l, double w_t) const {
            const double kl = hi_l > lo_l ? (w.length - lo_l) / (hi_l - lo_l) : 0.0;
            const double kt = hi_t > lo_t ? (w.turn - lo_t) / (hi_t - lo_t) : 0.0;
            return w_l * kl + w_t * kt;
        }
    };
    Colony hand(c);
    hand.prepare(p);
    Bounds running;
    Walk best;
    std::uint64_t best_at = 0;
    for (std::uint64_t k = 1; k <= 2; ++k) {
        std::vector<Walk> reached;
        for (int a = 0; a < c.ants; ++a) {
            Walk w;
            hand.construct_one(kSeed, k, a, &w.path);
            if (w.path.back() != p.goal) continue;
            const WalkShape s = walk_shape(w.path);
            w.length = s.length;
            w.turn = s.turn_deg;
            reached.push_back(w);
        }
        ASSERT_GE(reached.size(), 3u) << "iteration " << k;
        Bounds own;
        for (const Walk& w : reached) {
            running.add(w);
            own.add(w);
        }
        double top = 1e300, sum = 0, sum_own = 0;
        const Walk* iteration_best = nullptr;
        for (const Walk& w : reached) {
            const double f = running.fit(w, c.w_length, c.w_turn);
            sum += f;
            sum_own += own.fit(w, c.w_length, c.w_turn);
            if (f < top) {
                top = f;
                iteration_best = &w;
            }
        }
        const double n = static_cast<double>(reached.size());
        const TracePoint& t = r.trace[k - 1];
        EXPECT_EQ(t.successful_ants, reached.size()) << k;
        EXPECT_DOUBLE_EQ(t.best_fitness, top) << k;
        EXPECT_DOUBLE_EQ(t.mean_fitness, sum / n) << k;
        EXPECT_DOUBLE_EQ(*t.best_length, iteration_best->length) << k;
        // The best so far, re-scored under the widened bounds, against the iteration best.
        double best_so_far = best_at > 0 ? running.fit(best, c.w_length, c.w_turn) : c.penalty;
        if (best_at == 0 || top < best_so_far) {
            best = *iteration_best;
            best_at = k;
            best_so_far = top;
        }
        EXPECT_DOUBLE_EQ(t.best_so_far_fitness, best_so_far) << k;
        if (k == 2) {
            ASSERT_GT(std::abs(sum_own - sum) / n, 0.01) << "iteration 2's own bounds give the "
                                                            "same mean: the test cannot tell";
        }
        std::vector<std::vector<Cell>> deposits;
        for (const Walk& w : reached) deposits.push_back(w.path);
        hand.update_pheromone(deposits);  // Eqs. 20-21, every successful ant
    }
    EXPECT_EQ(r.path, best.path);
    EXPECT_EQ(*r.stats.best_found_at_iteration, best_at);
    EXPECT_DOUBLE_EQ(r.cost, running.fit(best, c.w_length, c.w_turn));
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

// --- The transition rule as the ants apply it -------------------------------------------------
// The tests above check transition_weights() against the equations; these sample the real walk
// (Colony::construct_one, the code run() uses) over many ants with fixed seeds and compare the
// frequencies of one move with the probabilities from transition_weights(): a chi-square test
// at the 0.1% level plus a 5-sd bound per move (deterministic: the seeds are fixed).

constexpr int kSamples = 100000;

/// How often each direction was the ant's move number `step` (0 = the first) over kSamples ants
/// of iteration 1.
std::array<int, 8> sampled_moves(Colony& colony, std::size_t step, std::uint64_t seed = 2024) {
    std::array<int, 8> counts{};
    std::vector<Cell> path;
    for (int ant = 0; ant < kSamples; ++ant) {
        colony.construct_one(seed, 1, ant, &path);
        if (path.size() <= step + 1) {
            ADD_FAILURE() << "ant " << ant << " made fewer than " << step + 1 << " moves";
            continue;
        }
        ++counts[static_cast<std::size_t>(direction_between(path[step], path[step + 1]))];
    }
    return counts;
}

/// Chi-square critical values at the 0.1% level, 1..7 degrees of freedom.
constexpr double kChiSquare999[] = {10.83, 13.82, 16.27, 18.47, 20.52, 22.46, 24.32};

void expect_frequencies(const std::array<int, 8>& counts, const std::array<double, 8>& p) {
    double chi2 = 0.0;
    int cells = 0;
    std::string table;
    for (std::size_t d = 0; d < 8; ++d) {
        const double expected = kSamples * p[d];
        table += "  d" + std::to_string(d) + ": " + std::to_string(counts[d]) + " vs " +
                 std::to_string(expected) + "\n";
        if (p[d] == 0.0) {
            EXPECT_EQ(counts[d], 0) << "move " << d << " has probability 0";
            continue;
        }
        const double sd = std::sqrt(kSamples * p[d] * (1.0 - p[d]));
        EXPECT_NEAR(counts[d], expected, 5.0 * sd + 1.0) << "move " << d;
        chi2 += (counts[d] - expected) * (counts[d] - expected) / expected;
        ++cells;
    }
    ASSERT_GE(cells, 2);
    EXPECT_LT(chi2, kChiSquare999[cells - 2]) << "observed vs expected:\n" << table;
}

TEST(AcoEquations, SampledFirstMovesFollowEq12) {
    // From the centre of an open 3x3 grid all eight moves are candidates; pheromone differs per
    // edge so that the draw has no symmetry to hide behind.
    const Grid g = test::grid_from_rows({"...", "...", "..."});
    ColonyConfig c;  // Eq. 12: alpha 2, beta 7, eta = 1 / d_ij
    Colony colony(c);
    colony.prepare(Problem{g, {1, 1}, {2, 2}});
    const double tau[8] = {1.0, 3.0, 0.7, 2.5, 1.3, 4.0, 0.9, 3.5};
    for (int d = 0; d < 8; ++d) colony.set_pheromone({1, 1}, d, tau[d]);
    const auto p = probabilities(colony.transition_weights({1, 1}, -1));
    for (int d = 0; d < 8; ++d) ASSERT_GT(p[d], 0.01) << d;  // every move is drawn often
    expect_frequencies(sampled_moves(colony, 0), p);
}

// The start (0,1) has one legal move (east: its diagonals cut blocked corners), so every ant
// arrives at (1,1) heading east; its second move is Eq. 28's full rule: tau, eta (Eq. 25), the
// turning heuristic mu (Eq. 27) and the safety heuristic phi (Eq. 24) of a previous move. The
// 135-degree limit keeps the way back (the taboo start) out of both the walk and the weights.
const std::vector<std::string> kAlcove = {
    "#....",
    ".....",
    "#....",
};

ColonyConfig eq28_config() {
    ColonyConfig c;
    c.alpha = 2;
    c.beta = 2;
    c.gamma = 3;
    c.epsilon = 2;
    c.w_d = 1;
    c.lambda = 1;
    c.zeta = 0.3;
    return c;
}

TEST(AcoEquations, SampledMovesFollowEq28) {
    const Grid g = test::grid_from_rows(kAlcove);
    Problem p{g, {0, 1}, {4, 2}};
    p.constraints.max_turn_deg = 135;
    Colony colony(eq28_config());
    colony.prepare(p);
    const auto first = colony.transition_weights({0, 1}, -1);
    for (int d = 1; d < 8; ++d) ASSERT_EQ(first[d], 0.0) << d;  // east only
    colony.set_pheromone({1, 1}, 0, 0.6);                       // straight on
    colony.set_pheromone({1, 1}, 6, 1.8);                       // north
    const auto w = colony.transition_weights({1, 1}, 0);
    ASSERT_EQ(w[4], 0.0);  // back west: over the turn limit
    const auto prob = probabilities(w);
    int drawn_often = 0;
    for (int d = 0; d < 8; ++d) drawn_often += prob[d] > 0.05;
    ASSERT_GE(drawn_often, 4);
    // The turning and safety factors matter here: without them the probabilities differ.
    ColonyConfig plain = eq28_config();
    plain.gamma = 0;
    plain.epsilon = 0;
    Colony without(plain);
    without.prepare(p);
    without.set_pheromone({1, 1}, 0, 0.6);
    without.set_pheromone({1, 1}, 6, 1.8);
    const auto q = probabilities(without.transition_weights({1, 1}, 0));
    EXPECT_GT(std::abs(prob[0] - q[0]), 0.05);
    expect_frequencies(sampled_moves(colony, 1), prob);
}

// Eq. 24's L_j is the number of allowed, unvisited candidates: a visited neighbour other than
// the cell just left lowers it, and with it raises every turn's phi = (1 - zeta) r / L_j.
// Pheromone next to nothing on the other edges of (0,0) and (1,0) makes every ant walk (0,0) E
// (1,0) S (1,1): there, heading south under a 135-degree limit, seven moves are allowed (all but
// back north) and the start (0,0), north-west, is on the taboo list, so L_j = 6, not 7. The
// third moves' frequencies must follow Eq. 28 with L_j = 6, worked out here from the equations.
TEST(AcoEquations, AVisitedNeighbourLowersLjEq24) {
    const Grid g = test::grid_from_rows({"....", "....", "....", "...."});
    Problem p{g, {0, 0}, {3, 3}};
    p.constraints.max_turn_deg = 135;
    const ColonyConfig c = eq28_config();
    Colony colony(c);
    colony.prepare(p);
    colony.set_pheromone({0, 0}, 1, 1e-9);  // SE
    colony.set_pheromone({0, 0}, 2, 1e-9);  // S
    colony.set_pheromone({1, 0}, 0, 1e-9);  // E
    colony.set_pheromone({1, 0}, 1, 1e-9);  // SE
    colony.set_pheromone({1, 0}, 3, 1e-9);  // SW
    const auto expected = [&](int candidates) {
        std::array<double, 8> w{};
        for (int d = 0; d < 8; ++d) {
            const Cell j = step({1, 1}, d);
            if (d == 6 || d == 5) continue;  // back north: the turn limit; north-west: visited
            const double eta =
                1.0 / (c.w_d * step_length(d) + c.lambda * std::hypot(j.x - 3, j.y - 3));
            const double mu = std::exp(1.0 - turn_units(2, d) / 4.0);  // Eq. 27, theta / pi
            const double phi = d == 2 ? c.zeta : (1.0 - c.zeta) / candidates;
            w[static_cast<std::size_t>(d)] = std::pow(c.tau0, c.alpha) * std::pow(eta, c.beta) *
                                             std::pow(mu, c.gamma) * std::pow(phi, c.epsilon);
        }
        return probabilities(w);
    };
    const auto six = expected(6);
    const auto seven = expected(7);
    ASSERT_GT(std::abs(six[2] - seven[2]), 0.02) << "L_j = 6 and 7 too close to tell apart";
    std::vector<Cell> path;
    colony.construct_one(2024, 1, 0, &path);
    ASSERT_GE(path.size(), 4u);
    ASSERT_EQ(path[1], (Cell{1, 0}));
    ASSERT_EQ(path[2], (Cell{1, 1}));
    expect_frequencies(sampled_moves(colony, 2), six);
}

// Ant Colony System's greedy branch: with probability q0 the ant takes the move of largest
// weight (Eq. 28's numerator), otherwise it draws by roulette.
TEST(AcoEquations, GreedyBranchTakesTheUniqueArgmax) {
    const Grid g = test::grid_from_rows(kAlcove);
    Problem p{g, {0, 1}, {4, 2}};
    p.constraints.max_turn_deg = 135;
    for (const double q0 : {1.0, 0.5}) {
        ColonyConfig c = eq28_config();
        c.q0 = q0;
        Colony colony(c);
        colony.prepare(p);
        const auto w = colony.transition_weights({1, 1}, 0);
        const auto best =
            static_cast<std::size_t>(std::max_element(w.begin(), w.end()) - w.begin());
        for (std::size_t d = 0; d < 8; ++d) {
            if (d != best) {
                ASSERT_LT(w[d], 0.9 * w[best]) << "argmax not unique: " << d;
            }
        }
        // P(d) = q0 [d = argmax] + (1 - q0) p_d.
        auto prob = probabilities(w);
        for (double& x : prob) x *= 1.0 - q0;
        prob[best] += q0;
        const auto counts = sampled_moves(colony, 1);
        if (q0 == 1.0) {
            EXPECT_EQ(counts[best], kSamples) << "q0 = 1: every ant takes the best move " << best;
        } else {
            expect_frequencies(counts, prob);
        }
    }
}

TEST(AcoEquations, GreedyBranchSplitsTiesEvenly) {
    // The goal straight ahead at (4,1) and pheromone on the straight edge lowered: north-east
    // and south-east are the two equal maxima (mirror images), and a greedy ant must take each
    // half the time, never another move.
    const Grid g = test::grid_from_rows(kAlcove);
    Problem p{g, {0, 1}, {4, 1}};
    p.constraints.max_turn_deg = 135;
    ColonyConfig c = eq28_config();
    c.q0 = 1.0;
    Colony colony(c);
    colony.prepare(p);
    colony.set_pheromone({1, 1}, 0, 0.05);
    const auto w = colony.transition_weights({1, 1}, 0);
    ASSERT_EQ(w[1], w[7]);  // south-east, north-east
    for (int d : {0, 2, 3, 4, 5, 6}) ASSERT_LT(w[d], w[1]) << d;
    const auto counts = sampled_moves(colony, 1);
    EXPECT_EQ(counts[1] + counts[7], kSamples) << "a greedy ant took a move that is not a maximum";
    const double sd = std::sqrt(kSamples * 0.25);
    EXPECT_NEAR(counts[1], kSamples / 2.0, 5.0 * sd)
        << "ties must be broken uniformly at random, not by direction order (SE " << counts[1]
        << ", NE " << counts[7] << ")";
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
