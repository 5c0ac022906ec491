#include "saco/setup/planning_map.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/io/image.hpp"
#include "saco/io/scene_io.hpp"

namespace saco {

namespace {

bool ends_with(std::string_view s, std::string_view suffix) {
    return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

bool parse_int(std::string_view text, long long& out) {
    const char* first = text.data();
    const char* last = first + text.size();
    if (first != last && *first == '+') ++first;
    auto [ptr, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && ptr == last && first != last;
}

/// The costmap's read: the map's limits and stop, its own image folder.
MapReadOptions costmap_read_options(const PlanningMapOptions& options) {
    MapReadOptions read = options.read;
    if (options.stop != nullptr) read.stop = options.stop;
    read.image_folder = options.costmap_image_folder;
    return read;
}

bool same_number(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

std::string frame_number(double v) {
    char text[40];
    saco::format_c(text, sizeof text, "%.10g", v);
    return text;
}

/// A yaml costmap's resolution and origin against the map's frame: ParseError at the yaml's
/// line naming both files; a map without a frame of its own gets a warning instead.
void check_costmap_frame(PlanningMap& map, const LoadedCostmap& costs) {
    const RosMapInfo& y = *costs.yaml;
    const std::string name = printable_path(costs.file);
    const std::string map_name = quote_path(map.file);
    const auto origin_text = [](double x, double oy, double yaw) {
        return "[" + frame_number(x) + ", " + frame_number(oy) + ", " + frame_number(yaw) + "]";
    };
    if (!map.frame_given) {
        map.warnings.push_back(name + ":" + std::to_string(y.resolution_line) +
                               ": the costmap's resolution and origin are not used: the map " +
                               map_name +
                               " has no frame of its own (give --resolution and --origin, or "
                               "a ROS yaml map)");
        return;
    }
    const MapFrame& f = map.frame;
    if (!same_number(y.resolution, f.resolution))
        throw ParseError(name, y.resolution_line,
                         "the costmap's resolution " + frame_number(y.resolution) +
                             " is not the map " + map_name + "'s " + frame_number(f.resolution) +
                             " (a costmap must have its map's resolution and origin)");
    if (!same_number(y.origin_x, f.origin_x) || !same_number(y.origin_y, f.origin_y) ||
        !same_number(y.origin_yaw, f.origin_yaw))
        throw ParseError(name, y.origin_line,
                         "the costmap's origin " +
                             origin_text(y.origin_x, y.origin_y, y.origin_yaw) +
                             " is not the map " + map_name + "'s " +
                             origin_text(f.origin_x, f.origin_y, f.origin_yaw) +
                             " (a costmap must have its map's resolution and origin)");
}

}  // namespace

void set_cost_layer(PlanningMap& map, CostLayer costs, bool unknown_is_blocked) {
    if (costs.width() != map.grid.width() || costs.height() != map.grid.height())
        throw ConfigError("the cost layer is " + std::to_string(costs.width()) + "x" +
                          std::to_string(costs.height()) + ", the map " +
                          std::to_string(map.grid.width()) + "x" +
                          std::to_string(map.grid.height()));
    map.costs = std::move(costs);
    // Cells a cost-aware move never enters are obstacles for every planner and rule.
    for (CellIndex i = 0; i < map.grid.size(); ++i) {
        const std::uint8_t c = map.costs.data()[static_cast<std::size_t>(i)];
        if (is_obstacle_cost(c) || (c == kUnknownCost && unknown_is_blocked))
            map.grid.set_blocked(map.grid.cell(i));
    }
}

void add_cost_layer(PlanningMap& map, const PlanningMapOptions& options) {
    if (!map.complete) return;
    if (!options.costmap.empty()) {
        LoadedCostmap loaded = read_costmap(options.costmap, costmap_read_options(options));
        if (!loaded.complete) {
            // Cut short by the budget: as a map read cut short, its size known, nothing planned.
            map.complete = false;
            map.cut_width = map.grid.width();
            map.cut_height = map.grid.height();
            map.grid = map.original = Grid();
            return;
        }
        if (loaded.costs.width() != map.grid.width() || loaded.costs.height() != map.grid.height())
            throw ConfigError("the costmap " + printable_path(options.costmap) + " is " +
                              std::to_string(loaded.costs.width()) + "x" +
                              std::to_string(loaded.costs.height()) + ", the map " +
                              std::to_string(map.grid.width()) + "x" +
                              std::to_string(map.grid.height()));
        if (loaded.yaml) check_costmap_frame(map, loaded);
        for (std::string& w : loaded.warnings) map.warnings.push_back(std::move(w));
        set_cost_layer(map, std::move(loaded.costs), options.read.unknown_is_blocked);
        map.costmap = options.costmap;
    } else if (options.cost_inflation) {
        CostInflation params = *options.cost_inflation;
        params.resolution = map.frame.resolution;
        params.inscribed_radius = map.robot_radius.value_or(0.0);
        set_cost_layer(map, inflate_costs(map.original, map.unknown, params, options.stop),
                       options.read.unknown_is_blocked);
        map.cost_inflation = params;
    }
}

double estimate_run_memory(std::int64_t width, std::int64_t height, std::int64_t free_cells,
                           double read_bytes, const RunMemoryPlan& plan) {
    const double cells = static_cast<double>(width) * static_cast<double>(height);
    double peak = read_bytes;
    double held = kGridBytesPerCell * cells;
    if (plan.planning_map) {
        // The lower envelope of a distance transform's passes: a few arrays of the longer side.
        const double envelope = 32.0 * (static_cast<double>(width) + static_cast<double>(height));
        peak = std::max(peak, kInflationBytesPerCell * cells);
        held = kLoadedMapBytesPerCell * cells;
        if (plan.cost_layer) {
            // The inflation layer's distance transform runs with the loaded map held.
            held += kCostLayerBytesPerCell * cells;
            peak = std::max(peak, held + kClearanceBytesPerCell * cells + envelope);
        }
    }
    double planning = held;
    if (plan.planner) planning += plan.planner(width, height, free_cells);
    if (plan.picture_px > 0) {
        const double px = plan.picture_px;
        planning += kPictureBytesPerPixel * px * px + kPictureModuleBytes;
    }
    return plan.held_bytes + std::max(peak, planning);
}

MemoryBudget run_memory_budget(std::int64_t max_bytes, RunMemoryPlan plan) {
    MemoryBudget budget;
    budget.max_bytes = max_bytes;
    budget.estimate = [plan = std::move(plan)](std::int64_t w, std::int64_t h, std::int64_t free,
                                               double read_bytes) {
        return estimate_run_memory(w, h, free, read_bytes, plan);
    };
    return budget;
}

std::function<double(std::int64_t, std::int64_t, std::int64_t)> planner_memory(
    const Planner& planner, const PlanContext& context, const MotionModel& motion,
    const Constraints& constraints) {
    return [&planner, context, motion, constraints](std::int64_t w, std::int64_t h,
                                                    std::int64_t free) {
        const PlanShape shape{w, h, free, motion, constraints};
        const double bytes = planner.memory_estimate(shape, context);
        check_memory(planner.name(), bytes, context.limits);
        planner.check_shape(shape, context);  // the work bound: from the header too
        return bytes;
    };
}

namespace {
PlanningMap load_unmeasured(const std::string& path, const PlanningMapOptions& options) {
    PlanningMap map;
    map.file = path;
    map.inflate = options.inflate.value_or(0.0);
    InflationRule rule = options.rule.value_or(InflationRule::Overlap);
    const auto own_frame = [&](const char* kind) {
        if (options.frame)
            throw ConfigError(std::string("a ") + kind +
                              " has its own frame: --resolution and --origin are for matrix, "
                              "MovingAI, PGM and PNG maps");
        map.frame_given = true;
    };
    const bool costmap_alone =
        !options.costmap.empty() && (path.empty() || path == options.costmap);
    if (costmap_alone) {
        LoadedCostmap loaded = read_costmap(options.costmap, costmap_read_options(options));
        map.file = options.costmap;
        map.format = "costmap";
        map.costmap = options.costmap;
        map.warnings = std::move(loaded.warnings);
        map.complete = loaded.complete;
        map.costs = std::move(loaded.costs);
        if (map.complete) map.original = Grid(map.costs.width(), map.costs.height());
        for (CellIndex i = 0; map.complete && i < map.original.size(); ++i) {
            const std::uint8_t c = map.costs.data()[static_cast<std::size_t>(i)];
            if (c == kUnknownCost) {
                if (map.unknown.empty())
                    map.unknown.assign(static_cast<std::size_t>(map.original.size()), 0);
                map.unknown[static_cast<std::size_t>(i)] = 1;
            }
            if (c == kLethalCost || (c == kUnknownCost && options.read.unknown_is_blocked))
                map.original.set_blocked(map.original.cell(i));
        }
        if (loaded.yaml) {
            own_frame("ROS costmap yaml");
            map.frame.resolution = loaded.yaml->resolution;
            map.frame.origin_x = loaded.yaml->origin_x;
            map.frame.origin_y = loaded.yaml->origin_y;
            map.frame.origin_yaw = loaded.yaml->origin_yaw;
        } else if (options.frame) {
            map.frame = *options.frame;
            map.frame_given = true;
        }
    } else if (ends_with(path, ".json")) {
        const Scene scene = read_scene(path, options.read.max_cells);
        const GridSize size = scene_grid_size(scene, options.read.max_cells);
        options.read.memory.check(size.width, size.height, 0,
                                  kGridBytesPerCell * size.width * static_cast<double>(size.height),
                                  printable_path(path));
        const StopCondition* stop = options.stop != nullptr ? options.stop : options.read.stop;
        map.original = rasterize(scene, options.read.max_cells, stop);
        if (stop != nullptr && stop->has_fired()) {  // cut short: nothing of it is kept
            map.complete = false;
            map.cut_width = size.width;
            map.cut_height = size.height;
            map.original = Grid();
        }
        map.format = "scene";
        if (!options.inflate) map.inflate = scene.margin ? scene_margin_cells(scene) : 0.0;
        if (!options.rule) rule = scene_inflation_rule(scene);
        own_frame("scene");
        // Row 0 is at max_y (rasterize): the lower-left corner of the bottom row is h cells down.
        map.frame.resolution = scene.cell_size;
        map.frame.origin_x = scene.min_x;
        map.frame.origin_y = scene.max_y - scene.cell_size * size.height;
    } else {
        MapReadOptions read = options.read;
        if (options.stop != nullptr) read.stop = options.stop;
        LoadedMap loaded = read_map(path, read);
        map.complete = loaded.complete;
        map.cut_width = loaded.cut_width;
        map.cut_height = loaded.cut_height;
        map.original = std::move(loaded.grid);
        map.format = std::string(to_string(loaded.format));
        map.unknown = std::move(loaded.unknown);
        map.warnings = std::move(loaded.warnings);
        if (loaded.format == MapFormat::RosYaml) {
            own_frame("ROS map yaml");
            map.frame.resolution = loaded.resolution;
            map.frame.origin_x = loaded.origin_x;
            map.frame.origin_y = loaded.origin_y;
            map.frame.origin_yaw = loaded.origin_yaw;
        } else if (options.frame) {
            map.frame = *options.frame;
            map.frame_given = true;
        }
    }
    validate(map.frame);
    if (options.robot_radius) {
        if (options.inflate)
            throw ConfigError(
                "give the margin either as --inflate (cells) or as --robot-radius "
                "(map units), not both");
        map.inflate = *options.robot_radius / map.frame.resolution;
    }
    if (!map.complete) return map;
    if (options.read.memory.limited()) {
        // Now with the map's free cells (a colony's rows), before inflation and the field.
        const Grid& g = map.original;
        options.read.memory.check(g.width(), g.height(), g.size() - g.blocked_count(), 0.0,
                                  printable_path(path));
    }
    map.robot_radius = options.robot_radius;
    map.grid =
        map.inflate > 0.0 ? inflate(map.original, map.inflate, rule, options.stop) : map.original;
    if (costmap_alone) {
        set_cost_layer(map, std::move(map.costs), options.read.unknown_is_blocked);
    } else {
        add_cost_layer(map, options);
    }
    return map;
}
}  // namespace

PlanningMap load_planning_map(const std::string& path, const PlanningMapOptions& options) {
    const double t0 = steady_seconds();
    PlanningMap map = load_unmeasured(path, options);
    map.load_ms = (steady_seconds() - t0) * 1e3;
    return map;
}

namespace {
// "(3,4)", "3, 4", " 3,4 " -> "3,4"-like parts: the text without spaces and one pair of
// parentheses.
std::string strip_point(std::string_view text) {
    std::string t;
    for (char c : text)
        if (c != ' ' && c != '\t') t += c;
    if (t.size() >= 2 && t.front() == '(' && t.back() == ')') t = t.substr(1, t.size() - 2);
    return t;
}
}  // namespace

Point parse_world_point(std::string_view text, std::string_view what) {
    const std::string t = strip_point(text);
    const auto comma = t.find(',');
    double x = 0.0, y = 0.0;
    const auto number = [](std::string_view s, double& out) {
        if (s.empty()) return false;
        const char* first = s.data();
        if (*first == '+') ++first;
        auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), out);
        return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
    };
    if (comma == std::string::npos || !number(std::string_view(t).substr(0, comma), x) ||
        !number(std::string_view(t).substr(comma + 1), y)) {
        throw ConfigError(std::string(what) + " '" + std::string(text) +
                          "' is not of the form X,Y (map frame, finite numbers in map units)");
    }
    return {x, y};
}

Cell world_endpoint(const PlanningMap& map, Point p, std::string_view what) {
    const auto c = world_to_cell(map.frame, map.width(), map.height(), p.x, p.y);
    if (!c) {
        char text[120];
        saco::format_c(text, sizeof text, "%s (%.6g, %.6g) is outside the map (",
                       std::string(what).c_str(), p.x, p.y);
        throw ConfigError(text + world_extent_text(map.frame, map.width(), map.height()) +
                          " in the map frame)");
    }
    return *c;
}

Cell parse_cell(std::string_view raw, std::string_view what) {
    const std::string stripped = strip_point(raw);
    const std::string_view text = stripped;
    const auto comma = text.find(',');
    long long x = 0, y = 0;
    if (comma == std::string_view::npos || !parse_int(text.substr(0, comma), x) ||
        !parse_int(text.substr(comma + 1), y) || x < INT32_MIN || x > INT32_MAX || y < INT32_MIN ||
        y > INT32_MAX) {
        throw ConfigError(std::string(what) + " '" + std::string(raw) +
                          "' is not of the form X,Y (0-based column,row)");
    }
    return {static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)};
}

Cell resolve_endpoint(const std::optional<std::string>& cell_text,
                      const std::optional<long long>& paper_index, const Grid& grid, Cell fallback,
                      std::string_view what) {
    if (cell_text && paper_index) {
        throw ConfigError("give the " + std::string(what) +
                          " either as X,Y or as an index, not both");
    }
    if (cell_text) return parse_cell(*cell_text, what);
    if (paper_index) {
        if (*paper_index < 1 || *paper_index > grid.size()) {
            throw ConfigError(std::string(what) + " index " + std::to_string(*paper_index) +
                              " is outside the map (valid: 1.." + std::to_string(grid.size()) +
                              ")");
        }
        return from_paper_index(*paper_index, grid.width());
    }
    return fallback;
}

double near_distance_cells(const PlanningMap& map) {
    if (map.cost_inflation) return static_cast<double>(inflation_cells(*map.cost_inflation));
    return std::max(map.inflate, 0.0) + 1.0;
}

std::string describe_endpoint_problem(const PlanningMap& map, Cell c, std::string_view what) {
    return describe_named_endpoint_problem(map, c, std::string(what) + " " + to_string(c));
}

std::string describe_named_endpoint_problem(const PlanningMap& map, Cell c, std::string_view name) {
    const std::string where(name);
    if (c.x < 0 || c.y < 0 || c.x >= map.width() || c.y >= map.height()) {
        return where + " is outside the map (" + std::to_string(map.width()) + "x" +
               std::to_string(map.height()) + ", x in 0.." + std::to_string(map.width() - 1) +
               ", y in 0.." + std::to_string(map.height() - 1) + ")";
    }
    if (!map.complete) return {};  // the obstacles were not read
    if (map.is_unknown(c)) return where + " is in an unknown cell (the map does not know it)";
    if (map.original.is_blocked(c)) return where + " is on an obstacle";
    if (!map.costs.empty() && map.costs.at(c) == kLethalCost)
        return where + " is on a lethal cell of the costmap (cost 254)";
    if (map.grid.is_blocked(c)) {
        if (!map.costs.empty() && map.costs.at(c) == kInscribedCost)
            return where + " is inside the inscribed radius of an obstacle (cost 253)";
        return where + " is inside the inflation margin of an obstacle";
    }
    return {};
}

}  // namespace saco
