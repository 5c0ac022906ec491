// saco-paper and the parts of the paper's procedure it adds to the engine (initial path, local
// update, per-iteration straightening), the engine-feature switch, Eq. 24's readings, and the
// symmetry of the ants' choices (greedy ties broken at random).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "saco/core/params.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/registry.hpp"
#include "support/colony_replay.hpp"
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

double length_of(const std::vector<Cell>& path) {
    return compute_metrics(std::span<const Cell>(path)).length;
}

// Every edge of every free cell, `a` against `b`: how many differ.
int differing_edges(const Colony& a, const Colony& b, const Grid& g) {
    int n = 0;
    for (int y = 0; y < g.height(); ++y)
        for (int x = 0; x < g.width(); ++x)
            for (int d = 0; d < 8; ++d)
                if (g.is_free({x, y}) && a.pheromone({x, y}, d) != b.pheromone({x, y}, d)) ++n;
    return n;
}

const Grid& map24() {
    static const Grid g = test::random_grid(24, 24, 0.2, 5);
    return g;
}

// saco-paper's ants walk one after another, each on the pheromone its predecessors' local
// updates left, so no thread count may change the result; with xi = 0 (no local update) they
// are split among the threads, and the split may not change it either. Both against fixed
// numbers (a change is a change of behaviour or of the RNG) and against the procedure done
// again ant by ant through the hooks (support/colony_replay.hpp).
TEST(SacoPaper, SameGoldenResultAtAnyThreadCount) {
    const Problem p{map24(), {0, 0}, {23, 23}};
    struct Golden {
        const char* xi;
        double length;
        std::uint64_t ant_steps;
        std::uint64_t best_at;
    };
    for (const Golden& gold : {Golden{"0.1", 40.142135623730958, 86202, 10},
                               Golden{"0", 40.142135623730958, 86339, 10}}) {
        const ParamOverrides o = {{"xi", gold.xi}};
        Colony reference(aco::saco_config(resolved("saco-paper", o)));
        const test::ColonyReplay replay = test::replay_colony(reference, p, 3);
        for (int threads : {1, 2, 3, 4, 8}) {
            const std::string what =
                std::string("xi=") + gold.xi + " threads=" + std::to_string(threads);
            PlanContext ctx;
            ctx.seed = 3;
            ctx.threads = threads;
            const PlanResult r = make_planner("saco-paper", o)->plan(p, ctx);
            ASSERT_TRUE(r.solved()) << what;
            EXPECT_NEAR(length_of(r.path), gold.length, 1e-9) << what;
            EXPECT_EQ(r.stats.ant_steps, gold.ant_steps) << what;
            EXPECT_EQ(r.stats.best_found_at_iteration, gold.best_at) << what;
            test::expect_run_matches_replay(r, replay, what);
        }
    }
}

// Each step of the procedure, on and off, does exactly what docs/planners/saco-paper.md reads:
// the run equals the procedure done again through the hooks (the initial path drawn and
// deposited, the local update after each ant, the per-iteration straightening as the
// candidate, Eqs. 27 and 24 in the ants' walks), trace point by trace point, and leaves the same
// pheromone on every edge.
TEST(SacoPaper, EachProcedureStepRunsAsTheProcedureSays) {
    const Problem p{map24(), {0, 0}, {23, 23}};
    for (const ParamOverrides& o : std::vector<ParamOverrides>{{},
                                                               {{"initial_path", "0"}},
                                                               {{"xi", "0"}},
                                                               {{"iter_smooth", "0"}},
                                                               {{"gamma", "0"}},
                                                               {{"epsilon", "0"}}}) {
        const std::string what = o.empty() ? "paper" : o[0].first + "=" + o[0].second;
        const ColonyConfig c = aco::saco_config(resolved("saco-paper", o));
        Colony run(c), reference(c);
        PlanContext ctx;
        ctx.seed = 3;
        const PlanResult r = run.run(p, ctx);
        ASSERT_TRUE(r.solved()) << what;
        const test::ColonyReplay replay = test::replay_colony(reference, p, 3);
        test::expect_run_matches_replay(r, replay, what);
        EXPECT_EQ(differing_edges(run, reference, p.grid), 0) << what;
        EXPECT_EQ(replay.initial_path.empty(), !c.initial_path) << what;
    }
}

// Step (1) seen in the pheromone. With rho = 0 Eq. 20 leaves every edge as it is (tau' = tau)
// and with xi = 0 there is no local update, so after the run the pheromone is what step (1)
// left: tau0 + Q / L on each edge of the initial path, tau0 on every other. The initial path is
// the first of iteration 0's draws to reach the goal (found here with construct_one); on this
// map the first draws dead-end. The draws' moves count in ant_steps, and the iterations' ants
// walk on the deposit.
TEST(SacoPaper, InitialPathIsDrawnBeforeTheFirstIteration) {
    const Grid g = test::random_grid(12, 10, 0.3, 8);
    const Problem p{g, {0, 0}, {11, 9}};
    constexpr std::uint64_t kSeed = 4;
    const ColonyConfig c =
        aco::saco_config(resolved("saco-paper", {{"rho", "0"}, {"xi", "0"}, {"iterations", "2"}}));
    Colony draws(c);
    draws.prepare(p);
    std::vector<Cell> initial;
    std::uint64_t steps = 0;
    int drawn = 0;
    for (int t = 0; t < c.ants && initial.empty(); ++t, ++drawn) {
        std::vector<Cell> cells;
        steps += static_cast<std::uint64_t>(draws.construct_one(kSeed, 0, t, &cells));
        if (cells.back() == p.goal) initial = cells;
    }
    ASSERT_FALSE(initial.empty());
    EXPECT_GT(drawn, 1) << "no draw dead-ended: the first-to-reach rule is not exercised";
    const double tau = std::min(c.tau_max, c.tau0 + c.q / length_of(initial));
    ASSERT_GT(tau, c.tau0);
    std::set<std::pair<std::pair<int, int>, int>> edges;
    for (std::size_t i = 0; i + 1 < initial.size(); ++i) {
        const int d = direction_between(initial[i], initial[i + 1]);
        edges.insert({{initial[i].x, initial[i].y}, d});
        draws.set_pheromone(initial[i], d, tau);
    }
    // The iterations' ants on the deposited pheromone (which rho = 0 keeps as it is).
    for (std::uint64_t k = 1; k <= 2; ++k)
        for (int a = 0; a < c.ants; ++a)
            steps += static_cast<std::uint64_t>(draws.construct_one(kSeed, k, a));

    Colony colony(c);
    PlanContext ctx;
    ctx.seed = kSeed;
    const PlanResult r = colony.run(p, ctx);
    ASSERT_TRUE(r.solved());
    int wrong = 0;
    for (int y = 0; y < g.height(); ++y) {
        for (int x = 0; x < g.width(); ++x) {
            if (!g.is_free({x, y})) continue;
            for (int d = 0; d < 8; ++d) {
                const double expected = edges.count({{x, y}, d}) ? tau : c.tau0;
                if (colony.pheromone({x, y}, d) != expected) {
                    ++wrong;
                    ADD_FAILURE() << "edge (" << x << "," << y << ") d" << d << ": "
                                  << colony.pheromone({x, y}, d) << ", expected " << expected;
                }
                if (wrong > 5) return;
            }
        }
    }
    EXPECT_EQ(r.stats.ant_steps, steps);
}

// Step (5) changes the choice of the best, not the ants: their deposits are their own paths,
// so the same seed walks the same ants with and without it, while the best is the
// straightened copy of an iteration best: shorter than that ant's path. Without step (5) the
// best is an ant's path.
TEST(SacoPaper, IterationSmoothingStraightensTheBestAndLeavesTheAntsAlone) {
    const Problem p{map24(), {0, 0}, {23, 23}};
    int shorter = 0;
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        PlanContext ctx;
        ctx.seed = seed;
        const PlanResult with = make_planner("saco-paper")->plan(p, ctx);
        const PlanResult without = make_planner("saco-paper", {{"iter_smooth", "0"}})->plan(p, ctx);
        ASSERT_TRUE(with.solved() && without.solved()) << seed;
        EXPECT_EQ(with.stats.ant_steps, without.stats.ant_steps) << seed;
        EXPECT_EQ(with.stats.dead_end_ants, without.stats.dead_end_ants) << seed;
        ASSERT_EQ(with.trace.size(), without.trace.size());
        for (std::size_t i = 0; i < with.trace.size(); ++i)
            EXPECT_EQ(with.trace[i].successful_ants, without.trace[i].successful_ants) << seed;
        const auto ant_length = [](const PlanResult& r) {
            const std::uint64_t at = *r.stats.best_found_at_iteration;
            return at == 0 ? std::optional<double>() : r.trace[at - 1].best_length;
        };
        // Without step (5): the best is the iteration best ant of the iteration that found it
        // (or step (1)'s path, iteration 0).
        if (const auto l = ant_length(without)) {
            EXPECT_EQ(length_of(without.path), *l) << seed;
        }
        // With it: no longer than that ant's path, and mostly shorter.
        if (const auto l = ant_length(with)) {
            EXPECT_LE(length_of(with.path), *l + 1e-9) << seed;
            shorter += length_of(with.path) < *l - 1e-9;
        }
        // And on this map and these seeds shorter than the best without it (40.14 against
        // 44.14-56.00).
        EXPECT_LT(length_of(with.path), length_of(without.path)) << seed;
    }
    EXPECT_GE(shorter, 6) << "the best so far is rarely a straightened path";
}

// Eq. 27 (gamma) and Eq. 24 (epsilon) favour going straight: with either term off the ants'
// walks turn more often (on the first iteration's ants, drawn with construct_one: 0.30 turns a
// move, 0.40 without gamma, 0.59 without epsilon), and the returned paths turn more (median over
// seeds: 720 degrees, 990 and 1170). The paths are taken without step (5), whose straightening
// leaves them alike (360 degrees either way on this map).
TEST(SacoPaper, TurningAndSafetyHeuristicsMakeFewerTurns) {
    const Problem p{map24(), {0, 0}, {23, 23}};
    const auto turns_per_move = [&](const ParamOverrides& o) {
        Colony colony(aco::saco_config(resolved("saco-paper", o)));
        colony.prepare(p);
        double turns = 0, moves = 0;
        std::vector<Cell> path;
        for (int ant = 0; ant < 2000; ++ant) {
            colony.construct_one(11, 1, ant, &path);
            for (std::size_t i = 2; i < path.size(); ++i)
                turns += direction_between(path[i - 2], path[i - 1]) !=
                         direction_between(path[i - 1], path[i]);
            moves += static_cast<double>(path.size() - 1);
        }
        return turns / moves;
    };
    const auto median_turns = [&](ParamOverrides o) {
        o.emplace_back("iter_smooth", "0");
        std::vector<double> v;
        for (std::uint64_t seed = 1; seed <= 9; ++seed) {
            PlanContext ctx;
            ctx.seed = seed;
            const PlanResult r = make_planner("saco-paper", o)->plan(p, ctx);
            v.push_back(r.solved() ? compute_metrics(std::span<const Cell>(r.path)).turn_deg : 1e9);
        }
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    const double paper = turns_per_move({});
    const double paper_turns = median_turns({});
    for (const char* off : {"gamma", "epsilon"}) {
        const double ants = turns_per_move({{off, "0"}});
        const double result = median_turns({{off, "0"}});
        EXPECT_GT(ants, 1.2 * paper) << off << "=0: " << ants << " turns a move against " << paper;
        EXPECT_GT(result, paper_turns) << off << "=0";
    }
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
