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

/// The distance from column x to the nearest blocked cell of `row` (w cells) at most `limit`
/// columns away, or kNone.
long long nearest_in_row(const std::uint8_t* row, long long w, long long x, long long limit) {
    long long found = kNone;
    // Right of x (x included).
    const long long right_end = std::min(w - 1, x + limit);
    for (long long i = x; i <= right_end;) {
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
    for (long long i = x - 1; i >= left_end;) {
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

long long LocalClearance::search(Cell c) const {
    const long long w = grid_->width(), h = grid_->height();
    const std::uint8_t* cells = grid_->data().data();
    long long best = kNone;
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
            const long long dx = nearest_in_row(cells + r * w, w, c.x, limit);
            if (dx != kNone) best = std::min(best, dx * dx + dy * dy);
        }
        if (!row_in) break;  // every row read
    }
    return best == kNone ? -1 : best;
}

long long LocalClearance::squared_at(Cell c) const {
    if (!grid_->in_bounds(c) || !has_obstacles()) return -1;
    const auto [it, added] = memo_.try_emplace(grid_->index(c), 0);
    if (added) it->second = search(c);
    return it->second;
}

std::optional<double> LocalClearance::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
