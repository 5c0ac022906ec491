#include "saco/core/grid.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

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

std::uint64_t detail::take_revision_block() {
    static std::atomic<std::uint64_t> blocks{1};  // block 0 would hold revision 0
    return blocks.fetch_add(1, std::memory_order_relaxed) * kRevisionBlock;
}

Grid::Grid(std::int32_t width, std::int32_t height) {
    check_grid_size(width, height, kHardMaxCells);
    auto cells = std::make_unique<Cells>();
    cells->bytes.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
    width_ = width;
    height_ = height;
    hold(cells.release());
    revision_ = detail::next_revision();
}

Grid::Grid(std::int32_t width, std::int32_t height, std::vector<std::uint8_t> cells) {
    check_grid_size(width, height, kHardMaxCells);
    if (static_cast<std::int64_t>(cells.size()) != std::int64_t{width} * height)
        throw std::invalid_argument("Grid: " + std::to_string(cells.size()) + " cells for a " +
                                    std::to_string(width) + "x" + std::to_string(height) + " grid");
    for (auto& c : cells) c = c != 0 ? 1 : 0;
    auto owned = std::make_unique<Cells>();
    owned->bytes = std::move(cells);
    width_ = width;
    height_ = height;
    hold(owned.release());
    revision_ = detail::next_revision();
}

Grid::Grid(const Grid& other) noexcept
    : width_(other.width_), height_(other.height_), revision_(other.revision_) {
    if (other.cells_ != nullptr) other.cells_->holders.fetch_add(1, std::memory_order_relaxed);
    hold(other.cells_);
}

Grid::Grid(Grid&& other) noexcept
    : width_(other.width_), height_(other.height_), revision_(other.revision_) {
    hold(std::exchange(other.cells_, nullptr));
    other.bytes_ = nullptr;
}

Grid& Grid::operator=(const Grid& other) noexcept {
    if (this == &other) return *this;
    if (other.cells_ != nullptr) other.cells_->holders.fetch_add(1, std::memory_order_relaxed);
    release();
    width_ = other.width_;
    height_ = other.height_;
    revision_ = other.revision_;
    hold(other.cells_);
    return *this;
}

Grid& Grid::operator=(Grid&& other) noexcept {
    if (this == &other) return *this;
    release();
    width_ = other.width_;
    height_ = other.height_;
    revision_ = other.revision_;
    hold(std::exchange(other.cells_, nullptr));
    other.bytes_ = nullptr;
    return *this;
}

Grid::~Grid() { release(); }

void Grid::hold(Cells* cells) noexcept {
    cells_ = cells;
    bytes_ = cells != nullptr ? cells->bytes.data() : nullptr;
}

void Grid::release() noexcept {
    // acq_rel: the last holder deletes the cells after every other holder's last use.
    if (cells_ != nullptr && cells_->holders.fetch_sub(1, std::memory_order_acq_rel) == 1)
        delete cells_;
    cells_ = nullptr;
    bytes_ = nullptr;
}

void Grid::own_cells() {
    auto copy = std::make_unique<Cells>();
    copy->bytes = cells_->bytes;  // may throw std::bad_alloc: this grid is unchanged then
    release();
    hold(copy.release());
}

const std::vector<std::uint8_t>& Grid::no_cells() {
    static const std::vector<std::uint8_t> none;
    return none;
}

std::int64_t Grid::blocked_count() const {
    // Cells are 0 or 1: added 8 at a time as the byte lanes of a word, at most 255 words a batch
    // so that no lane overflows, the lanes summed after each batch (std::count spends several
    // instructions a cell).
    const std::uint8_t* p = bytes_;
    const std::size_t n = data().size();
    std::int64_t total = 0;
    std::size_t i = 0;
    while (n - i >= 8) {
        const std::size_t words = std::min<std::size_t>((n - i) / 8, 255);
        std::uint64_t lanes = 0;
        for (std::size_t k = 0; k < words; ++k) {
            std::uint64_t v = 0;
            std::memcpy(&v, p + i + 8 * k, 8);
            lanes += v;
        }
        i += 8 * words;
        const std::uint64_t pairs =
            (lanes & 0x00FF00FF00FF00FFULL) + ((lanes >> 8) & 0x00FF00FF00FF00FFULL);
        total += static_cast<std::int64_t>((pairs * 0x0001000100010001ULL) >> 48);
    }
    for (; i < n; ++i) total += p[i];
    return total;
}

}  // namespace saco
