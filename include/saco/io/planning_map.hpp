#pragma once
// The map a planner sees: read from a file (any supported format) or rasterised from a scene,
// then inflated by a safety margin (paper Section 3).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/frame.hpp"
#include "saco/core/problem.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/distance_field.hpp"
#include "saco/map/inflation.hpp"

namespace saco {

struct PlanningMapOptions {
    MapReadOptions read;
    /// Second-expansion margin in cells (0 = none). Unset: a scene's own margin, else none.
    std::optional<double> inflate;
    /// Unset: a scene's own rule, else Overlap.
    std::optional<InflationRule> rule;
    /// The frame of a matrix, MovingAI, PGM or PNG map (--resolution, --origin); a ROS yaml or
    /// a scene has its own, and giving one for them is a ConfigError.
    std::optional<MapFrame> frame;
    /// The vehicle's radius in map units: the margin is radius / resolution cells (exclusive
    /// with `inflate`).
    std::optional<double> robot_radius;
};

struct PlanningMap {
    std::string file;
    std::string format;       ///< "matrix", "movingai", "ros", "pgm", "png" or "scene"
    Grid original;            ///< obstacles as read (scene: after the first expansion)
    Grid grid;                ///< what planners see: original inflated by the margin
    DistanceField clearance;  ///< distance to the original obstacles, for min_clearance
    double inflate = 0.0;
    /// Where the grid lies in the world: the yaml's (ROS), the scene's, the options' or the
    /// default (resolution 1, origin 0, 0, 0: the grid in cells with y up from the last row).
    MapFrame frame;
    bool frame_given = false;  ///< the map or the options gave the frame (not the default)
    /// Cells the map marks unknown (ROS trinary / scale / raw), row-major; empty: none.
    std::vector<std::uint8_t> unknown;
    /// Problems that did not stop the read ("file:line: ..."); the CLI prints them.
    std::vector<std::string> warnings;
    bool is_unknown(Cell c) const {
        return !unknown.empty() && grid.in_bounds(c) &&
               unknown[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(grid.width()) +
                       static_cast<std::size_t>(c.x)] != 0;
    }
};

/// Reads a map or a scene (`.json`) and inflates it. Throws ParseError, IoError, LimitError,
/// ConfigError.
PlanningMap load_planning_map(const std::string& path, const PlanningMapOptions& options);

/// Parses "X,Y" (0-based column, row; also "(X,Y)" and "X, Y"). Throws ConfigError naming
/// `what` ("start", "goal").
Cell parse_cell(std::string_view text, std::string_view what);

/// Parses a world point "X,Y" (also "(X,Y)", "X, Y"; finite numbers). Throws ConfigError.
Point parse_world_point(std::string_view text, std::string_view what);

/// The cell of world point `p` (map frame, Costmap2D's worldToMap); ConfigError naming `what`
/// and the map's extent when it is outside the map.
Cell world_endpoint(const PlanningMap& map, Point p, std::string_view what);

/// A start or goal given either as a cell or as the paper's 1-based index; out-of-range indices
/// are ConfigErrors. Without either, `fallback` is used.
Cell resolve_endpoint(const std::optional<std::string>& cell_text,
                      const std::optional<long long>& paper_index, const Grid& grid, Cell fallback,
                      std::string_view what);

/// ConfigError naming the endpoint and the reason when it is outside the map or blocked
/// (including blocked by inflation); used to report invalid_start / invalid_goal clearly.
std::string describe_endpoint_problem(const PlanningMap& map, Cell c, std::string_view what);

}  // namespace saco
