#include "saco/map/distance_field.hpp"

#include <cmath>

#include "lower_envelope.hpp"
#include "saco/core/error.hpp"

namespace saco {

DistanceField::DistanceField(const Grid& grid) : width_(grid.width()), height_(grid.height()) {
    const int w = width_;
    const int h = height_;
    has_obstacles_ = grid.blocked_count() > 0;
    sq_.assign(static_cast<std::size_t>(grid.size()), -1);
    if (!has_obstacles_) return;
    constexpr double kInf = detail::LowerEnvelope::kInf;
    detail::LowerEnvelope env;
    std::vector<double> f;
    std::vector<double> col(static_cast<std::size_t>(grid.size()));
    // Columns first, then rows. A grid with an obstacle has a finite value in every row after
    // the column pass, so every squared distance below is finite.
    f.resize(static_cast<std::size_t>(h));
    for (int x = 0; x < w; ++x) {
        for (int y = 0; y < h; ++y) f[y] = grid.is_blocked({x, y}) ? 0.0 : kInf;
        env.build(f);
        detail::LowerEnvelope::Cursor c(env);
        for (int y = 0; y < h; ++y)
            col[static_cast<std::size_t>(y) * w + x] = env.empty() ? kInf : c.at(y);
    }
    f.resize(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) f[x] = col[static_cast<std::size_t>(y) * w + x];
        env.build(f);
        SACO_ASSERT(!env.empty());
        detail::LowerEnvelope::Cursor c(env);
        for (int x = 0; x < w; ++x) {
            sq_[static_cast<std::size_t>(y) * w + x] = static_cast<long long>(c.at(x));
        }
    }
}

long long DistanceField::squared_at(Cell c) const {
    if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return -1;
    return sq_[static_cast<std::size_t>(c.y) * width_ + c.x];
}

std::optional<double> DistanceField::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
