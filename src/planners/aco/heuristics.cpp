#include "saco/planners/aco/heuristics.hpp"

#include <cmath>

namespace saco::aco {

double det_pow(double x, double e) {
    if (e == std::floor(e) && std::fabs(e) <= 64.0) {
        auto n = static_cast<long>(std::fabs(e));
        double result = 1.0;
        double base = x;
        while (n > 0) {
            if (n & 1) result *= base;
            base *= base;
            n >>= 1;
        }
        return e < 0 ? 1.0 / result : result;
    }
    return std::pow(x, e);
}

WalkShape walk_shape(std::span<const Cell> path) {
    WalkShape s;
    int prev = -1;
    for (std::size_t i = 1; i < path.size(); ++i) {
        const int d = direction_between(path[i - 1], path[i]);
        if (d < 0) continue;
        s.length += step_length(d);
        if (prev >= 0) s.turn_deg += 45.0 * turn_units(prev, d);
        prev = d;
    }
    return s;
}

}  // namespace saco::aco
