#pragma once
// MovingAI benchmark formats (Sturtevant 2012): `.map` grids and `.scen` problem lists.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/grid.hpp"
#include "saco/io/memory_budget.hpp"
#include "saco/io/read_stop.hpp"

namespace saco {

/// Parses a MovingAI `.map`: `type <word>`, `height H` and `width W` (either order), `map`,
/// then H rows of W characters (`.` `G` `S` passable, `@` `O` `T` `W` blocked). Trailing blank
/// lines and CRLF are accepted. Throws ParseError naming the line, or LimitError when H x W
/// exceeds max_cells or the run's estimate exceeds `memory` (both checked from the header,
/// before allocating). Polls `stop` as rows are read: ReadStopped when it fires.
Grid parse_movingai_map(std::string_view text, const std::string& name,
                        std::int64_t max_cells = kDefaultMaxCells,
                        const MemoryBudget* memory = nullptr, const StopCondition* stop = nullptr);

/// Writes `type octile`, `height`, `width`, `map` and the rows (`.` free, `@` blocked).
void write_movingai_map(const Grid& grid, std::ostream& out);

/// One line of a `.scen` file.
struct ScenProblem {
    int bucket = 0;
    std::string map;  ///< the map field as written, e.g. "maps/dao/arena2.map"
    std::int32_t map_width = 0;
    std::int32_t map_height = 0;
    Cell start;
    Cell goal;
    double optimal_length = 0.0;
    int optimal_decimals = 0;  ///< digits after the point as written (for comparison tolerances)
    std::int64_t line = 0;     ///< line number in the scenario file (1-based)
};

/// Parses a `.scen`: a `version 1` (or `1.0`) line, then one problem per line with nine fields
/// separated by tabs (or, when the line has no tab, by spaces). Blank lines are ignored.
/// Throws ParseError naming the line and the field.
std::vector<ScenProblem> parse_scen(std::string_view text, const std::string& name);

/// Reads and parses a `.scen` file. Throws IoError, ParseError or LimitError (absurd file size).
std::vector<ScenProblem> read_scen(const std::string& path);

/// The map a scenario names, looked up beside the `.scen` file by base name:
/// ("dir/arena2.map.scen", "maps/dao/arena2.map") -> "dir/arena2.map".
std::string resolve_scen_map(const std::string& scen_path, const std::string& map_field);

/// True when `length` is the scenario's optimal length as the file prints it: within half a unit
/// of the last printed digit, plus 2^-24 x max(1, optimum) for a float's rounding (the 2011
/// files summed diagonals as the float 1.414213562f, which can put the printed value just under
/// the exactly rounded one). The same rule as `saco scen --check-optimal`.
bool scen_length_matches(double length, const ScenProblem& problem);
/// The tolerance scen_length_matches allows around the stated optimum.
double scen_optimum_tolerance(const ScenProblem& problem);

}  // namespace saco
