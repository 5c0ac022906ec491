#pragma once
// The end of a jump point search, cold (jps.cpp) or over the jump table (jps_plus.cpp): the
// result's status, cost and path, each jump expanded back to its grid cells.

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/planners/plan_result.hpp"
#include "search/padded_grid.hpp"

namespace saco::detail {

/// `ws` holds g and parent per padded cell; `points` is scratch kept by the caller (its capacity
/// reused from query to query).
template <class Workspace>
void finish_jump_search(bool found, const Workspace& ws, const PaddedGrid& pg, std::int32_t goal,
                        const Problem& problem, std::vector<Cell>& points, PlanResult& result) {
    if (found && ws.g[goal] > problem.constraints.max_length + 1e-9) {
        result.status = PlanStatus::NoPath;  // Eq. 4: the shortest path is over the range limit
    } else if (found) {
        result.status = PlanStatus::Solved;
        result.cost = ws.g[goal];
        // The jump points from the goal back to the start (one division each), and the cells
        // they span, so that the path is allocated once at its size and filled in order.
        points.clear();
        points.push_back(problem.goal);
        std::size_t cells = 1;
        for (std::int32_t v = goal; ws.parent[v] != -1;) {
            v = ws.parent[v];
            const Cell c = ws.parent[v] == -1 ? problem.start : pg.cell(v);
            const Cell& next = points.back();
            cells +=
                static_cast<std::size_t>(std::max(std::abs(next.x - c.x), std::abs(next.y - c.y)));
            points.push_back(c);
        }
        std::vector<Cell> path(cells);
        Cell* out = path.data();
        *out++ = points.back();
        for (std::size_t i = points.size() - 1; i > 0; --i) {
            // One straight or diagonal segment a -> b.
            const Cell a = points[i], b = points[i - 1];
            const std::int32_t sx = (b.x > a.x) - (b.x < a.x), sy = (b.y > a.y) - (b.y < a.y);
            Cell c = a;
            while (c != b) {
                c.x += sx;
                c.y += sy;
                *out++ = c;
            }
        }
        result.path = std::move(path);
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
}

}  // namespace saco::detail
