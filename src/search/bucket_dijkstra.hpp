#pragma once
// Internal: exact single-source shortest-path lengths on a grid graph whose moves cost 1
// (straight) or sqrt 2 (diagonal), by Dial's bucket queue with buckets of width 1.
//
// Why buckets of width 1 are exact: every move costs at least 1, so a cell whose label lies in
// [k, k + 1) cannot lower the label of another cell of the same bucket. When bucket k is reached,
// every bucket below it is done, so its labels are final, in any order. A move from bucket k
// lands in bucket k + 1 or k + 2: three buckets in a ring are enough. Each cell is settled once;
// the work is linear in the cells and moves visited, with no heap.

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

#include "saco/core/stop_condition.hpp"

namespace saco::detail {

template <class T>
class BucketDijkstra {
  public:
    static constexpr T kInf = std::numeric_limits<T>::infinity();

    /// Fills dist (size n) with the shortest-path length from `source` to every cell, +inf where
    /// unreachable or beyond `radius`. `moves(u)` is the 8-bit move mask of cell u (bit d = the
    /// move in direction d is legal), `off[d]` the index offset of direction d, `diagonal(d)`
    /// whether it costs sqrt 2. The graph must be symmetric for "to" and "from" to agree.
    /// When `target` >= 0, the search stops `slack` x dist(target) beyond the target's label
    /// (radius = (1 + slack) dist(target)), so a corridor of near-optimal cells is complete.
    /// Returns the number of cells settled.
    /// `keep(v, label)` may refuse a label: the cell is then not reached through that move. With
    /// keep(v, g) = g + h(v) <= L for a lower bound h of the distance from v to some cell, the
    /// search reaches exactly the cells that can lie on a path of length <= L through it, each
    /// with its exact label (every cell of a shortest path to such a cell passes the test too).
    /// With a poll set (set_poll), the fill and every settled cell count as work; once it fires
    /// the run returns at once with dist incomplete.
    template <class Moves, class Keep = bool (*)(std::int32_t, T)>
    std::int64_t run(std::vector<T>& dist, std::size_t n, std::int32_t source, Moves&& moves,
                     const std::array<std::int32_t, 8>& off, double radius = kRadiusNone,
                     std::int32_t target = -1, double slack = 0.0, Keep keep = &keep_all) {
        for (auto& b : bucket_) b.clear();
        WorkPoll no_poll(nullptr);
        WorkPoll& poll = poll_ != nullptr ? *poll_ : no_poll;
        if (!assign_polled(dist, n, kInf, poll)) return 0;
        dist[static_cast<std::size_t>(source)] = T(0);
        bucket_[0].push_back(source);
        std::int64_t settled = 0;
        std::int64_t pending = 1;
        std::int64_t k = 0;
        constexpr T kStep[2] = {T(1), T(1.41421356237309504880)};
        for (; pending > 0; ++k) {
            if (static_cast<double>(k) > radius) break;
            std::vector<std::int32_t>& now = bucket_[static_cast<std::size_t>(k % 3)];
            std::vector<std::int32_t>& next = bucket_[static_cast<std::size_t>((k + 1) % 3)];
            std::vector<std::int32_t>& after = bucket_[static_cast<std::size_t>((k + 2) % 3)];
            const T split = static_cast<T>(k + 2);  // labels below go to bucket k + 1
            pending -= static_cast<std::int64_t>(now.size());
            // Moves from bucket k land in k + 1 or k + 2, never in `now`: it does not grow here.
            for (const std::int32_t u : now) {
                const auto su = static_cast<std::size_t>(u);
                const T du = dist[su];
                // An entry whose cell has since got a lower label is stale (that label's bucket
                // came first). Two entries in the same bucket relax twice: harmless.
                if (static_cast<std::int64_t>(du) != k) continue;
                if (poll(kSettleWork)) {
                    for (auto& b : bucket_) b.clear();
                    return settled;
                }
                ++settled;
                if (u == target) radius = std::min(radius, static_cast<double>(du) * (1.0 + slack));
                for (unsigned m = moves(u); m != 0; m &= m - 1) {
                    const int d = std::countr_zero(m);
                    const auto v = static_cast<std::size_t>(u + off[static_cast<std::size_t>(d)]);
                    const T dv = du + kStep[d & 1];
                    if (dv < dist[v] && keep(static_cast<std::int32_t>(v), dv)) {
                        dist[v] = dv;
                        (dv < split ? next : after).push_back(static_cast<std::int32_t>(v));
                        ++pending;
                    }
                }
            }
            now.clear();
        }
        // Cells left in the buckets past the radius were never settled: their labels are upper
        // bounds, not distances. (Stale entries of settled cells have labels below k; a cell
        // listed twice is already +inf the second time, hence the comparison in T.)
        const T first_unsettled = static_cast<T>(k);
        for (auto& b : bucket_) {
            for (const std::int32_t u : b) {
                T& du = dist[static_cast<std::size_t>(u)];
                if (du >= first_unsettled) du = kInf;
            }
            b.clear();
        }
        return settled;
    }

    /// Bytes of working memory per cell besides `dist` (bucket entries, at most about one per
    /// cell alive at a time).
    static constexpr double kBytesPerCell = 4.0;
    static constexpr double kRadiusNone = std::numeric_limits<double>::max();

    /// Polled by the runs that follow (null: none); the poll must outlive them.
    void set_poll(WorkPoll* poll) { poll_ = poll; }

  private:
    // A settled cell (its moves, their relaxations) costs about as much as filling 8 cells.
    static constexpr std::int64_t kSettleWork = 8;
    static bool keep_all(std::int32_t, T) { return true; }
    std::array<std::vector<std::int32_t>, 3> bucket_;
    WorkPoll* poll_ = nullptr;
};

}  // namespace saco::detail
