// Cost-aware dijkstra and astar against an independent Dijkstra of Smac 2D's objective (a move
// of length l into a cell of cost c costs l * (1 + W c / 252); cells of cost 253 and 254 are
// never entered), on bundled real maps and random maps.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/cost_inflation.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

// The oracle: its own neighbourhood (8 moves, a diagonal only when both side cells are free),
// its own step lengths and a plain binary heap.
double oracle_cost(const Grid& grid, const CostLayer& costs, double w, Cell s, Cell t) {
    const int width = grid.width();
    const auto free = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < width && y < grid.height() &&
               grid.data()[static_cast<std::size_t>(y * width + x)] == 0 &&
               costs.at({x, y}) != 253 && costs.at({x, y}) != 254;
    };
    std::vector<double> dist(static_cast<std::size_t>(grid.size()),
                             std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[static_cast<std::size_t>(s.y * width + s.x)] = 0.0;
    open.push({0.0, s.y * width + s.x});
    while (!open.empty()) {
        const auto [d, u] = open.top();
        open.pop();
        if (d > dist[static_cast<std::size_t>(u)]) continue;
        const int ux = u % width, uy = u / width;
        if (ux == t.x && uy == t.y) return d;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0) continue;
                const int vx = ux + dx, vy = uy + dy;
                if (!free(vx, vy)) continue;
                if (dx != 0 && dy != 0 && (!free(ux + dx, uy) || !free(ux, uy + dy))) continue;
                const double len = (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
                const double nd = d + len * (1.0 + w * costs.at({vx, vy}) / 252.0);
                const int v = vy * width + vx;
                if (nd < dist[static_cast<std::size_t>(v)]) {
                    dist[static_cast<std::size_t>(v)] = nd;
                    open.push({nd, v});
                }
            }
        }
    }
    return std::numeric_limits<double>::infinity();
}

// The grid a planner sees beside a cost layer: the obstacles and the cells of cost 253 and 254.
Grid planning_grid(const Grid& grid, const CostLayer& costs) {
    Grid g = grid;
    for (CellIndex i = 0; i < g.size(); ++i)
        if (is_obstacle_cost(costs.data()[static_cast<std::size_t>(i)])) g.set_blocked(g.cell(i));
    return g;
}

void check_oracle(const Grid& original, const std::vector<std::uint8_t>& unknown,
                  const CostInflation& inflation, const std::string& label, int count) {
    const CostLayer costs = inflate_costs(original, unknown, inflation);
    const Grid grid = planning_grid(original, costs);
    const auto problems = far_apart_problems(grid, MotionModel{}, count, 7);
    ASSERT_FALSE(problems.empty()) << label;
    auto dijkstra = make_planner("dijkstra");
    auto astar = make_planner("astar");
    for (const double w : {0.5, 1.0, 2.0, 10.0}) {
        for (const auto& q : problems) {
            Problem p{grid, q.start, q.goal};
            p.costs = &costs;
            p.cost_travel_multiplier = w;
            const double want = oracle_cost(grid, costs, w, q.start, q.goal);
            ASSERT_TRUE(std::isfinite(want)) << label;
            for (Planner* planner : {dijkstra.get(), astar.get()}) {
                const std::string where = label + " " + std::string(planner->name()) + " W " +
                                          std::to_string(w) + " " + to_string(q.start) + "->" +
                                          to_string(q.goal);
                const PlanReport r = run_planner(*planner, p, {}, SmoothMode::None, nullptr);
                ASSERT_TRUE(r.result.solved()) << where;
                EXPECT_NEAR(r.result.cost, want, 1e-9 * want) << where;
                EXPECT_TRUE(check_path(p, r.result.path).ok) << where;
                // The metric, recomputed from the cost layer, is the search's objective.
                const double again = path_cost(r.result.path, costs, w);
                EXPECT_NEAR(again, r.result.cost, 1e-12 * want) << where;
                ASSERT_TRUE(r.metrics && r.metrics->path_cost) << where;
                EXPECT_EQ(*r.metrics->path_cost, again) << where;
                for (Cell c : r.result.path) EXPECT_FALSE(is_obstacle_cost(costs.at(c))) << where;
            }
        }
    }
}

TEST(CostOracle, Nav2MapsWithNav2BringupInflation) {
    for (const char* name : {"ros/depot.yaml", "ros/tb3_sandbox.yaml"}) {
        const LoadedMap m = read_map(test::map_path(name));
        check_oracle(m.grid, m.unknown, CostInflation{0.70, 3.0, 0.22, m.resolution}, name, 2);
    }
}

TEST(CostOracle, SmallMovingAiMaps) {
    for (const char* name : {"movingai/maze-32-32-2.map", "movingai/random-32-32-10.map",
                             "movingai/room-32-32-4.map", "movingai/den312d.map"}) {
        const LoadedMap m = read_map(test::map_path(name));
        check_oracle(m.grid, m.unknown, CostInflation{3.0, 1.0, 0.0, 1.0}, name, 3);
    }
}

TEST(CostOracle, RandomMaps) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const Grid g = test::random_grid(40, 30, 0.08 + 0.02 * static_cast<double>(seed % 5), seed);
        // Radii from none to wide, inscribed zones from none to a cell and a half.
        const double radius = static_cast<double>(seed % 4) + 0.5;
        const double inscribed = static_cast<double>(seed % 3) * 0.75;
        check_oracle(
            g, {},
            CostInflation{radius, 0.5 + 0.25 * static_cast<double>(seed % 3), inscribed, 1.0},
            "random seed " + std::to_string(seed), 3);
    }
}

TEST(CostAware, DetoursAroundACostlyCell) {
    const Grid g(3, 3);
    CostLayer costs(3, 3);
    costs.set({1, 1}, 252);
    Problem p{g, {0, 1}, {2, 1}};
    p.costs = &costs;
    for (const char* name : {"dijkstra", "astar"}) {
        auto planner = make_planner(name);
        // W = 0: straight through, length 2.
        EXPECT_EQ(planner->plan(p, {}).cost, 2.0) << name;
        // W = 1: straight costs 1 + 1 * 2 = 3, the detour two diagonals 2 sqrt 2 = 2.83.
        p.cost_travel_multiplier = 1.0;
        const auto r = planner->plan(p, {});
        ASSERT_TRUE(r.solved()) << name;
        EXPECT_NEAR(r.cost, 2 * kSqrt2, 1e-12) << name;
        EXPECT_EQ(r.path.size(), 3u) << name;
        EXPECT_NE(r.path[1], (Cell{1, 1})) << name;
        p.cost_travel_multiplier = 0.0;
    }
}

TEST(CostAware, NeverEntersInscribedOrLethalCells) {
    const Grid g(3, 1);
    CostLayer costs(3, 1);
    Problem p{g, {0, 0}, {2, 0}};
    p.costs = &costs;
    p.cost_travel_multiplier = 1.0;
    for (const std::uint8_t c : {kInscribedCost, kLethalCost}) {
        costs.set({1, 0}, c);
        EXPECT_EQ(make_planner("astar")->plan(p, {}).status, PlanStatus::NoPath);
        EXPECT_EQ(make_planner("dijkstra")->plan(p, {}).status, PlanStatus::NoPath);
    }
    costs.set({2, 0}, kLethalCost);
    EXPECT_EQ(make_planner("astar")->plan(p, {}).status, PlanStatus::InvalidGoal);
}

TEST(CostAware, ZeroMultiplierChangesNothing) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const Grid raw = test::random_grid(50, 40, 0.2, seed);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{2.0, 1.0, 0.0, 1.0});
        const Grid grid = planning_grid(raw, costs);
        const auto qs = far_apart_problems(grid, MotionModel{}, 2, seed);
        for (const auto& q : qs) {
            const Problem plain{grid, q.start, q.goal};
            Problem with{grid, q.start, q.goal};
            with.costs = &costs;
            for (const char* name : {"dijkstra", "astar", "jps", "turn-astar"}) {
                const auto a = make_planner(name)->plan(plain, {});
                const auto b = make_planner(name)->plan(with, {});
                EXPECT_EQ(a.status, b.status) << name;
                EXPECT_EQ(a.cost, b.cost) << name;
                EXPECT_EQ(a.path, b.path) << name;
                EXPECT_EQ(a.stats.expansions, b.stats.expansions) << name;
            }
        }
    }
}

TEST(CostAware, OtherPlannersRefuseWithOneMessage) {
    const Grid g(4, 4);
    const CostLayer costs(4, 4);
    Problem p{g, {0, 0}, {3, 3}};
    p.costs = &costs;
    p.cost_travel_multiplier = 1.0;
    const std::string names = cost_aware_planner_names();
    for (const char* name : {"jps", "aco", "iaco", "saco-paper", "astar-manhattan"}) {
        try {
            make_planner(name)->plan(p, {});
            ADD_FAILURE() << name << " planned with costs";
        } catch (const ConfigError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find(name), std::string::npos) << what;
            EXPECT_NE(what.find("planners that do: " + names), std::string::npos) << what;
        }
    }
    EXPECT_EQ(names, "dijkstra, astar, turn-astar, saco");
    // The turn limit (cell, heading states) and the range limit take costs too.
    for (const char* name : {"dijkstra", "astar", "turn-astar"}) {
        Problem limited = p;
        limited.constraints.max_turn_deg = 45.0;
        EXPECT_TRUE(make_planner(name)->plan(limited, {}).solved()) << name;
        limited.constraints.max_length = 10.0;
        EXPECT_TRUE(make_planner(name)->plan(limited, {}).solved()) << name;
    }
}

TEST(CostAware, PathCostMetricByHand) {
    CostLayer costs(3, 3);
    costs.set({1, 0}, 126);  // factor 1 + 2 * 0.5 = 2
    costs.set({2, 1}, 252);  // factor 1 + 2 * 1 = 3
    const std::vector<Cell> path = {{0, 0}, {1, 0}, {2, 1}};
    EXPECT_DOUBLE_EQ(path_cost(path, costs, 2.0), 1.0 * 2.0 + kSqrt2 * 3.0);
    EXPECT_DOUBLE_EQ(path_cost(path, costs, 0.0), 1.0 + kSqrt2);
}

}  // namespace
}  // namespace saco
