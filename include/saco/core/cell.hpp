#pragma once

#include <cstdint>
#include <string>

namespace saco {

/// A grid cell: x = column (east), y = row (south), 0-based; row 0 is the first map row of a file.
struct Cell {
    std::int32_t x = 0;
    std::int32_t y = 0;
    friend constexpr bool operator==(Cell a, Cell b) = default;
};

/// Row-major cell index `y * width + x`. Grids are capped below 2^31 cells, so 32 bits suffice.
using CellIndex = std::int32_t;

/// A point in continuous grid coordinates: cell (x, y) has its centre at (x, y).
struct Point {
    double x = 0.0;
    double y = 0.0;
    friend constexpr bool operator==(Point a, Point b) = default;
};

constexpr Point centre(Cell c) { return {static_cast<double>(c.x), static_cast<double>(c.y)}; }

/// The paper's 1-based row-major index (Eqs. 10-11): index 1 is the top-left cell.
/// Used only at the I/O edge.
constexpr std::int64_t to_paper_index(Cell c, std::int32_t width) {
    return static_cast<std::int64_t>(c.y) * width + c.x + 1;
}
constexpr Cell from_paper_index(std::int64_t index, std::int32_t width) {
    return {static_cast<std::int32_t>((index - 1) % width),
            static_cast<std::int32_t>((index - 1) / width)};
}

inline std::string to_string(Cell c) {
    return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + ")";
}

}  // namespace saco
