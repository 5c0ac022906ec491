#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "saco/core/grid.hpp"

namespace saco::test {

/// Absolute path of a file under tests/data.
std::string data_path(const std::string& relative);

/// Absolute path of a bundled map under data/maps (e.g. "movingai/arena.map").
std::string map_path(const std::string& relative);

/// A random map with the given obstacle density; start (0,0) and goal (w-1,h-1) kept free.
Grid random_grid(std::int32_t width, std::int32_t height, double density, std::uint64_t seed);

/// A grid from rows of '.' (free) and '#' (blocked).
Grid grid_from_rows(const std::vector<std::string>& rows);

}  // namespace saco::test
