#pragma once
// Occupancy images (PGM P2/P5, PNG) with ROS map_server semantics.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/cost_layer.hpp"
#include "saco/core/enum_names.hpp"
#include "saco/core/grid.hpp"
#include "saco/io/memory_budget.hpp"
#include "saco/io/read_stop.hpp"

namespace saco {

/// How pixel values become occupancy (ROS map_server's `mode`; docs/environment.md, "ROS").
enum class OccupancyMode {
    Trinary,  ///< occupied / free / unknown by the thresholds
    Scale,    ///< as trinary, but in-between values are a cost (free, "scaled") and
              ///< translucent pixels are unknown
    Raw,      ///< the pixel value (0..255 scale) is the occupancy percent; above 100 = unknown
};

inline constexpr EnumNames<OccupancyMode, 3> kOccupancyModeNames = {{
    {OccupancyMode::Trinary, "trinary"},
    {OccupancyMode::Scale, "scale"},
    {OccupancyMode::Raw, "raw"},
}};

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

/// What map_server publishes for one pixel, in saco's terms.
enum class PixelClass : std::uint8_t {
    Free,      ///< published 0
    Occupied,  ///< published 100 (scale), or at least occupied_thresh * 100 (raw): blocked
    Unknown,   ///< published -1: blocked or free by OccupancyThresholds::unknown_is_blocked
    Scaled,    ///< a cost in 1..99 (scale's in-between values, raw's values below the
               ///< occupied threshold): free in saco, recorded in the cell masks
};

/// Classifies one pixel as Navigation2's map_server does (nav2_map_server map_io.cpp).
/// `value` is the mean of the colour channels in 0..maxval; `alpha` is the alpha sample in
/// 0..maxval for an image with an alpha channel, std::nullopt without one. With
/// shade = value / maxval and occ = negate ? shade : 1 - shade:
/// - Trinary: an image with an alpha channel averages it in as a fourth channel (shade =
///   (3 value + alpha) / 4 / maxval), as map_server does. occ > occupied -> Occupied, occ <
///   free -> Free, else Unknown.
/// - Scale: alpha below maxval -> Unknown; occ > occupied -> Occupied, occ < free -> Free; else
///   map_server publishes rint((occ - free) / (occupied - free) * 100): 0 -> Free, 100 ->
///   Occupied, 1..99 -> Scaled.
/// - Raw: percent = round(value * 255 / maxval), negate and alpha ignored; percent > 100 ->
///   Unknown, >= occupied * 100 -> Occupied (the costmap's lethal threshold), 0 -> Free, else
///   Scaled.
PixelClass classify_pixel(double value, std::uint32_t maxval, std::optional<double> alpha,
                          const OccupancyThresholds& thresholds);

/// classify_pixel for every pixel of an image, computed once for the readers to look pixels up:
/// entry s * (maxval + 1) + a (s alone when `alpha` is false) is classify_pixel(s / colours,
/// maxval, a, thresholds) for the sum s in 0..colours * maxval of a pixel's `colours` colour
/// samples and its alpha sample a in 0..maxval (std::nullopt without an alpha channel).
std::vector<PixelClass> pixel_class_table(std::uint32_t maxval, int colours, bool alpha,
                                          const OccupancyThresholds& thresholds);

/// Whether classify_pixel's class is an obstacle: Occupied, or Unknown when
/// thresholds.unknown_is_blocked. `opaque` false is a fully transparent pixel (alpha 0), true a
/// pixel of an image without an alpha channel.
bool pixel_blocked(double value, std::uint32_t maxval, bool opaque,
                   const OccupancyThresholds& thresholds);

/// An occupancy image read with map_server's semantics: the blocked cells, and the cells whose
/// class is Unknown or Scaled, as row-major masks (index y * width + x, 1 = yes) that stay
/// empty when no cell has the class.
struct OccupancyImage {
    Grid grid;
    std::vector<std::uint8_t> unknown;
    std::vector<std::uint8_t> scaled;
};

/// Decodes a PGM image (P2 ascii or P5 binary, maxval 1..65535, 16-bit samples big-endian,
/// `#` comments in the header). Image row 0 (top) becomes map row 0. Throws ParseError
/// (malformed or truncated) or LimitError (width x height above max_cells, checked first; the
/// run's estimate over `memory`, checked from the header), both before the grid is allocated.
/// Polls `stop` as rows are read: ReadStopped when it fires.
OccupancyImage parse_pgm_occupancy(std::string_view bytes, const std::string& name,
                                   const OccupancyThresholds& thresholds = {},
                                   std::int64_t max_cells = kDefaultMaxCells,
                                   const MemoryBudget* memory = nullptr,
                                   const StopCondition* stop = nullptr);
/// parse_pgm_occupancy's grid.
Grid parse_pgm(std::string_view bytes, const std::string& name,
               const OccupancyThresholds& thresholds = {},
               std::int64_t max_cells = kDefaultMaxCells);

/// Decodes a PNG image in memory with libpng (gray, gray+alpha, RGB, RGBA, palette, 1..16 bit,
/// interlaced or not); colour pixels use the mean of R, G and B, a tRNS chunk counts as an
/// alpha channel. Corrupt or truncated data gives ParseError, and so does a declared size the
/// IDAT chunks cannot hold (deflate expands at most 1032:1), before inflating anything;
/// dimensions above max_cells or a run estimate over `memory` give LimitError before pixel
/// memory is taken. Rows are decoded one at a time into the grid (interlaced images: the whole
/// image, after the transformations, is buffered). Polls `stop` as rows are decoded:
/// ReadStopped when it fires.
OccupancyImage decode_png_occupancy(std::string_view bytes, const std::string& name,
                                    const OccupancyThresholds& thresholds = {},
                                    std::int64_t max_cells = kDefaultMaxCells,
                                    const MemoryBudget* memory = nullptr,
                                    const StopCondition* stop = nullptr);
/// A cost image: each pixel's value is a Nav2 cost (0-252 traversable, 253 inscribed, 254
/// lethal, 255 unknown), as a costmap is saved (e.g. NavFn's Willow Garage test costmap).
struct CostImage {
    CostLayer costs;
};

/// Decodes a PNG (by its signature) or a PGM (P2 or P5) as a cost image: each pixel's value on
/// the 0..255 scale (a colour pixel's mean of R, G and B, alpha ignored; a 16-bit sample
/// rescaled, rounded) is its cell's cost; image row 0 is map row 0. Throws as the occupancy
/// readers.
CostImage decode_cost_image(std::string_view bytes, const std::string& name,
                            std::int64_t max_cells = kDefaultMaxCells,
                            const MemoryBudget* memory = nullptr,
                            const StopCondition* stop = nullptr);

/// decode_png_occupancy's grid.
Grid decode_png(std::string_view bytes, const std::string& name,
                const OccupancyThresholds& thresholds = {},
                std::int64_t max_cells = kDefaultMaxCells);

}  // namespace saco
