#pragma once
// Internal: a copy of the grid with a one-cell blocked border, so neighbour lookups need no bounds
// checks, plus precomputed index offsets of the eight directions.

#include <array>
#include <cstdint>
#include <vector>

#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco::detail {

class PaddedGrid {
  public:
    /// `poll` (optional) is ticked a row at a time; false when it fired (the copy is then
    /// incomplete and must be assigned again before use).
    bool assign(const Grid& grid, WorkPoll* poll = nullptr);

    std::int32_t pitch() const { return pitch_; }
    std::int32_t size() const { return static_cast<std::int32_t>(free_.size()); }
    std::int32_t index(Cell c) const { return (c.y + 1) * pitch_ + (c.x + 1); }
    Cell cell(std::int32_t i) const { return {i % pitch_ - 1, i / pitch_ - 1}; }
    bool free(std::int32_t i) const { return free_[static_cast<std::size_t>(i)] != 0; }
    /// The padded cells, row by row: 1 free, 0 blocked (the border included).
    const std::uint8_t* cells() const { return free_.data(); }
    std::int32_t offset(int dir) const { return offset_[static_cast<std::size_t>(dir)]; }

    /// Bit d set when the step from padded index i in direction d is legal under `motion`.
    std::uint8_t moves(std::int32_t i, const MotionModel& motion) const {
        std::uint8_t mask = 0;
        for (int d = 0; d < kNumDirections; d += 2) {
            if (free(i + offset_[d])) mask |= static_cast<std::uint8_t>(1u << d);
        }
        if (motion.connectivity == Connectivity::Four) return mask;
        for (int d = 1; d < kNumDirections; d += 2) {
            if (!free(i + offset_[d])) continue;
            // Side cells of diagonal d are the straight directions d - 1 and d + 1.
            const bool a = (mask >> (d - 1)) & 1u;
            const bool b = (mask >> ((d + 1) & 7)) & 1u;
            bool ok = true;
            switch (motion.corner) {
                case CornerRule::NoCornerCutting:
                    ok = a && b;
                    break;
                case CornerRule::AllowIfOneSideFree:
                    ok = a || b;
                    break;
                case CornerRule::Allow:
                    ok = true;
                    break;
            }
            if (ok) mask |= static_cast<std::uint8_t>(1u << d);
        }
        return mask;
    }

    /// moves(i, motion) for every padded index i (0 for blocked cells), into out; branch-free
    /// over whole rows, several times faster than calling moves() per cell.
    /// False when `poll` fired (out is then incomplete).
    bool compute_moves(const MotionModel& motion, std::vector<std::uint8_t>& out,
                       WorkPoll* poll = nullptr) const;

    /// Makes this the padded copy of `grid` with the move masks of `motion` precomputed, reusing
    /// the previous tables when grid and motion are unchanged (repeated queries on one map).
    /// False when `poll` fired: the tables are then incomplete and not cached.
    bool assign_cached(const Grid& grid, const MotionModel& motion, WorkPoll* poll = nullptr);
    /// The padded copy of `grid` alone, without move masks (cached_moves() is then invalid),
    /// reused while the grid is unchanged: for a search that reads only free().
    bool assign_cells_cached(const Grid& grid, WorkPoll* poll = nullptr);
    /// Bumped whenever assign() or assign_cached() rebuilds the tables: a user of the grid keeps
    /// tables of its own derived from it while the version is unchanged.
    std::uint64_t version() const { return version_; }
    /// The precomputed moves() of padded index i (after assign_cached).
    std::uint8_t cached_moves(std::int32_t i) const { return masks_[static_cast<std::size_t>(i)]; }

  private:
    /// `grid` is the one the cached copy was made from (same revision, else same bytes).
    bool same_source(const Grid& grid);

    std::int32_t pitch_ = 0;
    std::uint64_t version_ = 0;
    std::vector<std::uint8_t> masks_;
    std::int32_t source_width_ = -1;
    std::uint64_t source_revision_ = 0;  // the source's Grid::revision (0: compare the bytes)
    MotionModel source_motion_{};
    bool source_moves_ = false;  // masks_ holds the moves of source_motion_
    std::array<std::int32_t, 8> offset_{};
    std::vector<std::uint8_t> free_;
};

}  // namespace saco::detail
