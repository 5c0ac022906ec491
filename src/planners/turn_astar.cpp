#include "saco/planners/turn_astar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <vector>

#include "saco/planners/registry.hpp"
#include "search/bucket_dijkstra.hpp"
#include "search/bucket_queue.hpp"
#include "search/lazy_array.hpp"
#include "search/padded_grid.hpp"
#include "search_poll.hpp"

namespace saco {

namespace {

constexpr std::uint32_t kPollEvery = 4096;
constexpr int kNoHeading = 8;         // the start state has no heading yet
constexpr int kHeadings = 8;          // states per cell; the start's own state is stored apart
constexpr double kFieldSlack = 0.25;  // the cost-to-go field reaches (1 + this) d* from the goal

struct OpenEntry {
    double f;
    double g;
    std::int64_t state;
};

struct Later {
    bool operator()(const OpenEntry& a, const OpenEntry& b) const {
        if (a.f != b.f) return a.f > b.f;
        if (a.g != b.g) return a.g < b.g;
        return a.state > b.state;
    }
};

// True when the goal lies on the ray from (x, y) along direction d (including the cell itself).
bool on_ray(int dx, int dy, int d) {
    // (dx, dy) = goal - cell. Need t >= 0 with (dx, dy) = t * (kDx[d], kDy[d]).
    const int ux = kDx[d], uy = kDy[d];
    if (ux == 0 && dx != 0) return false;
    if (uy == 0 && dy != 0) return false;
    const int tx = ux != 0 ? dx * ux : -1;
    const int ty = uy != 0 ? dy * uy : -1;
    if (ux != 0 && uy != 0) return tx >= 0 && tx == ty;
    return ux != 0 ? tx >= 0 : ty >= 0;
}

}  // namespace

double turn_objective(std::span<const Cell> path, const TurnCostWeights& w) {
    double cost = 0.0;
    int prev = -1;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int d = direction_between(path[i - 1], path[i]);
        if (d < 0) {  // not a grid walk: measure the segment, turns at their true angle
            cost += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
            prev = -1;
            continue;
        }
        cost += step_length(d);
        if (prev >= 0) {
            const int units = turn_units(prev, d);
            if (units > 0) cost += w.w_turn * units * (kPi / 4.0) + w.w_count;
        }
        prev = d;
    }
    return cost;
}

struct TurnAStar::Workspace {
    detail::PaddedGrid grid;
    // Per (cell, heading) state, read only where stamp says this search wrote them: the best J
    // so far, and the heading of the state it came from (its cell is one step back), one byte.
    detail::LazyArray<double> g;
    detail::LazyArray<std::uint8_t> parent;
    detail::LazyArray<std::uint32_t> stamp;
    std::vector<double> to_goal;  // the exact shortest length to the goal: a lower bound of J
    detail::BucketDijkstra<double> field;
    detail::BucketQueue<OpenEntry, Later> open{0.25};
    std::uint32_t gen = 0;

    /// False when `poll` fired during the set-up.
    bool prepare(const Grid& map, const MotionModel& motion, WorkPoll& poll) {
        if (!grid.assign_cached(map, motion, &poll)) return false;
        const auto n = static_cast<std::size_t>(grid.size()) * kHeadings + 1;  // + the start
        if (stamp.size() != n || gen >= 0x7ffffff0u) {
            g.reset_raw(n);
            parent.reset_raw(n);
            stamp.reset_zero(n);
            gen = 0;
        }
        ++gen;
        open.clear();
        return true;
    }
};

TurnAStar::TurnAStar(TurnCostWeights weights) : weights_(weights) {}
TurnAStar::~TurnAStar() = default;

double TurnAStar::memory_estimate(const PlanShape& shape, const PlanContext&) const {
    // g, parent heading and stamp per (padded cell, heading); per padded cell the grid's bytes,
    // the cost-to-go field and its buckets, and the open list at one entry per cell (the
    // frontier is a thin band of states).
    const double padded =
        (static_cast<double>(shape.width) + 2.0) * (static_cast<double>(shape.height) + 2.0);
    return padded * (kHeadings * (sizeof(double) + 1 + 4) + 2 + sizeof(double) +
                     detail::BucketDijkstra<double>::kBytesPerCell + sizeof(OpenEntry));
}

void TurnAStar::check_limits(const Problem& problem, const PlanContext& context) const {
    check_memory(name(), memory_estimate(plan_shape(problem), context), context.limits);
}

PlanResult TurnAStar::plan(const Problem& problem, const PlanContext& context) {
    check_cost_support(name(), false, problem.cost_travel_multiplier);
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return result;
    WorkPoll poll(context.stop);
    Workspace* prepared = detail::prepare_workspace(*this, ws_, problem, context, poll);
    if (prepared == nullptr) return stopped_in_setup(result, context, t0);
    Workspace& ws = *prepared;
    const detail::PaddedGrid& pg = ws.grid;
    const MotionModel motion = problem.motion;
    const Cell gc = problem.goal;
    const std::int32_t pitch = pg.pitch();
    const std::int32_t goal = pg.index(gc);
    const std::uint32_t seen = 2 * ws.gen;
    const std::uint32_t closed = seen + 1;
    // Largest allowed turn in 45-degree units; reversals (4) are never useful.
    const int max_units =
        std::min(3, static_cast<int>(std::floor(problem.constraints.max_turn_deg / 45.0 + 1e-9)));
    double turn_cost[5];
    for (int u = 0; u <= 4; ++u) {
        turn_cost[u] = u == 0 ? 0.0 : weights_.w_turn * u * (kPi / 4.0) + weights_.w_count;
    }
    const double min_turn = turn_cost[1];
    const bool four = motion.connectivity == Connectivity::Four;
    // The exact shortest length to the goal (one Dijkstra over the cells) bounds J from below,
    // and so does the octile distance plus one turn when the goal is off the current ray: the
    // larger of two consistent heuristics is consistent. An unreachable goal ends here.
    std::array<std::int32_t, 8> off{};
    for (int d = 0; d < 8; ++d) off[static_cast<std::size_t>(d)] = pg.offset(d);
    // The field is needed only near the paths worth searching: the Dijkstra stops a quarter of
    // d* past the start, and a cell beyond (label +inf) is at least that far from the goal, a
    // bound that keeps the heuristic consistent. A short query on a large map pays for its part.
    const std::int32_t start_cell = pg.index(problem.start);
    ws.field.set_poll(&poll);
    ws.field.run(
        ws.to_goal, static_cast<std::size_t>(pg.size()), goal,
        [&pg](std::int32_t u) { return pg.cached_moves(u); }, off,
        detail::BucketDijkstra<double>::kRadiusNone, start_cell, kFieldSlack);
    ws.field.set_poll(nullptr);
    if (poll.fired()) return stopped_in_setup(result, context, t0);
    if (!std::isfinite(ws.to_goal[static_cast<std::size_t>(start_cell)])) {
        result.status = PlanStatus::NoPath;
        result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
        return result;
    }
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    const double* to_goal = ws.to_goal.data();
    const double beyond = ws.to_goal[static_cast<std::size_t>(start_cell)] * (1.0 + kFieldSlack);
    const auto h_of = [&](std::int32_t node, int heading) {
        const int dx = gc.x - (node % pitch - 1);
        const int dy = gc.y - (node / pitch - 1);
        const double ax = std::abs(dx), ay = std::abs(dy);
        double h = four ? ax + ay : std::max(ax, ay) + (kSqrt2 - 1.0) * std::min(ax, ay);
        if (heading != kNoHeading && !on_ray(dx, dy, heading)) h += min_turn;
        const double field = to_goal[static_cast<std::size_t>(node)];
        return std::max(h, field < std::numeric_limits<double>::infinity() ? field : beyond);
    };
    const std::int64_t start_state = static_cast<std::int64_t>(pg.size()) * kHeadings;
    const auto state_of = [](std::int32_t node, int heading) {
        return static_cast<std::int64_t>(node) * kHeadings + heading;
    };

    ws.g[start_state] = 0.0;
    ws.stamp[start_state] = seen;
    ws.open.push({h_of(start_cell, kNoHeading), 0.0, start_state});
    result.stats.generated = 1;
    std::int64_t found = -1;
    detail::SearchPoll poll_stop(context.stop, kPollEvery);
    while (!ws.open.empty()) {
        const OpenEntry top = ws.open.pop();
        const std::int64_t s = top.state;
        if (ws.stamp[s] == closed || top.g > ws.g[s]) continue;
        ws.stamp[s] = closed;
        ++result.stats.expansions;
        const bool at_start = s == start_state;
        const auto u = at_start ? start_cell : static_cast<std::int32_t>(s / kHeadings);
        const int heading = at_start ? kNoHeading : static_cast<int>(s % kHeadings);
        if (u == goal) {
            found = s;
            break;
        }
        if (const auto why = poll_stop()) {
            result.stop_reason = *why;
            break;
        }
        const double gs = ws.g[s];
        const unsigned mask = pg.cached_moves(u);
        for (int d = 0; d < kNumDirections; ++d) {
            if (((mask >> d) & 1u) == 0) continue;
            const int units = heading == kNoHeading ? 0 : turn_units(heading, d);
            if (units > max_units) continue;
            const std::int32_t v = u + pg.offset(d);
            const std::int64_t t = state_of(v, d);
            const double gv = gs + step_length(d) + turn_cost[units];
            const std::uint32_t st = ws.stamp[t];
            if (st == closed || (st == seen && gv >= ws.g[t])) continue;
            ws.stamp[t] = seen;
            ws.g[t] = gv;
            ws.parent[t] = static_cast<std::uint8_t>(heading);
            ws.open.push({gv + h_of(v, d), gv, t});
            ++result.stats.generated;
        }
    }
    if (found >= 0) {
        result.status = PlanStatus::Solved;
        // Back from the goal's state: each state's cell is one step against its heading from
        // the cell of the state before it, whose heading `parent` holds.
        std::int32_t cell = goal;
        int heading = found == start_state ? kNoHeading : static_cast<int>(found % kHeadings);
        result.path.push_back(pg.cell(cell));
        while (heading != kNoHeading) {
            const int before = ws.parent[state_of(cell, heading)];
            cell -= pg.offset(heading);
            result.path.push_back(pg.cell(cell));
            heading = before;
        }
        std::reverse(result.path.begin(), result.path.end());
        double length = 0.0;
        for (std::size_t i = 1; i < result.path.size(); ++i) {
            length += step_length(direction_between(result.path[i - 1], result.path[i]));
        }
        if (length > problem.constraints.max_length + 1e-9) {
            // Eq. 4: the smoothest path is too long; a shorter, less smooth one may exist.
            result.status = PlanStatus::NotFound;
            result.path.clear();
        }
        result.cost = ws.g[found];
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
    result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

}  // namespace saco
