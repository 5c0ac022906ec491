#include "saco/planners/detail/padded_grid.hpp"

#include <algorithm>

namespace saco::detail {

void PaddedGrid::assign(const Grid& grid) {
    const std::int32_t w = grid.width();
    const std::int32_t h = grid.height();
    pitch_ = w + 2;
    const auto rows = static_cast<std::size_t>(h + 2);
    const auto pitch = static_cast<std::size_t>(pitch_);
    free_.resize(pitch * rows);  // every byte is written below: no clearing pass
    std::uint8_t* out = free_.data();
    std::fill(out, out + pitch, std::uint8_t{0});
    std::fill(out + (rows - 1) * pitch, out + rows * pitch, std::uint8_t{0});
    const auto& blocked = grid.data();
    for (std::int32_t y = 0; y < h; ++y) {
        const std::uint8_t* src = blocked.data() + static_cast<std::size_t>(y) * w;
        std::uint8_t* dst = out + static_cast<std::size_t>(y + 1) * pitch;
        dst[0] = 0;
        dst[w + 1] = 0;
        for (std::int32_t x = 0; x < w; ++x) dst[x + 1] = static_cast<std::uint8_t>(src[x] == 0);
    }
    for (int d = 0; d < kNumDirections; ++d) offset_[d] = kDy[d] * pitch_ + kDx[d];
}

void PaddedGrid::assign_cached(const Grid& grid, const MotionModel& motion) {
    // A byte compare of the source costs far less than rebuilding the tables.
    if (source_width_ == grid.width() && source_motion_ == motion && source_ == grid.data()) return;
    assign(grid);
    masks_.resize(free_.size());
    for (std::int32_t i = 0; i < size(); ++i) {
        masks_[static_cast<std::size_t>(i)] = free(i) ? moves(i, motion) : std::uint8_t{0};
    }
    source_ = grid.data();
    source_width_ = grid.width();
    source_motion_ = motion;
}

}  // namespace saco::detail
