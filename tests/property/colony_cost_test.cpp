// The colony planners with cell costs (Smac 2D's objective: a move of length l into a cell of
// cost c costs l * (1 + W c / 252)). saco, the engineered colony, plans on it through its
// cost-to-go field, Eq. 25 and its fitness; the paper-literal colonies (aco, iaco, saco-paper)
// keep their equations and refuse W > 0. Stochastic: fixed seeds, thresholds over many seeds.

#include <gtest/gtest.h>

#include <algorithm>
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
#include "saco/map/distance_field.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/aco/colony.hpp"
#include "saco/planners/aco/config.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

// The grid a planner sees beside a cost layer: the obstacles and the cells of cost 253 and 254.
Grid planning_grid(const Grid& grid, const CostLayer& costs) {
    Grid g = grid;
    for (CellIndex i = 0; i < g.size(); ++i)
        if (is_obstacle_cost(costs.data()[static_cast<std::size_t>(i)])) g.set_blocked(g.cell(i));
    return g;
}

PlanContext seeded(std::uint64_t seed) {
    PlanContext c;
    c.seed = seed;
    return c;
}

const char* const kPaperColonies[] = {"aco", "iaco", "saco-paper"};

TEST(ColonyCosts, OnlyTheEngineeredColonyTakesCosts) {
    EXPECT_TRUE(find_planner("saco").traits.cost_aware);
    for (const char* name : kPaperColonies) EXPECT_FALSE(find_planner(name).traits.cost_aware);
    const std::string names = cost_aware_planner_names();
    EXPECT_NE(names.find("saco"), std::string::npos) << names;
    EXPECT_EQ(names.find("saco-paper"), std::string::npos) << names;
}

TEST(ColonyCosts, PaperLiteralColoniesRefuseWithTheListOfThoseThatTakeCosts) {
    const Grid g(6, 6);
    const CostLayer costs(6, 6, 10);
    Problem p{g, {0, 0}, {5, 5}};
    p.costs = &costs;
    p.cost_travel_multiplier = 1.0;
    for (const char* name : kPaperColonies) {
        // engine=1 (the engine features) does not make them cost-aware either.
        for (const ParamOverrides& o : {ParamOverrides{}, ParamOverrides{{"engine", "1"}}}) {
            try {
                make_planner(name, o)->plan(p, {});
                ADD_FAILURE() << name << " planned with costs";
            } catch (const ConfigError& e) {
                const std::string what = e.what();
                EXPECT_NE(what.find(std::string("planner '") + name + "'"), std::string::npos)
                    << what;
                EXPECT_NE(what.find("planners that do: "), std::string::npos) << what;
                EXPECT_NE(what.find(", saco"), std::string::npos) << what;
            }
        }
        // W = 0 beside a layer: binary planning, as before.
        p.cost_travel_multiplier = 0.0;
        EXPECT_TRUE(make_planner(name)->plan(p, {}).solved()) << name;
        p.cost_travel_multiplier = 1.0;
    }
    EXPECT_TRUE(make_planner("saco")->plan(p, {}).solved());
}

TEST(ColonyCosts, DetoursAroundACostlyCell) {
    const Grid g(3, 3);
    CostLayer costs(3, 3);
    costs.set({1, 1}, 252);
    Problem p{g, {0, 1}, {2, 1}};
    p.costs = &costs;
    auto saco = make_planner("saco");
    const auto straight = saco->plan(p, {});
    ASSERT_TRUE(straight.solved());
    EXPECT_EQ(straight.path.size(), 3u);
    EXPECT_EQ(straight.path[1], (Cell{1, 1}));
    // W = 1: straight through costs 1 + 1 * 2 = 3, around it two diagonals 2 sqrt 2.
    p.cost_travel_multiplier = 1.0;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const auto r = saco->plan(p, seeded(seed));
        ASSERT_TRUE(r.solved());
        EXPECT_NE(r.path[1], (Cell{1, 1})) << seed;
        EXPECT_EQ(r.cost, path_cost(r.path, costs, 1.0)) << seed;
        EXPECT_NEAR(r.cost, 2 * kSqrt2, 1e-12) << seed;
    }
}

TEST(ColonyCosts, NeverEntersInscribedOrLethalCellsTheGridLeavesFree) {
    const Grid g(5, 3);
    CostLayer costs(5, 3);
    for (int y = 0; y < 2; ++y) costs.set({2, y}, y == 0 ? kInscribedCost : kLethalCost);
    Problem p{g, {0, 0}, {4, 0}};
    p.costs = &costs;
    p.cost_travel_multiplier = 0.5;
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const auto r = make_planner("saco")->plan(p, seeded(seed));
        ASSERT_TRUE(r.solved()) << seed;
        for (Cell c : r.path) EXPECT_FALSE(is_obstacle_cost(costs.at(c))) << seed;
        EXPECT_EQ(r.cost, path_cost(r.path, costs, 0.5)) << seed;
    }
    // The only way through is a wall of them: no path.
    costs.set({2, 2}, kLethalCost);
    EXPECT_EQ(make_planner("saco")->plan(p, {}).status, PlanStatus::NoPath);
}

// Step (5)'s straightening weighs a stretch by its cost under costs: a diagonal run through an
// expensive cell does not replace a cheaper detour of the same ends.
TEST(ColonyCosts, StraighteningWeighsCosts) {
    const Grid g(5, 5);
    CostLayer costs(5, 5);
    costs.set({1, 1}, 252);
    const std::vector<Cell> around = {{0, 0}, {0, 1}, {0, 2}, {1, 2}, {2, 2}};
    Problem p{g, {0, 0}, {2, 2}};
    p.costs = &costs;
    // No corridor: it would take (1, 1) out of the move graph under costs by itself.
    aco::Colony colony(
        aco::saco_config(resolve_params("saco", aco::saco_params(), {{"corridor", "-1"}})));
    colony.prepare(p);
    // W = 0: the two diagonals through (1, 1) are shorter.
    EXPECT_EQ(colony.straighten(around), (std::vector<Cell>{{0, 0}, {1, 1}, {2, 2}}));
    // W = 2: (1, 1) costs 3 per unit, the diagonals through it 4 sqrt 2 = 5.66 against 4.
    p.cost_travel_multiplier = 2.0;
    colony.prepare(p);
    const std::vector<Cell> straight = colony.straighten(around);
    for (Cell c : straight) EXPECT_NE(c, (Cell{1, 1}));
    EXPECT_LT(path_cost(straight, costs, 2.0), path_cost(around, costs, 2.0));
}

// The oracle's fields of Smac 2D's objective, with its own neighbourhood (8 moves, a diagonal
// only when both side cells are free) and a plain heap: cost from `source` to every cell
// (`to_source` false: each move pays the cell it enters) or from every cell to `source` (true:
// the move u -> v pays v, so relaxing the popped v to u charges v).
std::vector<double> oracle_field(const Grid& grid, const CostLayer& costs, double w, Cell source,
                                 bool to_source) {
    const int width = grid.width();
    const auto free = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < width && y < grid.height() && grid.is_free({x, y}) &&
               !is_obstacle_cost(costs.at({x, y}));
    };
    std::vector<double> dist(static_cast<std::size_t>(grid.size()),
                             std::numeric_limits<double>::infinity());
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[static_cast<std::size_t>(source.y * width + source.x)] = 0.0;
    open.push({0.0, source.y * width + source.x});
    while (!open.empty()) {
        const auto [d, u] = open.top();
        open.pop();
        if (d > dist[static_cast<std::size_t>(u)]) continue;
        const int ux = u % width, uy = u / width;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (dx == 0 && dy == 0) continue;
                const int vx = ux + dx, vy = uy + dy;
                if (!free(vx, vy)) continue;
                if (dx != 0 && dy != 0 && (!free(ux + dx, uy) || !free(ux, uy + dy))) continue;
                const double len = (dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0;
                const Cell paid = to_source ? Cell{ux, uy} : Cell{vx, vy};
                const double nd = d + len * (1.0 + w * costs.at(paid) / 252.0);
                const int v = vy * width + vx;
                if (nd < dist[static_cast<std::size_t>(v)]) {
                    dist[static_cast<std::size_t>(v)] = nd;
                    open.push({nd, v});
                }
            }
        }
    }
    return dist;
}

aco::ColonyConfig field_config(const char* corridor) {
    // Eq. 25 alone (alpha 0: no pheromone; gamma = epsilon = 0: no turn or safety factor;
    // beta 1), the detour form on the field, no narrowing of the moves but the corridor's.
    return aco::saco_config(resolve_params("saco", aco::saco_params(),
                                           {{"alpha", "0"},
                                            {"beta", "1"},
                                            {"gamma", "0"},
                                            {"epsilon", "0"},
                                            {"pocket", "0"},
                                            {"prune", "0"},
                                            {"corridor", corridor}}));
}

// Eq. 25 under costs: eta = 1 / (w_d c_ij + lambda (c_ij + h(j) - h(i))), c_ij the move's cost,
// h the cheapest cost to the goal; checked against the oracle's field on random maps.
TEST(ColonyCosts, HeuristicIsEq25OnTheCostToGo) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Grid raw = test::random_grid(30, 20, 0.15, seed);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{3.0, 0.8, 0.5, 1.0});
        const Grid grid = planning_grid(raw, costs);
        const auto qs = far_apart_problems(grid, MotionModel{}, 1, seed);
        ASSERT_FALSE(qs.empty());
        const double w = 2.0;
        Problem p{grid, qs[0].start, qs[0].goal};
        p.costs = &costs;
        p.cost_travel_multiplier = w;
        const aco::ColonyConfig cfg = field_config("-1");
        aco::Colony colony(cfg);
        colony.prepare(p);
        const std::vector<double> h = oracle_field(grid, costs, w, p.goal, true);
        int checked = 0;
        for (CellIndex i = 0; i < grid.size(); ++i) {
            const Cell u = grid.cell(i);
            if (!grid.is_free(u) || !std::isfinite(h[static_cast<std::size_t>(i)])) continue;
            const auto weights = colony.transition_weights(u, -1);
            for (int d = 0; d < 8; ++d) {
                if (weights[static_cast<std::size_t>(d)] == 0.0) continue;
                const Cell v{u.x + kDx[static_cast<std::size_t>(d)],
                             u.y + kDy[static_cast<std::size_t>(d)]};
                const double c = step_length(d) * cost_travel_factor(costs.at(v), w);
                const double detour =
                    c + h[static_cast<std::size_t>(grid.index(v))] - h[static_cast<std::size_t>(i)];
                const double eta = 1.0 / (cfg.w_d * c + cfg.lambda * std::max(0.0, detour));
                EXPECT_NEAR(weights[static_cast<std::size_t>(d)], eta, 1e-4 * eta)
                    << "seed " << seed << " " << to_string(u) << " dir " << d;
                ++checked;
            }
        }
        EXPECT_GT(checked, 500) << seed;
    }
}

// The corridor under costs, delta = 0: the cells the ants may use are those on a cheapest path
// (cost from the start + cost to the goal = the optimum), up to the float labels' room.
TEST(ColonyCosts, CorridorKeepsTheCheapestPaths) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
        const Grid raw = test::random_grid(30, 20, 0.15, seed + 10);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{3.0, 0.8, 0.5, 1.0});
        const Grid grid = planning_grid(raw, costs);
        const auto qs = far_apart_problems(grid, MotionModel{}, 1, seed);
        ASSERT_FALSE(qs.empty());
        const double w = 2.0;
        Problem p{grid, qs[0].start, qs[0].goal};
        p.costs = &costs;
        p.cost_travel_multiplier = w;
        aco::Colony colony(field_config("0"));
        colony.prepare(p);
        const std::vector<double> g = oracle_field(grid, costs, w, p.start, false);
        const std::vector<double> h = oracle_field(grid, costs, w, p.goal, true);
        const double best = h[static_cast<std::size_t>(grid.index(p.start))];
        int on = 0;
        for (CellIndex i = 0; i < grid.size(); ++i) {
            const Cell u = grid.cell(i);
            if (!grid.is_free(u) || u == p.goal) continue;
            const double through = g[static_cast<std::size_t>(i)] + h[static_cast<std::size_t>(i)];
            const auto weights = colony.transition_weights(u, -1);
            const bool kept =
                std::any_of(weights.begin(), weights.end(), [](double x) { return x > 0.0; });
            if (through <= best * (1.0 + 1e-12)) {
                EXPECT_TRUE(kept) << "seed " << seed << " " << to_string(u);
                ++on;
            } else if (through > best * (1.0 + 1e-5) + 1e-2) {
                EXPECT_FALSE(kept) << "seed " << seed << " " << to_string(u);
            }
        }
        EXPECT_GT(on, 10) << seed;
    }
}

TEST(ColonyCosts, ZeroMultiplierIsBinaryPlanning) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
        const Grid raw = test::random_grid(40, 30, 0.2, seed);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{2.0, 1.0, 0.0, 1.0});
        const Grid grid = planning_grid(raw, costs);
        for (const auto& q : far_apart_problems(grid, MotionModel{}, 1, seed)) {
            const Problem plain{grid, q.start, q.goal};
            Problem with{grid, q.start, q.goal};
            with.costs = &costs;
            for (const char* name : {"saco", "aco", "iaco", "saco-paper"}) {
                const ParamOverrides o = {{"iterations", "30"}};
                const auto a = make_planner(name, o)->plan(plain, seeded(seed));
                const auto b = make_planner(name, o)->plan(with, seeded(seed));
                EXPECT_EQ(a.status, b.status) << name;
                EXPECT_EQ(a.cost, b.cost) << name;
                EXPECT_EQ(a.path, b.path) << name;
                EXPECT_EQ(a.stats.ant_steps, b.stats.ant_steps) << name;
                EXPECT_EQ(a.trace.size(), b.trace.size()) << name;
            }
        }
    }
}

// On the Nav2 maps with nav2_bringup's inflation (robot_radius 0.22, inflation_radius 0.70,
// cost_scaling_factor 3.0), three far-apart queries each, ten seeds each: saco's path never
// beats the optimum (dijkstra's), stays within kRatio of it in kWithin of the ten runs, keeps at
// least the binary path's mean clearance (saco, W = 0, same seed) in kClearer of them, and
// reports the cost path_cost() recomputes from the layer. (Measured: every run within 1.3% of
// the optimum; the binary path was clearer in 2 of 120 runs, a depot query whose binary paths
// are equally long ways along either side of a row of shelves.)
constexpr double kRatio = 1.02;
constexpr int kSeeds = 10;
constexpr int kWithin = 9;
constexpr int kClearer = 8;

void check_nav2(const char* name, double w) {
    const LoadedMap m = read_map(test::map_path(name));
    const CostLayer costs =
        inflate_costs(m.grid, m.unknown, CostInflation{0.70, 3.0, 0.22, m.resolution});
    const Grid grid = planning_grid(m.grid, costs);
    const DistanceField field(m.grid);
    const auto problems = far_apart_problems(grid, MotionModel{}, 3, 7);
    ASSERT_FALSE(problems.empty());
    auto saco = make_planner("saco");
    for (const auto& q : problems) {
        Problem with{grid, q.start, q.goal};
        with.costs = &costs;
        with.cost_travel_multiplier = w;
        Problem binary = with;
        binary.cost_travel_multiplier = 0.0;
        const auto best = make_planner("dijkstra")->plan(with, {});
        ASSERT_TRUE(best.solved());
        int within = 0;
        int clearer = 0;
        double worst = 0.0;
        for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
            const std::string where =
                std::string(name) + " W " + std::to_string(w) + " seed " + std::to_string(seed);
            const PlanReport r = run_planner(*saco, with, seeded(seed), SmoothMode::None, &field);
            ASSERT_TRUE(r.result.solved()) << where;
            EXPECT_TRUE(check_path(with, r.result.path).ok) << where;
            for (Cell c : r.result.path) EXPECT_FALSE(is_obstacle_cost(costs.at(c))) << where;
            const double cost = path_cost(r.result.path, costs, w);
            EXPECT_EQ(r.result.cost, cost) << where;
            ASSERT_TRUE(r.metrics && r.metrics->path_cost && r.metrics->mean_clearance) << where;
            EXPECT_EQ(*r.metrics->path_cost, cost) << where;
            EXPECT_GE(cost, best.cost * (1.0 - 1e-9)) << where;
            worst = std::max(worst, cost / best.cost);
            if (cost <= kRatio * best.cost) ++within;
            const PlanReport b = run_planner(*saco, binary, seeded(seed), SmoothMode::None, &field);
            ASSERT_TRUE(b.result.solved() && b.metrics && b.metrics->mean_clearance) << where;
            if (*r.metrics->mean_clearance >= *b.metrics->mean_clearance) ++clearer;
        }
        EXPECT_GE(within, kWithin) << name << " W " << w << ": worst ratio " << worst;
        EXPECT_GE(clearer, kClearer) << name << " W " << w;
    }
}

TEST(ColonyCostsNav2, DepotW1) { check_nav2("ros/depot.yaml", 1.0); }
TEST(ColonyCostsNav2, DepotW2) { check_nav2("ros/depot.yaml", 2.0); }
TEST(ColonyCostsNav2, Tb3SandboxW1) { check_nav2("ros/tb3_sandbox.yaml", 1.0); }
TEST(ColonyCostsNav2, Tb3SandboxW2) { check_nav2("ros/tb3_sandbox.yaml", 2.0); }

}  // namespace
}  // namespace saco
