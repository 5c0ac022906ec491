#pragma once
// Internal: the open-list entry of the grid searches (A* family, jump point search) and its
// total order, so that every search pops in an order that depends on nothing but the problem.

#include <bit>
#include <cstdint>

namespace saco::detail {

// 16 bytes, so queue moves stay cheap. g is only a tie-break here (as float bits); the exact g
// lives in the workspace.
struct OpenEntry {
    double f;
    std::uint64_t tie;  // (~bits of float g) << 32 | node: higher g, then lower index, pops first

    OpenEntry() = default;
    OpenEntry(double f_, double g, std::int32_t node)
        : f(f_),
          tie(std::uint64_t{~std::bit_cast<std::uint32_t>(static_cast<float>(g))} << 32 |
              static_cast<std::uint32_t>(node)) {}
    std::int32_t node() const { return static_cast<std::int32_t>(tie & 0xffffffffu); }
};

// Min-queue order: lower f, then higher g (= lower h: deeper nodes first), then lower index: a
// total order, so the expansion order never depends on the queue's internals. f and g are >= 0,
// so their IEEE bits order like their values and one wide unsigned comparison does it all.
struct Later {
    bool operator()(const OpenEntry& a, const OpenEntry& b) const {
#ifdef __SIZEOF_INT128__
        __extension__ typedef unsigned __int128 U;
        return (U{std::bit_cast<std::uint64_t>(a.f)} << 64 | a.tie) >
               (U{std::bit_cast<std::uint64_t>(b.f)} << 64 | b.tie);
#else
        if (a.f != b.f) return a.f > b.f;
        return a.tie > b.tie;
#endif
    }
};

}  // namespace saco::detail
