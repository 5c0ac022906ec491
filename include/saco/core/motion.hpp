#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "saco/core/enum_names.hpp"
#include "saco/core/grid.hpp"

namespace saco {

enum class Connectivity { Four = 4, Eight = 8 };

/// When a diagonal step between two cells is allowed, given the two cells that share a side
/// with both (Eq. 26's i' and i'').
enum class CornerRule {
    NoCornerCutting,     ///< both side cells free (MovingAI's rule and the paper's Eq. 26)
    AllowIfOneSideFree,  ///< at least one side cell free
    Allow,               ///< any diagonal between free cells
};

inline constexpr EnumNames<CornerRule, 3> kCornerRuleNames = {{
    {CornerRule::NoCornerCutting, "no-corner-cutting"},
    {CornerRule::AllowIfOneSideFree, "allow-if-one-side-free"},
    {CornerRule::Allow, "allow"},
}};

/// The corner rule itself: whether a diagonal step may pass between its two side cells, given
/// whether each is free. T is bool, or an unsigned 0/1 in the move-mask loops (padded_grid.cpp).
template <class T>
constexpr T corner_allows(CornerRule rule, T side_a, T side_b) {
    switch (rule) {
        case CornerRule::NoCornerCutting:
            return static_cast<T>(side_a & side_b);
        case CornerRule::AllowIfOneSideFree:
            return static_cast<T>(side_a | side_b);
        case CornerRule::Allow:
            return T{1};
    }
    return T{0};
}

/// The eight move directions. Even = straight, odd = diagonal; y grows southwards (down the file).
/// Direction d + 1 (mod 8) is 45 degrees clockwise on screen from d.
inline constexpr int kNumDirections = 8;
inline constexpr std::array<std::int32_t, 8> kDx = {1, 1, 0, -1, -1, -1, 0, 1};
inline constexpr std::array<std::int32_t, 8> kDy = {0, 1, 1, 1, 0, -1, -1, -1};
inline constexpr double kSqrt2 = 1.41421356237309504880;
inline constexpr double kPi = 3.14159265358979323846;

constexpr bool is_diagonal(int dir) { return (dir & 1) != 0; }
/// Length of one step in cells (Eq. 26: l or sqrt(2) l).
constexpr double step_length(int dir) { return is_diagonal(dir) ? kSqrt2 : 1.0; }
constexpr Cell step(Cell c, int dir) { return {c.x + kDx[dir], c.y + kDy[dir]}; }
/// Number of 45-degree units between two directions (0..4).
constexpr int turn_units(int from, int to) {
    const int k = (to - from + 8) & 7;
    return k <= 4 ? k : 8 - k;
}
/// The direction from a to an adjacent cell b, or -1 when they are not 8-neighbours.
int direction_between(Cell a, Cell b);

/// Move rules on a grid: connectivity and the corner rule.
struct MotionModel {
    Connectivity connectivity = Connectivity::Eight;
    CornerRule corner = CornerRule::NoCornerCutting;

    bool allows_direction(int dir) const {
        return connectivity == Connectivity::Eight || !is_diagonal(dir);
    }
    /// True when a step from a free cell `from` in direction `dir` is legal: the target is free
    /// and, for a diagonal, the corner rule holds.
    bool can_step(const Grid& grid, Cell from, int dir) const {
        if (!allows_direction(dir)) return false;
        const Cell to = step(from, dir);
        if (!grid.is_free(to)) return false;
        if (!is_diagonal(dir)) return true;
        return corner_allows(corner, grid.is_free({to.x, from.y}), grid.is_free({from.x, to.y}));
    }
    friend bool operator==(const MotionModel&, const MotionModel&) = default;
};

std::string_view to_string(CornerRule rule);
/// Parses "no-corner-cutting", "allow-if-one-side-free" or "allow"; throws ConfigError.
CornerRule parse_corner_rule(std::string_view text);

}  // namespace saco
