// The colony planners' iteration observer (PlanContext::observer, the viewer's trace): a run
// with it gives the same result as without, and it is called every K iterations and at the end.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

struct Seen {
    std::uint64_t iteration = 0;
    std::vector<Cell> best;
    double best_length = 0.0;
    double pheromone_max = 0.0;
    double pheromone_at_obstacle = 0.0;
};

PlanResult run(const std::string& name, const ParamOverrides& overrides, const Problem& problem,
               const IterationObserver* observer) {
    const PlannerInfo& info = find_planner(name);
    auto planner = info.make(resolve_params(info.name, info.params, overrides));
    PlanContext context;
    context.seed = 7;
    context.observer = observer;
    return planner->plan(problem, context);
}

void expect_same(const PlanResult& a, const PlanResult& b) {
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.stop_reason, b.stop_reason);
    EXPECT_EQ(a.path, b.path);
    EXPECT_EQ(a.cost, b.cost);
    EXPECT_EQ(a.stats.iterations, b.stats.iterations);
    EXPECT_EQ(a.stats.ant_steps, b.stats.ant_steps);
    EXPECT_EQ(a.stats.dead_end_ants, b.stats.dead_end_ants);
    EXPECT_EQ(a.stats.best_found_at_iteration, b.stats.best_found_at_iteration);
    ASSERT_EQ(a.trace.size(), b.trace.size());
    for (std::size_t i = 0; i < a.trace.size(); ++i) {
        EXPECT_EQ(a.trace[i].best_so_far_fitness, b.trace[i].best_so_far_fitness);
        EXPECT_EQ(a.trace[i].successful_ants, b.trace[i].successful_ants);
    }
}

class ObserverTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ObserverTest, SameResultAndCalledEveryKAndAtTheEnd) {
    const Grid grid = test::random_grid(16, 16, 0.08, 3);
    const Problem problem{grid, {0, 0}, {15, 15}};
    const Cell obstacle = [&] {
        for (std::int32_t y = 0; y < grid.height(); ++y)
            for (std::int32_t x = 0; x < grid.width(); ++x)
                if (grid.is_blocked({x, y})) return Cell{x, y};
        return Cell{-1, -1};
    }();
    ASSERT_GE(obstacle.x, 0);
    // 23 iterations, every 5: calls after 5, 10, 15, 20 and the last (23), unless a stagnation
    // stop ends the run earlier.
    const ParamOverrides overrides{{"ants", "20"}, {"iterations", "23"}};
    const PlanResult plain = run(GetParam(), overrides, problem, nullptr);
    ASSERT_TRUE(plain.solved()) << GetParam();

    std::vector<Seen> seen;
    IterationObserver observer;
    observer.every = 5;
    observer.on_iteration = [&](const IterationView& v) {
        Seen s;
        s.iteration = v.iteration;
        s.best = *v.best_path;
        s.best_length = v.best_length;
        for (std::int32_t y = 0; y < grid.height(); ++y)
            for (std::int32_t x = 0; x < grid.width(); ++x)
                s.pheromone_max = std::max(s.pheromone_max, v.pheromone({x, y}));
        s.pheromone_at_obstacle = v.pheromone(obstacle);
        seen.push_back(std::move(s));
    };
    const PlanResult observed = run(GetParam(), overrides, problem, &observer);
    expect_same(plain, observed);

    const std::uint64_t n = observed.stats.iterations;
    ASSERT_GT(n, 0u);
    std::vector<std::uint64_t> expected;
    for (std::uint64_t k = 5; k <= n; k += 5) expected.push_back(k);
    if (n % 5 != 0) expected.push_back(n);
    std::vector<std::uint64_t> got;
    for (const Seen& s : seen) got.push_back(s.iteration);
    EXPECT_EQ(got, expected) << GetParam();

    // The last call sees the result's path; every call a positive pheromone, none on obstacles.
    ASSERT_FALSE(seen.empty());
    EXPECT_EQ(seen.back().best, observed.path);
    EXPECT_NEAR(seen.back().best_length,
                compute_metrics(std::span<const Cell>(observed.path), nullptr).length, 1e-9);
    for (const Seen& s : seen) {
        EXPECT_GT(s.pheromone_max, 0.0);
        EXPECT_EQ(s.pheromone_at_obstacle, 0.0);
    }
}

// One meaning of the pheromone at a cell: the bench's pictures (Planner::cell_pheromone, after
// the run) show what the viewer's last frame (after the last iteration) shows, at every cell.
TEST_P(ObserverTest, BenchPictureShowsTheTracesLastPheromone) {
    const Grid grid = test::random_grid(16, 16, 0.08, 3);
    const Problem problem{grid, {0, 0}, {15, 15}};
    const PlannerInfo& info = find_planner(GetParam());
    auto planner =
        info.make(resolve_params(info.name, info.params, {{"ants", "20"}, {"iterations", "23"}}));
    std::vector<double> last;
    IterationObserver observer;
    observer.every = 1000;  // the last iteration only
    observer.on_iteration = [&](const IterationView& v) {
        last.clear();
        for (std::int32_t y = 0; y < grid.height(); ++y)
            for (std::int32_t x = 0; x < grid.width(); ++x) last.push_back(v.pheromone({x, y}));
    };
    PlanContext context;
    context.seed = 7;
    context.observer = &observer;
    ASSERT_TRUE(planner->plan(problem, context).solved());
    const std::vector<double> picture = planner->cell_pheromone(grid);
    ASSERT_EQ(picture.size(), last.size());
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        for (std::int32_t x = 0; x < grid.width(); ++x) {
            const auto i = static_cast<std::size_t>(y * grid.width() + x);
            if (grid.is_blocked({x, y})) {
                EXPECT_TRUE(std::isnan(picture[i])) << x << "," << y;
            } else {
                EXPECT_EQ(picture[i], last[i]) << GetParam() << " at " << x << "," << y;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Colony, ObserverTest,
                         ::testing::Values("aco", "iaco", "saco", "saco-paper"),
                         [](const auto& param_info) {
                             std::string n = param_info.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

TEST(ObserverTest, NonColonyPlannersIgnoreIt) {
    const Grid grid = test::random_grid(16, 16, 0.1, 5);
    const Problem problem{grid, {0, 0}, {15, 15}};
    int calls = 0;
    IterationObserver observer;
    observer.on_iteration = [&](const IterationView&) { ++calls; };
    for (const char* name : {"astar", "jps"}) {
        const PlanResult plain = run(name, {}, problem, nullptr);
        const PlanResult observed = run(name, {}, problem, &observer);
        EXPECT_EQ(plain.path, observed.path);
    }
    EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace saco
