#include "saco/map/local_clearance.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace saco {
namespace {

constexpr long long kNone = std::numeric_limits<long long>::max();

/// The largest d >= 0 with d * d <= v (v >= 0).
long long isqrt(long long v) {
    auto d = static_cast<long long>(std::sqrt(static_cast<double>(v)));
    while (d * d > v) --d;
    while ((d + 1) * (d + 1) <= v) ++d;
    return d;
}

/// Eight cells of a row as one word; the grid stores 0 or 1 a byte, so a non-zero word holds a
/// blocked cell and its lowest set bit is the first blocked cell in memory order.
std::uint64_t load8(const std::uint8_t* p) {
    std::uint64_t v;
    std::memcpy(&v, p, sizeof v);
    if constexpr (std::endian::native == std::endian::big) {
        std::uint64_t r = 0;
        for (int i = 0; i < 8; ++i) r |= std::uint64_t{p[i]} << (8 * i);
        v = r;
    }
    return v;
}

/// The smallest d >= 0 with d * d >= v.
long long isqrt_up(long long v) {
    if (v <= 0) return 0;
    const long long d = isqrt(v);
    return d * d == v ? d : d + 1;
}

/// The distance from column x to the nearest blocked cell of `row` (w cells) from `from` to
/// `limit` columns away, or kNone; the cells nearer than `from` are known to be free.
long long nearest_in_row(const std::uint8_t* row, long long w, long long x, long long from,
                         long long limit) {
    if (from > limit) return kNone;
    long long found = kNone;
    // Right of x (x included).
    const long long right_end = std::min(w - 1, x + limit);
    for (long long i = x + from; i <= right_end;) {
        if (right_end - i + 1 >= 8) {
            const std::uint64_t v = load8(row + i);
            if (v != 0) {
                found = i + std::countr_zero(v) / 8 - x;
                break;
            }
            i += 8;
        } else {
            if (row[i] != 0) {
                found = i - x;
                break;
            }
            ++i;
        }
    }
    if (found == 0) return 0;
    // Left of x, no further than the right side's find.
    const long long left_limit = found == kNone ? limit : found - 1;
    const long long left_end = std::max(0LL, x - left_limit);
    for (long long i = from == 0 ? x - 1 : x - from; i >= left_end;) {
        if (i - left_end + 1 >= 8) {
            const std::uint64_t v = load8(row + i - 7);
            if (v != 0) return x - (i - 7 + (63 - std::countl_zero(v)) / 8);
            i -= 8;
        } else {
            if (row[i] != 0) return x - i;
            --i;
        }
    }
    return found;
}

}  // namespace

bool LocalClearance::has_obstacles() const {
    if (!has_obstacles_) {
        const auto& d = grid_->data();
        has_obstacles_ = !d.empty() && std::memchr(d.data(), 1, d.size()) != nullptr;
    }
    return *has_obstacles_;
}

long long LocalClearance::search(Cell c, long long lower, long long upper) const {
    const long long w = grid_->width(), h = grid_->height();
    const std::uint8_t* cells = grid_->data().data();
    // The answer is at most `upper`: only squares below upper + 1 are looked for.
    long long best = upper == kNone ? kNone : upper + 1;
    for (long long dy = 0;; ++dy) {
        if (best != kNone && dy * dy >= best) break;
        bool row_in = false;
        for (int side = 0; side < (dy == 0 ? 1 : 2); ++side) {
            const long long r = side == 0 ? c.y - dy : c.y + dy;
            if (r < 0 || r >= h) continue;
            row_in = true;
            // Only a cell nearer than the best so far can change it: dx^2 < best - dy^2 (the
            // first row of this dy may have left no room for the second).
            if (best != kNone && best - dy * dy <= 0) continue;
            const long long limit = best == kNone ? w : isqrt(best - dy * dy - 1);
            // Cells nearer than `lower` are free: the row is read from that distance on.
            const long long from = isqrt_up(lower - dy * dy);
            const long long dx = nearest_in_row(cells + r * w, w, c.x, from, limit);
            if (dx != kNone) best = std::min(best, dx * dx + dy * dy);
        }
        if (!row_in) break;  // every row read
    }
    if (upper != kNone && best == upper + 1) return search(c, 0, kNone);  // not expected
    return best == kNone ? -1 : best;
}

long long LocalClearance::squared_at(Cell c) const {
    if (!grid_->in_bounds(c) || !has_obstacles()) return -1;
    const auto [it, added] = memo_.try_emplace(grid_->index(c), 0);
    if (added) {
        // Next to the cell asked before (a path's next sample), whose clearance d is known,
        // the distance is within d - s .. d + s, s the step (1 or sqrt 2): only that ring of
        // cells is read. Squares with 2 s d rounded outward keep both bounds safe.
        long long lower = 0, upper = kNone;
        const long long ddx = c.x - last_.x, ddy = c.y - last_.y;
        if (last_sq_ > 0 && ddx * ddx <= 1 && ddy * ddy <= 1) {
            const long long s2 = ddx * ddx + ddy * ddy;
            const long long twice = isqrt(4 * last_sq_ * s2) + 1;  // >= 2 s d
            lower = std::max(0LL, last_sq_ + s2 - twice);
            upper = last_sq_ + s2 + twice;
        }
        it->second = search(c, lower, upper);
    }
    last_ = c;
    last_sq_ = it->second;
    return it->second;
}

std::optional<double> LocalClearance::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
