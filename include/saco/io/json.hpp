#pragma once
// JSON documents of saco results (schema_version 1). Never NaN or Inf: absent or non-finite
// values are null.

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "saco/core/frame.hpp"
#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/planners/plan_report.hpp"

namespace saco {

inline constexpr int kJsonSchemaVersion = 1;

/// What a result document says about the run besides the report itself.
struct RunDescription {
    std::string planner;
    ParamValues params;
    std::uint64_t seed = 0;
    int threads = 1;
    std::string map_file;
    std::string map_format;
    double inflate = 0.0;  ///< inflation margin in cells (0 = none)
    MapFrame frame;        ///< the map's frame: every output also in map units
    /// Waypoints resampled at this spacing in map units (--waypoint-spacing; 0 = as smoothed).
    double waypoint_spacing = 0.0;
};

/// A pose in the map frame: position and heading (radians, counter-clockwise).
struct MapPose {
    double x = 0.0, y = 0.0, yaw = 0.0;
};

/// The poses of a polyline in grid coordinates, in the map frame: each point with the heading of
/// the segment leaving it (the last with the one arriving).
std::vector<MapPose> map_poses(const MapFrame& frame, std::int32_t height,
                               const std::vector<Point>& points);

/// The waypoints a report's outputs give (the smoothed path, resampled at the run's spacing;
/// the grid path's cell centres when there is no smoothing), in grid coordinates.
std::vector<Point> output_waypoints(const RunDescription& run, const PlanReport& report);

/// A finite number, or null.
nlohmann::json json_number(double value);
nlohmann::json to_json(Cell c);
nlohmann::json to_json(Point p);
nlohmann::json to_json(const PathMetrics& m);
nlohmann::json to_json(const SearchStats& s);
nlohmann::json to_json(const TracePoint& t);
nlohmann::json params_json(const ParamValues& params);

/// The result document of one `saco plan` run.
nlohmann::json plan_json(const RunDescription& run, const Problem& problem,
                         const PlanReport& report);

}  // namespace saco
