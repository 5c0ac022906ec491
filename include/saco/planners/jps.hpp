#pragma once
// jps: jump point search (Harabor and Grastien, AAAI 2011), optimal on 8-connected grids under
// every corner rule of the motion model.

#include <memory>

#include "saco/planners/planner.hpp"

namespace saco {

namespace detail {
class JumpPlusSearch;
}

/// A* over jump points: from each expanded cell the search runs straight and diagonal lines
/// until a cell that a shortest path must turn at (a forced neighbour, the goal) and adds only
/// those, so open areas cost a few nodes instead of every cell. The pruning rules depend on the
/// corner rule: with no corner cutting (MovingAI's, the paper's) a straight line turns where a
/// side cell opens behind a wall; when corners may be cut, where a side cell is blocked ahead.
/// Paths are expanded back to grid cells and equal A*'s length. 4-connected problems are
/// searched by A*, turn-limited ones (Eq. 5) by turn-astar, as `astar` does. On a warm map
/// (PlanContext::warm) the jumps are read from a table of jump distances built once per map and
/// corner rule (JPS+), which finds the same jump points and paths.
class JumpPointSearch final : public Planner {
  public:
    JumpPointSearch();
    ~JumpPointSearch() override;
    std::string_view name() const override { return "jps"; }
    PlanResult plan(const Problem& problem, const PlanContext& context) override;
    void check_limits(const Problem& problem, const PlanContext& context) const override;
    double memory_estimate(const PlanShape& shape, const PlanContext& context) const override;

    struct Workspace;

  private:
    std::unique_ptr<Workspace> ws_;
    std::unique_ptr<Planner> fallback_;
    std::unique_ptr<detail::JumpPlusSearch> plus_;  // warm maps
};

}  // namespace saco
