#pragma once
// Scene files: irregular obstacles in map units for the environment model (paper Section 3).
//
// {
//   "cell_size": 1.0,                        // required, map units per cell (the paper's l)
//   "bounds": [min_x, min_y, max_x, max_y],  // required, x east, y north
//   "obstacles": [                           // required (may be empty)
//     {"type": "polygon", "points": [[x, y], [x, y], [x, y], ...]},
//     {"type": "circle", "center": [x, y], "radius": r}
//   ],
//   "margin": 0.5,                           // optional, second-expansion margin in map units
//   "inflation": "overlap" | "centre",       // optional ("center" also accepted)
//   "description": "..."                     // optional free text
// }
//
// Unknown keys (top level and in obstacles) are errors, so typos do not pass silently. Errors are
// ParseErrors naming the file, the line and the JSON location in the style of
// saco/io/json_reader.hpp, e.g. "dam.json:12: 'obstacles[3].radius' must be a number > 0, not
// -1"; every violation is listed (up to 50). A grid above max_cells is a LimitError, raised
// before anything is allocated.

#include <cstdint>
#include <string>
#include <string_view>

#include "saco/core/grid.hpp"
#include "saco/map/inflation.hpp"

namespace saco {

/// Parses scene JSON; `name` is used in error messages.
Scene parse_scene(std::string_view text, const std::string& name,
                  std::int64_t max_cells = kDefaultMaxCells);

/// Reads and parses a scene file. Throws IoError when it cannot be read, LimitError when it is
/// larger than 64 MiB or its grid exceeds max_cells.
Scene read_scene(const std::string& path, std::int64_t max_cells = kDefaultMaxCells);

}  // namespace saco
