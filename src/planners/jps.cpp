#include "saco/planners/jps.hpp"

#include <algorithm>
#include <cmath>

#include "jps_plus.hpp"
#include "saco/planners/astar.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "search/lazy_array.hpp"
#include "search/open_entry.hpp"
#include "search/padded_grid.hpp"
#include "search_poll.hpp"

namespace saco {

namespace {

// Jump points between stop-condition polls: each one costs a few jumps, several A* expansions.
constexpr std::uint32_t kPollEvery = 256;
constexpr int kNone = 8;  // the start has no direction of arrival

using detail::Later;
using detail::OpenEntry;

}  // namespace

namespace {

// The free cells of every row and every column of the padded grid as bits, 64 cells a word, so
// that a straight jump tests 64 cells at once: bit x of row y (and bit y of column x) is
// free(x, y). Words past the end are 0 (blocked), like the border.
struct BitLines {
    std::int32_t pitch = 0, rows_n = 0, row_words = 0, col_words = 0;
    std::vector<std::uint64_t> rows, cols;

    /// False when `poll` fired (the lines are then incomplete).
    bool build(const detail::PaddedGrid& pg, WorkPoll& poll) {
        pitch = pg.pitch();
        rows_n = pg.size() / pitch;
        row_words = (pitch + 63) / 64 + 1;  // + 1: a zero word beyond, read by the scans
        col_words = (rows_n + 63) / 64 + 1;
        rows.assign(static_cast<std::size_t>(rows_n) * row_words, 0);
        cols.assign(static_cast<std::size_t>(pitch) * col_words, 0);
        for (std::int32_t y = 0; y < rows_n; ++y) {
            if (poll(pitch)) return false;
            for (std::int32_t x = 0; x < pitch; ++x) {
                if (!pg.free(y * pitch + x)) continue;
                rows[static_cast<std::size_t>(y) * row_words + x / 64] |= std::uint64_t{1}
                                                                          << (x % 64);
                cols[static_cast<std::size_t>(x) * col_words + y / 64] |= std::uint64_t{1}
                                                                          << (y % 64);
            }
        }
        return true;
    }
    const std::uint64_t* row(std::int32_t y) const {
        return rows.data() + static_cast<std::size_t>(y) * row_words;
    }
    const std::uint64_t* col(std::int32_t x) const {
        return cols.data() + static_cast<std::size_t>(x) * col_words;
    }
};

}  // namespace

struct JumpPointSearch::Workspace {
    detail::PaddedGrid grid;
    BitLines lines;
    std::uint64_t lines_version = ~std::uint64_t{0};
    // Read only where stamp says this search wrote them: a query touches what it explores.
    detail::LazyArray<double> g;
    detail::LazyArray<std::int32_t> parent;
    detail::LazyArray<std::uint8_t> arrival;  // direction a node was reached by (kNone: start)
    detail::LazyArray<std::uint32_t> stamp;   // 2*gen: seen this search; 2*gen+1: closed
    std::vector<OpenEntry> open;              // a binary heap under Later
    std::uint32_t gen = 0;

    /// False when `poll` fired during the set-up.
    bool prepare(const Grid& map, const MotionModel& motion, WorkPoll& poll) {
        if (!grid.assign_cached(map, motion, &poll)) return false;
        if (lines_version != grid.version()) {
            lines_version = ~std::uint64_t{0};
            if (!lines.build(grid, poll)) return false;
            lines_version = grid.version();
        }
        const auto n = static_cast<std::size_t>(grid.size());
        if (stamp.size() != n || gen >= 0x7ffffff0u) {
            g.reset_raw(n, true);
            parent.reset_raw(n, true);
            arrival.reset_raw(n, true);
            stamp.reset_zero(n, true);
            gen = 0;
        }
        ++gen;
        open.clear();
        return true;
    }
};

namespace {

// One search. Straight directions are even (0 E, 2 S, 4 W, 6 N), diagonals odd, d + 1 is 45
// degrees clockwise (motion.hpp). `free` has a blocked border, so no step leaves the map.
class Jumper {
  public:
    Jumper(const detail::PaddedGrid& pg, const BitLines& lines, CornerRule rule, std::int32_t goal)
        : pg_(pg), lines_(lines), rule_(rule), goal_(goal), pitch_(pg.pitch()) {
        for (int d = 0; d < 8; ++d) off_[d] = pg.offset(d);
        goal_x_ = goal % pitch_;
        goal_y_ = goal / pitch_;
    }

    bool free(std::int32_t i) const { return pg_.free(i); }

    // The diagonal step from i in direction d (odd) under the corner rule.
    bool diagonal_ok(std::int32_t i, int d) const {
        if (!free(i + off_[d])) return false;
        return corner_allows(rule_, free(i + off_[(d + 7) & 7]), free(i + off_[(d + 1) & 7]));
    }
    bool step_ok(std::int32_t i, int d) const {
        return (d & 1) ? diagonal_ok(i, d) : free(i + off_[d]);
    }

    // Forced neighbours of `x`, reached by straight direction d from x - off[d]: the diagonals
    // (d +- 1) and, without corner cutting, the sides (d +- 2) that a shortest path reaching them
    // must take through x. Returned as a direction mask.
    unsigned forced_straight(std::int32_t x, int d) const {
        unsigned m = 0;
        const std::int32_t p = x - off_[d];
        for (const int side : {(d + 6) & 7, (d + 2) & 7}) {
            const int diag = side == ((d + 6) & 7) ? (d + 7) & 7 : (d + 1) & 7;
            if (rule_ == CornerRule::NoCornerCutting) {
                // p could not step diagonally onto x's side cell: its own side was blocked.
                if (free(x + off_[side]) && !free(p + off_[side])) {
                    m |= 1u << side;
                    if (diagonal_ok(x, diag)) m |= 1u << diag;
                }
            } else if (!free(x + off_[side]) && diagonal_ok(x, diag)) {
                m |= 1u << diag;  // the side cell is a corner: the diagonal past it is x's
            }
        }
        return m;
    }

    // Forced neighbours of x reached by diagonal d: when corners may be cut, a blocked cell
    // behind x on one component makes the diagonal turning round it x's. None without corner
    // cutting (both cells behind are free, or the step would not have been allowed).
    unsigned forced_diagonal(std::int32_t x, int d) const {
        if (rule_ == CornerRule::NoCornerCutting) return 0;
        unsigned m = 0;
        const int a = (d + 7) & 7, b = (d + 1) & 7;  // the components of d
        if (!free(x - off_[a]) && diagonal_ok(x, (d + 2) & 7)) m |= 1u << ((d + 2) & 7);
        if (!free(x - off_[b]) && diagonal_ok(x, (d + 6) & 7)) m |= 1u << ((d + 6) & 7);
        return m;
    }

    // The next jump point from x along straight d (x itself excluded), or -1: the first cell
    // of the line that is blocked (then -1), the goal, or has a forced neighbour, found 64
    // cells at a time on the row (E, W) or column (S, N) and its two side lines. The same test
    // as forced_straight, in bits (checked against the cell-by-cell form by the tests).
    std::int32_t jump_straight(std::int32_t x, int d) const {
        const std::int32_t cx = x % pitch_, cy = x / pitch_;
        const bool horizontal = d == 0 || d == 4;
        const int dir = (d == 0 || d == 2) ? 1 : -1;
        const std::int32_t line = horizontal ? cy : cx;
        const std::int32_t pos = horizontal ? cx : cy;
        const std::uint64_t* l = horizontal ? lines_.row(line) : lines_.col(line);
        const std::uint64_t* a = horizontal ? lines_.row(line - 1) : lines_.col(line - 1);
        const std::uint64_t* b = horizontal ? lines_.row(line + 1) : lines_.col(line + 1);
        const std::int32_t goal_pos =
            horizontal ? (goal_y_ == line ? goal_x_ : -1) : (goal_x_ == line ? goal_y_ : -1);
        const std::int32_t j = scan(l, a, b, pos, dir, goal_pos);
        if (j < 0) return -1;
        return horizontal ? line * pitch_ + j : j * pitch_ + line;
    }

    // Bits of word w of a line, shifted so that bit i holds position i - 1 (`behind` for a
    // forward scan) or i + 1.
    static std::uint64_t minus1(const std::uint64_t* v, std::int32_t w) {
        return v[w] << 1 | (w > 0 ? v[w - 1] >> 63 : 0);
    }
    static std::uint64_t plus1(const std::uint64_t* v, std::int32_t w) {
        return v[w] >> 1 | v[w + 1] << 63;  // the line has a zero word beyond its end
    }

    std::int32_t scan(const std::uint64_t* l, const std::uint64_t* a, const std::uint64_t* b,
                      std::int32_t pos, int dir, std::int32_t goal_pos) const {
        std::int32_t w = (pos + dir) >> 6;
        for (bool first = true;; w += dir, first = false) {
            const std::uint64_t lw = l[w], aw = a[w], bw = b[w];
            // Behind and ahead of each position along the direction of travel.
            const std::uint64_t a_behind = dir > 0 ? minus1(a, w) : plus1(a, w);
            const std::uint64_t b_behind = dir > 0 ? minus1(b, w) : plus1(b, w);
            std::uint64_t forced;
            if (rule_ == CornerRule::NoCornerCutting) {
                forced = (aw & ~a_behind) | (bw & ~b_behind);
            } else {
                const std::uint64_t a_ahead = dir > 0 ? plus1(a, w) : minus1(a, w);
                const std::uint64_t b_ahead = dir > 0 ? plus1(b, w) : minus1(b, w);
                const std::uint64_t l_ahead = rule_ == CornerRule::Allow
                                                  ? ~std::uint64_t{0}
                                                  : (dir > 0 ? plus1(l, w) : minus1(l, w));
                forced = ((~aw & a_ahead) | (~bw & b_ahead)) & l_ahead;
            }
            std::uint64_t stop = ~lw | forced;
            if (goal_pos >= 0 && (goal_pos >> 6) == w) stop |= std::uint64_t{1} << (goal_pos & 63);
            if (first) {  // only positions beyond pos (the first word may be the next one)
                const std::int32_t edge = pos + dir - w * 64;  // in [0, 63]
                stop &= dir > 0 ? ~std::uint64_t{0} << edge : ~std::uint64_t{0} >> (63 - edge);
            }
            if (stop == 0) continue;
            const int bit = dir > 0 ? std::countr_zero(stop) : 63 - std::countl_zero(stop);
            const std::int32_t j = w * 64 + bit;
            return ((lw >> bit) & 1u) ? j : -1;
        }
    }

    // The next jump point from x along diagonal d, or -1. A cell is one when a straight line
    // from it along either component reaches a jump point.
    std::int32_t jump_diagonal(std::int32_t x, int d) const {
        const int a = (d + 7) & 7, b = (d + 1) & 7;
        for (std::int32_t cur = x;;) {
            if (!diagonal_ok(cur, d)) return -1;
            cur += off_[d];
            if (cur == goal_ || forced_diagonal(cur, d) != 0) return cur;
            if (jump_straight(cur, a) >= 0 || jump_straight(cur, b) >= 0) return cur;
        }
    }

    std::int32_t jump(std::int32_t x, int d) const {
        return (d & 1) ? jump_diagonal(x, d) : jump_straight(x, d);
    }

    // The directions to search from x, reached by direction `from` (kNone at the start): the
    // natural ones and the forced ones.
    unsigned successors(std::int32_t x, int from) const {
        unsigned m = 0;
        if (from == kNone) {
            for (int d = 0; d < 8; ++d) {
                if (step_ok(x, d)) m |= 1u << d;
            }
            return m;
        }
        if (from & 1) {
            for (const int d : {(from + 7) & 7, from, (from + 1) & 7}) {
                if (step_ok(x, d)) m |= 1u << d;
            }
            return m | forced_diagonal(x, from);
        }
        if (free(x + off_[from])) m |= 1u << from;
        return m | forced_straight(x, from);
    }

    std::int32_t offset(int d) const { return off_[d]; }

  private:
    const detail::PaddedGrid& pg_;
    const BitLines& lines_;
    CornerRule rule_;
    std::int32_t goal_;
    std::int32_t pitch_;
    std::int32_t goal_x_ = 0, goal_y_ = 0;
    std::int32_t off_[8];
};

bool needs_fallback(const MotionModel& motion, const Constraints& constraints) {
    if (motion.connectivity == Connectivity::Four) return true;
    return constraints.max_turn_deg < 135.0 - 1e-9;  // Eq. 5: (cell, heading) states
}
bool needs_fallback(const Problem& problem) {
    return needs_fallback(problem.motion, problem.constraints);
}
// A warm map's jumps come from a table (jps_plus.hpp).
bool uses_table(const PlanContext& context, std::int64_t width, std::int64_t height) {
    return context.warm && detail::jump_table_fits(width, height);
}

}  // namespace

JumpPointSearch::JumpPointSearch() = default;
JumpPointSearch::~JumpPointSearch() = default;

double JumpPointSearch::memory_estimate(const PlanShape& shape, const PlanContext& context) const {
    if (needs_fallback(shape.motion, shape.constraints))
        return GridSearch("jps", Heuristic::Octile).memory_estimate(shape, context);
    // g, parent, stamp, arrival and the padded grid's cell and move bytes per padded cell; the
    // open list holds jump points, a small share of the cells (counted at one per 8 cells).
    const double padded =
        (static_cast<double>(shape.width) + 2.0) * (static_cast<double>(shape.height) + 2.0);
    const double table = uses_table(context, shape.width, shape.height)
                             ? detail::jump_table_bytes(shape.width, shape.height)
                             : 0.0;
    return padded * (sizeof(double) + 4 + 4 + 1 + 2 + sizeof(OpenEntry) / 8.0) + table;
}

void JumpPointSearch::check_limits(const Problem& problem, const PlanContext& context) const {
    if (needs_fallback(problem)) {
        GridSearch("jps", Heuristic::Octile).check_limits(problem, context);
        return;
    }
    check_memory("jps", memory_estimate(plan_shape(problem), context), context.limits);
}

PlanResult JumpPointSearch::plan(const Problem& problem, const PlanContext& context) {
    // Jumps assume every free cell costs the same.
    check_cost_support("jps", false, problem.cost_travel_multiplier);
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return result;
    if (needs_fallback(problem)) {
        if (!fallback_) fallback_ = std::make_unique<GridSearch>("jps", Heuristic::Octile);
        return fallback_->plan(problem, context);
    }
    if (uses_table(context, problem.grid.width(), problem.grid.height())) {
        if (!plus_) plus_ = std::make_unique<detail::JumpPlusSearch>();
        return plus_->plan(*this, problem, context);
    }
    WorkPoll poll(context.stop);
    Workspace* prepared = detail::prepare_workspace(*this, ws_, problem, context, poll);
    if (prepared == nullptr) return stopped_in_setup(result, context, t0);
    Workspace& ws = *prepared;
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    const detail::PaddedGrid& pg = ws.grid;
    const std::int32_t pitch = pg.pitch();
    const std::int32_t start = pg.index(problem.start);
    const std::int32_t goal = pg.index(problem.goal);
    const std::int32_t gx = problem.goal.x + 1, gy = problem.goal.y + 1;
    const auto h = [&](std::int32_t i) {
        const double ax = std::abs(i % pitch - gx), ay = std::abs(i / pitch - gy);
        return ax > ay ? ax + (kSqrt2 - 1.0) * ay : ay + (kSqrt2 - 1.0) * ax;
    };
    const Jumper jumper(pg, ws.lines, problem.motion.corner, goal);
    const std::uint32_t seen = 2 * ws.gen, closed = seen + 1;

    ws.g[start] = 0.0;
    ws.parent[start] = -1;
    ws.arrival[start] = kNone;
    ws.stamp[start] = seen;
    ws.open.push_back({h(start), 0.0, start});
    result.stats.generated = 1;
    bool found = false;
    detail::SearchPoll poll_stop(context.stop, kPollEvery);
    result.stop_reason = StopReason::Completed;
    while (!ws.open.empty()) {
        std::pop_heap(ws.open.begin(), ws.open.end(), Later{});
        const OpenEntry top = ws.open.back();
        ws.open.pop_back();
        const std::int32_t u = top.node();
        if (ws.stamp[u] == closed) continue;  // a stale entry
        ws.stamp[u] = closed;
        ++result.stats.expansions;
        if (u == goal) {
            found = true;
            break;
        }
        if (const auto why = poll_stop()) {
            result.stop_reason = *why;
            break;
        }
        const double gu = ws.g[u];
        for (unsigned m = jumper.successors(u, ws.arrival[u]); m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t v = jumper.jump(u, d);
            if (v < 0) continue;
            // The segment u -> v is a straight or diagonal line of k steps.
            const std::int32_t dx = std::abs(v % pitch - u % pitch);
            const std::int32_t dy = std::abs(v / pitch - u / pitch);
            const double gv = gu + static_cast<double>(std::max(dx, dy)) * step_length(d);
            const std::uint32_t sv = ws.stamp[v];
            if (sv == closed) continue;
            if (sv == seen && gv >= ws.g[v]) continue;
            ws.stamp[v] = seen;
            ws.g[v] = gv;
            ws.parent[v] = u;
            ws.arrival[v] = static_cast<std::uint8_t>(d);
            ws.open.push_back({gv + h(v), gv, v});
            std::push_heap(ws.open.begin(), ws.open.end(), Later{});
            ++result.stats.generated;
        }
    }

    if (found && ws.g[goal] > problem.constraints.max_length + 1e-9) {
        result.status = PlanStatus::NoPath;  // Eq. 4: the shortest path is over the range limit
    } else if (found) {
        result.status = PlanStatus::Solved;
        result.cost = ws.g[goal];
        // Jump points back to the start, each segment expanded to its cells.
        std::vector<Cell> path;
        for (std::int32_t v = goal; ws.parent[v] != -1; v = ws.parent[v]) {
            const std::int32_t step = jumper.offset(ws.arrival[v]);
            for (std::int32_t c = v; c != ws.parent[v]; c -= step) path.push_back(pg.cell(c));
        }
        path.push_back(problem.start);
        std::reverse(path.begin(), path.end());
        result.path = std::move(path);
    } else {
        result.status =
            result.stop_reason == StopReason::Completed ? PlanStatus::NoPath : PlanStatus::NotFound;
    }
    result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

}  // namespace saco
