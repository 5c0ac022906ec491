#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "saco/core/cell.hpp"

namespace saco {

/// Default cap on the number of cells of a map read from a file (checked before allocating).
inline constexpr std::int64_t kDefaultMaxCells = std::int64_t{1} << 26;  // 8192 x 8192
/// Hard cap: cell indices must fit in CellIndex.
inline constexpr std::int64_t kHardMaxCells = (std::int64_t{1} << 31) - 1;

/// Throws LimitError when a width x height map is empty, negative or above max_cells.
void check_grid_size(std::int64_t width, std::int64_t height,
                     std::int64_t max_cells = kDefaultMaxCells);

namespace detail {
/// The first of a block of kRevisionBlock fresh grid revisions (never 0), for one thread.
std::uint64_t take_revision_block();
inline constexpr std::uint64_t kRevisionBlock = std::uint64_t{1} << 20;
inline thread_local std::uint64_t revision_next = 0;
inline thread_local std::uint64_t revision_end = 0;
/// A revision no grid has had: a thread takes them from its own block, without an atomic.
inline std::uint64_t next_revision() {
    if (revision_next == revision_end) {
        revision_next = take_revision_block();
        revision_end = revision_next + kRevisionBlock;
    }
    return revision_next++;
}
}  // namespace detail

/// An occupancy grid: a copyable value type of width x height cells, each free or blocked.
/// Copies share their cells until one of them changes a cell (copy on write): a map's planning
/// grid without a margin is its original, not a second megabyte of the same bytes.
class Grid {
  public:
    Grid() = default;
    Grid(const Grid& other) noexcept;
    Grid(Grid&& other) noexcept;
    Grid& operator=(const Grid& other) noexcept;
    Grid& operator=(Grid&& other) noexcept;
    ~Grid();
    /// All cells free. Throws LimitError above kHardMaxCells or for non-positive sizes.
    Grid(std::int32_t width, std::int32_t height);
    /// The given cells (row-major, non-zero = blocked, stored as 1). Throws LimitError as above
    /// and std::invalid_argument when cells.size() is not width x height.
    Grid(std::int32_t width, std::int32_t height, std::vector<std::uint8_t> cells);

    std::int32_t width() const { return width_; }
    std::int32_t height() const { return height_; }
    std::int64_t size() const { return static_cast<std::int64_t>(width_) * height_; }

    bool in_bounds(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
    /// False outside the map.
    bool is_free(Cell c) const { return in_bounds(c) && bytes_[index(c)] == 0; }
    /// True outside the map.
    bool is_blocked(Cell c) const { return !is_free(c); }
    void set_blocked(Cell c, bool blocked = true) {
        // Acquire: the other holders' reads of shared cells happen before a write in place.
        if (cells_->holders.load(std::memory_order_acquire) != 1) own_cells();
        cells_->bytes[static_cast<std::size_t>(index(c))] = blocked ? 1 : 0;
        revision_ = detail::next_revision();
    }

    CellIndex index(Cell c) const { return c.y * width_ + c.x; }
    Cell cell(CellIndex i) const { return {i % width_, i / width_}; }

    /// One byte per cell, row-major, 1 = blocked.
    const std::vector<std::uint8_t>& data() const {
        return cells_ != nullptr ? cells_->bytes : no_cells();
    }
    std::int64_t blocked_count() const;
    /// Names the cells' contents: two grids with the same non-zero revision have the same
    /// cells (a copy keeps its source's; every constructor and set_blocked give a new one). A
    /// per-map cache compares it instead of every cell on each query.
    std::uint64_t revision() const { return revision_; }

    friend bool operator==(const Grid& a, const Grid& b) {
        return a.width_ == b.width_ && a.height_ == b.height_ &&
               (a.cells_ == b.cells_ || a.data() == b.data());
    }

  private:
    /// Cells shared by the grids that hold them.
    struct Cells {
        std::atomic<std::uint32_t> holders{1};
        std::vector<std::uint8_t> bytes;
    };
    static const std::vector<std::uint8_t>& no_cells();
    /// Gives this grid cells of its own (a copy of the shared ones) before it changes one.
    void own_cells();
    void hold(Cells* cells) noexcept;
    void release() noexcept;

    std::int32_t width_ = 0;
    std::int32_t height_ = 0;
    Cells* cells_ = nullptr;
    const std::uint8_t* bytes_ = nullptr;  // cells_->bytes.data(), for is_free's one load
    std::uint64_t revision_ = 0;
};

}  // namespace saco
