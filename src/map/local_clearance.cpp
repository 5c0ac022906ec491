#include "saco/map/local_clearance.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace saco {
namespace {

constexpr long long kNone = std::numeric_limits<long long>::max();
/// A row's horizontal distance is capped here, beyond every real distance (width and height
/// are below 2^31 with width x height below 2^31): a capped square plus any dy^2 still fits,
/// and is larger than every real squared distance (below (width + height - 2)^2 < 2^62).
constexpr long long kCap = 1LL << 31;
constexpr std::int32_t kNoneLeft = std::numeric_limits<std::int32_t>::min();
constexpr std::int32_t kNoneRight = std::numeric_limits<std::int32_t>::max();

/// Eight cells of a row as one word, the first cell in the lowest byte; the grid stores 0 or 1
/// a byte, so a non-zero word holds a blocked cell.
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

/// The last blocked column <= from in `row`, or kNoneLeft.
std::int32_t last_blocked(const std::uint8_t* row, std::int64_t from) {
    std::int64_t i = from;
    for (; i >= 15; i -= 16) {
        const std::uint64_t hi = load8(row + i - 7), lo = load8(row + i - 15);
        if ((hi | lo) == 0) continue;
        if (hi != 0) return static_cast<std::int32_t>(i - 7 + (63 - std::countl_zero(hi)) / 8);
        return static_cast<std::int32_t>(i - 15 + (63 - std::countl_zero(lo)) / 8);
    }
    for (; i >= 0; --i)
        if (row[i] != 0) return static_cast<std::int32_t>(i);
    return kNoneLeft;
}

}  // namespace

bool LocalClearance::has_obstacles() const {
    if (!has_obstacles_) {
        const auto& d = grid_->data();
        has_obstacles_ = !d.empty() && std::memchr(d.data(), 1, d.size()) != nullptr;
    }
    return *has_obstacles_;
}

LocalClearance::Run LocalClearance::read_run(std::int64_t r, std::int64_t x) const {
    const std::int64_t w = grid_->width();
    const std::uint8_t* row = grid_->data().data() + r * w;
    if (row[x] != 0) return {static_cast<std::int32_t>(x), static_cast<std::int32_t>(x)};
    const void* right = std::memchr(row + x + 1, 1, static_cast<std::size_t>(w - x - 1));
    return {last_blocked(row, x - 1),
            right == nullptr
                ? kNoneRight
                : static_cast<std::int32_t>(static_cast<const std::uint8_t*>(right) - row)};
}

long long LocalClearance::search(Cell c) const {
    const std::int64_t h = grid_->height(), x = c.x, y = c.y;
    if (runs_.empty()) runs_.resize(static_cast<std::size_t>(h));
    // The blocked cell nearest the cell searched before bounds the answer, and is reached: only
    // rows nearer than it are read, and only a nearer cell replaces it.
    long long best = kNone;
    Cell found{};
    if (near_) {
        const long long dx = near_->x - x, dy = near_->y - y;
        best = dx * dx + dy * dy;
        found = *near_;
    }
    const auto read = [&](std::int64_t r, long long dy2) {
        Run& run = runs_[static_cast<std::size_t>(r)];
        if (!(run.lo <= x && x <= run.hi)) run = read_run(r, x);
        const long long left = x - run.lo, right = run.hi - x;
        const long long d = std::min({left, right, kCap});
        const long long v = d * d + dy2;
        if (v < best) {
            best = v;
            found = {left <= right ? run.lo : run.hi, static_cast<std::int32_t>(r)};
        }
    };
    for (std::int64_t dy = 0;; ++dy) {
        const long long dy2 = dy * dy;
        if (dy2 >= best || (y - dy < 0 && y + dy >= h)) break;
        if (y - dy >= 0) read(y - dy, dy2);
        if (dy > 0 && y + dy < h) read(y + dy, dy2);
    }
    if (best >= kCap * kCap) return -1;  // no blocked cell (has_obstacles says there is one)
    near_ = found;
    return best;
}

long long LocalClearance::squared_at(Cell c) const {
    if (!grid_->in_bounds(c) || !has_obstacles()) return -1;
    return search(c);
}

std::optional<double> LocalClearance::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
