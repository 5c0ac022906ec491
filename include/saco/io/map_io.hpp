#pragma once
// Reading maps from files: format detection, size limits and the ROS map_server yaml.
// Includes every map format header, so this is the one header a map reader needs.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/grid.hpp"
#include "saco/io/image.hpp"
#include "saco/io/matrix_map.hpp"
#include "saco/io/memory_budget.hpp"
#include "saco/io/movingai.hpp"
#include "saco/io/read_stop.hpp"

namespace saco {

enum class MapFormat { Auto, Matrix, MovingAI, RosYaml, Pgm, Png };

std::string_view to_string(MapFormat format);  ///< "auto","matrix","movingai","ros","pgm","png"
/// Parses one of the names to_string gives; throws ConfigError listing them.
MapFormat parse_map_format(std::string_view text);

struct MapReadOptions {
    MapFormat format = MapFormat::Auto;         ///< Auto: by extension, else by content
    std::int64_t max_cells = kDefaultMaxCells;  ///< checked before allocating the grid
    /// Cells the map marks unknown (ROS yaml, direct .pgm/.png reads) are obstacles; else free.
    /// Either way they are listed in LoadedMap::unknown.
    bool unknown_is_blocked = true;
    /// A ROS yaml key that is a warning otherwise (a misspelt map_server key, a merge key) is a
    /// ParseError naming file:line and the key.
    bool strict = false;
    /// The run's working-memory limit: read_map refuses a file that alone exceeds it before
    /// reading it, each reader a map whose estimate exceeds it as soon as its size is known.
    MemoryBudget memory;
    /// The run's time budget (null: none), polled as the map is read; when it fires the read
    /// ends early and the LoadedMap comes back incomplete.
    const StopCondition* stop = nullptr;
    /// Not empty: a ROS yaml's image must resolve, links followed, to a file inside this folder
    /// (a server's map folder, or its folder of uploads); any other image is refused before it
    /// is opened, with one message that does not tell whether such a file exists.
    std::string image_folder;
};

struct LoadedMap {
    Grid grid;
    std::string file;
    MapFormat format = MapFormat::Matrix;
    double resolution = 1.0;  ///< map units per cell (ROS yaml), 1 otherwise
    double origin_x = 0.0;    ///< ROS origin: the lower-left pixel's position
    double origin_y = 0.0;
    double origin_yaw = 0.0;  ///< as given in the yaml; saco does not rotate maps
    /// Per cell, row-major (index y * width + x): 1 where the map says "unknown" (map_server's
    /// -1: trinary's in-between values, scale's translucent pixels, raw values above 100).
    /// Whether such a cell is blocked is MapReadOptions::unknown_is_blocked. Empty when no cell
    /// is unknown (always for matrix and MovingAI maps).
    std::vector<std::uint8_t> unknown;
    /// Per cell like `unknown`: 1 where map_server publishes a cost in 1..99 (scale mode's
    /// in-between values, raw values below the occupied threshold). saco plans through these
    /// cells as free. Empty when there are none.
    std::vector<std::uint8_t> scaled;
    /// Problems that do not stop the read, each "file:line: ..." (a ROS yaml key that is not
    /// map_server's but close to one). The library does not print them; the CLI prints each
    /// as "warning: ..." on stderr.
    std::vector<std::string> warnings;
    /// False when MapReadOptions::stop fired during the read: `grid` is then empty (0 x 0:
    /// allocating a large map's grid after its budget ended would overrun it) and `cut_width`
    /// and `cut_height` give the size the header had declared (0 when it had not been read).
    bool complete = true;
    std::int32_t cut_width = 0;
    std::int32_t cut_height = 0;

    bool is_unknown(Cell c) const { return in_mask(unknown, c); }
    bool is_scaled(Cell c) const { return in_mask(scaled, c); }

  private:
    bool in_mask(const std::vector<std::uint8_t>& mask, Cell c) const {
        return !mask.empty() && grid.in_bounds(c) &&
               mask[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(grid.width()) +
                    static_cast<std::size_t>(c.x)] != 0;
    }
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
    std::int64_t resolution_line = 0;  ///< the value's line
    std::int64_t origin_line = 0;      ///< the key's line
    double resolution = 0.0;
    double origin_x = 0.0;
    double origin_y = 0.0;
    double origin_yaw = 0.0;
    OccupancyThresholds thresholds;     ///< negate, thresholds, mode (unknown_is_blocked: default)
    std::vector<std::string> warnings;  ///< as LoadedMap::warnings
};

/// Parses and checks the yaml fields without touching any file (see parse_ros_yaml). `strict`:
/// what would be a warning is a ParseError (MapReadOptions::strict).
RosMapInfo parse_ros_map_info(std::string_view text, const std::string& name, bool strict = false);

/// The file a ROS yaml's image names: relative to the yaml's folder unless absolute. With an
/// `image_folder` (MapReadOptions::image_folder) the image's canonical path, which must lie
/// inside that folder: otherwise ParseError naming yaml_path:line, decided before any file is
/// opened and worded alike whether or not such a file exists.
std::string ros_image_path(const std::string& yaml_path, const RosMapInfo& info,
                           const std::string& image_folder = {});

/// Parses ROS map_server yaml text with yaml-cpp (block or flow style, quoting, anchors and
/// aliases, comments; the first document only): `image` (relative to the yaml's folder unless
/// absolute), `resolution` (> 0), `origin` [x, y, yaw] are required; `negate` (0/1 or a yaml
/// boolean), `occupied_thresh`, `free_thresh` (in [0, 1], free below occupied), `mode`
/// (trinary, scale, raw) are optional with ROS's defaults. Unknown keys are ignored as
/// map_server does, with a warning when they are close to a known key (`ocupied_thresh`).
/// Then reads the image. Errors name `yaml_path:line`: syntax errors, a missing key (the line
/// where the mapping starts), wrong types, bad values, an image that cannot be read.
LoadedMap parse_ros_yaml(std::string_view text, const std::string& yaml_path,
                         const MapReadOptions& options = {});

/// A cost layer read from a file (read_costmap): a cost image, or a ROS yaml naming one.
struct LoadedCostmap {
    CostLayer costs;
    std::string file;  ///< the path read (the yaml's for a yaml)
    /// A ROS yaml costmap: its header (resolution, origin and their lines); unset for an image.
    std::optional<RosMapInfo> yaml;
    std::vector<std::string> warnings;  ///< as LoadedMap::warnings
    /// False when MapReadOptions::stop fired during the read: `costs` is then empty.
    bool complete = true;
};

/// Reads a cost layer: a PGM or PNG whose pixel values are Nav2 costs (decode_cost_image), or,
/// for a `.yaml`/`.yml` path, a ROS map_server yaml whose image is one. The yaml is read as
/// parse_ros_map_info reads a map's (the same keys, checks and file:line errors); its image is
/// resolved by ros_image_path (relative to the yaml, confined to options.image_folder when
/// given) and read with its raw values: negate, the thresholds and mode are not applied.
/// options.max_cells, memory, stop and strict apply as for read_map (options.format does not;
/// a bare image's path is the caller's to confine, as a map's).
/// Throws as read_map; errors about the image name the yaml's image line.
LoadedCostmap read_costmap(const std::string& path, const MapReadOptions& options = {});

/// Reads a whole file as bytes: every file saco reads goes through here. `-` is standard input
/// (a pipe, a FIFO, a terminal or a redirected file; read to its end, at most max_bytes).
/// Anything else must be a regular file (or a symbolic link to one): a FIFO, a device, a socket
/// or a folder is refused before it is opened for reading ("'x' is a FIFO, not a regular
/// file"), so a FIFO without a writer cannot block and /dev/zero cannot fill memory. The file
/// is opened non-blocking and checked again on the open descriptor (the path may have been
/// replaced in between), and its size is checked before anything is read. Throws IoError
/// ("cannot open 'x': No such file or directory", not a regular file, read errors) or
/// LimitError when the file is larger than max_bytes. `stop` (null: none) is polled between
/// chunks: ReadStopped when it fires.
std::string read_file_limited(const std::string& path, std::int64_t max_bytes,
                              const StopCondition* stop = nullptr);

/// The first max_bytes bytes of a file (all of it when shorter), with read_file_limited's
/// checks: for the first line of a log that may be large.
std::string read_file_head(const std::string& path, std::int64_t max_bytes);

/// The name error messages give the file `path`: "<stdin>" for `-`, else the path with control
/// characters, backslashes and bytes that are not UTF-8 escaped (\n, \t, \xNN), so that one
/// error is always one line of valid UTF-8.
std::string printable_path(std::string_view path);

/// A message as one line of valid UTF-8: as printable_path, but backslashes are left as they
/// are (a message's own escapes). The CLI prints every error through it.
std::string printable_text(std::string_view text);

/// printable_path in single quotes, as IoError messages name files: "cannot open 'a\nb.txt'".
std::string quote_path(std::string_view path);

/// A real number for error messages, "%.15g": "0.65", "1e-300", "1e+301" (not the 302 digits
/// std::to_string prints).
std::string format_number(double value);

}  // namespace saco
