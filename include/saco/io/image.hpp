#pragma once
// Occupancy images (PGM P2/P5, PNG) with ROS map_server semantics.

#include <cstdint>
#include <string>
#include <string_view>

#include "saco/core/grid.hpp"

namespace saco {

/// How pixel values become occupancy (ROS map_server's `mode`).
enum class OccupancyMode {
    Trinary,  ///< occupied / free / unknown by the thresholds
    Scale,    ///< as trinary; in-between values and translucent pixels count as unknown
    Raw,      ///< the pixel value (0..255 scale) is the occupancy percent; above 100 = unknown
};

std::string_view to_string(OccupancyMode mode);  ///< "trinary", "scale", "raw"
/// Parses "trinary", "scale" or "raw"; throws ConfigError listing them.
OccupancyMode parse_occupancy_mode(std::string_view text);

/// The yaml fields of a ROS map that say how to read its image; defaults are ROS's.
struct OccupancyThresholds {
    double occupied_thresh = 0.65;
    double free_thresh = 0.196;
    bool negate = false;
    OccupancyMode mode = OccupancyMode::Trinary;
    bool unknown_is_blocked = true;  ///< unknown cells are obstacles (else free)
};

/// Classifies one pixel. `value` is the average of the colour channels (alpha excluded) in
/// 0..maxval; `opaque` is false for a pixel whose alpha is below the maximum.
/// Trinary/scale: p = (maxval - value) / maxval (value / maxval when negated); p > occupied ->
/// blocked, p < free -> free, else unknown (scale: translucent pixels are unknown too).
/// Raw: percent = round(value * 255 / maxval), negate ignored (as in Navigation2);
/// percent > 100 -> unknown, >= occupied * 100 -> blocked, <= free * 100 -> free, else unknown.
/// Unknown cells are blocked when thresholds.unknown_is_blocked.
bool pixel_blocked(double value, std::uint32_t maxval, bool opaque,
                   const OccupancyThresholds& thresholds);

/// Decodes a PGM image (P2 ascii or P5 binary, maxval 1..65535, 16-bit samples big-endian,
/// `#` comments in the header). Image row 0 (top) becomes map row 0. Throws ParseError
/// (malformed or truncated) or LimitError (width x height above max_cells, checked first).
Grid parse_pgm(std::string_view bytes, const std::string& name,
               const OccupancyThresholds& thresholds = {},
               std::int64_t max_cells = kDefaultMaxCells);

/// Decodes a PNG image in memory with libpng (gray, gray+alpha, RGB, RGBA, palette, 1..16 bit,
/// interlaced or not); colour pixels use the mean of R, G and B. Corrupt or truncated data
/// gives ParseError, dimensions above max_cells give LimitError before pixel memory is taken.
Grid decode_png(std::string_view bytes, const std::string& name,
                const OccupancyThresholds& thresholds = {},
                std::int64_t max_cells = kDefaultMaxCells);

}  // namespace saco
