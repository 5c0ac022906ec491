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

std::string_view to_string(CornerRule rule) {
    switch (rule) {
        case CornerRule::NoCornerCutting:
            return "no-corner-cutting";
        case CornerRule::AllowIfOneSideFree:
            return "allow-if-one-side-free";
        case CornerRule::Allow:
            return "allow";
    }
    return "?";
}

CornerRule parse_corner_rule(std::string_view text) {
    for (auto rule :
         {CornerRule::NoCornerCutting, CornerRule::AllowIfOneSideFree, CornerRule::Allow}) {
        if (text == to_string(rule)) return rule;
    }
    throw ConfigError("unknown corner rule '" + std::string(text) +
                      "' (valid: no-corner-cutting, allow-if-one-side-free, allow)");
}

}  // namespace saco
