#pragma once
// Reading maps from files: format detection, size limits and the ROS map_server yaml.
// Includes every map format header, so this is the one header a map reader needs.

#include <cstdint>
#include <string>
#include <string_view>

#include "saco/core/grid.hpp"
#include "saco/io/image.hpp"
#include "saco/io/matrix_map.hpp"
#include "saco/io/movingai.hpp"

namespace saco {

enum class MapFormat { Auto, Matrix, MovingAI, RosYaml, Pgm, Png };

std::string_view to_string(MapFormat format);  ///< "auto","matrix","movingai","ros","pgm","png"
/// Parses one of the names to_string gives; throws ConfigError listing them.
MapFormat parse_map_format(std::string_view text);

struct MapReadOptions {
    MapFormat format = MapFormat::Auto;         ///< Auto: by extension, else by content
    std::int64_t max_cells = kDefaultMaxCells;  ///< checked before allocating the grid
    bool unknown_is_blocked = true;  ///< ROS "unknown" cells (and direct .pgm/.png reads)
};

struct LoadedMap {
    Grid grid;
    std::string file;
    MapFormat format = MapFormat::Matrix;
    double resolution = 1.0;  ///< map units per cell (ROS yaml), 1 otherwise
    double origin_x = 0.0;    ///< ROS origin: the lower-left pixel's position
    double origin_y = 0.0;
    double origin_yaw = 0.0;  ///< as given in the yaml; saco does not rotate maps
};

/// Reads a map file. Auto detection: `.map` MovingAI, `.yaml`/`.yml` ROS, `.pgm` PGM, `.png`
/// PNG; otherwise by content (`type ` MovingAI, `P2`/`P5` PGM, PNG signature, else matrix).
/// Direct .pgm/.png reads use ROS's trinary defaults. Throws IoError (cannot open or read, a
/// folder), ParseError, LimitError (too many cells, or a file larger than any map of max_cells
/// cells could be), ConfigError (bad options).
LoadedMap read_map(const std::string& path, const MapReadOptions& options = {});

/// The fields of a ROS map_server yaml file.
struct RosMapInfo {
    std::string image;  ///< as written (unquoted), not yet resolved
    std::int64_t image_line = 0;
    double resolution = 0.0;
    double origin_x = 0.0;
    double origin_y = 0.0;
    double origin_yaw = 0.0;
    OccupancyThresholds thresholds;  ///< negate, thresholds, mode (unknown_is_blocked: default)
};

/// Parses and checks the yaml fields without touching any file (see parse_ros_yaml).
RosMapInfo parse_ros_map_info(std::string_view text, const std::string& name);

/// Parses ROS map_server yaml text (flat `key: value` lines): `image` (relative to the yaml's
/// folder unless absolute), `resolution` (> 0), `origin` [x, y, yaw] are required; `negate`,
/// `occupied_thresh`, `free_thresh`, `mode` are optional; unknown keys are ignored. Then reads
/// the image. Errors name `yaml_path:line`.
LoadedMap parse_ros_yaml(std::string_view text, const std::string& yaml_path,
                         const MapReadOptions& options = {});

/// Reads a whole file as bytes. Throws IoError ("cannot open 'x': No such file or directory",
/// folders, read errors) or LimitError when the file is larger than max_bytes.
std::string read_file_limited(const std::string& path, std::int64_t max_bytes);

}  // namespace saco
