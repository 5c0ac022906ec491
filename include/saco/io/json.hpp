#pragma once
// JSON documents of saco results (schema_version 1). Never NaN or Inf: absent or non-finite
// values are null.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/core/error.hpp"

#include "saco/core/frame.hpp"
#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/planner.hpp"

namespace saco {

inline constexpr int kJsonSchemaVersion = 1;

// --- Reading: every JSON document saco reads (bench requests, scenes, runs logs, headers) goes
// through parse_json, which bounds what a hostile file can cost. nlohmann's parser is iterative,
// but dump(), comparisons and copies recurse per level: a document nested 70 000 levels deep
// crashed them. saco's own documents never nest deeper than 8 levels.

/// Deepest nesting parse_json accepts (objects and arrays, the outermost counting 1).
inline constexpr int kMaxJsonDepth = 64;
/// Most values (scalars, objects, arrays) in one document by default: a DOM of about 1 million
/// values takes some 100 MB.
inline constexpr std::int64_t kMaxJsonValues = 1'000'000;

struct JsonLimits {
    int max_depth = kMaxJsonDepth;
    std::int64_t max_values = kMaxJsonValues;
};

/// A document that is not valid JSON or nests too deeply: "file:line: problem"; problem() is
/// the text after "file:line: ".
class JsonParseError : public ParseError {
  public:
    JsonParseError(std::string file, std::int64_t line, const std::string& problem)
        : ParseError(std::move(file), line, problem), problem_(problem) {}
    const std::string& problem() const { return problem_; }

  private:
    std::string problem_;
};

using JsonEvent = nlohmann::json::parse_event_t;
/// Sees each parse event as nlohmann's parser callback does, with the line (1-based, counted
/// from first_line) of the last character read; returning false drops the value just parsed
/// (on value, object_end, array_end), so a reader can consume large parts as they stream by.
using JsonFilter =
    std::function<bool(int depth, JsonEvent event, nlohmann::json& parsed, std::int64_t line)>;

/// Parses `text` (named `name` in messages, its first line numbered first_line). Throws
/// JsonParseError "name:line: invalid JSON: ..." or "name:line: JSON nested deeper than 64
/// levels", LimitError "name:line: JSON document has more than N values".
nlohmann::json parse_json(std::string_view text, const std::string& name,
                          const JsonLimits& limits = {}, const JsonFilter& filter = {},
                          std::int64_t first_line = 1);
/// parse_json keeping the keys in the order written (bench requests, echoed as written).
nlohmann::ordered_json parse_ordered_json(std::string_view text, const std::string& name,
                                          const JsonLimits& limits = {});

/// The text of a document saco writes (`indent` as nlohmann's dump: -1 one line). A string that
/// is not valid UTF-8 (a file name is any bytes) has each invalid byte written as U+FFFD, the
/// replacement character, where nlohmann's plain dump would throw: every document saco writes
/// goes through here.
std::string dump_json(const nlohmann::json& doc, int indent = -1);
std::string dump_json(const nlohmann::ordered_json& doc, int indent = -1);

/// What a result document says about the run besides the report itself.
struct RunDescription {
    std::string planner;
    ParamValues params;
    std::uint64_t seed = 0;
    int threads = 1;
    std::string map_file;
    std::string map_format;
    double inflate = 0.0;  ///< inflation margin in cells (0 = none)
    /// The map's size when the problem's grid is not the map (a read cut short by the time
    /// budget leaves it empty); 0: the grid's.
    std::int32_t map_width = 0;
    std::int32_t map_height = 0;
    MapFrame frame;  ///< the map's frame: every output also in map units
    /// Waypoints resampled at this spacing in map units (--waypoint-spacing; 0 = as smoothed).
    double waypoint_spacing = 0.0;
    /// The run's working-memory limit (--max-memory), which bounds the output waypoints.
    std::int64_t max_memory_bytes = kDefaultMaxPlannerMemory;
};

/// Memory one output waypoint takes at the peak of writing a run's outputs: its point and pose,
/// its values in the result document and in a GeoJSON feature, and their text (about 400
/// bytes measured, rounded up).
inline constexpr double kWaypointBytes = 512.0;
/// The most output waypoints of one run whatever the memory limit: about 800 MB of JSON.
inline constexpr std::int64_t kMaxWaypoints = 10'000'000;

/// The most output waypoints under a working-memory limit of `max_memory_bytes`: at most
/// kMaxWaypoints, and max_memory_bytes / kWaypointBytes.
std::int64_t max_output_waypoints(std::int64_t max_memory_bytes);

/// LimitError "--waypoint-spacing D: about N waypoints along L map units ..., over the limit of
/// M waypoints (...); give a spacing of at least S" when `count` waypoints over `length` map
/// units exceed max_output_waypoints(max_memory_bytes). `at_least`: `count` is a lower bound
/// (the straight line from start to goal, checked before planning).
void check_output_waypoints(double count, double length, double spacing,
                            std::int64_t max_memory_bytes, bool at_least);

/// A pose in the map frame: position and heading (radians, counter-clockwise).
struct MapPose {
    double x = 0.0, y = 0.0, yaw = 0.0;
};

/// The poses of a polyline in grid coordinates, in the map frame: each point with the heading of
/// the segment leaving it (the last with the one arriving).
std::vector<MapPose> map_poses(const MapFrame& frame, std::int32_t height,
                               const std::vector<Point>& points);

/// The waypoints a report's outputs give (the smoothed path, resampled at the run's spacing;
/// the grid path's cell centres when there is no smoothing), in grid coordinates. Their count is
/// checked (check_output_waypoints) before they are made.
std::vector<Point> output_waypoints(const RunDescription& run, const PlanReport& report);

/// A finite number, or null.
nlohmann::json json_number(double value);
nlohmann::json to_json(Cell c);
nlohmann::json to_json(Point p);
nlohmann::json to_json(const PathMetrics& m);
/// A result document's "metrics": to_json(m) and the lengths in map units (`_m`).
nlohmann::json metrics_json(const PathMetrics& m, double resolution);
nlohmann::json to_json(const SearchStats& s);
nlohmann::json to_json(const TracePoint& t);
nlohmann::json params_json(const ParamValues& params);

/// A result document with its large arrays ("path", "path_map", "waypoints", "waypoints_map",
/// "trace") kept as numbers: text() writes them straight from the numbers, byte for byte what
/// dump_json(tree()) writes, at a fraction of the cost of building and dumping their values.
struct PlanDocument {
    nlohmann::json head;          ///< every member but the large arrays
    std::vector<Cell> path;       ///< "path": [x, y] cells
    std::vector<Point> path_map;  ///< "path_map": the cells' centres in the map frame
    bool has_waypoints = false;   ///< else "waypoints" is null
    std::vector<Point> waypoints;
    bool has_waypoints_map = false;  ///< else "waypoints_map" is null
    std::vector<MapPose> waypoints_map;
    std::vector<TracePoint> trace;

    /// The whole document as a tree.
    nlohmann::json tree() const;
    /// dump_json(tree(), indent).
    std::string text(int indent = -1) const;
};

/// The result document of one `saco plan` run, its large arrays apart.
PlanDocument plan_parts(const RunDescription& run, const Problem& problem,
                        const PlanReport& report);
/// The result document of one `saco plan` run: plan_parts(...).tree().
nlohmann::json plan_json(const RunDescription& run, const Problem& problem,
                         const PlanReport& report);

}  // namespace saco
