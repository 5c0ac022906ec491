#pragma once
// What the two jump point searches, cold (jps.cpp) and over the jump table (jps_plus.cpp),
// share: their per-cell records, their open list, and their end (the result's status, cost and
// path, each jump expanded back to its grid cells).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/planners/plan_result.hpp"
#include "search/lazy_array.hpp"
#include "search/open_entry.hpp"
#include "search/padded_grid.hpp"

namespace saco::detail {

/// One padded cell's search record, 16 bytes: a node's g, parent and state share a cache line,
/// and a query starts without clearing them (the state names the query that wrote it).
struct JumpNode {
    double g;
    std::int32_t parent;
    /// query << 5 | closed << 4 | the direction the node was reached by (8: the start). Fields
    /// other than mark are read only when mark names the current query.
    std::uint32_t mark;
};
static_assert(sizeof(JumpNode) == 16);

/// The records of a query's nodes and the query's number: mark >> 4 is open() or closed()
/// for a node this query has reached, anything else for one it has not.
class JumpNodes {
  public:
    /// Makes the records fit n padded cells and starts a new query. Records are cleared only
    /// when the size changes or the query numbers run out (every 2^27 queries).
    void begin(std::size_t n) {
        if (nodes_.size() != n || query_ >= kLastQuery) {
            nodes_.reset_zero(n, true);
            query_ = 0;
        }
        ++query_;
    }
    /// Makes the records fit n padded cells now, written once so that their pages are in
    /// (a warm map's preparation: its queries then do not fault them in).
    void allocate(std::size_t n) {
        if (nodes_.size() == n) return;
        nodes_.reset_zero(n, true);
        query_ = 0;
        std::memset(static_cast<void*>(nodes_.data()), 0, n * sizeof(JumpNode));
    }
    JumpNode* data() { return nodes_.data(); }
    /// The padded cells the records are for (0 before the first begin()).
    std::size_t size() const { return nodes_.size(); }
    const JumpNode& operator[](std::int32_t i) const { return nodes_[static_cast<std::size_t>(i)]; }
    std::uint32_t open() const { return query_ << 1; }
    std::uint32_t closed() const { return query_ << 1 | 1u; }

  private:
    static constexpr std::uint32_t kLastQuery = (1u << 27) - 1;
    LazyArray<JumpNode> nodes_;
    std::uint32_t query_ = 0;
};

/// Reaches the node of record `nv` from u by move d at cost gv: false when it is closed or
/// already open at no higher cost; else its record says so, open, and the caller pushes it.
inline bool reach(JumpNode& nv, double gv, std::int32_t u, int d, std::uint32_t open_mark,
                  std::uint32_t closed_mark) {
    const std::uint32_t sv = nv.mark >> 4;
    if (sv == closed_mark || (sv == open_mark && gv >= nv.g)) return false;
    nv = {gv, u, open_mark << 4 | static_cast<std::uint32_t>(d)};
    return true;
}

/// The open list: OpenEntry under Later's total order, so it pops what a binary heap would, in
/// the same order. Most entries a jump point search pushes are better than all it holds (the
/// successors on the line to the goal have the same f and a higher g), so those wait in a small
/// sorted front, popped from its end, with any other entry better than the heap's best; only the
/// rest go to the heap: every front entry is better than every heap entry. The storage is kept
/// from query to query.
class JumpOpenList {
  public:
    void clear() {
        front_n_ = 0;
        size_ = 0;
    }
    bool empty() const { return front_n_ == 0 && size_ == 0; }
    void push(const OpenEntry& e) {
        // Worse than the heap's best: into the heap.
        if (size_ > 0 && Later{}(e, heap_[0])) {
            heap_push(e);
            return;
        }
        if (front_n_ == kFront) {
            // The front's worst becomes the heap's best, which e may be worse than.
            spill();
            if (Later{}(e, heap_[0])) {
                heap_push(e);
                return;
            }
        }
        // Sorted from the worst (slot 1) to the best (popped first), above the sentinel in slot
        // 0 that no entry is worse than, which ends the walk.
        std::size_t j = ++front_n_;
        for (; Later{}(e, slots_[j - 1]); --j) slots_[j] = slots_[j - 1];
        slots_[j] = e;
    }
    OpenEntry pop() {
        if (front_n_ > 0) return slots_[front_n_--];
        OpenEntry* h = heap_.data();
        const OpenEntry top = h[0];
        const std::size_t n = --size_;
        if (n == 0) return top;
        // The hole moves to a leaf, then the last entry is sifted up from there (it is usually
        // a leaf's, so this compares less than sifting it down from the root).
        // Both children there: the better one taken without a branch (the comparison is a coin
        // toss the predictor loses); then a last single child.
        OpenEntry* hole = h;
        OpenEntry* c = h + 1;  // the hole's first child: h + 2 (hole - h) + 1
        const OpenEntry* const last = h + n;
        for (; c + 1 < last; c += (c - h) + 1) {
            c += Later{}(c[0], c[1]) ? 1 : 0;
            *hole = *c;
            hole = c;
        }
        if (c < last) {
            *hole = *c;
            hole = c;
        }
        sift_up(h, static_cast<std::size_t>(hole - h), h[n]);
        return top;
    }

  private:
    static constexpr std::size_t kFront = 32;

    // Out of line, so that push() stays small where it is inlined. The front's worst becomes
    // the heap's best.
    [[gnu::noinline]] void spill() {
        heap_push(slots_[1]);
        std::copy(slots_ + 2, slots_ + kFront + 1, slots_ + 1);
        --front_n_;
    }
    void heap_push(const OpenEntry& e) {
        if (size_ == heap_.size()) grow();
        sift_up(heap_.data(), size_++, e);
    }
    [[gnu::noinline]] void grow() { heap_.resize(std::max<std::size_t>(64, 2 * heap_.size())); }
    static void sift_up(OpenEntry* h, std::size_t i, const OpenEntry e) {
        while (i > 0) {
            const std::size_t p = (i - 1) / 2;
            if (!Later{}(h[p], e)) break;
            h[i] = h[p];
            i = p;
        }
        h[i] = e;
    }

    // An entry worse than any: every bit set. Later compares the bits, so it comes last; where
    // it compares doubles instead, its f is a NaN and no comparison with it is true.
    static OpenEntry worst() {
        OpenEntry w;
        w.f = std::bit_cast<double>(~std::uint64_t{0});
        w.tie = ~std::uint64_t{0};
        return w;
    }

    OpenEntry slots_[kFront + 1] = {worst()};  // the sentinel, then the front
    std::size_t front_n_ = 0;
    std::vector<OpenEntry> heap_;  // a binary heap of size_ entries
    std::size_t size_ = 0;
};

/// `goal_g` is the goal's g when `found`; parent(v) the jump point before v (-1 at the start);
/// `points` is scratch kept by the caller (its capacity reused from query to query).
template <class Parent>
void finish_jump_search(bool found, double goal_g, const Parent& parent, const PaddedGrid& pg,
                        std::int32_t goal, const Problem& problem, std::vector<Cell>& points,
                        PlanResult& result) {
    if (found && goal_g > problem.constraints.max_length + 1e-9) {
        result.status = PlanStatus::NoPath;  // Eq. 4: the shortest path is over the range limit
    } else if (found) {
        result.status = PlanStatus::Solved;
        result.cost = goal_g;
        // The jump points from the goal back to the start (one division each), and the cells
        // they span, so that the path is allocated once at its size and filled in order.
        points.clear();
        points.push_back(problem.goal);
        std::size_t cells = 1;
        for (std::int32_t v = parent(goal); v != -1; v = parent(v)) {
            const Cell c = parent(v) == -1 ? problem.start : pg.cell(v);
            const Cell& next = points.back();
            cells +=
                static_cast<std::size_t>(std::max(std::abs(next.x - c.x), std::abs(next.y - c.y)));
            points.push_back(c);
        }
        std::vector<Cell> path(cells);
        Cell* out = path.data();
        *out++ = points.back();
        for (std::size_t i = points.size() - 1; i > 0; --i) {
            // One straight or diagonal segment a -> b (a loop on its end cell: the segments are
            // short, and a counted loop is vectorised at a cost they do not repay).
            const Cell a = points[i], b = points[i - 1];
            const std::int32_t sx = (b.x > a.x) - (b.x < a.x), sy = (b.y > a.y) - (b.y < a.y);
            if constexpr (std::endian::native == std::endian::little && sizeof(Cell) == 8) {
                // A cell as one word, y above x: a step adds sy * 2^32 + sx, and no borrow
                // crosses the halves because every cell's x and y are >= 0.
                const auto word = [](Cell c) {
                    return std::uint64_t{static_cast<std::uint32_t>(c.y)} << 32 |
                           static_cast<std::uint32_t>(c.x);
                };
                const auto step =
                    static_cast<std::uint64_t>(std::int64_t{sy} * (std::int64_t{1} << 32) + sx);
                for (std::uint64_t c = word(a), end = word(b); c != end;) {
                    c += step;
                    *out++ = std::bit_cast<Cell>(c);
                }
            } else {
                for (Cell c = a; c != b;) {
                    c.x += sx;
                    c.y += sy;
                    *out++ = c;
                }
            }
        }
        result.path = std::move(path);
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
}

}  // namespace saco::detail
