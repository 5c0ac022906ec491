#pragma once
// Exact clearance of the cells a query asks about, computed on demand: the same squared
// distances as DistanceField without the transform of the whole map.

#include <cstdint>
#include <optional>
#include <unordered_map>

#include "saco/core/grid.hpp"

namespace saco {

/// For a cell, the squared Euclidean distance (in cells) from its centre to the centre of the
/// nearest blocked cell of `obstacles`, exactly DistanceField::squared_at's value (0 on blocked
/// cells; -1 outside the map and on a map without obstacles), found by searching the rows
/// outward from the cell (a row further than the best distance so far is not read) and
/// remembered per cell. Next to the cell asked before, only the ring of distances its value
/// allows is read in each row: the cells of a path cost about their clearance each in rows,
/// not the map's size. Holds a reference
/// to `obstacles`, which must outlive it; not safe to share between threads (the memo): one per
/// query.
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
    /// The squared distance, known to be in lower..upper (kNone-like LLONG_MAX: no bound).
    long long search(Cell c, long long lower, long long upper) const;

    const Grid* grid_;
    mutable std::optional<bool> has_obstacles_;
    mutable std::unordered_map<CellIndex, long long> memo_;
    mutable Cell last_{-2, -2};  ///< the cell asked last and its squared distance
    mutable long long last_sq_ = -1;
};

}  // namespace saco
