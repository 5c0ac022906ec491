#include "saco/planners/astar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>

#include "saco/core/error.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "search/bucket_queue.hpp"
#include "search/lazy_array.hpp"
#include "search/open_entry.hpp"
#include "search/padded_grid.hpp"
#include "search_poll.hpp"

namespace saco {

namespace {

constexpr std::uint32_t kPollEvery = 4096;  // expansions between stop-condition polls

}  // namespace

using detail::Later;
using detail::OpenEntry;

struct GridSearch::Workspace {
    detail::PaddedGrid grid;
    // One record per cell, 16 bytes: a neighbour's stamp, g and parent share a cache line.
    // Read only where the stamp says this search wrote them: a query touches what it explores;
    // huge pages, since a search walks long lines across the map.
    struct Node {
        double g;
        std::int32_t parent;
        std::uint32_t stamp;  // 2*gen: seen this search; 2*gen+1: closed
    };
    detail::LazyArray<Node> nodes;
    detail::BucketQueue<OpenEntry, Later> open;
    std::vector<OpenEntry> level;  // successors with the heap's minimum f, expanded first
    std::uint32_t gen = 0;

    /// False when `poll` fired during the set-up.
    bool prepare(const Grid& map, const MotionModel& motion, WorkPoll& poll) {
        if (!grid.assign_cached(map, motion, &poll)) return false;
        const auto n = static_cast<std::size_t>(grid.size());
        if (nodes.size() != n || gen >= 0x7ffffff0u) {
            nodes.reset_zero(n, true);
            gen = 0;
        }
        ++gen;
        open.clear();
        level.clear();
        return true;
    }
};

namespace {

// Equal-f successors within this of the heap's minimum skip the heap. Path lengths a + b sqrt 2
// that differ at all differ by far more, so optimality is kept.
constexpr double kLevelEpsilon = 1e-9;

struct SearchOutcome {
    bool found = false;
    StopReason stop = StopReason::Completed;
};

// The search loop, instantiated per heuristic so the heuristic inlines. `h(dx, dy)` takes the
// offset to the goal in cells. Costed: a move pays its length times cost_travel_factor of the
// cell it enters (problem.costs, W = problem.cost_travel_multiplier); the heuristics stay
// admissible since that factor is at least 1.
template <bool Costed, class H>
SearchOutcome best_first(GridSearch::Workspace& ws, const Problem& problem,
                         const PlanContext& context, SearchStats& stats, H h) {
    const detail::PaddedGrid& pg = ws.grid;
    const std::int32_t pitch = pg.pitch();
    const std::int32_t start = pg.index(problem.start);
    const std::int32_t goal = pg.index(problem.goal);
    const std::int32_t gx = problem.goal.x + 1;  // padded coordinates
    const std::int32_t gy = problem.goal.y + 1;
    const std::uint32_t seen = 2 * ws.gen;
    const std::uint32_t closed = seen + 1;

    ws.nodes[start].g = 0.0;
    ws.nodes[start].parent = -1;
    ws.nodes[start].stamp = seen;
    ws.open.push({h(problem.start.x + 1 - gx, problem.start.y + 1 - gy), 0.0, start});
    stats.generated = 1;

    SearchOutcome out;
    double f_level = 0.0;
    // Costed path lengths differ by arbitrarily little: only exact ties skip the heap.
    const double level_epsilon = Costed ? 0.0 : kLevelEpsilon;
    [[maybe_unused]] const CostLayer* costs = problem.costs;
    [[maybe_unused]] const double multiplier = problem.cost_travel_multiplier;
    detail::SearchPoll poll_stop(context.stop, kPollEvery);
    while (true) {
        OpenEntry top;
        if (!ws.level.empty()) {
            top = ws.level.back();
            ws.level.pop_back();
        } else if (!ws.open.empty()) {
            top = ws.open.pop();
            f_level = top.f;
        } else {
            break;
        }
        const std::int32_t u = top.node();
        // A node's best entry has the lowest f of its entries and pops first; later ones are stale.
        if (ws.nodes[u].stamp == closed) continue;
        ws.nodes[u].stamp = closed;
        ++stats.expansions;
        if (u == goal) {
            out.found = true;
            break;
        }
        if (const auto why = poll_stop()) {
            out.stop = *why;
            break;
        }
        const double gu = ws.nodes[u].g;
        const std::int32_t ux = u % pitch;
        const std::int32_t uy = u / pitch;
        const unsigned mask = pg.cached_moves(u);
        for (int d = 0; d < kNumDirections; ++d) {
            if (((mask >> d) & 1u) == 0) continue;
            const std::int32_t v = u + pg.offset(d);
            double gv;
            if constexpr (Costed) {
                const std::uint8_t cv = costs->at({ux + kDx[d] - 1, uy + kDy[d] - 1});
                if (is_obstacle_cost(cv)) continue;
                gv = gu + step_length(d) * cost_travel_factor(cv, multiplier);
            } else {
                gv = gu + step_length(d);
            }
            const std::uint32_t sv = ws.nodes[v].stamp;
            if (sv == closed) continue;
            if (sv == seen && gv >= ws.nodes[v].g) continue;
            ws.nodes[v].stamp = seen;
            ws.nodes[v].g = gv;
            ws.nodes[v].parent = u;
            const double fv = gv + h(ux + kDx[d] - gx, uy + kDy[d] - gy);
            ++stats.generated;
            if (fv <= f_level + level_epsilon) {
                ws.level.emplace_back(fv, gv, v);
            } else {
                ws.open.push({fv, gv, v});
            }
        }
    }
    return out;
}

}  // namespace

GridSearch::GridSearch(std::string name, Heuristic heuristic, double weight)
    : name_(std::move(name)), heuristic_(heuristic), weight_(weight) {}

GridSearch::~GridSearch() = default;

namespace {
// A turn limit (Eq. 5) below the sharpest turn of the motion model needs (cell, heading) states.
bool needs_headings(const MotionModel& motion, const Constraints& constraints) {
    const double sharpest = motion.connectivity == Connectivity::Four ? 90.0 : 135.0;
    return constraints.max_turn_deg < sharpest - 1e-9;
}
bool needs_headings(const Problem& problem) {
    return needs_headings(problem.motion, problem.constraints);
}
}  // namespace

double GridSearch::memory_estimate(const PlanShape& shape, const PlanContext& context) const {
    if (needs_headings(shape.motion, shape.constraints))
        return TurnAStar(TurnCostWeights{0, 0}).memory_estimate(shape, context);
    // g, parent, stamp and the padded grid's cell and move bytes, per padded cell, and the open
    // list at one entry per cell (its peak on the real-map suite's far-apart queries is below).
    const double padded =
        (static_cast<double>(shape.width) + 2.0) * (static_cast<double>(shape.height) + 2.0);
    return padded * (sizeof(double) + 4 + 4 + 2 + sizeof(OpenEntry));
}

void GridSearch::check_limits(const Problem& problem, const PlanContext& context) const {
    if (needs_headings(problem)) {
        TurnAStar(TurnCostWeights{0, 0}).check_limits(problem, context);
        return;
    }
    check_memory(name_, memory_estimate(plan_shape(problem), context), context.limits);
}

PlanResult GridSearch::plan(const Problem& problem, const PlanContext& context) {
    const bool costed = weighs_costs(problem);
    if (costed) {
        // Only the octile heuristic times 1 (or none) is known admissible under every cost.
        const bool admissible =
            heuristic_ == Heuristic::Zero || (heuristic_ == Heuristic::Octile && weight_ == 1.0);
        check_cost_support(name_, admissible, problem.cost_travel_multiplier);
        if (problem.costs->width() != problem.grid.width() ||
            problem.costs->height() != problem.grid.height())
            throw ConfigError("the cost layer's size differs from the map's");
    }
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return result;
    // Cell-space search cannot see headings; zero turn weights make this a shortest path (the
    // cheapest one with costs, within the range limit: RangeLimit::Exact).
    const auto heading_search = [&]() -> Planner& {
        if (!heading_search_)
            heading_search_ = std::make_unique<TurnAStar>(TurnCostWeights{0, 0}, RangeLimit::Exact);
        return *heading_search_;
    };
    if (needs_headings(problem)) return heading_search().plan(problem, context);
    WorkPoll poll(context.stop);
    Workspace* prepared = detail::prepare_workspace(*this, ws_, problem, context, poll);
    if (prepared == nullptr) return stopped_in_setup(result, context, t0);
    Workspace& ws = *prepared;
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    const MotionModel motion = problem.motion;
    const double w = weight_;
    const bool four = motion.connectivity == Connectivity::Four;
    const auto absd = [](int v) { return static_cast<double>(v < 0 ? -v : v); };
    const auto search = [&](GridSearch::Workspace& w_s, const Problem& p, const PlanContext& c,
                            SearchStats& s, auto h) {
        return costed ? best_first<true>(w_s, p, c, s, h) : best_first<false>(w_s, p, c, s, h);
    };
    SearchOutcome out;
    switch (heuristic_) {
        case Heuristic::Zero:
            out = search(ws, problem, context, result.stats, [](int, int) { return 0.0; });
            break;
        case Heuristic::Octile:
            if (four) {
                out = search(ws, problem, context, result.stats,
                             [&](int dx, int dy) { return w * (absd(dx) + absd(dy)); });
            } else {
                out = search(ws, problem, context, result.stats, [&](int dx, int dy) {
                    const double ax = absd(dx), ay = absd(dy);
                    return w * (ax > ay ? ax + (kSqrt2 - 1.0) * ay : ay + (kSqrt2 - 1.0) * ax);
                });
            }
            break;
        case Heuristic::Manhattan:
            out = search(ws, problem, context, result.stats,
                         [&](int dx, int dy) { return w * (absd(dx) + absd(dy)); });
            break;
        case Heuristic::Euclidean:
            out = search(ws, problem, context, result.stats, [&](int dx, int dy) {
                return w * std::sqrt(absd(dx) * absd(dx) + absd(dy) * absd(dy));
            });
            break;
        case Heuristic::Chebyshev:
            out = search(ws, problem, context, result.stats,
                         [&](int dx, int dy) { return w * std::max(absd(dx), absd(dy)); });
            break;
    }
    result.stop_reason = out.stop;
    const bool found = out.found;
    const detail::PaddedGrid& pg = ws.grid;
    const std::int32_t goal = pg.index(problem.goal);

    const bool optimal = weight_ <= 1.0 && !(heuristic_ == Heuristic::Manhattan &&
                                             motion.connectivity == Connectivity::Eight);
    if (costed && found && std::isfinite(problem.constraints.max_length)) {
        // Eq. 4 bounds the length, the search the cost: the cheapest path is the answer when it
        // is short enough; otherwise a shorter, costlier one may be, which the exact
        // range-limited search over (cell, heading) finds (headings unused: no turn limit).
        double length = 0.0;
        std::int32_t prev = -1;
        for (std::int32_t n = goal; n != -1; prev = n, n = ws.nodes[n].parent)
            if (prev >= 0) length += step_length(direction_between(pg.cell(n), pg.cell(prev)));
        if (length > problem.constraints.max_length + 1e-9) {
            const SearchStats first = result.stats;
            PlanResult exact = heading_search().plan(problem, context);
            exact.stats.expansions += first.expansions;
            exact.stats.generated += first.generated;
            exact.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
            return exact;
        }
    }
    if (!costed && found && ws.nodes[goal].g > problem.constraints.max_length + 1e-9) {
        // Eq. 4: over the range limit. A shortest path proves that no feasible path exists.
        result.status = optimal ? PlanStatus::NoPath : PlanStatus::NotFound;
    } else if (found) {
        result.status = PlanStatus::Solved;
        result.cost = ws.nodes[goal].g;
        for (std::int32_t n = goal; n != -1; n = ws.nodes[n].parent)
            result.path.push_back(pg.cell(n));
        std::reverse(result.path.begin(), result.path.end());
    } else if (result.stop_reason == StopReason::Completed) {
        result.status = PlanStatus::NoPath;
    } else {
        result.status = PlanStatus::NotFound;
    }
    result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

}  // namespace saco
