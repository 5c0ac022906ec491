#pragma once

#include <optional>
#include <vector>

#include "saco/core/grid.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco {

/// Clearance field: for every cell, the Euclidean distance (in cells) from its centre to the
/// centre of the nearest blocked cell; 0 on blocked cells. Exact (Felzenszwalb-Huttenlocher
/// separable transform, O(cells)). Cells outside the map do not count as obstacles; on a map
/// without obstacles every distance is absent.
class DistanceField {
  public:
    DistanceField() = default;
    /// `stop` (optional) is polled every few thousand cells; once it is reached the field is
    /// left empty (every distance absent) and stop->has_fired() is true.
    explicit DistanceField(const Grid& grid, const StopCondition* stop = nullptr);

    std::int32_t width() const { return width_; }
    std::int32_t height() const { return height_; }
    bool has_obstacles() const { return has_obstacles_; }
    /// Distance to the nearest blocked cell centre; nullopt when the map has no obstacle or the
    /// cell is outside the map.
    std::optional<double> at(Cell c) const;
    /// Squared distance, exact integer; -1 when the map has no obstacle.
    long long squared_at(Cell c) const;

  private:
    std::int32_t width_ = 0;
    std::int32_t height_ = 0;
    bool has_obstacles_ = false;
    std::vector<long long> sq_;
};

}  // namespace saco
