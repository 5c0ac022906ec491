#pragma once
// The end of a jump point search, cold (jps.cpp) or over the jump table (jps_plus.cpp): the
// result's status, cost and path, each jump expanded back to its grid cells.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/planners/plan_result.hpp"
#include "search/padded_grid.hpp"

namespace saco::detail {

/// `ws` holds g, parent and arrival per padded cell; offset(d) is the padded index step of
/// direction d.
template <class Workspace, class Jumper>
void finish_jump_search(bool found, const Workspace& ws, const PaddedGrid& pg, const Jumper& jumper,
                        std::int32_t goal, const Problem& problem, PlanResult& result) {
    if (found && ws.g[goal] > problem.constraints.max_length + 1e-9) {
        result.status = PlanStatus::NoPath;  // Eq. 4: the shortest path is over the range limit
    } else if (found) {
        result.status = PlanStatus::Solved;
        result.cost = ws.g[goal];
        // Jump points back to the start, each segment expanded to its cells.
        std::vector<Cell> path;
        for (std::int32_t v = goal; ws.parent[v] != -1; v = ws.parent[v]) {
            const std::int32_t step = jumper.offset(ws.arrival[v]);
            for (std::int32_t c = v; c != ws.parent[v]; c -= step) path.push_back(pg.cell(c));
        }
        path.push_back(problem.start);
        std::reverse(path.begin(), path.end());
        result.path = std::move(path);
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
}

}  // namespace saco::detail
