// Cost-aware searches over (cell, heading) against independent Dijkstras of their objective:
// Smac 2D's traversal cost (a move of length l into a cell of cost c costs l (1 + W c / 252);
// cells of cost 253 and 254 are never entered) plus turn-astar's turn weights (w_turn per
// radian, w_count per turn), under a turn limit, and under a range limit on the geometric
// length (Eq. 4), on bundled real maps with Nav2's inflation and on random maps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "saco/io/map_io.hpp"
#include "saco/map/cost_inflation.hpp"
#include "saco/map/far_apart.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The oracles' own world: moves listed counter-clockwise from east (not the library's order),
// turn angles from the move vectors, the neighbourhood and the corner rule written out.
struct Move {
    int dx, dy;
};
constexpr Move kMoves[8] = {{1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, 1}, {1, 1}};
constexpr int kNone = 8;  // no move yet: the start's heading

double turn_angle(int a, int b) {
    const double ax = kMoves[a].dx, ay = kMoves[a].dy, bx = kMoves[b].dx, by = kMoves[b].dy;
    const double c = (ax * bx + ay * by) / (std::hypot(ax, ay) * std::hypot(bx, by));
    return std::acos(std::clamp(c, -1.0, 1.0));
}

struct Query {
    const Grid* grid;
    const CostLayer* costs;  // null: none
    double w = 0.0;          // cost_travel_multiplier
    double w_turn = 0.0;
    double w_count = 0.0;
    double max_turn_deg = 180.0;
    bool four = false;
    double max_length = kInf;  // the range limit on the geometric length
};

bool enterable(const Query& q, int x, int y) {
    const Grid& g = *q.grid;
    if (x < 0 || y < 0 || x >= g.width() || y >= g.height()) return false;
    if (g.data()[static_cast<std::size_t>(y * g.width() + x)] != 0) return false;
    return q.costs == nullptr || (q.costs->at({x, y}) != 253 && q.costs->at({x, y}) != 254);
}

// The legal moves from (x, y) after heading h: the new cell, the move, the cost of the move
// (length times the cost factor of the cell entered, the turn weights on top).
template <class F>
void for_moves(const Query& q, int x, int y, int h, F&& f) {
    for (int m = 0; m < 8; ++m) {
        const int dx = kMoves[m].dx, dy = kMoves[m].dy;
        const bool diagonal = dx != 0 && dy != 0;
        if (diagonal && q.four) continue;
        if (!enterable(q, x + dx, y + dy)) continue;
        if (diagonal && (!enterable(q, x + dx, y) || !enterable(q, x, y + dy))) continue;
        double turn = 0.0;
        if (h != kNone) {
            const double a = turn_angle(h, m);
            if (a * 180.0 / std::acos(-1.0) > q.max_turn_deg + 1e-6) continue;
            if (a > 1e-6) turn = q.w_turn * a + q.w_count;
        }
        const double length = diagonal ? std::sqrt(2.0) : 1.0;
        const double factor =
            q.costs == nullptr ? 1.0 : 1.0 + q.w * q.costs->at({x + dx, y + dy}) / 252.0;
        f(x + dx, y + dy, m, diagonal, length * factor + turn);
    }
}

// Dijkstra over (cell, heading) with a plain binary heap: the least objective from s to t.
double oracle(const Query& q, Cell s, Cell t) {
    const int width = q.grid->width();
    std::vector<double> dist(static_cast<std::size_t>(q.grid->size()) * 9, kInf);
    using Item = std::pair<double, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    const auto key = [&](int x, int y, int h) {
        return static_cast<std::size_t>((y * width + x) * 9 + h);
    };
    dist[key(s.x, s.y, kNone)] = 0.0;
    open.push({0.0, key(s.x, s.y, kNone)});
    while (!open.empty()) {
        const auto [d, k] = open.top();
        open.pop();
        if (d > dist[k]) continue;
        const int cell = static_cast<int>(k / 9), h = static_cast<int>(k % 9);
        const int x = cell % width, y = cell / width;
        if (x == t.x && y == t.y) return d;
        for_moves(q, x, y, h, [&](int vx, int vy, int m, bool, double c) {
            const std::size_t kv = key(vx, vy, m);
            if (d + c < dist[kv]) {
                dist[kv] = d + c;
                open.push({d + c, kv});
            }
        });
    }
    return kInf;
}

// The same over (cell, heading, a, b), the length so far being a + b sqrt 2 exactly: the least
// objective among the paths no longer than q.max_length.
double range_oracle(const Query& q, Cell s, Cell t) {
    const int width = q.grid->width();
    const double limit = q.max_length + 1e-9;
    const int na = static_cast<int>(std::floor(limit)) + 1;
    const int nb = static_cast<int>(std::floor(limit / std::sqrt(2.0))) + 1;
    std::vector<double> dist(
        static_cast<std::size_t>(q.grid->size()) * 9 * static_cast<std::size_t>(na * nb), kInf);
    const auto key = [&](int x, int y, int h, int a, int b) {
        return ((static_cast<std::size_t>(y * width + x) * 9 + static_cast<std::size_t>(h)) *
                    static_cast<std::size_t>(na) +
                static_cast<std::size_t>(a)) *
                   static_cast<std::size_t>(nb) +
               static_cast<std::size_t>(b);
    };
    using Item = std::tuple<double, int, int, int, int, int>;  // d, x, y, h, a, b
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    dist[key(s.x, s.y, kNone, 0, 0)] = 0.0;
    open.push({0.0, s.x, s.y, kNone, 0, 0});
    while (!open.empty()) {
        const auto [d, x, y, h, a, b] = open.top();
        open.pop();
        if (d > dist[key(x, y, h, a, b)]) continue;
        if (x == t.x && y == t.y) return d;
        for_moves(q, x, y, h, [&](int vx, int vy, int m, bool diagonal, double c) {
            const int va = a + (diagonal ? 0 : 1), vb = b + (diagonal ? 1 : 0);
            if (va + vb * std::sqrt(2.0) > limit) return;
            const std::size_t kv = key(vx, vy, m, va, vb);
            if (d + c < dist[kv]) {
                dist[kv] = d + c;
                open.push({d + c, vx, vy, m, va, vb});
            }
        });
    }
    return kInf;
}

// The objective of a grid path, evaluated with the oracles' own rules (no limits checked).
double objective_of(const Query& q, const std::vector<Cell>& path) {
    double j = 0.0;
    int h = kNone;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int dx = path[i].x - path[i - 1].x, dy = path[i].y - path[i - 1].y;
        int m = 0;
        while (kMoves[m].dx != dx || kMoves[m].dy != dy) ++m;
        const double length = dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0;
        j += length * (q.costs == nullptr ? 1.0 : 1.0 + q.w * q.costs->at(path[i]) / 252.0);
        if (h != kNone && turn_angle(h, m) > 1e-6) j += q.w_turn * turn_angle(h, m) + q.w_count;
        h = m;
    }
    return j;
}

double length_of(const std::vector<Cell>& path) {
    double l = 0.0;
    for (std::size_t i = 1; i < path.size(); ++i)
        l += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    return l;
}

// The grid a planner sees beside a cost layer: the obstacles and the cells of cost 253 and 254.
Grid planning_grid(const Grid& grid, const CostLayer& costs) {
    Grid g = grid;
    for (CellIndex i = 0; i < g.size(); ++i)
        if (is_obstacle_cost(costs.data()[static_cast<std::size_t>(i)])) g.set_blocked(g.cell(i));
    return g;
}

Problem problem_of(const Query& q, Cell s, Cell t) {
    Problem p{*q.grid, s, t};
    p.costs = q.costs;
    p.cost_travel_multiplier = q.w;
    p.constraints.max_turn_deg = q.max_turn_deg;
    p.constraints.max_length = q.max_length;
    if (q.four) p.motion.connectivity = Connectivity::Four;
    return p;
}

std::string describe(const Query& q, Cell s, Cell t) {
    return "W " + std::to_string(q.w) + " w_turn " + std::to_string(q.w_turn) + " w_count " +
           std::to_string(q.w_count) + " max_turn " + std::to_string(q.max_turn_deg) +
           (q.four ? " 4-conn" : "") + " max_length " + std::to_string(q.max_length) + " " +
           to_string(s) + "->" + to_string(t);
}

// One planner's answer against the oracle's optimum `want` (+inf: none exists).
void expect_optimal(Planner& planner, const Query& q, Cell s, Cell t, double want,
                    const std::string& where) {
    const Problem p = problem_of(q, s, t);
    const PlanReport r = run_planner(planner, p, {}, SmoothMode::None, nullptr);
    if (!std::isfinite(want)) {
        EXPECT_EQ(r.result.status, PlanStatus::NoPath) << where;
        return;
    }
    ASSERT_TRUE(r.result.solved()) << where;
    EXPECT_NEAR(r.result.cost, want, 1e-9 * want) << where;
    const PathCheck check = check_path(p, r.result.path);
    EXPECT_TRUE(check.ok) << where << ": " << check.problem;
    EXPECT_LE(length_of(r.result.path), q.max_length + 1e-9) << where;
    // The returned cost is the objective of the returned path, recomputed from the layer.
    EXPECT_NEAR(objective_of(q, r.result.path), r.result.cost, 1e-9 * want) << where;
    if (q.costs != nullptr) {
        EXPECT_NEAR(
            turn_objective(r.result.path, TurnCostWeights{q.w_turn, q.w_count}, *q.costs, q.w),
            r.result.cost, 1e-9 * want)
            << where;
        ASSERT_TRUE(r.metrics && r.metrics->path_cost) << where;
        EXPECT_EQ(*r.metrics->path_cost, path_cost(r.result.path, *q.costs, q.w)) << where;
        if (q.w_turn == 0.0 && q.w_count == 0.0) {
            EXPECT_NEAR(*r.metrics->path_cost, r.result.cost, 1e-12 * want) << where;
        }
        for (Cell c : r.result.path) EXPECT_FALSE(is_obstacle_cost(q.costs->at(c))) << where;
    }
}

struct Weights {
    double w_turn, w_count;
};

// turn-astar over the combinations, and dijkstra/astar where the turn weights are 0.
void check_turn_oracle(const Grid& original, const std::vector<std::uint8_t>& unknown,
                       const CostInflation& inflation, const std::string& label, int count,
                       const std::vector<double>& ws, const std::vector<Weights>& weights,
                       const std::vector<double>& turns, bool four = false) {
    const CostLayer costs = inflate_costs(original, unknown, inflation);
    const Grid grid = planning_grid(original, costs);
    MotionModel motion;
    if (four) motion.connectivity = Connectivity::Four;
    const auto problems = far_apart_problems(grid, motion, count, 7);
    ASSERT_FALSE(problems.empty()) << label;
    auto dijkstra = make_planner("dijkstra");
    auto astar = make_planner("astar");
    int solved = 0;
    for (const double w : ws) {
        for (const Weights& wt : weights) {
            TurnAStar turn(TurnCostWeights{wt.w_turn, wt.w_count});
            for (const double max_turn : turns) {
                for (const auto& pq : problems) {
                    Query q{&grid, &costs, w, wt.w_turn, wt.w_count, max_turn, four};
                    const double want = oracle(q, pq.start, pq.goal);
                    solved += std::isfinite(want) ? 1 : 0;
                    const std::string where = label + " " + describe(q, pq.start, pq.goal);
                    expect_optimal(turn, q, pq.start, pq.goal, want, "turn-astar " + where);
                    if (wt.w_turn != 0.0 || wt.w_count != 0.0) continue;
                    expect_optimal(*dijkstra, q, pq.start, pq.goal, want, "dijkstra " + where);
                    expect_optimal(*astar, q, pq.start, pq.goal, want, "astar " + where);
                }
            }
        }
    }
    EXPECT_GT(solved, 0) << label;
}

TEST(TurnCostOracle, Nav2MapsWithNav2BringupInflation) {
    for (const char* name : {"ros/depot.yaml", "ros/tb3_sandbox.yaml"}) {
        const LoadedMap m = read_map(test::map_path(name));
        const CostInflation inflation{0.70, 3.0, 0.22, m.resolution};
        check_turn_oracle(m.grid, m.unknown, inflation, name, 1, {1.0}, {{1.0, 0.0}}, {180.0});
        check_turn_oracle(m.grid, m.unknown, inflation, name, 1, {2.0}, {{0.0, 0.0}}, {90.0});
        check_turn_oracle(m.grid, m.unknown, inflation, name, 1, {10.0}, {{0.5, 2.0}}, {90.0});
    }
}

TEST(TurnCostOracle, SmallMovingAiMaps) {
    for (const char* name : {"movingai/maze-32-32-2.map", "movingai/random-32-32-10.map",
                             "movingai/room-32-32-4.map", "movingai/den312d.map"}) {
        const LoadedMap m = read_map(test::map_path(name));
        check_turn_oracle(m.grid, m.unknown, CostInflation{3.0, 1.0, 0.0, 1.0}, name, 2,
                          {0.5, 2.0, 10.0}, {{1.0, 0.0}, {0.0, 0.0}, {0.5, 2.0}},
                          {180.0, 90.0, 45.0});
    }
}

TEST(TurnCostOracle, RandomMaps) {
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const Grid g = test::random_grid(40, 30, 0.08 + 0.02 * static_cast<double>(seed % 5), seed);
        const double radius = static_cast<double>(seed % 4) + 0.5;
        const double inscribed = static_cast<double>(seed % 3) * 0.75;
        const CostInflation inflation{radius, 0.5 + 0.25 * static_cast<double>(seed % 3), inscribed,
                                      1.0};
        const std::string label = "random seed " + std::to_string(seed);
        check_turn_oracle(g, {}, inflation, label, 2, {0.5, 1.0, 2.0, 10.0},
                          {{1.0, 0.0}, {0.0, 0.0}, {3.0, 0.5}}, {180.0, 90.0, 45.0}, seed % 4 == 0);
    }
}

// W = 0 with a layer is the search without one, to the bit, over the turn weights, the turn
// limit and the range limit (the heading search of astar and dijkstra included).
TEST(TurnCostAware, ZeroMultiplierChangesNothing) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
        const Grid raw = test::random_grid(40, 30, 0.15, seed);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{2.0, 1.0, 0.0, 1.0});
        const Grid grid = planning_grid(raw, costs);
        for (const auto& pq : far_apart_problems(grid, MotionModel{}, 2, seed)) {
            for (const double max_turn : {180.0, 90.0}) {
                for (const double max_length : {kInf, 45.0}) {
                    Problem plain{grid, pq.start, pq.goal};
                    plain.constraints = {max_turn, max_length};
                    Problem with = plain;
                    with.costs = &costs;
                    std::vector<std::unique_ptr<Planner>> planners;
                    planners.push_back(make_planner("dijkstra"));
                    planners.push_back(make_planner("astar"));
                    planners.push_back(std::make_unique<TurnAStar>(TurnCostWeights{1.0, 0.0}));
                    planners.push_back(std::make_unique<TurnAStar>(TurnCostWeights{0.5, 2.0}));
                    for (auto& planner : planners) {
                        const auto a = planner->plan(plain, {});
                        const auto b = planner->plan(with, {});
                        const std::string where = std::string(planner->name()) + " seed " +
                                                  std::to_string(seed) + " turn " +
                                                  std::to_string(max_turn) + " length " +
                                                  std::to_string(max_length);
                        EXPECT_EQ(a.status, b.status) << where;
                        EXPECT_EQ(a.cost, b.cost) << where;
                        EXPECT_EQ(a.path, b.path) << where;
                        EXPECT_EQ(a.stats.expansions, b.stats.expansions) << where;
                    }
                }
            }
        }
    }
}

// W = 0 takes the search without costs itself, not a costed one with factor 1: on a grid that
// leaves a cell of cost 253 free (the setup layer would block it) only that search enters it.
TEST(TurnCostAware, ZeroMultiplierIsTheSearchWithoutCosts) {
    const Grid g(3, 1);
    CostLayer costs(3, 1);
    costs.set({1, 0}, kInscribedCost);
    Problem p{g, {0, 0}, {2, 0}};
    p.costs = &costs;
    for (const double max_turn : {180.0, 45.0}) {
        p.constraints.max_turn_deg = max_turn;
        for (const char* name : {"dijkstra", "astar", "turn-astar"}) {
            p.cost_travel_multiplier = 0.0;
            EXPECT_TRUE(make_planner(name)->plan(p, {}).solved()) << name;
            p.cost_travel_multiplier = 1.0;
            EXPECT_EQ(make_planner(name)->plan(p, {}).status, PlanStatus::NoPath) << name;
        }
    }
}

// dijkstra and astar under a range limit with costs: the least cost among the paths no longer
// than the limit, which is often not the cheapest path; turn-astar keeps its rule (the optimum
// or not_found).
TEST(RangeLimitedCosts, ExactAgainstOracle) {
    int binding = 0, none = 0;
    auto dijkstra = make_planner("dijkstra");
    auto astar = make_planner("astar");
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const Grid raw = test::random_grid(13, 9, 0.12, seed);
        const CostLayer costs = inflate_costs(raw, {}, CostInflation{2.5, 0.8, 0.0, 1.0});
        const Grid grid = planning_grid(raw, costs);
        for (const auto& pq : far_apart_problems(grid, MotionModel{}, 2, seed)) {
            for (const double w : {3.0, 30.0}) {
                for (const double max_turn : {180.0, 90.0}) {
                    Query q{&grid, &costs, w, 0.0, 0.0, max_turn};
                    // The shortest length and the cheapest path's length bracket the limits
                    // where the range limit binds.
                    Query geometric = q;
                    geometric.costs = nullptr;
                    const double shortest = oracle(geometric, pq.start, pq.goal);
                    if (!std::isfinite(shortest)) continue;
                    Problem free_p = problem_of(q, pq.start, pq.goal);
                    const PlanResult cheapest = astar->plan(free_p, {});
                    ASSERT_TRUE(cheapest.solved());
                    const double cheap_length = length_of(cheapest.path);
                    std::vector<double> limits = {shortest - 0.5, shortest, cheap_length,
                                                  cheap_length + 3.0};
                    if (cheap_length > shortest + 0.5) {
                        limits.push_back((shortest + cheap_length) / 2.0);
                        limits.push_back(cheap_length - 0.3);
                    }
                    for (const double limit : limits) {
                        q.max_length = limit;
                        const double want = range_oracle(q, pq.start, pq.goal);
                        const std::string where =
                            "seed " + std::to_string(seed) + " " + describe(q, pq.start, pq.goal);
                        if (!std::isfinite(want)) ++none;
                        if (std::isfinite(want) && want > cheapest.cost * (1.0 + 1e-9)) ++binding;
                        expect_optimal(*dijkstra, q, pq.start, pq.goal, want, "dijkstra " + where);
                        expect_optimal(*astar, q, pq.start, pq.goal, want, "astar " + where);
                        // turn-astar: the unconstrained optimum when it fits, else not_found.
                        TurnAStar turn(TurnCostWeights{0.0, 0.0});
                        const PlanResult rt = turn.plan(problem_of(q, pq.start, pq.goal), {});
                        Query open_q = q;
                        open_q.max_length = kInf;
                        const double best = oracle(open_q, pq.start, pq.goal);
                        if (rt.solved()) {
                            EXPECT_NEAR(rt.cost, best, 1e-9 * best) << "turn-astar " << where;
                            EXPECT_LE(length_of(rt.path), limit + 1e-9) << "turn-astar " << where;
                        } else {
                            EXPECT_EQ(rt.status, PlanStatus::NotFound) << "turn-astar " << where;
                        }
                    }
                }
            }
        }
    }
    // The limits bind (a shorter, costlier path is the answer) and exclude every path.
    EXPECT_GT(binding, 20);
    EXPECT_GT(none, 5);
}

TEST(TurnCostAware, TurnWeightsOnTopOfTheCost) {
    const Grid g(3, 3);
    CostLayer costs(3, 3);
    costs.set({1, 1}, 252);
    Problem p{g, {0, 1}, {2, 1}};
    p.costs = &costs;
    p.cost_travel_multiplier = 1.0;
    // Without turn weights the two diagonals round the costly cell (2 sqrt 2 < 1 + 2).
    const PlanResult around = TurnAStar(TurnCostWeights{0.0, 0.0}).plan(p, {});
    ASSERT_TRUE(around.solved());
    EXPECT_NEAR(around.cost, 2 * kSqrt2, 1e-12);
    EXPECT_NE(around.path[1], (Cell{1, 1}));
    // With w_turn 1 the detour's 90-degree turn costs pi / 2 more: straight through, 3.
    const PlanResult straight = TurnAStar(TurnCostWeights{1.0, 0.0}).plan(p, {});
    ASSERT_TRUE(straight.solved());
    EXPECT_NEAR(straight.cost, 3.0, 1e-12);
    EXPECT_EQ(straight.path[1], (Cell{1, 1}));
}

}  // namespace
}  // namespace saco
