#include "saco/core/motion.hpp"

#include <string>

#include "saco/core/error.hpp"

namespace saco {

int direction_between(Cell a, Cell b) {
    const int dx = b.x - a.x;
    const int dy = b.y - a.y;
    for (int d = 0; d < kNumDirections; ++d) {
        if (kDx[d] == dx && kDy[d] == dy) return d;
    }
    return -1;
}

std::string_view to_string(CornerRule rule) { return enum_name(kCornerRuleNames, rule); }

CornerRule parse_corner_rule(std::string_view text) {
    return parse_enum_name(kCornerRuleNames, text, "corner rule");
}

}  // namespace saco
