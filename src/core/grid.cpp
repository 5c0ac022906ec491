#include "saco/core/grid.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "saco/core/error.hpp"

namespace saco {

void check_grid_size(std::int64_t width, std::int64_t height, std::int64_t max_cells) {
    if (width <= 0 || height <= 0) {
        throw LimitError("map size " + std::to_string(width) + "x" + std::to_string(height) +
                         " is empty or negative");
    }
    const std::int64_t cap = std::min(max_cells, kHardMaxCells);
    // Compare without overflow: width * height > cap  <=>  width > cap / height (rounded).
    if (width > cap || height > cap || width > cap / height) {
        throw LimitError("map size " + std::to_string(width) + "x" + std::to_string(height) +
                         " exceeds the limit of " + std::to_string(cap) +
                         " cells (raise it with --max-cells)");
    }
}

Grid::Grid(std::int32_t width, std::int32_t height) {
    check_grid_size(width, height, kHardMaxCells);
    width_ = width;
    height_ = height;
    blocked_.assign(static_cast<std::size_t>(size()), 0);
}

Grid::Grid(std::int32_t width, std::int32_t height, std::vector<std::uint8_t> cells) {
    check_grid_size(width, height, kHardMaxCells);
    width_ = width;
    height_ = height;
    if (static_cast<std::int64_t>(cells.size()) != size())
        throw std::invalid_argument("Grid: " + std::to_string(cells.size()) + " cells for a " +
                                    std::to_string(width) + "x" + std::to_string(height) + " grid");
    for (auto& c : cells) c = c != 0 ? 1 : 0;
    blocked_ = std::move(cells);
}

std::int64_t Grid::blocked_count() const {
    // Cells are 0 or 1: summed in chunks whose 32-bit sums vectorise (a 64-bit count per cell
    // does not), a few hundred microseconds less on a large map.
    constexpr std::size_t kChunk = std::size_t{1} << 16;
    std::int64_t total = 0;
    const std::uint8_t* p = blocked_.data();
    for (std::size_t left = blocked_.size(); left > 0;) {
        const std::size_t n = std::min(left, kChunk);
        std::uint32_t sum = 0;
        for (std::size_t i = 0; i < n; ++i) sum += p[i];
        total += sum;
        p += n;
        left -= n;
    }
    return total;
}

}  // namespace saco
