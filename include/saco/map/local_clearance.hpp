#pragma once
// Exact clearance of the cells a query asks about, computed on demand: the same squared
// distances as DistanceField without the transform of the whole map.

#include <cstdint>
#include <optional>
#include <vector>

#include "saco/core/grid.hpp"

namespace saco {

/// For a cell, the squared Euclidean distance (in cells) from its centre to the centre of the
/// nearest blocked cell of `obstacles`, exactly DistanceField::squared_at's value (0 on blocked
/// cells; -1 outside the map and on a map without obstacles), found by reading the rows outward
/// from the cell until a row is further than the best distance so far. The search starts from the
/// distance to the blocked cell nearest the cell asked before, so next to it (a path's next cell)
/// only the rows within about that distance are read. Each row keeps the two blocked cells around
/// the column last read in it (its free run), so a path's cells, which move a column at a time,
/// read a row in O(1) until they leave the run: a path costs about the sum of its cells'
/// clearances, not the map's size (a cell asked again is searched again: a path's metrics ask few
/// cells twice). Holds a reference to `obstacles`, which must outlive it; not safe to share between
/// threads (the row runs): one per query.
class LocalClearance {
  public:
    explicit LocalClearance(const Grid& obstacles) : grid_(&obstacles) {}

    std::int32_t width() const { return grid_->width(); }
    std::int32_t height() const { return grid_->height(); }
    bool has_obstacles() const;
    /// Squared distance, exact integer; -1 when the map has no obstacle or c is outside it.
    long long squared_at(Cell c) const;
    /// Distance to the nearest blocked cell centre; nullopt as squared_at's -1.
    std::optional<double> at(Cell c) const;

  private:
    /// Blocked columns lo <= hi of a row with every cell between them free (lo or hi beyond
    /// the row's ends when it has no blocked cell on that side); lo > hi: not read yet.
    struct Run {
        std::int32_t lo = 1, hi = 0;
    };

    long long search(Cell c) const;
    Run read_run(std::int64_t row, std::int64_t x) const;

    const Grid* grid_;
    mutable std::optional<bool> has_obstacles_;
    mutable std::vector<Run> runs_;     ///< per row, once a search has run
    mutable std::optional<Cell> near_;  ///< the blocked cell nearest the cell searched last
};

}  // namespace saco
