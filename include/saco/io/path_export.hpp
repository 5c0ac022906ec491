#pragma once
// A planned path as a file for other tools, in the map frame: CSV (x,y,yaw), GeoJSON (a
// LineString Feature with the metrics as properties; the point twice for a one-point path, a
// null geometry without a path) or a nav_msgs/Path message as `ros2 topic echo` prints it
// (YAML, one document: without echo's closing `---`). The format follows the file's extension.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/io/json.hpp"

namespace saco {

enum class PathFileFormat { Csv, GeoJson, RosPathYaml };

/// By extension: .csv, .geojson (or .json), .yaml / .yml. ConfigError naming the file otherwise.
PathFileFormat path_file_format(const std::string& file);

/// Writes `poses` (map frame) to `file` atomically ("-" = stdout as CSV unless the format is
/// named by `format`). `properties` (e.g. the metrics) go into the GeoJSON feature.
void write_path_file(const std::string& file, PathFileFormat format, const std::string& frame_id,
                     const std::vector<MapPose>& poses, const nlohmann::json& properties);

}  // namespace saco
