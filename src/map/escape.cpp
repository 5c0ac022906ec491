#include "saco/map/escape.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>

#include "search/lazy_array.hpp"

namespace saco {

EscapeRoute escape_route(const Grid& passable, const Grid& planning, Cell endpoint,
                         const MotionModel& motion, const EscapeMoveCost& cost,
                         std::optional<Cell> also, bool way_in) {
    EscapeRoute route;
    if (!passable.is_free(endpoint)) return route;
    const std::int32_t w = passable.width();
    const auto n = static_cast<std::size_t>(passable.size());
    const auto index = [w](Cell c) {
        return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(w) +
               static_cast<std::size_t>(c.x);
    };
    const auto cell_of = [w](std::size_t i) {
        return Cell{static_cast<std::int32_t>(i % static_cast<std::size_t>(w)),
                    static_cast<std::int32_t>(i / static_cast<std::size_t>(w))};
    };
    const auto is_target = [&](Cell c) { return planning.is_free(c) || (also && c == *also); };
    // Per-cell tables read only where stamped: the search pays for the cells it reaches.
    detail::LazyArray<std::uint8_t> state;  // 0 unseen, 1 open, 2 settled
    detail::LazyArray<double> dist;
    detail::LazyArray<std::uint8_t> parent;  // the direction of the move that reached the cell
    state.reset_zero(n);
    dist.reset_raw(n);
    parent.reset_raw(n);
    using Entry = std::pair<double, std::size_t>;  // (cost, index): ties by index
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> open;
    const std::size_t source = index(endpoint);
    state[source] = 1;
    dist[source] = 0.0;
    open.push({0.0, source});
    std::optional<std::size_t> reached;
    while (!open.empty()) {
        const auto [g, i] = open.top();
        open.pop();
        if (state[i] == 2 || g > dist[i]) continue;
        state[i] = 2;
        const Cell c = cell_of(i);
        if (is_target(c)) {
            reached = i;
            break;
        }
        for (int d = 0; d < kNumDirections; ++d) {
            // The moves are symmetric (the corner rule looks at the same two side cells either
            // way), so a way in is searched outwards from the goal too.
            if (!motion.can_step(passable, c, d)) continue;
            const Cell next = step(c, d);
            const std::size_t j = index(next);
            if (state[j] == 2) continue;
            const double len = step_length(d);
            double move = len;
            if (cost) move = way_in ? cost(next, c, len) : cost(c, next, len);
            if (!(move >= 0.0) || !std::isfinite(move)) continue;
            const double ng = g + move;
            if (state[j] == 0 || ng < dist[j]) {
                state[j] = 1;
                dist[j] = ng;
                parent[j] = static_cast<std::uint8_t>(d);
                open.push({ng, j});
            }
        }
    }
    if (!reached) return route;
    // Back from the exit to the endpoint: the way out is that list reversed, a way in is it.
    std::vector<Cell> back;
    for (std::size_t i = *reached;;) {
        const Cell c = cell_of(i);
        back.push_back(c);
        if (i == source) break;
        const int d = parent[i];
        const Cell prev{c.x - kDx[static_cast<std::size_t>(d)],
                        c.y - kDy[static_cast<std::size_t>(d)]};
        route.length += step_length(d);
        i = index(prev);
    }
    route.cost = dist[*reached];
    if (!cost) route.length = route.cost;  // the same sum, in the same order
    if (!way_in) std::reverse(back.begin(), back.end());
    route.cells = std::move(back);
    return route;
}

}  // namespace saco
