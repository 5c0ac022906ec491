// The colony's move graph: the motion model's moves per cell, narrowed by Eq. 26's pocket rule
// and by dead-end pruning. Each narrowing keeps every simple start-goal path the ants may use.

#include <algorithm>
#include <bit>
#include <vector>

#include "engine.hpp"
#include "saco/core/error.hpp"

namespace saco::aco::detail {

void Engine::prepare_moves(const Problem& problem) {
    pg.compute_moves(problem.motion, mask, &setup_poll);
    if (!costed || setup_poll.fired()) return;
    // Under costs a cell of cost 253 or 254 is never entered, even where the grid leaves it free
    // (as in GridSearch): its moves in and out go, and the graph stays symmetric.
    const auto n = static_cast<std::size_t>(pg.size());
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        if (mask[i] == 0 || !is_obstacle_cost(enter_cost[i])) continue;
        for (unsigned m = mask[i]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const auto v = static_cast<std::size_t>(static_cast<std::int32_t>(i) +
                                                    off[static_cast<std::size_t>(d)]);
            mask[v] &= static_cast<std::uint8_t>(~(1u << ((d + 4) & 7)));
        }
        mask[i] = 0;
    }
}

void Engine::prepare_costs(const Problem& problem) {
    costed = weighs_costs(problem);
    if (!costed) {
        std::vector<std::uint8_t>().swap(enter_cost);
        return;
    }
    const CostLayer& costs = *problem.costs;
    if (costs.width() != problem.grid.width() || costs.height() != problem.grid.height())
        throw ConfigError("the cost layer's size differs from the map's");
    for (int c = 0; c < 256; ++c)
        enter_factor[c] =
            cost_travel_factor(static_cast<std::uint8_t>(c), problem.cost_travel_multiplier);
    if (!assign_polled(enter_cost, static_cast<std::size_t>(pg.size()), std::uint8_t{0},
                       setup_poll))
        return;
    const std::uint8_t* src = costs.data().data();
    const auto w = static_cast<std::size_t>(costs.width());
    for (std::int32_t y = 0; y < costs.height(); ++y) {
        if (setup_poll(costs.width())) return;
        const std::size_t row = static_cast<std::size_t>(pg.index({0, y}));
        std::copy(src + static_cast<std::size_t>(y) * w, src + static_cast<std::size_t>(y + 1) * w,
                  enter_cost.begin() + static_cast<std::ptrdiff_t>(row));
    }
}

double Engine::objective_of(const std::uint8_t* dirs, std::int64_t steps) const {
    double total = 0.0;
    if (!costed) {
        for (std::int64_t i = 0; i < steps; ++i) total += step_length(dirs[i]);
        return total;
    }
    std::int32_t cell = start;
    for (std::int64_t i = 0; i < steps; ++i) {
        cell += off[dirs[i]];
        total += move_cost(cell, dirs[i]);
    }
    return total;
}

// Reachability on the plain move graph, when no Dijkstra field answers it: lets run() report
// NoPath, which a stochastic search could not prove on its own.
// False too when the set-up poll fires (prepare() checks it).
bool Engine::reachable_by_bfs() {
    const auto n = static_cast<std::size_t>(pg.size());
    std::vector<std::int32_t> queue;
    std::vector<std::uint8_t> seen;
    if (!assign_polled(seen, n, std::uint8_t{0}, setup_poll)) return false;
    // Room for every cell up front: no doubling copies megabytes between two polls.
    queue.reserve(static_cast<std::size_t>(free_cells) + 1);
    queue.push_back(start);
    seen[static_cast<std::size_t>(start)] = 1;
    for (std::size_t h = 0; h < queue.size(); ++h) {
        if (poll_at(h)) return false;
        const std::int32_t u = queue[h];
        if (u == goal) return true;
        for (unsigned m = mask[static_cast<std::size_t>(u)]; m != 0; m &= m - 1) {
            const std::int32_t v = u + off[static_cast<std::size_t>(std::countr_zero(m))];
            if (!seen[static_cast<std::size_t>(v)]) {
                seen[static_cast<std::size_t>(v)] = 1;
                queue.push_back(v);
            }
        }
    }
    return false;
}

// Eq. 26's pocket conditions on the grid (G = 1 blocked): a straight move into j is refused
// when j's other three side neighbours i1..i3 are blocked; a diagonal move into j when both
// cells continuing its components from j (i4, i5) are blocked. The goal is never refused.
// Under no-corner-cutting (the paper's rule) every move out of such a j leads back to i or to a
// cell i can enter directly, so the refusal loses no path. Under the other corner rules j may
// have diagonal exits that i cannot take: the move is refused only when that loss cannot
// happen (every exit of j other than i is a legal move from i).
void Engine::refuse_pockets() {
    const auto n = static_cast<std::size_t>(pg.size());
    // Direction of the step off[d] + off[e] (two unit moves), or -1 when it is no single move.
    int combined[8][8];
    for (int d = 0; d < 8; ++d) {
        for (int e = 0; e < 8; ++e) {
            combined[d][e] = -1;
            const int dx = kDx[static_cast<std::size_t>(d)] + kDx[static_cast<std::size_t>(e)];
            const int dy = kDy[static_cast<std::size_t>(d)] + kDy[static_cast<std::size_t>(e)];
            for (int f = 0; f < 8; ++f) {
                if (kDx[static_cast<std::size_t>(f)] == dx &&
                    kDy[static_cast<std::size_t>(f)] == dy)
                    combined[d][e] = f;
            }
        }
    }
    std::vector<std::uint8_t> refused;
    if (!assign_polled(refused, n, std::uint8_t{0}, setup_poll)) return;
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        const auto u = static_cast<std::int32_t>(i);
        for (unsigned m = mask[i]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t j = u + off[static_cast<std::size_t>(d)];
            if (j == goal) continue;
            bool pocket;
            if (!is_diagonal(d)) {
                pocket = !pg.free(j + off[d]) && !pg.free(j + off[(d + 2) & 7]) &&
                         !pg.free(j + off[(d + 6) & 7]);
            } else {
                pocket = !pg.free(j + off[d - 1]) && !pg.free(j + off[(d + 1) & 7]);
            }
            if (!pocket) continue;
            const int back = (d + 4) & 7;
            for (unsigned x = mask[static_cast<std::size_t>(j)]; x != 0 && pocket; x &= x - 1) {
                const int e = std::countr_zero(x);
                if (e == back) continue;
                const int f = combined[d][e];
                pocket = f >= 0 && ((mask[i] >> f) & 1u);
            }
            if (pocket) refused[i] |= static_cast<std::uint8_t>(1u << d);
        }
    }
    for (std::size_t i = 0; i < n; ++i) mask[i] &= static_cast<std::uint8_t>(~refused[i]);
}

// Eq. 26's straight rule taken to its fixed point: a cell (not start or goal) with at most one
// neighbour can be on no simple start-goal path, so remove it and repeat. Lossless; on a perfect
// maze it leaves only the solution corridor. Pockets refused earlier stay refused. Runs on the
// graph as narrowed by the corridor (whose edge makes new dead ends: removing them is lossless
// too).
void Engine::prune_dead_ends(std::vector<std::uint8_t> links) {
    // links: the symmetric move graph before pocket refusals (motion model and corridor).
    const auto n = static_cast<std::size_t>(pg.size());
    std::vector<std::uint8_t> removed;
    if (!assign_polled(removed, n, std::uint8_t{0}, setup_poll)) return;
    std::vector<std::int32_t> stack;
    stack.reserve(static_cast<std::size_t>(free_cells) + 1);  // as in reachable_by_bfs
    for (std::size_t i = 0; i < n; ++i) {
        if (poll_at(i)) return;
        const auto u = static_cast<std::int32_t>(i);
        if (links[i] != 0 && u != start && u != goal && std::popcount(links[i]) <= 1)
            stack.push_back(u);
    }
    for (std::size_t popped = 0; !stack.empty(); ++popped) {
        if (poll_at(popped)) return;
        const std::int32_t u = stack.back();
        stack.pop_back();
        const auto su = static_cast<std::size_t>(u);
        if (removed[su]) continue;
        removed[su] = 1;
        for (unsigned m = links[su]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const auto v = static_cast<std::size_t>(u + off[static_cast<std::size_t>(d)]);
            const auto back = static_cast<std::uint8_t>(1u << ((d + 4) & 7));
            links[v] &= static_cast<std::uint8_t>(~back);
            mask[v] &= static_cast<std::uint8_t>(~back);
            const auto sv = static_cast<std::int32_t>(v);
            if (sv != start && sv != goal && !removed[v] && std::popcount(links[v]) <= 1)
                stack.push_back(sv);
        }
        links[su] = 0;
        mask[su] = 0;
    }
}

}  // namespace saco::aco::detail
