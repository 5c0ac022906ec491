#pragma once
// The map frame: where a grid lies in the world (ROS map_server's convention). Cell (x, y) of a
// Grid has y = 0 at the top (the first row of the image); the map frame has y up, with the
// image's last row at the bottom. `origin` is the world pose of the lower-left corner of the
// bottom-left cell; `resolution` the side of a cell in map units. Conversions follow
// Navigation2's Costmap2D (worldToMap truncates, mapToWorld gives cell centres) with the
// origin's yaw honoured (a rotation about the origin).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "saco/core/cell.hpp"

namespace saco {

struct MapFrame {
    std::string name = "map";  ///< frame_id of the outputs
    double resolution = 1.0;   ///< map units per cell
    double origin_x = 0.0;     ///< world x of the lower-left corner of the bottom-left cell
    double origin_y = 0.0;
    double origin_yaw = 0.0;  ///< radians, counter-clockwise
};

/// The largest |origin yaw| a frame takes, radians. Beyond it a yaw is a mistake (a value in
/// degrees times a large factor, or garbage), and its sine and cosine have lost all precision.
inline constexpr double kMaxOriginYaw = 1e6;

/// What is wrong with an origin yaw ("yaw 1e+300 is not within +-1e+06 radians"), empty when it
/// is a finite number within +-kMaxOriginYaw. Every reader of a frame (CLI options, ROS yaml,
/// Python) calls it, so each can name its own option or key.
std::string yaw_problem(double yaw);

/// The angle in (-pi, pi], in constant time for any finite angle (NaN stays NaN).
double normalize_angle(double angle);

/// Reads an origin "X,Y[,YAW]" (brackets or parentheses and spaces around the numbers allowed)
/// into the frame's origin, the same in every locale. ConfigError naming `what` (the option,
/// e.g. "--origin") for anything else, a non-finite number or a yaw with a yaw_problem().
void parse_origin(std::string_view text, MapFrame& frame, std::string_view what);

/// Throws ConfigError when resolution is not finite and > 0, the origin is not finite or its yaw
/// has a yaw_problem().
void validate(const MapFrame& frame);

/// The cell holding world point (wx, wy) of a width x height grid, as Costmap2D::worldToMap
/// (mx = floor(u / resolution) along the rotated axes, my the same, y = height - 1 - my);
/// nullopt when the point is outside the map.
std::optional<Cell> world_to_cell(const MapFrame& frame, std::int32_t width, std::int32_t height,
                                  double wx, double wy);

/// World position of a point in grid coordinates (cell (x, y) has its centre at (x, y)): the
/// centre of a cell is Costmap2D::mapToWorld of it.
Point grid_to_world(const MapFrame& frame, std::int32_t height, Point p);
inline Point cell_to_world(const MapFrame& frame, std::int32_t height, Cell c) {
    return grid_to_world(frame, height, centre(c));
}

/// Heading in the world (radians in (-pi, pi], counter-clockwise from the world's x axis) of a
/// displacement (dx, dy) in grid coordinates (y down).
double world_yaw(const MapFrame& frame, double dx, double dy);

/// "x in [a, b], y in [c, d]": the world extent of the map's cells' centres, for error messages.
std::string world_extent_text(const MapFrame& frame, std::int32_t width, std::int32_t height);

}  // namespace saco
