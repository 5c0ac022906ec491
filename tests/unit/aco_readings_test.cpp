// saco-paper's readings as switches (docs/planners/saco-paper.md, "Readings as switches"): the
// stop on unchanged results (step 6), where Eq. 21's tau* applies, the sign of step (2)'s
// deposit during the movement, Eq. 27's s; and the advice of a failed run.

#include <gtest/gtest.h>

#include <cmath>

#include "saco/core/params.hpp"
#include "saco/io/map_io.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using aco::Colony;
using aco::ColonyConfig;

ColonyConfig paper_config(const ParamOverrides& o = {}) {
    const PlannerInfo& info = find_planner("saco-paper");
    return aco::saco_config(resolve_params(info.name, info.params, o));
}

PlanResult plan(const std::string& planner, const ParamOverrides& o, const Problem& p,
                std::uint64_t seed = 1) {
    PlanContext ctx;
    ctx.seed = seed;
    return make_planner(planner, o)->plan(p, ctx);
}

TEST(Readings, DefaultsAreThePaperLiteralOnes) {
    const ColonyConfig c = paper_config();
    EXPECT_EQ(c.stagnation, 0);
    EXPECT_EQ(c.adjust, aco::AdjustWhere::Every);
    EXPECT_EQ(c.local_rule, aco::LocalRule::TowardTau0);
    EXPECT_EQ(c.theta_from, aco::ThetaFrom::Previous);
    const ColonyConfig r =
        paper_config({{"adjust", "deposited"}, {"local", "deposit"}, {"theta_from", "start"}});
    EXPECT_EQ(r.adjust, aco::AdjustWhere::Deposited);
    EXPECT_EQ(r.local_rule, aco::LocalRule::Deposit);
    EXPECT_EQ(r.theta_from, aco::ThetaFrom::Start);
}

// Step (6), "until ... the iteration results are consistently the same for multiple
// generations": with stagnation=K the run ends K iterations after the best last changed.
TEST(Readings, StagnationStopsSacoPaperOnUnchangedResults) {
    const Grid g = test::random_grid(20, 20, 0.2, 7);
    const Problem p{g, {0, 0}, {19, 19}};
    const PlanResult all = plan("saco-paper", {{"iterations", "60"}}, p);
    const PlanResult stop = plan("saco-paper", {{"iterations", "60"}, {"stagnation", "6"}}, p);
    ASSERT_TRUE(all.solved() && stop.solved());
    EXPECT_EQ(all.stats.iterations, 60u);
    EXPECT_EQ(all.stop_reason, StopReason::IterationLimit);
    ASSERT_EQ(stop.stop_reason, StopReason::Stagnation);
    ASSERT_TRUE(stop.stats.best_found_at_iteration.has_value());
    EXPECT_EQ(stop.stats.iterations, *stop.stats.best_found_at_iteration + 6);
    EXPECT_LT(stop.stats.ant_steps, all.stats.ant_steps);
}

// Eq. 21's tau* on every edge pulls every edge towards sqrt(tau_max); read as applying where
// the deposit was made, the edges without one evaporate (Eq. 15) and the trail stands out.
TEST(Readings, AdjustDepositedLiftsOnlyTheEdgesWithADeposit) {
    const Grid g = test::grid_from_rows({"....", "....", "...."});
    const Problem p{g, {0, 0}, {3, 2}};
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 1}, {3, 2}};
    const double d = 1.0 / (1.0 + 2.0 * std::sqrt(2.0));  // Q / L, Eq. 17
    for (const char* where : {"every", "deposited"}) {
        const ColonyConfig c = paper_config({{"adjust", where}});
        Colony colony(c);
        colony.prepare(p);
        colony.update_pheromone({path});
        const double on = aco::adjusted_update(c.tau0, d, c.rho, c.tau_min, c.tau_max);
        EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), on) << where;  // E, on the path
        const double off = std::string(where) == "every"
                               ? aco::adjusted_update(c.tau0, 0.0, c.rho, c.tau_min, c.tau_max)
                               : (1.0 - c.rho) * c.tau0;
        EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), off) << where;  // S, off the path
        EXPECT_DOUBLE_EQ(colony.pheromone({2, 2}, 0), off) << where;  // a background edge
    }
    // The paper-literal reading: an edge off the path rests at sqrt(tau_max) = tau0.
    EXPECT_DOUBLE_EQ(aco::adjusted_update(2.0, 0.0, 0.5, 1e-12, 4.0), 2.0);
}

// Step (2)'s "ants deposit pheromones during the movement" with a deposit's sign.
TEST(Readings, LocalDepositAddsXiTau0UpToTauMax) {
    const Grid g = test::grid_from_rows({"....", "....", "...."});
    const Problem p{g, {0, 0}, {3, 2}};
    for (const char* rule : {"acs", "deposit"}) {
        const ColonyConfig c = paper_config({{"xi", "0.25"}, {"local", rule}});
        Colony colony(c);
        colony.prepare(p);
        colony.set_pheromone({0, 0}, 0, 3.0);
        colony.set_pheromone({1, 0}, 1, 3.9);
        colony.local_update({{0, 0}, {1, 0}, {2, 1}});
        if (std::string(rule) == "acs") {
            EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 0.75 * 3.0 + 0.25 * c.tau0);
        } else {
            EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 0), 3.0 + 0.25 * c.tau0);
            EXPECT_DOUBLE_EQ(colony.pheromone({1, 0}, 1), c.tau_max);  // Eq. 21's bound
        }
        EXPECT_DOUBLE_EQ(colony.pheromone({0, 0}, 2), c.tau0);  // not walked
    }
}

// Eq. 27's theta with s = the cell before i (the turn from the previous move) or s = the
// path's start. At (2,2), reached from (2,1) by a move S, with the start at (0,0): going on S is
// straight for the first reading, SE continues the line from the start for the second.
TEST(Readings, ThetaFromStartMeasuresTheTurnFromTheLineToTheStart) {
    const Grid g = test::grid_from_rows({".....", ".....", ".....", ".....", "....."});
    const Problem p{g, {0, 0}, {4, 4}};
    constexpr int kS = 2, kSE = 1, kE = 0;
    for (const char* from : {"previous", "start"}) {
        const ColonyConfig c =
            paper_config({{"theta_from", from}, {"beta", "0"}, {"epsilon", "0"}, {"pocket", "0"}});
        Colony colony(c);
        colony.prepare(p);
        const auto w = colony.transition_weights({2, 2}, kS);
        ASSERT_GT(w[kS], 0.0);
        ASSERT_GT(w[kSE], 0.0);
        if (std::string(from) == "previous") {
            EXPECT_GT(w[kS], w[kSE]) << from;
            EXPECT_NEAR(w[kS] / w[kSE], std::pow(aco::mu_turn(0) / aco::mu_turn(1), 3), 1e-9);
        } else {
            EXPECT_GT(w[kSE], w[kS]) << from;
            // S and E are both 45 degrees off the line from the start.
            EXPECT_NEAR(w[kS] / w[kE], 1.0, 1e-12);
            EXPECT_NEAR(w[kSE] / w[kS], std::pow(aco::mu_turn(0) / aco::mu_turn(1), 3), 1e-9);
        }
    }
}

// Each switch reaches a run: the same seed, another result.
TEST(Readings, EachSwitchChangesARun) {
    const Grid g = test::random_grid(24, 24, 0.2, 5);
    const Problem p{g, {0, 0}, {23, 23}};
    const PlanResult a = plan("saco-paper", {}, p, 3);
    ASSERT_TRUE(a.solved());
    for (const ParamOverrides& o : std::vector<ParamOverrides>{
             {{"adjust", "deposited"}}, {{"local", "deposit"}}, {{"theta_from", "start"}}}) {
        const PlanResult r = plan("saco-paper", o, p, 3);
        EXPECT_NE(r.stats.ant_steps, a.stats.ant_steps) << o[0].first;
    }
}

// A failed run suggests what was measured to solve such maps (docs/planners/saco-paper.md,
// "When it finds nothing"): engine=1, not the single features measured not to help.
TEST(Readings, AFailedRunSuggestsWhatWasMeasuredToHelp) {
    const Grid g = read_map(test::map_path("movingai/hrt201d.map")).grid;
    const Problem p{g, {5, 38}, {285, 184}};
    const ParamOverrides few = {{"iterations", "2"}, {"ants", "5"}};
    const PlanResult r = plan("saco-paper", few, p);
    ASSERT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_NE(r.diagnosis.find("dead-ended"), std::string::npos) << r.diagnosis;
    EXPECT_NE(r.diagnosis.find("engine=1"), std::string::npos) << r.diagnosis;
    for (const char* alone : {"backtrack=1", "goal=field", "prune=1"})
        EXPECT_EQ(r.diagnosis.find(alone), std::string::npos) << alone << ": " << r.diagnosis;
    ParamOverrides engine = few;
    engine.emplace_back("engine", "1");
    const PlanResult e = plan("saco-paper", engine, p);
    EXPECT_TRUE(e.solved()) << e.diagnosis;
    // With the features on, nothing of them is suggested.
    EXPECT_TRUE(e.diagnosis.empty());
}

}  // namespace
}  // namespace saco
