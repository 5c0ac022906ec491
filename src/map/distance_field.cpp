#include "saco/map/distance_field.hpp"

#include <cmath>
#include <memory>

#include "lower_envelope.hpp"
#include "saco/core/error.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco {

DistanceField::DistanceField(const Grid& grid, const StopCondition* stop)
    : width_(grid.width()), height_(grid.height()) {
    const int w = width_;
    const int h = height_;
    has_obstacles_ = grid.blocked_count() > 0;
    if (!has_obstacles_) return;  // every distance absent: no table
    WorkPoll poll(stop);
    const auto give_up = [this] { *this = DistanceField(); };
    constexpr double kInf = detail::LowerEnvelope::kInf;
    detail::LowerEnvelope env;
    std::vector<double> f;
    // Both tables are written whole below, in order (col is column-major), so their pages are
    // first touched a line at a time between polls, not in one unpolled fill.
    const std::unique_ptr<double[]> col(new double[static_cast<std::size_t>(grid.size())]);
    sq_.reserve(static_cast<std::size_t>(grid.size()));
    // Columns first, then rows. A grid with an obstacle has a finite value in every row after
    // the column pass, so every squared distance below is finite.
    f.resize(static_cast<std::size_t>(h));
    for (int x = 0; x < w; ++x) {
        if (poll(h)) {
            give_up();
            return;
        }
        for (int y = 0; y < h; ++y) f[y] = grid.is_blocked({x, y}) ? 0.0 : kInf;
        env.build(f);
        detail::LowerEnvelope::Cursor c(env);
        for (int y = 0; y < h; ++y)
            col[static_cast<std::size_t>(x) * h + y] = env.empty() ? kInf : c.at(y);
    }
    f.resize(static_cast<std::size_t>(w));
    for (int y = 0; y < h; ++y) {
        if (poll(w)) {
            give_up();
            return;
        }
        for (int x = 0; x < w; ++x) f[x] = col[static_cast<std::size_t>(x) * h + y];
        env.build(f);
        SACO_ASSERT(!env.empty());
        detail::LowerEnvelope::Cursor c(env);
        for (int x = 0; x < w; ++x) sq_.push_back(static_cast<long long>(c.at(x)));
    }
}

long long DistanceField::squared_at(Cell c) const {
    if (!has_obstacles_ || c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return -1;
    return sq_[static_cast<std::size_t>(c.y) * width_ + c.x];
}

std::optional<double> DistanceField::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
