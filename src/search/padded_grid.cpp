#include "search/padded_grid.hpp"

#include <algorithm>

namespace saco::detail {

bool PaddedGrid::assign(const Grid& grid, WorkPoll* poll) {
    const std::int32_t w = grid.width();
    const std::int32_t h = grid.height();
    pitch_ = w + 2;
    ++version_;
    source_width_ = -1;  // the cache's source is no longer what the tables hold
    source_moves_ = false;
    const auto rows = static_cast<std::size_t>(h + 2);
    const auto pitch = static_cast<std::size_t>(pitch_);
    for (int d = 0; d < kNumDirections; ++d) offset_[d] = kDy[d] * pitch_ + kDx[d];
    WorkPoll none(nullptr);
    if (!assign_polled(free_, pitch * rows, std::uint8_t{0}, poll != nullptr ? *poll : none))
        return false;
    std::uint8_t* out = free_.data();
    const auto& blocked = grid.data();
    for (std::int32_t y = 0; y < h; ++y) {
        if (poll != nullptr && (*poll)(w)) return false;
        const std::uint8_t* src = blocked.data() + static_cast<std::size_t>(y) * w;
        std::uint8_t* dst = out + static_cast<std::size_t>(y + 1) * pitch;
        dst[0] = 0;
        dst[w + 1] = 0;
        for (std::int32_t x = 0; x < w; ++x) dst[x + 1] = static_cast<std::uint8_t>(src[x] == 0);
    }
    return true;
}

bool PaddedGrid::assign_cached(const Grid& grid, const MotionModel& motion, WorkPoll* poll) {
    if (source_moves_ && source_motion_ == motion && same_source(grid)) return true;
    if (!assign_cells_cached(grid, poll)) return false;
    source_moves_ = false;  // not cached until the masks are complete
    if (!compute_moves(motion, masks_, poll)) return false;
    source_motion_ = motion;
    source_moves_ = true;
    return true;
}

bool PaddedGrid::assign_cells_cached(const Grid& grid, WorkPoll* poll) {
    if (same_source(grid)) return true;
    source_width_ = -1;  // not cached until the copy is complete
    source_moves_ = false;
    if (!assign(grid, poll)) return false;
    source_width_ = grid.width();
    source_revision_ = grid.revision();
    return true;
}

bool PaddedGrid::same_source(const Grid& grid) {
    const std::int32_t w = grid.width();
    const std::int32_t h = grid.height();
    if (source_width_ != w || free_.size() != static_cast<std::size_t>(w + 2) * (h + 2))
        return false;
    if (grid.revision() != 0 && grid.revision() == source_revision_) return true;
    // Another grid with another revision: compared with the padded copy itself, which holds
    // every cell (a copy of the source's bytes kept for this cost a one-shot query a whole
    // map's allocation and copy). Still far less than a rebuild.
    const auto& blocked = grid.data();
    const auto pitch = static_cast<std::size_t>(pitch_);
    for (std::int32_t y = 0; y < h; ++y) {
        const std::uint8_t* src = blocked.data() + static_cast<std::size_t>(y) * w;
        const std::uint8_t* row = free_.data() + static_cast<std::size_t>(y + 1) * pitch + 1;
        unsigned differ = 0;
        for (std::int32_t x = 0; x < w; ++x) differ |= static_cast<unsigned>(src[x] == 0) ^ row[x];
        if (differ != 0) return false;
    }
    source_revision_ = grid.revision();
    return true;
}

namespace {

// One row of move masks; the rule is a template argument, so the loop is straight byte
// arithmetic the compiler vectorises (16 cells an SSE2 instruction).
template <bool kEight, CornerRule kRule>
void row_moves(const std::uint8_t* up, const std::uint8_t* c, const std::uint8_t* dn,
               std::uint8_t* o, std::size_t from, std::size_t to) {
    for (std::size_t x = from; x < to; ++x) {
        const unsigned e = c[x + 1], s = dn[x], w = c[x - 1], n = up[x];
        unsigned m = e | s << 2 | w << 4 | n << 6;
        if constexpr (kEight) {
            const unsigned se = dn[x + 1], sw = dn[x - 1], nw = up[x - 1], ne = up[x + 1];
            // Side conditions of the four diagonals.
            const unsigned a1 = corner_allows(kRule, e, s), a3 = corner_allows(kRule, s, w),
                           a5 = corner_allows(kRule, w, n), a7 = corner_allows(kRule, n, e);
            m |= (se & a1) << 1 | (sw & a3) << 3 | (nw & a5) << 5 | (ne & a7) << 7;
        }
        o[x] = static_cast<std::uint8_t>(m & (0u - c[x]));  // blocked cells have no moves
    }
}

template <bool kEight, CornerRule kRule>
bool all_moves(const std::vector<std::uint8_t>& f, std::size_t pitch, std::uint8_t* out,
               WorkPoll& poll) {
    const std::size_t rows = f.size() / pitch;
    for (std::size_t y = 1; y + 1 < rows; ++y) {
        if (poll(static_cast<std::int64_t>(pitch))) return false;
        const std::uint8_t* c = f.data() + y * pitch;
        row_moves<kEight, kRule>(c - pitch, c, c + pitch, out + y * pitch, 1, pitch - 1);
    }
    return true;
}

}  // namespace

// Directions: 0 E, 1 SE, 2 S, 3 SW, 4 W, 5 NW, 6 N, 7 NE (motion.hpp); y grows southwards.
bool PaddedGrid::compute_moves(const MotionModel& motion, std::vector<std::uint8_t>& out,
                               WorkPoll* poll) const {
    WorkPoll none(nullptr);
    WorkPoll& p = poll != nullptr ? *poll : none;
    if (!assign_polled(out, free_.size(), std::uint8_t{0}, p)) return false;
    const auto pitch = static_cast<std::size_t>(pitch_);
    if (motion.connectivity == Connectivity::Four)
        return all_moves<false, CornerRule::Allow>(free_, pitch, out.data(), p);
    switch (motion.corner) {
        case CornerRule::NoCornerCutting:
            return all_moves<true, CornerRule::NoCornerCutting>(free_, pitch, out.data(), p);
        case CornerRule::AllowIfOneSideFree:
            return all_moves<true, CornerRule::AllowIfOneSideFree>(free_, pitch, out.data(), p);
        case CornerRule::Allow:
            return all_moves<true, CornerRule::Allow>(free_, pitch, out.data(), p);
    }
    return true;
}

}  // namespace saco::detail
