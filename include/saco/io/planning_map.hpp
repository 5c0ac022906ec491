#pragma once
// The map a planner sees: read from a file (any supported format) or rasterised from a scene,
// then inflated by a safety margin (paper Section 3).

#include <optional>
#include <string>
#include <string_view>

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
};

struct PlanningMap {
    std::string file;
    std::string format;       ///< "matrix", "movingai", "ros", "pgm", "png" or "scene"
    Grid original;            ///< obstacles as read (scene: after the first expansion)
    Grid grid;                ///< what planners see: original inflated by the margin
    DistanceField clearance;  ///< distance to the original obstacles, for min_clearance
    double inflate = 0.0;
};

/// Reads a map or a scene (`.json`) and inflates it. Throws ParseError, IoError, LimitError,
/// ConfigError.
PlanningMap load_planning_map(const std::string& path, const PlanningMapOptions& options);

/// Parses "X,Y" (0-based column, row). Throws ConfigError naming `what` ("start", "goal").
Cell parse_cell(std::string_view text, std::string_view what);

/// A start or goal given either as a cell or as the paper's 1-based index; out-of-range indices
/// are ConfigErrors. Without either, `fallback` is used.
Cell resolve_endpoint(const std::optional<std::string>& cell_text,
                      const std::optional<long long>& paper_index, const Grid& grid, Cell fallback,
                      std::string_view what);

/// ConfigError naming the endpoint and the reason when it is outside the map or blocked
/// (including blocked by inflation); used to report invalid_start / invalid_goal clearly.
std::string describe_endpoint_problem(const PlanningMap& map, Cell c, std::string_view what);

}  // namespace saco
