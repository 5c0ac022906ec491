// The colony engine's guidance features: Eq. 25 with the exact cost-to-go and in its detour form,
// the (1 + delta) corridor, the same features on aco and iaco, the diagnosis of a failed colony,
// and the working-memory estimate.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "saco/core/error.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco::aco {
namespace {

using test::probabilities;

double length_of(const PlanResult& r) {
    return compute_metrics(std::span<const Cell>(r.path)).length;
}

// A wall between the start and the goal: the straight line points into it, the cost-to-go
// around it does not.
const std::vector<std::string> kWall = {
    ".......",  //
    ".#####.",  //
    ".......",
};

ColonyConfig guided(GoalDistance distance, GoalForm form) {
    ColonyConfig c;
    c.lambda = 4;
    c.w_d = 1;
    c.goal_distance = distance;
    c.goal_form = form;
    return c;
}

TEST(AcoGuidance, Eq25WithTheCostToGoInTheDetourForm) {
    // From (3,2) below the wall's middle to the goal (3,0) above it: the way round is 4 + 2 sqrt2
    // either way; a move away from both ends of the wall makes a detour.
    const Grid g = test::grid_from_rows(kWall);
    Colony colony(guided(GoalDistance::Field, GoalForm::Detour));
    colony.prepare(Problem{g, {3, 2}, {3, 0}});
    const auto w = colony.transition_weights({3, 2}, -1);
    // East to (4,2) and west to (2,2) are on shortest paths (detour 0): eta = 1 / (1 * 1).
    const double h_here = shortest_distances(g, {3, 0}, {})[2 * 7 + 3];
    for (int d = 0; d < 8; ++d) {
        const Cell j = step({3, 2}, d);
        if (!g.is_free(j) || !MotionModel{}.can_step(g, {3, 2}, d)) {
            EXPECT_EQ(w[d], 0.0) << d;
            continue;
        }
        const double h_j =
            shortest_distances(g, {3, 0}, {})[static_cast<std::size_t>(j.y) * 7 + j.x];
        const double detour = step_length(d) + h_j - h_here;
        const double eta = 1.0 / (step_length(d) + 4.0 * detour);
        EXPECT_NEAR(w[d], std::pow(eta, 7), 1e-12 * std::pow(eta, 7)) << d;  // tau0 = 1
    }
    EXPECT_NEAR(w[0], 1.0, 1e-12);  // east: no detour
    EXPECT_NEAR(w[4], 1.0, 1e-12);  // west: no detour
}

TEST(AcoGuidance, TheFieldSeesAroundTheWallWhereTheStraightLineDoesNot) {
    const Grid g = test::grid_from_rows(kWall);
    // At (2,2) heading for (3,0) above the wall: the straight line favours going east, under
    // the wall's long side; the cost-to-go favours west, round its nearer end (7 moves, not 9).
    Colony euclid(guided(GoalDistance::Euclidean, GoalForm::Absolute));
    Colony field(guided(GoalDistance::Field, GoalForm::Absolute));
    const Problem p{g, {2, 2}, {3, 0}};
    euclid.prepare(p);
    field.prepare(p);
    const auto pe = probabilities(euclid.transition_weights({2, 2}, -1));
    const auto pf = probabilities(field.transition_weights({2, 2}, -1));
    EXPECT_LT(pe[4], pe[0]);
    EXPECT_GT(pf[4], pf[0]);
    // West (d = 4) leads round the wall's left end; east (d = 0) along its underside.
    EXPECT_GT(pf[4] / pf[0], pe[4] / pe[0]);
}

TEST(AcoGuidance, ADetourFreeMoveKeepsItsPullFarFromTheGoal) {
    // Eq. 25 as printed loses its pull with distance: on a long corridor the ratio between the
    // move towards the goal and the move away tends to 1; the detour form keeps it fixed.
    const Grid g(400, 3);
    const Problem near{g, {5, 1}, {0, 1}};
    const Problem far{g, {395, 1}, {0, 1}};
    for (const GoalForm form : {GoalForm::Absolute, GoalForm::Detour}) {
        Colony c(guided(GoalDistance::Field, form));
        c.prepare(near);
        const auto wn = c.transition_weights(near.start, -1);
        c.prepare(far);
        const auto wf = c.transition_weights(far.start, -1);
        const double ratio_near = wn[4] / wn[0], ratio_far = wf[4] / wf[0];  // west / east
        if (form == GoalForm::Absolute) {
            EXPECT_LT(ratio_far, 1.1);  // nearly no pull 395 cells away
            EXPECT_GT(ratio_near, 10.0);
        } else {
            EXPECT_NEAR(ratio_far, ratio_near, 1e-9 * ratio_near);
            EXPECT_GT(ratio_far, 1e4);  // (1 + 4 * 2)^7
        }
    }
}

// With delta = 0 only the cells of shortest paths remain: the colony must still find one, on
// every map and corner rule, which fails if the corridor ever drops a cell of a shortest path.
TEST(AcoGuidance, ZeroWidthCorridorKeepsEveryShortestPath) {
    auto astar = make_planner("astar");
    int solved = 0;
    for (std::uint64_t seed = 1; seed <= 15; ++seed) {
        const Grid g = test::random_grid(30, 24, 0.3, seed);
        for (const CornerRule rule :
             {CornerRule::NoCornerCutting, CornerRule::AllowIfOneSideFree, CornerRule::Allow}) {
            const Problem p{g, {0, 0}, {29, 23}, {Connectivity::Eight, rule}};
            const PlanResult best = astar->plan(p, {});
            auto saco = make_planner("saco", {{"corridor", "0"}, {"stagnation", "5"}});
            const PlanResult r = saco->plan(p, {});
            ASSERT_EQ(r.solved(), best.solved()) << seed;
            if (!best.solved()) continue;
            EXPECT_NEAR(length_of(r), best.cost, 1e-9) << seed;
            ++solved;
        }
    }
    EXPECT_GT(solved, 10);
}

TEST(AcoGuidance, TheCorridorHoldsFewerCellsThanTheMap) {
    const Grid g(120, 60);
    const Problem p{g, {0, 30}, {119, 30}};
    auto narrow = make_planner("saco", {{"corridor", "0.01"}, {"iterations", "2"}});
    auto wide = make_planner("saco", {{"corridor", "-1"}, {"iterations", "2"}});
    const PlanResult a = narrow->plan(p, {});
    const PlanResult b = wide->plan(p, {});
    ASSERT_TRUE(a.solved() && b.solved());
    EXPECT_EQ(b.stats.region_cells, 120u * 60u);
    EXPECT_LT(a.stats.region_cells, b.stats.region_cells / 2);
    EXPECT_GT(a.stats.region_cells, 119u);
}

// A comb: the straight line to the goal leads into the teeth. Eq. 13 has no goal term, so the
// paper's ACO ants walk into a tooth (or back against the wall) and stop there: on this comb of
// 15 teeth all 50 ants of each of seeds 1-20 do. The engine features get the same planner
// through.
const std::vector<std::string> kComb = {
    "...............................",  //
    ".#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.",  //
    ".#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.",  //
    ".#.#.#.#.#.#.#.#.#.#.#.#.#.#.#.",  //
    "##############################.",  //
    "...............................",
};

TEST(AcoGuidance, PaperAcoDeadEndsAndSaysWhyAndWhatHelps) {
    const Grid g = test::grid_from_rows(kComb);
    const Problem p{g, {0, 5}, {0, 3}};
    auto aco = make_planner("aco", {{"iterations", "5"}, {"ants", "10"}});
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        PlanContext ctx;
        ctx.seed = seed;
        const PlanResult r = aco->plan(p, ctx);
        ASSERT_EQ(to_string(r.status), to_string(PlanStatus::NotFound)) << "seed " << seed;
        EXPECT_EQ(r.stats.dead_end_ants, 50u) << "seed " << seed;
        // Why: the counts of the ants' fates.
        EXPECT_EQ(r.diagnosis.rfind("no ant reached the goal in 5 iterations: 50 of 50 ants "
                                    "dead-ended (every move taboo or refused), 0 over the range "
                                    "limit, 0 at the step limit; ",
                                    0),
                  0u)
            << r.diagnosis;
        // What helps: the feature set measured to solve such maps (saco-paper.md, "When it
        // finds nothing"), not the single features measured not to.
        EXPECT_NE(r.diagnosis.find("engine=1"), std::string::npos) << r.diagnosis;
        EXPECT_EQ(r.diagnosis.find("goal=field"), std::string::npos) << r.diagnosis;
    }
    for (const char* name : {"aco", "iaco"}) {
        const std::string weight = std::string(name) == "aco" ? "lambda" : "omega2";
        const std::vector<ParamOverrides> helps = {{{"engine", "1"}},
                                                   {{"backtrack", "1"}},
                                                   {{"goal", "field"},
                                                    {"goal_form", "detour"},
                                                    {"backtrack", "1"},
                                                    {"prune", "1"},
                                                    {weight, "4"}}};
        for (ParamOverrides o : helps) {
            o.emplace_back("iterations", "5");
            o.emplace_back("ants", "10");
            for (std::uint64_t seed = 1; seed <= 3; ++seed) {
                PlanContext ctx;
                ctx.seed = seed;
                const PlanResult f = make_planner(name, o)->plan(p, ctx);
                EXPECT_TRUE(f.solved()) << name << " " << o[0].first << ": " << f.diagnosis;
                EXPECT_TRUE(f.diagnosis.empty());
            }
        }
    }
}

TEST(AcoGuidance, TheDiagnosisOfAStepLimit) {
    const Grid g(30, 3);
    const PlanResult r = make_planner("aco", {{"iterations", "2"}, {"max_steps", "3"}})
                             ->plan(Problem{g, {0, 1}, {29, 1}}, {});
    ASSERT_EQ(r.status, PlanStatus::NotFound);
    EXPECT_NE(r.diagnosis.find("at the step limit"), std::string::npos) << r.diagnosis;
    EXPECT_NE(r.diagnosis.find("max_steps"), std::string::npos) << r.diagnosis;
}

TEST(AcoGuidance, MemoryEstimateFollowsTheTables) {
    const Grid g(1000, 1000);
    ColonyConfig paper;  // no field, no corridor, no pruning
    ColonyConfig engine = paper;
    engine.goal_distance = GoalDistance::Field;
    engine.lambda = 4;
    engine.corridor = 0.05;
    const double padded = 1002.0 * 1002.0;
    const double base = colony_memory_bytes(paper, g, 1);
    // Per padded cell: free byte, mask, row index, one stamp (4), a BFS (5); per free cell one
    // row (40); one longest path (1 byte per cell); per ant 40 bytes; the trace.
    const double expected = padded * (1 + 1 + 4 + 4 + 5) + 1e6 * 40 + (1e6 + 2) + 40 * 40;
    EXPECT_NEAR(base, expected, 60 * sizeof(TracePoint) + 1.0);
    EXPECT_NEAR(colony_memory_bytes(paper, g, 3) - base, 2 * 4.0 * padded + 2 * (1e6 + 2), 1.0);
    // The fields (4 bytes each) and their buckets (4 bytes a cell, two searches) instead of
    // the BFS's 5 bytes.
    EXPECT_NEAR(colony_memory_bytes(engine, g, 1) - base, padded * (4 + 4 + 8 - 5), 1.0);
    EXPECT_THROW(check_resources("saco", engine, g, 1, ResourceLimits{16 << 20, 1e12}), LimitError);
    EXPECT_NO_THROW(check_resources("saco", engine, g, 1, ResourceLimits{128 << 20, 1e12}));
}

}  // namespace
}  // namespace saco::aco
