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

#include "saco/core/cell.hpp"

namespace saco {

struct MapFrame {
    std::string name = "map";  ///< frame_id of the outputs
    double resolution = 1.0;   ///< map units per cell
    double origin_x = 0.0;     ///< world x of the lower-left corner of the bottom-left cell
    double origin_y = 0.0;
    double origin_yaw = 0.0;  ///< radians, counter-clockwise
};

/// Throws ConfigError when resolution is not finite and > 0 or the origin is not finite.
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
