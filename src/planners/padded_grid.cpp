#include "saco/planners/detail/padded_grid.hpp"

namespace saco::detail {

void PaddedGrid::assign(const Grid& grid) {
    const std::int32_t w = grid.width();
    const std::int32_t h = grid.height();
    pitch_ = w + 2;
    free_.assign(static_cast<std::size_t>(pitch_) * static_cast<std::size_t>(h + 2), 0);
    const auto& blocked = grid.data();
    for (std::int32_t y = 0; y < h; ++y) {
        const std::uint8_t* src = blocked.data() + static_cast<std::size_t>(y) * w;
        std::uint8_t* dst = free_.data() + static_cast<std::size_t>(y + 1) * pitch_ + 1;
        for (std::int32_t x = 0; x < w; ++x) dst[x] = static_cast<std::uint8_t>(src[x] == 0);
    }
    for (int d = 0; d < kNumDirections; ++d) offset_[d] = kDy[d] * pitch_ + kDx[d];
}

}  // namespace saco::detail
