#pragma once
// Grid best-first search: Dijkstra and the A* family (octile, Manhattan, Euclidean, Chebyshev).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "saco/planners/planner.hpp"

namespace saco {

enum class Heuristic {
    Zero,       ///< Dijkstra
    Octile,     ///< exact on an empty 8-connected grid (Manhattan with 4-connectivity)
    Manhattan,  ///< |dx| + |dy|: inadmissible with diagonal moves, may return longer paths
    Euclidean,
    Chebyshev,  ///< max(|dx|, |dy|)
};

/// Best-first grid search with an explicit tie-break (lower f, then higher g, then the lower
/// cell index), so paths never depend on heap internals. Closed nodes are not reopened: with an
/// admissible, consistent heuristic (all but Manhattan on 8-connected grids) the path is optimal.
/// A turn limit (Eq. 5) below the sharpest turn the motion model can make is honoured by
/// searching over (cell, heading) states instead: the shortest path among those that respect it.
class GridSearch final : public Planner {
  public:
    GridSearch(std::string name, Heuristic heuristic, double weight = 1.0);
    ~GridSearch() override;
    std::string_view name() const override { return name_; }
    PlanResult plan(const Problem& problem, const PlanContext& context) override;
    void check_limits(const Problem& problem, const PlanContext& context) const override;
    double memory_estimate(const PlanShape& shape, const PlanContext& context) const override;

    struct Workspace;  ///< scratch memory kept between calls (defined in astar.cpp)

  private:
    std::string name_;
    Heuristic heuristic_;
    double weight_;
    std::unique_ptr<Workspace> ws_;
    std::unique_ptr<Planner> heading_search_;  // for turn-limited problems
};

}  // namespace saco
