#pragma once
// Environment modelling (paper Section 3): irregular obstacles in map units are rasterised onto
// the grid (first expansion) and then grown by a safety margin (second expansion, l/2 in the
// paper).
//
// Coordinates. A Scene is in map units with x east and y NORTH (y up, as on a chart). The grid
// covers [min_x, min_x + width * cell_size] x [max_y - height * cell_size, max_y] with
// width = ceil((max_x - min_x) / cell_size) and height = ceil((max_y - min_y) / cell_size), so it
// may overhang max_x and min_y by less than a cell. Grid column 0 is the min_x side and grid
// row 0 is the TOP row (the max_y side): cell (c, r) is the square
// [min_x + c s, min_x + (c+1) s] x [max_y - (r+1) s, max_y - r s], s = cell_size.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/enum_names.hpp"
#include "saco/core/grid.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco {

/// A simple polygon (may be non-convex), vertices in map units, either orientation, not closed
/// (the last vertex connects back to the first). A degenerate polygon (zero area) still blocks
/// every cell its edges pass through.
struct Polygon {
    std::vector<Point> vertices;
};

/// A disc in map units.
struct Circle {
    Point centre;
    double radius = 0.0;
};

/// How the second expansion decides that a cell is too close to an obstacle cell.
enum class InflationRule {
    /// The paper's conservative reading: the cell's square comes closer than the margin to an
    /// obstacle cell's square (square-to-square distance < margin). Margin 0.5 blocks all eight
    /// neighbours of an obstacle cell.
    Overlap,
    /// Occupancy-grid (ROS costmap) reading: the cell's centre lies within the margin of an
    /// obstacle cell's square (distance <= margin). Margin 0.5 blocks the four side neighbours
    /// but not the diagonal ones.
    Centre,
};

inline constexpr EnumNames<InflationRule, 3> kInflationRuleNames = {{
    {InflationRule::Overlap, "overlap"},
    {InflationRule::Centre, "centre"},
    {InflationRule::Centre, "center", false},
}};

std::string_view to_string(InflationRule rule);
/// Parses "overlap" or "centre" (also "center"); throws ConfigError listing the valid names.
InflationRule parse_inflation_rule(std::string_view text);

/// The paper's second-expansion size: l/2, half a cell.
inline constexpr double kDefaultMarginCells = 0.5;

/// Obstacles in map units (see the coordinate note at the top of this header).
struct Scene {
    double cell_size = 1.0;
    double min_x = 0.0;
    double min_y = 0.0;
    double max_x = 0.0;
    double max_y = 0.0;
    std::vector<Polygon> polygons;
    std::vector<Circle> circles;
    std::optional<double> margin;            ///< second-expansion margin, map units
    std::optional<InflationRule> inflation;  ///< second-expansion rule
    std::string description;                 ///< free text, ignored by the modelling
};

struct GridSize {
    std::int32_t width = 0;
    std::int32_t height = 0;
};

/// Throws ConfigError listing every violation: cell_size and bounds finite, cell_size > 0,
/// max > min, polygons with >= 3 finite vertices, circles with finite centre and radius > 0,
/// margin finite and >= 0, obstacle coordinates within 1e12 cells of the map.
void validate_scene(const Scene& scene);

/// The grid size of a valid scene. Throws ConfigError for an invalid scene and LimitError when
/// the grid would exceed max_cells (before anything is allocated). A quotient within 1e-9 of an
/// integer counts as that integer, so 3.0 / 0.1 gives 30 columns, not 31.
GridSize scene_grid_size(const Scene& scene, std::int64_t max_cells = kDefaultMaxCells);

/// The margin in cells: scene.margin / cell_size, or kDefaultMarginCells when absent.
double scene_margin_cells(const Scene& scene);
/// scene.inflation, or Overlap when absent.
InflationRule scene_inflation_rule(const Scene& scene);

/// First expansion: every cell that an obstacle touches, even partly, is blocked. "Touches"
/// means the closed obstacle and the OPEN cell square intersect (a positive-area overlap), so an
/// obstacle edge lying exactly on a cell border does not block the cell on its other side, and a
/// circle tangent to a cell does not block it. Coordinates within 1e-9 cells of a cell border are
/// snapped onto it first so that rounding of (x - min_x) / cell_size does not spill obstacles
/// into neighbours. Cost: about the cells of each obstacle's bounding box (plus its edges per
/// row), not all cells times all obstacles. Throws like scene_grid_size.
/// `stop` (null: none) is polled per row with the cells the row touched: when it fires, the
/// grid comes back unfinished (stop->has_fired()), to be thrown away.
Grid rasterize(const Scene& scene, std::int64_t max_cells = kDefaultMaxCells,
               const StopCondition* stop = nullptr);

/// Second expansion: the grid's blocked cells grown by margin_cells (in cells) under `rule`.
/// Blocked cells stay blocked; margin 0 adds nothing. Exact: margins up to 64 cells by dilating
/// bit-packed rows with the rule's structuring element (O(cells * margin / 64)), larger ones by
/// a separable distance transform (O(cells)), both giving the same grid. Throws ConfigError when
/// the margin is negative or not finite. `stop` (optional) is polled every few thousand cells;
/// once it is reached the result is incomplete (partly inflated) and stop->has_fired() is true.
Grid inflate(const Grid& grid, double margin_cells, InflationRule rule = InflationRule::Overlap,
             const StopCondition* stop = nullptr);

/// Both stages of the environment model.
struct Environment {
    Grid original;  ///< after the first expansion (rasterised obstacles)
    Grid inflated;  ///< after the second expansion (what planners should use)
};

/// rasterize() then inflate(). Use scene_margin_cells() and scene_inflation_rule() to apply the
/// scene's own settings.
Environment model_environment(const Scene& scene, double margin_cells, InflationRule rule,
                              std::int64_t max_cells = kDefaultMaxCells);

}  // namespace saco
