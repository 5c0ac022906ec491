#include "saco/planners/turn_astar.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

#include "saco/core/error.hpp"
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

// The range-limited search's labels: a path to a state, its objective g1 and geometric length g2,
// and the label it extends (kNoLabel at the start).
struct Label {
    double g1;
    double g2;
    std::int64_t state;
    std::uint32_t parent;
};
constexpr std::uint32_t kNoLabel = 0xffffffffu;

struct LabelEntry {
    double f;   // g1 + h1
    double f2;  // g2 + h2
    std::uint32_t label;
};

// Lexicographic (f, f2), then the older label: the order the dominance test relies on.
struct LabelLater {
    bool operator()(const LabelEntry& a, const LabelEntry& b) const {
        if (a.f != b.f) return a.f > b.f;
        if (a.f2 != b.f2) return a.f2 > b.f2;
        return a.label > b.label;
    }
};

struct FieldEntry {
    double f;  // the label
    std::int32_t node;
};
struct FieldLater {
    bool operator()(const FieldEntry& a, const FieldEntry& b) const {
        if (a.f != b.f) return a.f > b.f;
        return a.node > b.node;
    }
};
using FieldQueue = detail::BucketQueue<FieldEntry, FieldLater>;

// The exact cost-to-go to `source` (the goal) over the cells under the cell costs: a move into
// cell v costs its length times factor[cost(v)], so from a settled v every neighbour u pays v's
// factor. Cells of cost 253/254 get no label. Dijkstra with the A* family's exact bucket queue
// (the costs are not multiples of a bucket width, as BucketDijkstra needs); like it, it stops
// `slack` x dist(target) past the target's label, leaving +inf on every cell not settled by then:
// such a cell is at least that far. False when `poll` fired (dist is then incomplete).
bool costed_field(std::vector<double>& dist, FieldQueue& open, const detail::PaddedGrid& pg,
                  const std::array<std::int32_t, 8>& off, const std::uint8_t* padded_costs,
                  const std::array<double, 256>& factor, std::int32_t source, std::int32_t target,
                  double slack, WorkPoll& poll) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    if (!assign_polled(dist, static_cast<std::size_t>(pg.size()), kInf, poll)) return false;
    const auto cost_of = [&](std::int32_t i) { return padded_costs[i]; };
    open.clear();
    dist[static_cast<std::size_t>(source)] = 0.0;
    open.push({0.0, source});
    double radius = kInf;
    while (!open.empty()) {
        const FieldEntry top = open.pop();
        const std::int32_t v = top.node;
        if (top.f > dist[static_cast<std::size_t>(v)]) continue;  // stale
        if (top.f > radius) {
            open.push(top);  // not settled: cleared below with the rest
            break;
        }
        if (poll(8)) return false;
        if (v == target) radius = top.f * (1.0 + slack);
        const double step_factor = factor[cost_of(v)];
        for (unsigned m = pg.cached_moves(v); m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t u = v + off[static_cast<std::size_t>(d)];
            if (is_obstacle_cost(cost_of(u))) continue;
            const double du = top.f + step_length(d) * step_factor;
            if (du < dist[static_cast<std::size_t>(u)]) {
                dist[static_cast<std::size_t>(u)] = du;
                open.push({du, u});
            }
        }
    }
    // Labels left in the queue were never settled: upper bounds, not distances.
    while (!open.empty()) {
        double& d = dist[static_cast<std::size_t>(open.pop().node)];
        if (d > radius) d = kInf;
    }
    return true;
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

double turn_objective(std::span<const Cell> path, const TurnCostWeights& w, const CostLayer& costs,
                      double multiplier) {
    double cost = 0.0;
    int prev = -1;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int d = direction_between(path[i - 1], path[i]);
        if (d < 0) throw std::invalid_argument("turn_objective: the path is not a grid walk");
        cost += step_length(d) * cost_travel_factor(costs.at(path[i]), multiplier);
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
    std::vector<double> to_goal;  // the exact cost-to-go over the cells: a lower bound of J
    detail::BucketDijkstra<double> field;
    detail::BucketQueue<OpenEntry, Later> open{0.25};
    FieldQueue field_open{1.0};       // the costed field's (a move costs at least 1)
    std::vector<std::uint8_t> costs;  // the cost layer on the padded grid (border: lethal)
    // The exact range-limited search: the shortest length to the goal (a lower bound of the
    // length still to go), the labels, their open list.
    std::vector<double> length_to_goal;
    std::vector<Label> labels;
    detail::BucketQueue<LabelEntry, LabelLater> label_open{0.25};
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
        label_open.clear();
        labels.clear();
        return true;
    }
};

TurnAStar::TurnAStar(TurnCostWeights weights, RangeLimit range)
    : weights_(weights), range_(range) {}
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
    if (!weighs_costs(problem)) return search<false>(problem, context);
    if (problem.costs->width() != problem.grid.width() ||
        problem.costs->height() != problem.grid.height())
        throw ConfigError("the cost layer's size differs from the map's");
    return search<true>(problem, context);
}

// Costed: a move into cell v costs its length times cost_travel_factor(cost(v), W), cells of
// cost 253/254 are never entered, and the cost-to-go field is the costed one. Not costed: the
// search as it was before cell costs, to the bit.
template <bool Costed>
PlanResult TurnAStar::search(const Problem& problem, const PlanContext& context) {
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
    // Costed: the travel factor of each cost, the one function's values.
    [[maybe_unused]] const CostLayer* costs = problem.costs;
    std::array<double, 256> factor{};
    [[maybe_unused]] const std::uint8_t* padded_costs = nullptr;
    if constexpr (Costed) {
        for (std::size_t c = 0; c < factor.size(); ++c)
            factor[c] =
                cost_travel_factor(static_cast<std::uint8_t>(c), problem.cost_travel_multiplier);
        // Indexed like the padded grid, so a move's cost is one load.
        if (!assign_polled(ws.costs, static_cast<std::size_t>(pg.size()), kLethalCost, poll))
            return stopped_in_setup(result, context, t0);
        const std::int32_t width = costs->width();
        const std::uint8_t* row = costs->data().data();
        for (std::int32_t y = 0; y < costs->height(); ++y, row += width)
            std::copy(row, row + width, ws.costs.begin() + pg.index({0, y}));
        padded_costs = ws.costs.data();
    }
    // The exact cost-to-go over the cells (one Dijkstra; the length without costs) bounds J
    // from below, and so does the octile distance plus one turn when the goal is off the current
    // ray: the larger of two consistent heuristics is consistent. An unreachable goal ends here.
    // Both stay lower bounds with costs: a move costs at least its length, the turns on top.
    std::array<std::int32_t, 8> off{};
    for (int d = 0; d < 8; ++d) off[static_cast<std::size_t>(d)] = pg.offset(d);
    // The field is needed only near the paths worth searching: the Dijkstra stops a quarter of
    // d* past the start, and a cell beyond (label +inf) is at least that far from the goal, a
    // bound that keeps the heuristic consistent. A short query on a large map pays for its part.
    const std::int32_t start_cell = pg.index(problem.start);
    if constexpr (Costed) {
        if (!costed_field(ws.to_goal, ws.field_open, pg, off, padded_costs, factor, goal,
                          start_cell, kFieldSlack, poll))
            return stopped_in_setup(result, context, t0);
    } else {
        ws.field.set_poll(&poll);
        ws.field.run(
            ws.to_goal, static_cast<std::size_t>(pg.size()), goal,
            [&pg](std::int32_t u) { return pg.cached_moves(u); }, off,
            detail::BucketDijkstra<double>::kRadiusNone, start_cell, kFieldSlack);
        ws.field.set_poll(nullptr);
        if (poll.fired()) return stopped_in_setup(result, context, t0);
    }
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
    // The cost of the move from padded cell u in direction d, or a negative value when the cell
    // it enters may not be entered.
    const auto move_cost = [&](std::int32_t u, int d) {
        if constexpr (Costed) {
            const std::uint8_t cv = padded_costs[u + pg.offset(d)];
            return is_obstacle_cost(cv) ? -1.0 : step_length(d) * factor[cv];
        } else {
            (void)u;
            return step_length(d);
        }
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
            const double step = move_cost(u, d);
            if constexpr (Costed) {
                if (step < 0.0) continue;
            }
            const std::int32_t v = u + pg.offset(d);
            const std::int64_t t = state_of(v, d);
            const double gv = gs + step + turn_cost[units];
            const std::uint32_t st = ws.stamp[t];
            if (st == closed || (st == seen && gv >= ws.g[t])) continue;
            ws.stamp[t] = seen;
            ws.g[t] = gv;
            ws.parent[t] = static_cast<std::uint8_t>(heading);
            ws.open.push({gv + h_of(v, d), gv, t});
            ++result.stats.generated;
        }
    }
    const auto path_length = [](const std::vector<Cell>& path) {
        double length = 0.0;
        for (std::size_t i = 1; i < path.size(); ++i)
            length += step_length(direction_between(path[i - 1], path[i]));
        return length;
    };
    bool within_range = true;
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
        if (path_length(result.path) > problem.constraints.max_length + 1e-9) {
            // Eq. 4: the smoothest path is too long; a shorter, less smooth one may exist.
            result.status = PlanStatus::NotFound;
            result.path.clear();
            within_range = false;
        }
        result.cost = ws.g[found];
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
    if constexpr (Costed) {
        if (!within_range && range_ == RangeLimit::Exact) {
            // The cheapest path is too long. The least J among the paths within the limit: a
            // bi-criteria A* over labels (J, length), popped in the lexicographic order of
            // (g1 + h1, g2 + h2) with h1 the consistent bound above and h2 the exact shortest
            // length to the goal. A label whose length is no shorter than that of one already
            // expanded at its state is dominated (that one's J is no larger: popped earlier,
            // same h1) and dropped; one that cannot reach the goal within the limit too. The
            // first label expanded at the goal is the optimum (BOA*'s argument, Hernandez et
            // al. 2020, with the bound on the second criterion).
            const double limit = problem.constraints.max_length + 1e-9;
            result.cost = 0.0;  // the stats add up over both passes
            ws.field.set_poll(&poll);
            ws.field.run(
                ws.length_to_goal, static_cast<std::size_t>(pg.size()), goal,
                [&pg](std::int32_t u) { return pg.cached_moves(u); }, off, limit);
            ws.field.set_poll(nullptr);
            if (poll.fired()) return stopped_in_setup(result, context, t0);
            const double* to_go = ws.length_to_goal.data();
            ++ws.gen;  // the stamps and g of the first pass are spent: g is now the least g2
            const std::uint32_t expanded = 2 * ws.gen;
            const double base_bytes = memory_estimate(plan_shape(problem), context);
            std::vector<Label>& labels = ws.labels;
            auto& open = ws.label_open;
            labels.clear();
            open.clear();
            std::int64_t goal_label = -1;
            if (to_go[static_cast<std::size_t>(start_cell)] <= limit) {
                labels.push_back({0.0, 0.0, start_state, kNoLabel});
                open.push(
                    {h_of(start_cell, kNoHeading), to_go[static_cast<std::size_t>(start_cell)], 0});
                ++result.stats.generated;
            }
            detail::SearchPoll label_poll(context.stop, kPollEvery);
            while (!open.empty()) {
                const LabelEntry top = open.pop();
                const Label lab = labels[top.label];
                const std::int64_t s = lab.state;
                if (ws.stamp[s] == expanded && lab.g2 >= ws.g[s]) continue;
                ws.stamp[s] = expanded;
                ws.g[s] = lab.g2;
                ++result.stats.expansions;
                const bool at_start = s == start_state;
                const auto u = at_start ? start_cell : static_cast<std::int32_t>(s / kHeadings);
                const int heading = at_start ? kNoHeading : static_cast<int>(s % kHeadings);
                if (u == goal) {
                    goal_label = top.label;
                    break;
                }
                if (const auto why = label_poll()) {
                    result.stop_reason = *why;
                    break;
                }
                if ((result.stats.expansions & 0xfff) == 0)  // the labels grow with the search
                    check_memory(name(),
                                 base_bytes + static_cast<double>(labels.capacity()) *
                                                  (sizeof(Label) + sizeof(LabelEntry)),
                                 context.limits);
                const unsigned mask = pg.cached_moves(u);
                for (int d = 0; d < kNumDirections; ++d) {
                    if (((mask >> d) & 1u) == 0) continue;
                    const int units = heading == kNoHeading ? 0 : turn_units(heading, d);
                    if (units > max_units) continue;
                    const double step = move_cost(u, d);
                    if (step < 0.0) continue;
                    const std::int32_t v = u + pg.offset(d);
                    const double g2 = lab.g2 + step_length(d);
                    const double f2 = g2 + to_go[static_cast<std::size_t>(v)];
                    if (!(f2 <= limit)) continue;  // also +inf: too far from the goal
                    const std::int64_t t = state_of(v, d);
                    if (ws.stamp[t] == expanded && g2 >= ws.g[t]) continue;
                    if (labels.size() >= kNoLabel)
                        throw LimitError(std::string(name()) +
                                         ": the range-limited search has too many labels");
                    const double g1 = lab.g1 + step + turn_cost[units];
                    const auto id = static_cast<std::uint32_t>(labels.size());
                    labels.push_back({g1, g2, t, top.label});
                    open.push({g1 + h_of(v, d), f2, id});
                    ++result.stats.generated;
                }
            }
            if (goal_label >= 0) {
                result.status = PlanStatus::Solved;
                result.cost = labels[static_cast<std::size_t>(goal_label)].g1;
                for (auto l = static_cast<std::uint32_t>(goal_label); l != kNoLabel;
                     l = labels[l].parent) {
                    const std::int64_t st = labels[l].state;
                    result.path.push_back(pg.cell(st == start_state
                                                      ? start_cell
                                                      : static_cast<std::int32_t>(st / kHeadings)));
                }
                std::reverse(result.path.begin(), result.path.end());
            } else {
                // Every path within the limit was searched: none reaches the goal.
                result.status = result.stop_reason == StopReason::Completed ? PlanStatus::NoPath
                                                                            : PlanStatus::NotFound;
            }
        }
    }
    result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

template PlanResult TurnAStar::search<false>(const Problem&, const PlanContext&);
template PlanResult TurnAStar::search<true>(const Problem&, const PlanContext&);

}  // namespace saco
