#pragma once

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
class Grid {
  public:
    Grid() = default;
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
    bool is_free(Cell c) const { return in_bounds(c) && blocked_[index(c)] == 0; }
    /// True outside the map.
    bool is_blocked(Cell c) const { return !is_free(c); }
    void set_blocked(Cell c, bool blocked = true) {
        blocked_[index(c)] = blocked ? 1 : 0;
        revision_ = detail::next_revision();
    }

    CellIndex index(Cell c) const { return c.y * width_ + c.x; }
    Cell cell(CellIndex i) const { return {i % width_, i / width_}; }

    /// One byte per cell, row-major, 1 = blocked.
    const std::vector<std::uint8_t>& data() const { return blocked_; }
    std::int64_t blocked_count() const;
    /// Names the cells' contents: two grids with the same non-zero revision have the same
    /// cells (a copy keeps its source's; every constructor and set_blocked give a new one). A
    /// per-map cache compares it instead of every cell on each query.
    std::uint64_t revision() const { return revision_; }

    friend bool operator==(const Grid& a, const Grid& b) {
        return a.width_ == b.width_ && a.height_ == b.height_ && a.blocked_ == b.blocked_;
    }

  private:
    std::int32_t width_ = 0;
    std::int32_t height_ = 0;
    std::vector<std::uint8_t> blocked_;
    std::uint64_t revision_ = 0;
};

}  // namespace saco
