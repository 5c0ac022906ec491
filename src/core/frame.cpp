#include "saco/core/frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "saco/core/error.hpp"

namespace saco {

void validate(const MapFrame& frame) {
    if (!std::isfinite(frame.resolution) || !(frame.resolution > 0.0))
        throw ConfigError("the map frame's resolution must be a finite number > 0");
    if (!std::isfinite(frame.origin_x) || !std::isfinite(frame.origin_y) ||
        !std::isfinite(frame.origin_yaw))
        throw ConfigError("the map frame's origin must be finite");
}

std::optional<Cell> world_to_cell(const MapFrame& f, std::int32_t width, std::int32_t height,
                                  double wx, double wy) {
    const double dx = wx - f.origin_x;
    const double dy = wy - f.origin_y;
    // Into the map's own axes; with yaw 0 exactly Costmap2D's (wx - origin_x) / resolution.
    double u = dx, v = dy;
    if (f.origin_yaw != 0.0) {
        const double c = std::cos(f.origin_yaw), s = std::sin(f.origin_yaw);
        u = c * dx + s * dy;
        v = -s * dx + c * dy;
    }
    if (!(u >= 0.0) || !(v >= 0.0)) return std::nullopt;  // Costmap2D: below the origin
    const double mx = std::floor(u / f.resolution);
    const double my = std::floor(v / f.resolution);
    if (!(mx < width) || !(my < height)) return std::nullopt;
    return Cell{static_cast<std::int32_t>(mx), height - 1 - static_cast<std::int32_t>(my)};
}

Point grid_to_world(const MapFrame& f, std::int32_t height, Point p) {
    const double u = (p.x + 0.5) * f.resolution;
    const double v = (static_cast<double>(height) - 0.5 - p.y) * f.resolution;
    if (f.origin_yaw == 0.0) return {f.origin_x + u, f.origin_y + v};
    const double c = std::cos(f.origin_yaw), s = std::sin(f.origin_yaw);
    return {f.origin_x + c * u - s * v, f.origin_y + s * u + c * v};
}

double world_yaw(const MapFrame& f, double dx, double dy) {
    double yaw = std::atan2(-dy, dx) + f.origin_yaw;
    constexpr double kPi = 3.14159265358979323846;
    while (yaw > kPi) yaw -= 2 * kPi;
    while (yaw <= -kPi) yaw += 2 * kPi;
    return yaw;
}

std::string world_extent_text(const MapFrame& f, std::int32_t width, std::int32_t height) {
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    // The corners of the map's area (not the cell centres): where worldToMap succeeds.
    for (const Point corner : {Point{-0.5, height - 0.5}, Point{width - 0.5, height - 0.5},
                               Point{-0.5, -0.5}, Point{width - 0.5, -0.5}}) {
        const Point w = grid_to_world(f, height, corner);
        lo_x = std::min(lo_x, w.x);
        hi_x = std::max(hi_x, w.x);
        lo_y = std::min(lo_y, w.y);
        hi_y = std::max(hi_y, w.y);
    }
    char text[200];
    std::snprintf(text, sizeof text, "x in [%.6g, %.6g), y in [%.6g, %.6g)%s", lo_x, hi_x, lo_y,
                  hi_y, f.origin_yaw != 0.0 ? ", rotated by the origin's yaw" : "");
    return text;
}

}  // namespace saco
