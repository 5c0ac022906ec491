// The colony planners end to end: statuses, determinism (same seed, any thread count), seeded
// golden results and statistics over fixed seeds against the paper's figures and the optimum.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/registry.hpp"
#include "support/colony_replay.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

Grid read_matrix(const std::string& relative) { return read_map(test::map_path(relative)).grid; }

Grid read_movingai(const std::string& relative) {
    std::ifstream in(test::map_path(relative));
    std::string line;
    int w = 0, h = 0;
    while (std::getline(in, line) && line != "map") {
        std::istringstream is(line);
        std::string key;
        is >> key;
        if (key == "height") is >> h;
        if (key == "width") is >> w;
    }
    Grid g(w, h);
    for (int y = 0; y < h && std::getline(in, line); ++y)
        for (int x = 0; x < w; ++x)
            if (line[x] != '.' && line[x] != 'G' && line[x] != 'S') g.set_blocked({x, y});
    return g;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Problem corners(const Grid& g) { return Problem{g, {0, 0}, {g.width() - 1, g.height() - 1}}; }

ParamOverrides paper_config(int n) {
    if (n == 30) return {{"ants", "100"}, {"iterations", "150"}};
    if (n == 40) return {{"ants", "100"}, {"iterations", "400"}};
    return {{"ants", "40"}, {"iterations", "60"}};
}

struct Summary {
    int solved = 0;
    std::vector<double> length, inflections, turn_deg;
};

Summary run_seeds(const std::string& planner, const Problem& p, const ParamOverrides& o,
                  int seeds) {
    Summary s;
    auto pl = make_planner(planner, o);
    for (int seed = 1; seed <= seeds; ++seed) {
        PlanContext c;
        c.seed = static_cast<std::uint64_t>(seed);
        const PlanResult r = pl->plan(p, c);
        if (!r.solved()) continue;
        EXPECT_TRUE(check_path(p, r.path).ok) << planner << ": " << check_path(p, r.path).problem;
        ++s.solved;
        const PathMetrics m = compute_metrics(std::span<const Cell>(r.path));
        s.length.push_back(m.length);
        s.inflections.push_back(m.inflection_points);
        s.turn_deg.push_back(m.turn_deg);
    }
    return s;
}

void expect_same(const PlanResult& a, const PlanResult& b) {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.stop_reason, b.stop_reason);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.stats.ant_steps, b.stats.ant_steps);
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
    EXPECT_EQ(a.stats.dead_end_ants, b.stats.dead_end_ants);
    EXPECT_EQ(a.stats.best_found_at_iteration, b.stats.best_found_at_iteration);
    ASSERT_EQ(a.trace.size(), b.trace.size());
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
        EXPECT_EQ(a.trace[i].best_fitness, b.trace[i].best_fitness);
        EXPECT_EQ(a.trace[i].mean_fitness, b.trace[i].mean_fitness);
        EXPECT_EQ(a.trace[i].best_so_far_fitness, b.trace[i].best_so_far_fitness);
        EXPECT_EQ(a.trace[i].successful_ants, b.trace[i].successful_ants);
    }
}

const char* const kColony[] = {"aco", "iaco", "saco", "saco-paper"};

// saco as the paper writes it (Eqs. 20-21 with Q = 1, all successful ants deposit, ants stop at
// dead ends, pure Eq. 28 roulette) with the previous engineer's zeta and equal fitness weights:
// docs/planners/saco.md, "The paper-literal configuration".
const char* const kPaperLiteral =
    "update=adjusted deposit=all backtrack=0 q0=0 zeta=0.3 w_turn=1 stagnation=0 iterations=60 "
    "lambda=2 goal=euclid goal_form=absolute corridor=-1";

TEST(Colony, RegisteredWithTheirTables) {
    for (const char* name : kColony) {
        const PlannerInfo& info = find_planner(name);
        EXPECT_TRUE(info.traits.stochastic);
        EXPECT_FALSE(info.traits.optimal);
        const auto has = [&](const char* key) {
            return std::any_of(info.params.begin(), info.params.end(),
                               [&](const ParamSpec& s) { return s.key == key; });
        };
        for (const char* key : {"ants", "iterations", "alpha", "beta", "rho", "q", "stagnation"})
            EXPECT_TRUE(has(key)) << name << " " << key;
    }
    EXPECT_NE(make_planner("saco")->name(), "aco");
}

TEST(Colony, Statuses) {
    const Grid g = test::grid_from_rows({"..#..", "..#..", "..#.."});
    for (const char* name : kColony) {
        auto pl = make_planner(name);
        EXPECT_EQ(pl->plan(Problem{g, {0, 0}, {4, 0}}, {}).status, PlanStatus::NoPath) << name;
        EXPECT_EQ(pl->plan(Problem{g, {2, 0}, {0, 0}}, {}).status, PlanStatus::InvalidStart);
        EXPECT_EQ(pl->plan(Problem{g, {0, 0}, {9, 9}}, {}).status, PlanStatus::InvalidGoal);
        const PlanResult same = pl->plan(Problem{g, {1, 1}, {1, 1}}, {});
        EXPECT_TRUE(same.solved());
        EXPECT_EQ(same.path, (std::vector<Cell>{{1, 1}}));
    }
}

// Eq. 4 must constrain: on an open 8x8 map (optimum 7 sqrt 2 = 9.90) aco's weak heuristic
// prefers straight moves and returns 13.41 without a limit; with L_max = 13, between the two,
// it must return a path within the limit (12.83: two diagonals more). Just below the optimum no
// path is feasible, and no colony planner may report one.
TEST(Colony, RangeLimitEq4ConstrainsThePathAndBelowTheOptimumNothingIsFound) {
    const Grid g(8, 8);
    Problem p = corners(g);
    const double optimum = make_planner("astar")->plan(p, {}).cost;
    ASSERT_NEAR(optimum, 7 * kSqrt2, 1e-9);
    constexpr double kLimit = 13.0;
    PlanContext c;
    c.seed = 1;
    const PlanResult free_run = make_planner("aco")->plan(p, c);
    ASSERT_TRUE(free_run.solved());
    ASSERT_GT(compute_metrics(std::span<const Cell>(free_run.path)).length, kLimit)
        << "the limit would not constrain this run";
    p.constraints.max_length = kLimit;
    const PlanResult limited = make_planner("aco")->plan(p, c);
    ASSERT_EQ(limited.status, PlanStatus::Solved) << limited.diagnosis;
    EXPECT_TRUE(check_path(p, limited.path).ok);
    const double length = compute_metrics(std::span<const Cell>(limited.path)).length;
    EXPECT_LE(length, kLimit);
    EXPECT_GE(length, optimum - 1e-9);
    // Every colony planner: a path within the limit or none.
    for (const char* name : kColony) {
        const PlanResult r = make_planner(name)->plan(p, c);
        if (r.solved()) {
            EXPECT_LE(compute_metrics(std::span<const Cell>(r.path)).length, kLimit) << name;
        }
    }

    p.constraints.max_length = optimum - 1e-6;
    for (const char* name : kColony) {
        const PlanResult r = make_planner(name)->plan(p, c);
        EXPECT_TRUE(r.status == PlanStatus::NotFound || r.status == PlanStatus::NoPath)
            << name << ": " << to_string(r.status);
        EXPECT_TRUE(r.path.empty()) << name;
        if (r.status == PlanStatus::NotFound) {
            EXPECT_NE(r.diagnosis.find("max-length"), std::string::npos)
                << name << ": " << r.diagnosis;
        }
    }
}

TEST(Colony, TurnLimitEq5HoldsOnEveryPath) {
    const Grid g = read_matrix("classic/classic20.txt");
    Problem p = corners(g);
    p.constraints.max_turn_deg = 90.0;
    // With the engine features (backtracking ants) every planner must find a path; every path
    // found, with or without them, honours the limit.
    for (const char* name : kColony) {
        for (const char* engine : {"1", "0"}) {
            const PlanResult r = make_planner(name, {{"engine", engine}})->plan(p, {});
            if (engine[0] == '1') {
                ASSERT_TRUE(r.solved()) << name;
            }
            if (!r.solved()) continue;
            EXPECT_TRUE(check_path(p, r.path).ok) << name;
            EXPECT_LE(compute_metrics(std::span<const Cell>(r.path)).max_turn_deg, 90.0 + 1e-9)
                << name << " engine=" << engine;
        }
    }
}

TEST(Colony, StopsOnStagnationAndCancellation) {
    const Grid g = read_matrix("paper/paper20_recon.txt");
    const Problem p = corners(g);
    const PlanResult r = make_planner("saco", {{"stagnation", "5"}})->plan(p, {});
    ASSERT_TRUE(r.solved());
    EXPECT_EQ(r.stop_reason, StopReason::Stagnation);
    EXPECT_EQ(r.stats.iterations, *r.stats.best_found_at_iteration + 5);
    EXPECT_EQ(r.trace.size(), r.stats.iterations);

    std::atomic<bool> cancel{true};
    StopCondition stop;
    stop.set_cancel_flag(&cancel);
    PlanContext c;
    c.stop = &stop;
    const PlanResult cancelled = make_planner("aco")->plan(p, c);
    EXPECT_EQ(cancelled.stop_reason, StopReason::Cancelled);
    EXPECT_EQ(cancelled.status, PlanStatus::NotFound);
}

// A run's statistics and trace against an independent account of the same run: the procedure
// done again through the hooks with its own bookkeeping of Eq. 22's bounds, Eq. 23's fitness,
// the bests and the counts (support/colony_replay.hpp), for the paper's planners and the
// engineered saco; then what the trace and the path alone must show.
TEST(Colony, StatsAndTraceAreConsistent) {
    const Grid g = read_matrix("paper/paper20_recon.txt");
    const Problem p = corners(g);
    const std::vector<std::pair<std::string, ParamOverrides>> runs = {
        {"saco-paper", {}}, {"aco", {}},
        {"iaco", {}},       {"saco", {{"stagnation", "0"}, {"iterations", "60"}}},
        {"saco", {}},  // the stagnation stop
    };
    for (const auto& [planner, o] : runs) {
        const std::string what = planner + (o.empty() ? "" : " " + o[0].first + "=" + o[0].second);
        auto pl = make_planner(planner, o);
        auto* colony_planner = dynamic_cast<aco::ColonyPlanner*>(pl.get());
        ASSERT_NE(colony_planner, nullptr);
        const aco::ColonyConfig& c = colony_planner->colony().config();
        PlanContext ctx;
        ctx.seed = 5;
        const PlanResult r = pl->plan(p, ctx);
        ASSERT_TRUE(r.solved()) << what;
        aco::Colony reference(c);
        test::expect_run_matches_replay(r, test::replay_colony(reference, p, ctx.seed), what);

        // From the trace and the path alone.
        ASSERT_EQ(r.trace.size(), r.stats.iterations) << what;
        std::uint64_t succeeded = 0;
        for (std::size_t i = 0; i < r.trace.size(); ++i) {
            const TracePoint& t = r.trace[i];
            EXPECT_EQ(t.iteration, i + 1) << what;
            EXPECT_EQ(t.best_length.has_value(), t.successful_ants > 0) << what << " " << i;
            if (t.successful_ants == 0) {
                EXPECT_EQ(t.best_fitness, c.penalty) << what << " " << i;  // Eq. 19
            }
            succeeded += t.successful_ants;
        }
        // No step or range limit: an ant that missed the goal dead-ended.
        EXPECT_EQ(succeeded + r.stats.dead_end_ants,
                  r.stats.iterations * static_cast<std::uint64_t>(c.ants))
            << what;
        EXPECT_EQ(r.stats.expansions, r.stats.ant_steps) << what;
        // A successful ant made at least the 19 moves from corner to corner.
        EXPECT_GE(r.stats.ant_steps, 19 * succeeded) << what;
        const std::uint64_t at = *r.stats.best_found_at_iteration;
        ASSERT_LE(at, r.stats.iterations) << what;
        if (c.stagnation > 0) {
            EXPECT_EQ(r.stop_reason, StopReason::Stagnation) << what;
            EXPECT_EQ(r.stats.iterations, at + static_cast<std::uint64_t>(c.stagnation)) << what;
        } else {
            EXPECT_EQ(r.stop_reason, StopReason::IterationLimit) << what;
            EXPECT_EQ(r.stats.iterations, static_cast<std::uint64_t>(c.iterations)) << what;
        }
        // Found in iteration `at` (0: step (1)'s initial path): without step (5) it is that
        // iteration's best ant; in that iteration it became the best so far.
        if (at > 0) {
            const TracePoint& found = r.trace[at - 1];
            ASSERT_TRUE(found.best_length.has_value()) << what;
            if (!c.iteration_smoothing) {
                EXPECT_EQ(*found.best_length, compute_metrics(std::span<const Cell>(r.path)).length)
                    << what;
                EXPECT_EQ(found.best_so_far_fitness, found.best_fitness) << what;
            }
        }
        if (c.fitness == aco::FitnessRule::Length) {
            EXPECT_NEAR(r.cost, compute_metrics(std::span<const Cell>(r.path)).length, 1e-9)
                << what;
        }
        // The reported cost is the best path's fitness under the final bounds.
        EXPECT_EQ(r.cost, r.trace.back().best_so_far_fitness) << what;
    }
}

// With the classic objective (fitness = length) the trace must agree exactly with the path: the
// best so far is the running minimum of the iteration bests, the reported path's length is the
// overall minimum, and it was first reached in best_found_at_iteration.
TEST(Colony, TraceBestIsTheRunningMinimumAndThePathsLength) {
    const Grid g = read_matrix("paper/paper20_recon.txt");
    for (const char* name : {"aco", "iaco"}) {
        PlanContext c;
        c.seed = 3;
        const PlanResult r = make_planner(name)->plan(corners(g), c);
        ASSERT_TRUE(r.solved()) << name;
        ASSERT_EQ(r.trace.size(), 60u) << name;
        const double length = compute_metrics(std::span<const Cell>(r.path)).length;
        EXPECT_NEAR(r.cost, length, 1e-9) << name;
        double running = 10000.0;  // Eq. 19's penalty: no ant succeeded yet
        std::uint64_t first_at = 0;
        double lowest_mean = 1e300;
        for (const TracePoint& t : r.trace) {
            if (t.best_fitness < running) {
                running = t.best_fitness;
                first_at = t.iteration;
            }
            EXPECT_EQ(t.best_so_far_fitness, running) << name << " iteration " << t.iteration;
            if (t.best_length) {
                EXPECT_EQ(*t.best_length, t.best_fitness) << name << " iteration " << t.iteration;
            }
            lowest_mean = std::min(lowest_mean, t.mean_fitness);
        }
        EXPECT_EQ(running, r.cost) << name;
        EXPECT_EQ(first_at, *r.stats.best_found_at_iteration) << name;
        // The ants are not all equal: some iteration's mean lies above the best found.
        EXPECT_GT(r.trace.front().mean_fitness, r.cost) << name;
    }
}

TEST(Colony, SameSeedSameResultAtAnyThreadCount) {
    const Grid g = read_matrix("paper/paper20_recon.txt");
    const Problem p = corners(g);
    for (const char* name : kColony) {
        auto pl = make_planner(name);
        PlanContext c;
        c.seed = 42;
        const PlanResult one = pl->plan(p, c);
        const PlanResult again = pl->plan(p, c);
        expect_same(one, again);
        for (int threads : {2, 3}) {
            c.threads = threads;
            expect_same(one, pl->plan(p, c));
        }
        c.threads = 1;
        c.seed = 43;
        EXPECT_NE(one.stats.ant_steps, pl->plan(p, c).stats.ant_steps) << name;
    }
}

TEST(Colony, BacktrackingRunsAreThreadCountIndependent) {
    // Backtracking ants walk very different distances, so the blocks of ants are unbalanced:
    // still the same results at 1, 2, 3 and 5 threads.
    const Grid g = read_movingai("movingai/maze-32-32-2.map");
    const Problem p{g, {19, 15}, {7, 10}};  // the last problem of maze-32-32-2-even-1.scen
    auto pl = make_planner("saco");
    PlanContext c;
    c.seed = 9;
    const PlanResult one = pl->plan(p, c);
    ASSERT_TRUE(one.solved());
    for (int threads : {2, 3, 5}) {
        c.threads = threads;
        expect_same(one, pl->plan(p, c));
    }
}

TEST(Colony, SplitSweepIsThreadCountIndependent) {
    // 256x256 cells: over 2^19 live edges at first, so the sweep is split into blocks across
    // the threads (and compacted back), unlike on the paper's maps.
    Grid g(256, 256);
    for (int y = 20; y < 236; ++y) g.set_blocked({128, y});
    const Problem p = corners(g);
    for (const char* name : {"aco", "saco"}) {
        auto pl = make_planner(name, {{"ants", "6"}, {"iterations", "30"}, {"stagnation", "0"}});
        PlanContext c;
        c.seed = 5;
        const PlanResult one = pl->plan(p, c);
        for (int threads : {2, 3}) {
            c.threads = threads;
            expect_same(one, pl->plan(p, c));
        }
    }
}

TEST(Colony, SeededGoldenResults) {
    // Snapshots: a change of any of these numbers is a change of behaviour (or of the RNG).
    const Grid g = read_matrix("paper/paper20_recon.txt");
    const Problem p = corners(g);
    struct Golden {
        const char* planner;
        const char* params;
        double length;
        std::uint64_t ant_steps;
    };
    for (const Golden& gold : {Golden{"aco", "", 55.414213562373092, 93180},
                               Golden{"iaco", "", 55.071067811865468, 104274},
                               Golden{"saco", "", 28.627416997969529, 44881},
                               Golden{"saco", kPaperLiteral, 29.213203435596434, 62671},
                               Golden{"saco-paper", "", 28.627416997969529, 71787}}) {
        PlanContext c;
        c.seed = 1;
        ParamOverrides o;
        std::istringstream is(gold.params);
        for (std::string kv; is >> kv;) o.push_back(split_param(kv));
        const PlanResult r = make_planner(gold.planner, o)->plan(p, c);
        ASSERT_TRUE(r.solved()) << gold.planner;
        EXPECT_NEAR(compute_metrics(std::span<const Cell>(r.path)).length, gold.length, 1e-9)
            << gold.planner << " " << gold.params;
        EXPECT_EQ(r.stats.ant_steps, gold.ant_steps) << gold.planner << " " << gold.params;
    }
}

// The paper's Tables 4, 6, 8 (published SACO figures, data/maps/paper_paths.json) against
// saco-paper, the paper's SACO as printed, on the reconstructed maps at the paper's M and T, 20
// seeds. The maps keep the published paths free (the published figures are reachable; the
// optimum is 28.63, 42.77 and 56.91) and are the tuning maps of the engineered saco
// (bench/tuning/tuning_set.json); saco-paper's values are the paper's tables and neutral
// readings, none tuned there. Measured: 28.63, 44.53, 56.91 with 5 inflection points each.
TEST(ColonyStatistics, SacoPaperAgainstThePaperOnItsMaps) {
    const struct {
        int n;
        double length;       // published
        double inflections;  // published
        bool meets_length;   // saco-paper's median length at or below the published one
    } table[] = {{20, 28.63, 5, true}, {30, 43.94, 12, false}, {40, 58.08, 10, true}};
    for (const auto& row : table) {
        const Grid g = read_matrix("paper/paper" + std::to_string(row.n) + "_recon.txt");
        const Summary s = run_seeds("saco-paper", corners(g), paper_config(row.n), 20);
        EXPECT_EQ(s.solved, 20) << row.n;
        EXPECT_LE(median(s.inflections), row.inflections) << row.n;
        if (row.meets_length) {
            EXPECT_LE(median(s.length), row.length + 1e-6) << row.n;
        } else {
            // 30x30: saco-paper misses the published 43.94 (median 44.53, 1.3% over; the
            // optimum is 42.77). Should it meet the figure one day, this fails: then say so in
            // docs/planners/saco.md and here.
            EXPECT_GT(median(s.length), row.length) << row.n << ": saco-paper meets the figure now";
            EXPECT_LE(median(s.length), 1.02 * row.length) << row.n;
        }
    }
}

// The engineered saco (not the paper's procedure: its defaults were tuned on these very maps,
// bench/tuning/tuning_set.json) meets the published SACO figures there.
TEST(ColonyStatistics, EngineeredSacoMeetsThePaperOnItsTuningMaps) {
    const struct {
        int n;
        double length;
        double inflections;
    } table[] = {{20, 28.63, 5}, {30, 43.94, 12}, {40, 58.08, 10}};
    for (const auto& row : table) {
        const Grid g = read_matrix("paper/paper" + std::to_string(row.n) + "_recon.txt");
        const Summary s = run_seeds("saco", corners(g), paper_config(row.n), 20);
        EXPECT_EQ(s.solved, 20) << row.n;
        EXPECT_LE(median(s.length), row.length + 1e-6) << row.n;
        EXPECT_LE(median(s.inflections), row.inflections) << row.n;
    }
}

/// Each planner's median Eq. 23 fitness over its 20 seeds, with one set of bounds over every
/// path of the three. A seed that found no path counts as worse than every path (aco and iaco
/// ants die in dead ends: that is their result, not a run to drop).
std::vector<double> median_fitness(const Summary (&all)[3]) {
    aco::FitnessBounds bounds;
    for (const Summary& s : all)
        for (std::size_t i = 0; i < s.length.size(); ++i) bounds.add(s.length[i], s.turn_deg[i]);
    std::vector<double> med;
    for (const Summary& s : all) {
        std::vector<double> fit(20, std::numeric_limits<double>::infinity());
        for (std::size_t i = 0; i < s.length.size(); ++i)
            fit[i] = aco::paper_fitness(true, s.length[i], s.turn_deg[i], bounds, {});
        med.push_back(median(fit));
    }
    return med;
}

// The paper's claim (Tables 4, 6, 8): SACO's paths are better than ACO's and IACO's. Here the
// paper-literal planners (saco-paper, aco, iaco) at the paper's M and T, 20 seeds, on the
// reconstructed maps (the tuning maps of the engineered saco, not of these planners), on
// Eq. 23's fitness over one set of bounds per map: every path of the three planners. Measured
// medians (aco, iaco, saco-paper): 1.20, 1.35, 0 on 20x20; 1.52, 1.36, 0 on 30x30; on 40x40 aco
// and iaco solve 7 and 4 of 20 (median +inf), saco-paper 20.
TEST(ColonyStatistics, SacoPaperBeatsAcoAndIacoOnThePaperFitness) {
    for (int n : {20, 30, 40}) {
        const Grid g = read_matrix("paper/paper" + std::to_string(n) + "_recon.txt");
        const Problem p = corners(g);
        const Summary all[] = {run_seeds("aco", p, paper_config(n), 20),
                               run_seeds("iaco", p, paper_config(n), 20),
                               run_seeds("saco-paper", p, paper_config(n), 20)};
        const std::vector<double> med = median_fitness(all);
        EXPECT_EQ(all[2].solved, 20) << n;
        EXPECT_LT(med[2], med[0]) << n;
        EXPECT_LT(med[2], med[1]) << n;
    }
}

// The same comparison for the engineered saco (not the paper's procedure) on paper20, one of the
// maps its defaults were tuned on: docs/planners/saco.md, "Paper maps".
TEST(ColonyStatistics, EngineeredSacoBeatsAcoAndIacoOnItsTuningMap) {
    const Grid g = read_matrix("paper/paper20_recon.txt");
    const Problem p = corners(g);
    const Summary all[] = {run_seeds("aco", p, paper_config(20), 20),
                           run_seeds("iaco", p, paper_config(20), 20),
                           run_seeds("saco", p, paper_config(20), 20)};
    const std::vector<double> med = median_fitness(all);
    EXPECT_EQ(all[2].solved, 20);
    EXPECT_LT(med[2], med[0]);
    EXPECT_LT(med[2], med[1]);
}

TEST(ColonyStatistics, SacoNearTheOptimumOnSmallMaps) {
    const Grid g = read_matrix("classic/classic10.txt");
    const Problem p = corners(g);
    const double optimum = make_planner("astar")->plan(p, {}).cost;
    const Summary s = run_seeds("saco", p, {}, 20);
    EXPECT_EQ(s.solved, 20);
    EXPECT_LE(median(s.length), 1.05 * optimum);
}

TEST(ColonyStatistics, SacoSolvesALongMazeProblem) {
    // maze512-1-0.map.scen, bucket 1196: 1-wide corridors, optimum about 4786. With saco's
    // defaults pruning and the corridor leave only the solution corridor (the ants have no
    // choice); so also without them (the ants walk the whole maze and must choose at every
    // junction), and with aco's ants, which have only backtracking to get out of dead ends.
    const Grid g = read_movingai("movingai/maze512-1-0.map");
    const Problem p{g, {314, 21}, {22, 13}};
    const double optimum = make_planner("astar")->plan(p, {}).cost;
    const auto free_cells = static_cast<std::uint64_t>(g.width()) * g.height() -
                            static_cast<std::uint64_t>(g.blocked_count());
    struct Run {
        const char* planner;
        ParamOverrides params;
        bool whole_map;  // nothing pruned: the ants choose
    };
    const Run runs[] = {
        {"saco", {}, false},
        {"saco", {{"prune", "0"}, {"corridor", "-1"}, {"backtrack", "1"}}, true},
        {"aco", {{"ants", "2"}, {"iterations", "1"}, {"prune", "0"}, {"backtrack", "1"}}, true},
    };
    for (const Run& run : runs) {
        PlanContext c;
        c.threads = 2;
        const PlanResult r = make_planner(run.planner, run.params)->plan(p, c);
        ASSERT_TRUE(r.solved()) << run.planner << " " << run.whole_map << ": " << r.diagnosis;
        EXPECT_TRUE(check_path(p, r.path).ok);
        EXPECT_LE(compute_metrics(std::span<const Cell>(r.path)).length, 1.10 * optimum);
        if (run.whole_map) {
            EXPECT_EQ(r.stats.region_cells, free_cells) << run.planner;
            EXPECT_EQ(r.stats.dead_end_ants, 0u) << run.planner;  // backtracking
        }
        if (std::string(run.planner) == "aco") {
            // Two ants without a goal term: they explored side branches and came back, many
            // more moves than the path has.
            EXPECT_GT(r.stats.ant_steps, 2 * 10 * (r.path.size() - 1));
        }
    }
}

// The experiment behind saco's defaults that the paper does not give (docs/planners/saco.md).
// Not run by default; reproduce with
//   aco_colony_test --gtest_also_run_disabled_tests --gtest_filter='*DefaultsExperiment*'
// Optional: SACO_TUNING="zeta=0.3 lambda=2;zeta=0.5" (configs separated by ';').
TEST(ColonyStatistics, DISABLED_DefaultsExperiment) {
    std::vector<std::string> configs = {"zeta=0.5 lambda=1",
                                        "zeta=0.3 lambda=1",
                                        "zeta=0.2 lambda=1",
                                        "zeta=0.3 lambda=2",
                                        "zeta=0.3 lambda=3",
                                        "zeta=0.35 lambda=2",
                                        "zeta=0.3 lambda=2 deposit=iteration-best",
                                        "zeta=0.3 lambda=2 tau_max=2 tau0=1.4142",
                                        "zeta=0.3 lambda=2 w_length=2"};
    if (const char* env = std::getenv("SACO_TUNING")) {
        configs.clear();
        std::stringstream ss(env);
        for (std::string item; std::getline(ss, item, ';');) configs.push_back(item);
    }
    for (const std::string& config : configs) {
        ParamOverrides base;
        std::istringstream is(config);
        for (std::string kv; is >> kv;) base.push_back(split_param(kv));
        std::string line = "[" + config + "]";
        for (int n : {20, 30, 40}) {
            const Grid g = read_matrix("paper/paper" + std::to_string(n) + "_recon.txt");
            ParamOverrides o = paper_config(n);
            o.insert(o.end(), base.begin(), base.end());
            const Summary s = run_seeds("saco", corners(g), o, 20);
            char buf[160];
            std::snprintf(buf, sizeof buf, "  %dx%d: solved %d/20 median length %.3f turns %.1f", n,
                          n, s.solved, s.solved ? median(s.length) : -1.0,
                          s.solved ? median(s.inflections) : -1.0);
            line += buf;
        }
        std::printf("%s\n", line.c_str());
    }
}

}  // namespace
}  // namespace saco
