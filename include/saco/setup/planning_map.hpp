#pragma once
// The map a planner sees: read from a file (any supported format) or rasterised from a scene,
// then inflated by a safety margin (paper Section 3).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/frame.hpp"
#include "saco/core/problem.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/io/map_io.hpp"
#include "saco/map/cost_inflation.hpp"
#include "saco/map/distance_field.hpp"
#include "saco/map/inflation.hpp"
#include "saco/planners/planner.hpp"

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
    /// Nav2's inflation layer over the map's lethal cells (inflation_radius and
    /// cost_scaling_factor in map units; the inscribed radius is robot_radius, else 0; the
    /// resolution the map's). Unset: no cost layer from inflation.
    std::optional<CostInflation> cost_inflation;
    /// A cost image (PGM or PNG of Nav2 costs), or a ROS yaml naming one, of the map's size
    /// (read_costmap); exclusive with cost_inflation. Equal to the map's path, or with an empty
    /// path, the cost image is the map: its lethal cells (254) are the obstacles, its 255 cells
    /// unknown.
    std::string costmap;
    /// Not empty: a ROS yaml costmap's image must lie inside this folder (MapReadOptions::
    /// image_folder's rule, for the costmap: a server's folder of the costmap's yaml).
    std::string costmap_image_folder;
    /// Polled by the readers and the inflation (null: none). When it is
    /// reached there, the map comes back incomplete (stop->has_fired()): plan nothing on it.
    const StopCondition* stop = nullptr;
};

/// True when the options give the map a cost layer (an inflation layer or a cost image).
inline bool has_cost_layer(const PlanningMapOptions& o) {
    return o.cost_inflation.has_value() || !o.costmap.empty();
}

struct PlanningMap {
    std::string file;
    std::string format;  ///< "matrix", "movingai", "ros", "pgm", "png" or "scene"
    Grid original;       ///< obstacles as read (scene: after the first expansion)
    Grid grid;           ///< what planners see: original inflated by the margin
    /// Per-cell Nav2 costs (empty: none). When present, `grid` also blocks its cells of cost
    /// 253 and 254, and its 255 cells unless the map's unknown cells are free.
    CostLayer costs;
    /// Where `costs` came from: the inflation layer's parameters as applied (resolution and
    /// inscribed radius filled in), or the cost image's path; neither without a layer.
    std::optional<CostInflation> cost_inflation;
    std::string costmap;
    double inflate = 0.0;
    /// The margin given as a radius in map units (the inflation layer's inscribed radius).
    std::optional<double> robot_radius;
    /// Where the grid lies in the world: the yaml's (ROS), the scene's, the options' or the
    /// default (resolution 1, origin 0, 0, 0: the grid in cells with y up from the last row).
    MapFrame frame;
    bool frame_given = false;  ///< the map or the options gave the frame (not the default)
    /// Cells the map marks unknown (ROS trinary / scale / raw), row-major; empty: none.
    std::vector<std::uint8_t> unknown;
    /// Problems that did not stop the read ("file:line: ..."); the CLI prints them.
    std::vector<std::string> warnings;
    /// False when options.stop fired while the map was read: grid and original are then empty
    /// (0 x 0), nothing was inflated, and width()/height() are the size the header declared
    /// (0 when it had not been read).
    bool complete = true;
    std::int32_t cut_width = 0;
    std::int32_t cut_height = 0;
    /// The time load_planning_map took (ms): the read, the inflation and the cost layer.
    double load_ms = 0.0;
    /// The map's size: the grid's, or the declared one of a read cut short.
    std::int32_t width() const { return complete ? grid.width() : cut_width; }
    std::int32_t height() const { return complete ? grid.height() : cut_height; }
    bool is_unknown(Cell c) const {
        return !unknown.empty() && grid.in_bounds(c) &&
               unknown[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(grid.width()) +
                       static_cast<std::size_t>(c.x)] != 0;
    }
};

/// Working memory per map cell of the stages after the read (docs/hardening.md, "Resource
/// limits and time budgets"). A loaded PlanningMap: the grid as read, the inflated grid and the
/// unknown mask (the metrics' clearance is computed for the path's cells only: LocalClearance).
inline constexpr double kLoadedMapBytesPerCell = 3.0;
/// inflate(): the grid as read and the unknown mask, the inflated copy, the column distances (4).
inline constexpr double kInflationBytesPerCell = 7.0;
/// A whole-map distance transform (DistanceField, which Nav2's inflation layer runs over the
/// lethal cells): both grids and the mask, its squared distances (8) and its column pass (8).
inline constexpr double kClearanceBytesPerCell = 19.0;
/// A cost layer (one byte a cell), held beside the loaded map.
inline constexpr double kCostLayerBytesPerCell = 1.0;
/// A --png/--svg picture: its surface (4 bytes a pixel) per pixel of the largest picture
/// (picture_px squared), and the picture module with cairo's libraries (about 7 MiB measured).
inline constexpr double kPictureBytesPerPixel = 4.0;
inline constexpr double kPictureModuleBytes = 16.0 * 1024 * 1024;

/// What a run does once its map is read, for estimate_run_memory.
struct RunMemoryPlan {
    /// load_planning_map (the inflated copy); false: read_map alone, the
    /// grid held while planning (saco scen).
    bool planning_map = true;
    /// The planner's working memory on a width x height map of at least free_cells free cells
    /// (see planner_memory); may throw the planner's own LimitError. Null: no planning.
    std::function<double(std::int64_t width, std::int64_t height, std::int64_t free_cells)> planner;
    int picture_px = 0;       ///< the longest side of a picture drawn after planning (0: none)
    double held_bytes = 0.0;  ///< already held by the caller (a bench: the maps read before)
    /// The map gets a cost layer (inflation layer or cost image): its byte a cell is held, and
    /// Nav2's inflation is a distance transform over the lethal cells beside the map.
    bool cost_layer = false;
};

/// The run's peak working memory, in bytes, on a width x height map of at least free_cells free
/// cells, given the reader's own peak read_bytes (the file held, the grid, the masks, decode
/// buffers): held_bytes plus the largest stage of reading, inflation, a cost layer's distance
/// transform and planning (the loaded map, the planner's estimate, the picture). Grows with each argument.
double estimate_run_memory(std::int64_t width, std::int64_t height, std::int64_t free_cells,
                           double read_bytes, const RunMemoryPlan& plan);

/// The budget the readers check (MapReadOptions::memory): estimate_run_memory against
/// max_bytes.
MemoryBudget run_memory_budget(std::int64_t max_bytes, RunMemoryPlan plan);

/// RunMemoryPlan::planner for one planner: its memory_estimate for the query's motion and
/// constraints; when that alone exceeds context.limits, the LimitError its check_limits gives,
/// and then the planner's check_shape (a colony's work bound), so a map is refused from its
/// header. `planner` must outlive the function.
std::function<double(std::int64_t, std::int64_t, std::int64_t)> planner_memory(
    const Planner& planner, const PlanContext& context, const MotionModel& motion,
    const Constraints& constraints);

/// Reads a map or a scene (`.json`) and inflates it. options.read.memory is checked as soon as
/// the map's size is known (before the grid is allocated), and again with the map's free cells
/// before inflation. Throws ParseError, IoError, LimitError, ConfigError.
PlanningMap load_planning_map(const std::string& path, const PlanningMapOptions& options);

/// Gives the prepared `map` the cost layer `costs` (the map's size, else ConfigError): map.grid
/// then also blocks its cells of cost 253 and 254, and 255 when unknown_is_blocked. Sets neither
/// map.costmap nor map.cost_inflation (the layer's source is the caller's).
void set_cost_layer(PlanningMap& map, CostLayer costs, bool unknown_is_blocked);

/// The cost layer of options.costmap (a cost image or a ROS yaml costmap beside the map, of the
/// map's size; a yaml's resolution and origin must be the map's when the map has a frame) or of
/// options.cost_inflation (inscribed radius: map.robot_radius) given to the prepared `map`;
/// neither: nothing. A read cut short by options.stop leaves the map incomplete. Throws as
/// load_planning_map.
void add_cost_layer(PlanningMap& map, const PlanningMapOptions& options);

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

/// The distance (cells) within which a path counts as near the obstacles (the metrics'
/// near_length): the cells the inflation layer gives a cost, ceil(inflation_radius /
/// resolution), when the map has one; else one cell beyond the margin (the band along the
/// margin's edge that a binary path hugs).
double near_distance_cells(const PlanningMap& map);
/// The same with the endpoint named `name` (e.g. "start (1.25, 2.5)", the point as given in map
/// units) instead of `what` and the cell.
std::string describe_named_endpoint_problem(const PlanningMap& map, Cell c, std::string_view name);

}  // namespace saco
