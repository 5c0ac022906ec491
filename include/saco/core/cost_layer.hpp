#pragma once
// A per-cell traversal cost beside the occupancy grid, with Nav2's values (nav2_costmap_2d's
// cost_values.hpp): 0-252 traversable, 253 inscribed, 254 lethal, 255 no information.

#include <cstdint>
#include <vector>

#include "saco/core/cell.hpp"

namespace saco {

inline constexpr std::uint8_t kFreeCost = 0;
/// The highest cost of a cell a robot may enter (Nav2's MAX_NON_OBSTACLE).
inline constexpr std::uint8_t kMaxTraversableCost = 252;
/// The robot's centre here would put it in collision (Nav2's INSCRIBED_INFLATED_OBSTACLE).
inline constexpr std::uint8_t kInscribedCost = 253;
inline constexpr std::uint8_t kLethalCost = 254;
/// Nothing is known of the cell (Nav2's NO_INFORMATION).
inline constexpr std::uint8_t kUnknownCost = 255;

/// width x height costs, row-major like Grid; a copyable value type.
class CostLayer {
  public:
    CostLayer() = default;
    /// Every cell `fill`. Throws LimitError for non-positive sizes or above kHardMaxCells.
    CostLayer(std::int32_t width, std::int32_t height, std::uint8_t fill = kFreeCost);
    /// The given costs (row-major). Throws LimitError as above and std::invalid_argument when
    /// costs.size() is not width x height.
    CostLayer(std::int32_t width, std::int32_t height, std::vector<std::uint8_t> costs);

    std::int32_t width() const { return width_; }
    std::int32_t height() const { return height_; }
    bool empty() const { return costs_.empty(); }
    bool in_bounds(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
    /// The cell's cost; the cell must be in bounds.
    std::uint8_t at(Cell c) const { return costs_[index(c)]; }
    void set(Cell c, std::uint8_t cost) { costs_[index(c)] = cost; }
    const std::vector<std::uint8_t>& data() const { return costs_; }

    friend bool operator==(const CostLayer&, const CostLayer&) = default;

  private:
    std::size_t index(Cell c) const {
        return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) +
               static_cast<std::size_t>(c.x);
    }
    std::int32_t width_ = 0;
    std::int32_t height_ = 0;
    std::vector<std::uint8_t> costs_;
};

/// True for a cost a move may never enter whatever the multiplier: inscribed or lethal. (255,
/// no information, is the grid's to decide: blocked or free per the map's `unknown` rule.)
constexpr bool is_obstacle_cost(std::uint8_t cost) {
    return cost == kInscribedCost || cost == kLethalCost;
}

/// Smac 2D's traversal factor of entering a cell of `cost` (Node2D::getTraversalCost): a move of
/// length l costs l * (1 + multiplier * cost / 252).
inline double cost_travel_factor(std::uint8_t cost, double multiplier) {
    return 1.0 + multiplier * static_cast<double>(cost) / static_cast<double>(kMaxTraversableCost);
}

}  // namespace saco
