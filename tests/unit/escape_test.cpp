// Starts and goals inside the inflation margin: escape_route against a Dijkstra of the test's
// own, and run_planner's escapes for every registered planner.

#include "saco/map/escape.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <queue>

#include "saco/map/cost_inflation.hpp"
#include "saco/map/inflation.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Cheapest cost from `from` to every cell over cells free in `g` (moves as `motion` allows),
/// each move costing cost(a, b, length): a plain Dijkstra over a full table.
std::vector<double> reference_costs(const Grid& g, Cell from, const MotionModel& motion,
                                    const EscapeMoveCost& cost) {
    std::vector<double> dist(static_cast<std::size_t>(g.size()), kInf);
    using Entry = std::pair<double, CellIndex>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    dist[static_cast<std::size_t>(g.index(from))] = 0.0;
    open.push({0.0, g.index(from)});
    while (!open.empty()) {
        const auto [d, i] = open.top();
        open.pop();
        if (d > dist[static_cast<std::size_t>(i)]) continue;
        const Cell c{i % g.width(), i / g.width()};
        for (int dir = 0; dir < kNumDirections; ++dir) {
            if (!motion.can_step(g, c, dir)) continue;
            const Cell n = step(c, dir);
            const double len = step_length(dir);
            const double nd = d + (cost ? cost(c, n, len) : len);
            if (nd < dist[static_cast<std::size_t>(g.index(n))]) {
                dist[static_cast<std::size_t>(g.index(n))] = nd;
                open.push({nd, g.index(n)});
            }
        }
    }
    return dist;
}

/// The route is a walk on `read` from its first to its last cell, its length the sum of its
/// steps; every cell but the exit is blocked in `planning`.
void expect_valid_route(const EscapeRoute& r, const Grid& read, const Grid& planning,
                        const MotionModel& motion, bool way_in) {
    ASSERT_TRUE(r.found());
    double length = 0.0;
    for (std::size_t i = 1; i < r.cells.size(); ++i) {
        const int d = direction_between(r.cells[i - 1], r.cells[i]);
        ASSERT_GE(d, 0);
        EXPECT_TRUE(motion.can_step(read, r.cells[i - 1], d));
        length += step_length(d);
    }
    EXPECT_NEAR(r.length, length, 1e-12);
    for (std::size_t i = 0; i < r.cells.size(); ++i) {
        const bool is_exit = way_in ? i == 0 : i + 1 == r.cells.size();
        EXPECT_EQ(planning.is_free(r.cells[i]), is_exit) << i;
    }
}

TEST(EscapeRoute, IsTheShortestWayOutOnRandomMaps) {
    int escapes = 0;
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
        const Grid read = test::random_grid(18, 14, 0.12, seed);
        const double margin = 0.5 + static_cast<double>(seed % 5) * 0.5;
        const InflationRule rule = seed % 2 == 0 ? InflationRule::Overlap : InflationRule::Centre;
        const Grid planning = inflate(read, margin, rule);
        const MotionModel motion{seed % 3 == 0 ? Connectivity::Four : Connectivity::Eight,
                                 seed % 4 == 1 ? CornerRule::Allow : CornerRule::NoCornerCutting};
        for (std::int32_t y = 0; y < read.height(); y += 3) {
            for (std::int32_t x = 0; x < read.width(); x += 2) {
                const Cell c{x, y};
                if (!read.is_free(c) || planning.is_free(c)) continue;
                const std::vector<double> dist = reference_costs(read, c, motion, {});
                double best = kInf;
                for (std::int32_t i = 0; i < read.size(); ++i)
                    if (planning.data()[static_cast<std::size_t>(i)] == 0)
                        best = std::min(best, dist[static_cast<std::size_t>(i)]);
                const EscapeRoute out = escape_route(read, planning, c, motion);
                const EscapeRoute in = escape_route(read, planning, c, motion, {}, {}, true);
                if (best == kInf) {
                    EXPECT_FALSE(out.found());
                    EXPECT_FALSE(in.found());
                    continue;
                }
                ++escapes;
                expect_valid_route(out, read, planning, motion, false);
                expect_valid_route(in, read, planning, motion, true);
                EXPECT_NEAR(out.length, best, 1e-9) << seed << " " << to_string(c);
                EXPECT_EQ(out.cells.front(), c);
                EXPECT_EQ(in.cells.back(), c);
                // The same search: the way in is the way out reversed.
                EXPECT_EQ(std::vector<Cell>(in.cells.rbegin(), in.cells.rend()), out.cells);
                EXPECT_EQ(out.cost, out.length);
            }
        }
    }
    EXPECT_GT(escapes, 200);
}

TEST(EscapeRoute, FollowsAMoveCost) {
    // Leaving west is shorter, but moves into the west half cost ten times their length.
    const Grid read = test::grid_from_rows({
        ".........",
        ".........",
        "....#....",
        ".........",
        ".........",
    });
    const Grid planning = inflate(read, 2.0, InflationRule::Overlap);
    const MotionModel motion;
    const Cell start{3, 2};
    ASSERT_TRUE(read.is_free(start));
    ASSERT_FALSE(planning.is_free(start));
    const EscapeMoveCost cost = [](Cell, Cell to, double length) {
        return to.x < 3 ? 10.0 * length : length;
    };
    const EscapeRoute plain = escape_route(read, planning, start, motion);
    const EscapeRoute costly = escape_route(read, planning, start, motion, cost);
    expect_valid_route(costly, read, planning, motion, false);
    EXPECT_LT(plain.exit(false).x, 3);
    EXPECT_GE(costly.exit(false).x, 3);
    const std::vector<double> dist = reference_costs(read, start, motion, cost);
    double best = kInf;
    for (std::int32_t i = 0; i < read.size(); ++i)
        if (planning.data()[static_cast<std::size_t>(i)] == 0)
            best = std::min(best, dist[static_cast<std::size_t>(i)]);
    EXPECT_NEAR(costly.cost, best, 1e-9);
    // A way in asks the cost in the direction of travel: into the endpoint's cells.
    const EscapeRoute in = escape_route(read, planning, start, motion, cost, {}, true);
    double asked = 0.0;
    for (std::size_t i = 1; i < in.cells.size(); ++i)
        asked += cost(in.cells[i - 1], in.cells[i],
                      step_length(direction_between(in.cells[i - 1], in.cells[i])));
    EXPECT_NEAR(in.cost, asked, 1e-12);
}

TEST(EscapeRoute, EdgeCases) {
    const Grid read = test::grid_from_rows({
        "..#....",
        "..#....",
        "###....",
        ".......",
    });
    const Grid planning = inflate(read, 1.5, InflationRule::Overlap);
    // A pocket walled off by obstacles: no way out; the other endpoint inside it is reached.
    EXPECT_FALSE(escape_route(read, planning, {0, 0}, {}).found());
    const EscapeRoute to_other = escape_route(read, planning, {0, 0}, {}, {}, Cell{1, 1});
    ASSERT_TRUE(to_other.found());
    EXPECT_EQ(to_other.cells, (std::vector<Cell>{{0, 0}, {1, 1}}));
    // On an obstacle or outside the map: none; already free after inflation: itself.
    EXPECT_FALSE(escape_route(read, planning, {2, 0}, {}).found());
    EXPECT_FALSE(escape_route(read, planning, {-1, 0}, {}).found());
    const EscapeRoute here = escape_route(read, planning, {6, 3}, {});
    EXPECT_EQ(here.cells, (std::vector<Cell>{Cell{6, 3}}));
    EXPECT_EQ(here.length, 0.0);
}

// --- run_planner with escapes, every planner --------------------------------------------------

class PlannerEscape : public ::testing::TestWithParam<std::string> {};

struct Room {
    Grid read = test::grid_from_rows({
        "..............",
        "..............",
        "...#######....",
        "..............",
        "..............",
        "..............",
        "......#.......",
        "......#.......",
        "..............",
        "..............",
    });
    Grid planning = inflate(read, 1.0, InflationRule::Overlap);
};

/// A walk on the map as read from problem.start to problem.goal.
void expect_walk(const Problem& p, const Grid& read, const std::vector<Cell>& path) {
    ASSERT_FALSE(path.empty());
    EXPECT_EQ(path.front(), p.start);
    EXPECT_EQ(path.back(), p.goal);
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int d = direction_between(path[i - 1], path[i]);
        ASSERT_GE(d, 0) << i;
        EXPECT_TRUE(p.motion.can_step(read, path[i - 1], d)) << i;
    }
}

TEST_P(PlannerEscape, StartAndGoalInsideTheMarginLeaveIt) {
    const Room room;
    const Problem p{room.planning, {5, 3}, {7, 7}};  // under the wall; beside the post
    ASSERT_TRUE(room.read.is_free(p.start) && !room.planning.is_free(p.start));
    ASSERT_TRUE(room.read.is_free(p.goal) && !room.planning.is_free(p.goal));
    auto planner = make_planner(GetParam());
    PlanContext context;
    context.seed = 3;
    RunOptions options;
    options.smoothing = SmoothMode::Curve;
    options.escape_through = &room.read;
    const PlanReport r = run_planner(*planner, p, context, options);
    ASSERT_EQ(r.result.status, PlanStatus::Solved) << r.result.diagnosis;
    expect_walk(p, room.read, r.result.path);
    ASSERT_EQ(r.escapes.size(), 2u);
    EXPECT_FALSE(r.escapes[0].goal);
    EXPECT_TRUE(r.escapes[1].goal);
    const EscapeRoute& out = r.escapes[0].route;
    const EscapeRoute& in = r.escapes[1].route;
    // The path begins with the way out and ends with the way in; between them it is the
    // planner's, on free cells of the inflated map.
    ASSERT_GE(r.result.path.size(), out.cells.size() + in.cells.size() - 1);
    EXPECT_TRUE(std::equal(out.cells.begin(), out.cells.end(), r.result.path.begin()));
    EXPECT_TRUE(std::equal(in.cells.rbegin(), in.cells.rend(), r.result.path.rbegin()));
    for (std::size_t i = out.cells.size() - 1; i + in.cells.size() <= r.result.path.size(); ++i)
        EXPECT_TRUE(room.planning.is_free(r.result.path[i])) << i;
    // The metrics and the smoothing are of the whole path.
    ASSERT_TRUE(r.metrics);
    EXPECT_NEAR(r.metrics->length, compute_metrics(std::span<const Cell>(r.result.path)).length,
                1e-12);
    ASSERT_FALSE(r.waypoints.empty());
    EXPECT_EQ(r.waypoints.front(), centre(p.start));
    EXPECT_EQ(r.waypoints.back(), centre(p.goal));
    // The cost: the planner's own for its part (the same run again), plus the routes' lengths.
    const Problem part{room.planning, out.exit(false), in.exit(true)};
    const PlanResult alone = make_planner(GetParam())->plan(part, context);
    ASSERT_TRUE(alone.solved());
    EXPECT_NEAR(r.result.cost, alone.cost + out.length + in.length, 1e-9);
}

TEST_P(PlannerEscape, RefusedWithoutTheMapAsRead) {
    const Room room;
    const Problem p{room.planning, {5, 3}, {13, 9}};
    auto planner = make_planner(GetParam());
    RunOptions options;
    const PlanReport r = run_planner(*planner, p, {}, options);
    EXPECT_EQ(r.result.status, PlanStatus::InvalidStart);
    EXPECT_TRUE(r.escapes.empty());
}

TEST_P(PlannerEscape, ARouteWithinTheMarginIsThePath) {
    const Room room;
    // Under the wall, the margin's edge two rows down; the goal one cell along.
    const Grid planning = inflate(room.read, 2.0, InflationRule::Overlap);
    const Problem p{planning, {5, 3}, {6, 3}};
    auto planner = make_planner(GetParam());
    RunOptions options;
    options.escape_through = &room.read;
    const PlanReport r = run_planner(*planner, p, {}, options);
    ASSERT_EQ(r.result.status, PlanStatus::Solved);
    EXPECT_EQ(r.result.path, (std::vector<Cell>{{5, 3}, {6, 3}}));
    EXPECT_EQ(r.result.cost, 1.0);
    EXPECT_EQ(r.result.stats.expansions, 0u);  // the planner did not run
    ASSERT_EQ(r.escapes.size(), 1u);
    EXPECT_TRUE(r.escapes[0].direct);
}

TEST_P(PlannerEscape, NoWayOutIsNoPath) {
    const Grid read = test::grid_from_rows({
        "..#.....",
        "..#.....",
        "###.....",
        "........",
    });
    const Grid planning = inflate(read, 1.5, InflationRule::Overlap);
    const Problem p{planning, {0, 0}, {7, 3}};
    ASSERT_TRUE(planning.is_free(p.goal));
    auto planner = make_planner(GetParam());
    RunOptions options;
    options.escape_through = &read;
    const PlanReport r = run_planner(*planner, p, {}, options);
    EXPECT_EQ(r.result.status, PlanStatus::NoPath);
    EXPECT_NE(r.result.diagnosis.find(kNoWayOut), std::string::npos) << r.result.diagnosis;
    ASSERT_EQ(r.escapes.size(), 1u);
    EXPECT_FALSE(r.escapes[0].route.found());
}

TEST_P(PlannerEscape, TheRangeLimitCountsTheEscapes) {
    const Room room;
    // One cell out of the margin, then seven along the row: 8 at the least.
    const Problem p{room.planning, {5, 3}, {12, 4}};
    auto planner = make_planner(GetParam());
    RunOptions options;
    options.escape_through = &room.read;
    Problem limited = p;
    limited.constraints.max_length = 8.0;
    const PlanReport r = run_planner(*planner, limited, {}, options);
    if (find_planner(GetParam()).traits.optimal) {
        ASSERT_TRUE(r.result.solved());
        EXPECT_NEAR(r.metrics->length, 8.0, 1e-12);
    }
    if (r.result.solved()) {
        EXPECT_LE(r.metrics->length, 8.0 + 1e-9);
    }
    limited.constraints.max_length = 7.5;
    EXPECT_FALSE(run_planner(*planner, limited, {}, options).result.solved());
}

INSTANTIATE_TEST_SUITE_P(All, PlannerEscape, ::testing::ValuesIn(test::planner_names()),
                         test::PlannerTestName{});

// --- with a cost layer ------------------------------------------------------------------------

/// A room whose wall's inscribed cells (cost 253) hold the start: the planning grid blocks the
/// 253 and 254 cells, as a PlanningMap does.
struct CostedRoom {
    Grid read = test::grid_from_rows({
        "..............",
        "..############",
        "..............",
        "..............",
        "..............",
        "..............",
        "..............",
        "..............",
    });
    CostLayer costs = inflate_costs(read, {}, CostInflation{5.0, 0.5, 1.0, 1.0});
    Grid planning = blocked_by_costs();

    Grid blocked_by_costs() const {
        Grid g = read;
        for (std::int32_t y = 0; y < g.height(); ++y)
            for (std::int32_t x = 0; x < g.width(); ++x)
                if (is_obstacle_cost(costs.at({x, y}))) g.set_blocked({x, y}, true);
        return g;
    }
};

TEST(CostedEscape, TheWayOutIsTheCheapestAndItsCostCounts) {
    const CostedRoom room;
    const Problem base{room.planning, {8, 2}, {8, 7}};
    ASSERT_EQ(room.costs.at(base.start), kInscribedCost);
    for (const double w : {0.0, 2.0, 10.0}) {
        Problem p = base;
        p.costs = &room.costs;
        p.cost_travel_multiplier = w;
        for (const std::string name : {"dijkstra", "astar"}) {
            auto planner = make_planner(name);
            RunOptions options;
            options.escape_through = &room.read;
            const PlanReport r = run_planner(*planner, p, {}, options);
            ASSERT_EQ(r.result.status, PlanStatus::Solved) << name << " W " << w;
            ASSERT_EQ(r.escapes.size(), 1u);
            const EscapeRoute& out = r.escapes[0].route;
            EXPECT_EQ(room.costs.at(out.exit(false)) < kInscribedCost, true);
            // The planner's objective over the whole path, escape included, is the metric's.
            ASSERT_TRUE(r.metrics && r.metrics->path_cost);
            EXPECT_NEAR(r.result.cost, *r.metrics->path_cost, 1e-9 * r.result.cost)
                << name << " W " << w;
            EXPECT_NEAR(*r.metrics->path_cost,
                        path_cost(std::span<const Cell>(r.result.path), room.costs, w), 1e-12);
            // The escape is the cheapest way to its exit by that objective.
            const EscapeMoveCost smac = [&](Cell, Cell to, double len) {
                return len * cost_travel_factor(room.costs.at(to), w);
            };
            const std::vector<double> best = reference_costs(room.read, p.start, p.motion, smac);
            EXPECT_NEAR(out.cost, best[static_cast<std::size_t>(room.read.index(out.exit(false)))],
                        1e-9);
            if (w > 0.0) {
                EXPECT_GT(out.cost, out.length);  // the inscribed cells weigh
            }
        }
    }
}

TEST(CostedEscape, ALethalCostIsNeverEscaped) {
    const CostedRoom room;
    // A costmap beside the map may mark lethal a cell the map as read leaves free.
    std::vector<std::uint8_t> values = room.costs.data();
    values[static_cast<std::size_t>(room.read.index({8, 2}))] = kLethalCost;
    const CostLayer marked(room.costs.width(), room.costs.height(), std::move(values));
    Problem p{room.planning, {8, 2}, {8, 7}};
    p.costs = &marked;
    p.cost_travel_multiplier = 1.0;
    auto planner = make_planner("astar");
    RunOptions options;
    options.escape_through = &room.read;
    const PlanReport r = run_planner(*planner, p, {}, options);
    EXPECT_EQ(r.result.status, PlanStatus::InvalidStart);
    EXPECT_TRUE(r.escapes.empty());
}

}  // namespace
}  // namespace saco
