#pragma once
// Nav2's inflation layer (nav2_costmap_2d's InflationLayer, classic form): costs that fall off
// exponentially with the distance to the nearest lethal cell.

#include <cstdint>
#include <vector>

#include "saco/core/cost_layer.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco {

/// Nav2's InflationLayer default cost_scaling_factor (its code; nav2_bringup's yaml sets 3.0).
inline constexpr double kNav2CostScalingFactor = 10.0;

/// The inflation layer's parameters, with Nav2's names; lengths in map units.
struct CostInflation {
    double inflation_radius = 0.0;
    double cost_scaling_factor = 0.0;
    /// The robot's inscribed radius (saco's --robot-radius; 0 without one).
    double inscribed_radius = 0.0;
    double resolution = 1.0;  ///< map units per cell
};

/// ConfigError listing every violation: radii finite and >= 0, cost_scaling_factor finite and
/// >= 0, resolution finite and > 0.
void check_cost_inflation(const CostInflation& params);

/// Nav2's computeCost at `distance_cells` (centre to centre, in cells) from the nearest lethal
/// cell: 254 at 0; 253 while distance * resolution <= inscribed_radius; else
/// 252 * exp(-cost_scaling_factor * (distance * resolution - inscribed_radius)) truncated to an
/// integer. Does not apply the radius cut (inflation_cells).
std::uint8_t inflation_cost(double distance_cells, const CostInflation& params);

/// Nav2's cellDistance of the inflation radius: ceil(inflation_radius / resolution) cells, the
/// farthest (centre to centre) a cell may lie from a lethal cell and still get a cost.
std::int64_t inflation_cells(const CostInflation& params);

/// The cost layer of `grid`'s obstacles: a blocked cell not marked in `unknown` (row-major, 1 =
/// unknown; empty: none) is lethal (254) and inflates; an unknown cell is 255 and inflates
/// nothing (Nav2's inflate_unknown: false); any other cell gets inflation_cost of its exact
/// Euclidean distance to the nearest lethal cell centre when that distance is at most
/// inflation_cells, else 0. Throws as check_cost_inflation. `stop` (optional) is polled as by
/// DistanceField; once it fires the layer is incomplete and stop->has_fired() is true.
CostLayer inflate_costs(const Grid& grid, const std::vector<std::uint8_t>& unknown,
                        const CostInflation& params, const StopCondition* stop = nullptr);

}  // namespace saco
