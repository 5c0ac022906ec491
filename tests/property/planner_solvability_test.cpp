// Every registered planner solves every solvable problem under every corner rule: over random
// small maps (and random endpoints), when astar finds a path the planner must return Solved with
// a valid path (8-connected steps between free cells that the corner rule allows); when astar
// proves there is none, NoPath (a colony planner may say NotFound). Colony planners run with
// their default parameters and fixed seeds. A failure prints the map as a matrix file and the
// saco command that reproduces it.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "saco/core/rng.hpp"
#include "saco/io/matrix_map.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

constexpr CornerRule kCornerRules[] = {CornerRule::NoCornerCutting, CornerRule::AllowIfOneSideFree,
                                       CornerRule::Allow};
constexpr int kMaps = 200;

/// The map as the CLI reads a matrix file: one row per line, 1 = blocked.
std::string matrix_text(const Grid& g) {
    std::string text;
    for (std::int32_t y = 0; y < g.height(); ++y) {
        for (std::int32_t x = 0; x < g.width(); ++x) {
            text += x > 0 ? " " : "";
            text += g.is_blocked({x, y}) ? '1' : '0';
        }
        text += '\n';
    }
    return text;
}

/// A shell command line that reproduces one run with the saco binary.
std::string repro(const Problem& p, const std::string& planner, std::uint64_t seed) {
    std::string rows = matrix_text(p.grid);
    std::string escaped;
    for (char c : rows) escaped += c == '\n' ? std::string("\\n") : std::string(1, c);
    std::ostringstream out;
    out << "printf '" << escaped << "' > m.txt && saco plan m.txt --start " << p.start.x << ","
        << p.start.y << " --goal " << p.goal.x << "," << p.goal.y << " --corner "
        << to_string(p.motion.corner) << " --planner " << planner << " --seed " << seed;
    return out.str();
}

/// Checks one planner's result against astar's on the same problem; "" when consistent.
std::string disagreement(const PlannerInfo& info, const Problem& p, const PlanResult& ref,
                         const PlanResult& r) {
    const std::string got = std::string(to_string(r.status));
    if (ref.solved()) {
        if (!r.solved()) {
            return "astar finds a path of length " + std::to_string(ref.cost) + ", " + info.name +
                   " returns " + got + (r.diagnosis.empty() ? "" : " (" + r.diagnosis + ")");
        }
        const PathCheck check = check_path(p, r.path);
        if (!check.ok) return "invalid path: " + check.problem;
        return "";
    }
    if (r.solved()) return "astar proves there is no path, " + info.name + " returns one";
    if (r.status == PlanStatus::NoPath) return "";
    if (info.traits.stochastic && r.status == PlanStatus::NotFound) return "";
    return "astar proves there is no path, " + info.name + " returns " + got;
}

struct RandomProblem {
    Grid grid;
    Cell start, goal;
};

/// The problems: kMaps maps of 1..12 x 1..12 cells, density 0.1..0.5, each with two problems:
/// corner to corner (kept free by random_grid) and between two random free cells (possibly
/// equal).
std::vector<RandomProblem> suite() {
    std::vector<RandomProblem> out;
    for (int i = 0; i < kMaps; ++i) {
        const std::uint64_t r = mix64(0x5ac0 + static_cast<std::uint64_t>(i));
        const auto w = static_cast<std::int32_t>(1 + r % 12);
        const auto h = static_cast<std::int32_t>(1 + (r >> 8) % 12);
        const double density = 0.1 + 0.1 * static_cast<double>((r >> 16) % 5);
        const Grid g = test::random_grid(w, h, density, r);
        out.push_back({g, {0, 0}, {w - 1, h - 1}});
        std::vector<Cell> free;
        for (std::int32_t y = 0; y < h; ++y)
            for (std::int32_t x = 0; x < w; ++x)
                if (g.is_free({x, y})) free.push_back({x, y});
        const std::uint64_t k = mix64(r);
        out.push_back({g, free[k % free.size()], free[(k >> 32) % free.size()]});
    }
    return out;
}

class PlannerSolvability : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerSolvability, SolvesEverySolvableRandomMapUnderEveryCornerRule) {
    const PlannerInfo& info = find_planner(GetParam());
    auto astar = make_planner("astar");
    auto planner = make_planner(GetParam());  // one object for every problem, as a caller would
    int solvable = 0, unsolvable = 0, failures = 0;
    std::uint64_t run = 0;
    for (const RandomProblem& rp : suite()) {
        for (const CornerRule rule : kCornerRules) {
            const Problem p{rp.grid, rp.start, rp.goal, MotionModel{Connectivity::Eight, rule}};
            const PlanResult ref = astar->plan(p, {});
            ASSERT_TRUE(ref.solved() || ref.status == PlanStatus::NoPath) << repro(p, "astar", 1);
            if (ref.solved()) {
                ASSERT_TRUE(check_path(p, ref.path).ok) << repro(p, "astar", 1);
                ++solvable;
            } else {
                ++unsolvable;
            }
            PlanContext ctx;
            ctx.seed = ++run;
            const PlanResult r = planner->plan(p, ctx);
            const std::string why = disagreement(info, p, ref, r);
            if (!why.empty() && ++failures <= 10) {
                ADD_FAILURE() << info.name << ", corner rule " << to_string(rule) << ": " << why
                              << "\n  map (matrix rows):\n"
                              << matrix_text(p.grid) << "  repro: " << repro(p, info.name, run);
            }
        }
    }
    EXPECT_EQ(failures, 0) << info.name << " disagrees with astar on " << failures << " of "
                           << solvable + unsolvable << " problems (the first 10 are listed)";
    // Both branches are exercised.
    EXPECT_GT(solvable, 600);
    EXPECT_GT(unsolvable, 200);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerSolvability,
                         ::testing::ValuesIn(test::planner_names()), test::PlannerTestName{});

// The reported case: the 3-row, 2-column matrix map "1 0 / 0 1 / 0 1" read as the CLI reads it
// (x = column, y = row), from (0,2) up to (0,1) and diagonally past two blocked corners to (1,0).
// Only the `allow` rule permits that diagonal: astar finds the path, and so must every planner.
TEST(PlannerSolvabilityRepro, CornerAllowTwoByThreeMatrix) {
    const Grid g = parse_matrix("1 0\n0 1\n0 1\n", "repro.txt");
    ASSERT_EQ(g.width(), 2);
    ASSERT_EQ(g.height(), 3);
    ASSERT_TRUE(g.is_free({0, 2}) && g.is_free({0, 1}) && g.is_free({1, 0}));
    for (const CornerRule rule : kCornerRules) {
        const Problem p{g, {0, 2}, {1, 0}, MotionModel{Connectivity::Eight, rule}};
        const PlanResult ref = make_planner("astar")->plan(p, {});
        EXPECT_EQ(ref.solved(), rule == CornerRule::Allow) << to_string(rule);
        if (rule == CornerRule::Allow) {
            EXPECT_EQ(ref.path, (std::vector<Cell>{{0, 2}, {0, 1}, {1, 0}}));
        }
        for (const PlannerInfo& info : planner_registry()) {
            for (const std::uint64_t seed : {1u, 2u, 3u}) {
                PlanContext ctx;
                ctx.seed = seed;
                const PlanResult r =
                    info.make(resolve_params(info.name, info.params, {}))->plan(p, ctx);
                const std::string why = disagreement(info, p, ref, r);
                EXPECT_TRUE(why.empty()) << info.name << ", " << to_string(rule) << ": " << why
                                         << "\n  repro: " << repro(p, info.name, seed);
            }
        }
    }
}

}  // namespace
}  // namespace saco
