#include "centre_walk.hpp"

namespace saco::detail {

bool centre_walk_is_free(const Grid& grid, Cell a, Cell b, const MotionModel& motion,
                         Cell* blocked) {
    const std::int64_t w = grid.width();
    const std::uint8_t* cells = grid.data().data();
    const std::uint8_t* at = cells + a.y * w + a.x;
    const auto stop_at = [&](const std::uint8_t* c) {
        if (blocked != nullptr) {
            const std::int64_t i = c - cells;
            *blocked = {static_cast<std::int32_t>(i % w), static_cast<std::int32_t>(i / w)};
        }
        return false;
    };
    if (*at != 0) return stop_at(at);
    const std::int64_t adx = std::abs(std::int64_t{b.x} - a.x),
                       ady = std::abs(std::int64_t{b.y} - a.y);
    const std::int64_t sx = b.x > a.x ? 1 : -1, sy = b.y > a.y ? 1 : -1, syw = sy * w;
    const CornerRule rule =
        motion.connectivity == Connectivity::Four ? CornerRule::NoCornerCutting : motion.corner;
    // e = (2i + 1) |dy| - (2j + 1) |dx| after i vertical and j horizontal lines: < 0, the next
    // vertical line comes first. Once every vertical line is crossed e > 0 (and once every
    // horizontal one e < 0), so the count of lines left is the only end test.
    std::int64_t e = ady - adx;
    for (std::int64_t left = adx + ady; left > 0;) {
        if (e < 0) {
            at += sx;
            e += 2 * ady;
            --left;
        } else if (e > 0) {
            at += syw;
            e -= 2 * adx;
            --left;
        } else {
            // Through a grid corner: the two cells beside it fall under the corner rule.
            if (!corner_allows(rule, at[sx] == 0, at[syw] == 0)) return false;
            at += sx + syw;
            e += 2 * (ady - adx);
            left -= 2;
        }
        if (*at != 0) return stop_at(at);
    }
    return true;
}

}  // namespace saco::detail
