#include "saco/io/planning_map.hpp"

#include <charconv>
#include <string>

#include "saco/core/error.hpp"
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

}  // namespace

PlanningMap load_planning_map(const std::string& path, const PlanningMapOptions& options) {
    PlanningMap map;
    map.file = path;
    map.inflate = options.inflate.value_or(0.0);
    InflationRule rule = options.rule.value_or(InflationRule::Overlap);
    if (ends_with(path, ".json")) {
        const Scene scene = read_scene(path, options.read.max_cells);
        map.original = rasterize(scene, options.read.max_cells);
        map.format = "scene";
        if (!options.inflate) map.inflate = scene.margin ? scene_margin_cells(scene) : 0.0;
        if (!options.rule) rule = scene_inflation_rule(scene);
    } else {
        LoadedMap loaded = read_map(path, options.read);
        map.original = std::move(loaded.grid);
        map.format = std::string(to_string(loaded.format));
    }
    map.grid = map.inflate > 0.0 ? inflate(map.original, map.inflate, rule) : map.original;
    map.clearance = DistanceField(map.original);
    return map;
}

Cell parse_cell(std::string_view text, std::string_view what) {
    const auto comma = text.find(',');
    long long x = 0, y = 0;
    if (comma == std::string_view::npos || !parse_int(text.substr(0, comma), x) ||
        !parse_int(text.substr(comma + 1), y) || x < INT32_MIN || x > INT32_MAX || y < INT32_MIN ||
        y > INT32_MAX) {
        throw ConfigError(std::string(what) + " '" + std::string(text) +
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

std::string describe_endpoint_problem(const PlanningMap& map, Cell c, std::string_view what) {
    const std::string where = std::string(what) + " " + to_string(c);
    if (!map.grid.in_bounds(c)) {
        return where + " is outside the map (" + std::to_string(map.grid.width()) + "x" +
               std::to_string(map.grid.height()) + ", x in 0.." +
               std::to_string(map.grid.width() - 1) + ", y in 0.." +
               std::to_string(map.grid.height() - 1) + ")";
    }
    if (map.original.is_blocked(c)) return where + " is on an obstacle";
    if (map.grid.is_blocked(c)) return where + " is inside the inflation margin of an obstacle";
    return {};
}

}  // namespace saco
