#include "saco/planners/jps.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "jps_plus.hpp"
#include "jump_path.hpp"
#include "saco/planners/astar.hpp"
#include "saco/planners/registry.hpp"
#include "saco/planners/turn_astar.hpp"
#include "search/lazy_array.hpp"
#include "search/open_entry.hpp"
#include "search/padded_grid.hpp"
#include "search_poll.hpp"
#include "sparse_jump_nodes.hpp"

namespace saco {

namespace {

// Jump points between stop-condition polls: each one costs a few jumps, several A* expansions.
constexpr std::uint32_t kPollEvery = 256;
constexpr int kNone = 8;  // the start has no direction of arrival

using detail::OpenEntry;

}  // namespace

namespace {

// The bits of n cells (1 free, 0 blocked) from their bytes, 8 at a time: the product moves the
// low bit of byte k to bit 56 + k and every other partial product out of the top byte.
void pack_bits(const std::uint8_t* cells, std::int32_t n, std::uint64_t* out) {
    const auto byte8 = [](std::uint64_t v) { return (v * 0x0102040810204080ull) >> 56; };
    std::int32_t k = 0;
#if defined(__SSE2__)
    // 16 cells an instruction: each byte's low bit shifted to its top bit, which movemask packs.
    for (; k + 16 <= n; k += 16) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cells + k));
        const auto bits = static_cast<unsigned>(_mm_movemask_epi8(_mm_slli_epi64(v, 7)));
        out[k >> 6] |= std::uint64_t{bits} << (k & 63);
    }
#endif
    for (; k + 8 <= n; k += 8) {
        std::uint64_t v = 0;
        if constexpr (std::endian::native == std::endian::little) {
            std::memcpy(&v, cells + k, 8);
        } else {
            for (int b = 0; b < 8; ++b) v |= std::uint64_t{cells[k + b]} << (8 * b);
        }
        out[k >> 6] |= byte8(v) << (k & 63);
    }
    for (; k < n; ++k) out[k >> 6] |= std::uint64_t{cells[k]} << (k & 63);
}

// Transposes a 64 x 64 bit block in place (bit c of a[r] becomes bit r of a[c]): the
// off-diagonal halves swap, then the quarters inside each half, down to single bits.
void transpose64(std::uint64_t* a) {
    std::uint64_t m = 0x00000000ffffffffull;
    for (int j = 32; j != 0; j >>= 1, m ^= m << j) {
        for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
            const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
            a[k] ^= t << j;
            a[k | j] ^= t;
        }
    }
}

// The free cells of every row and every column of the padded grid as bits, 64 cells a word, so
// that a straight jump tests 64 cells at once: bit x of row y (and bit y of column x) is
// free(x, y). Words past the end are 0 (blocked), like the border. The rows are packed from the
// cell bytes and the columns transposed from the rows 64 x 64 bits at a time, with no branch
// per cell: on a cold map of 1.4 M cells this is a small part of a query.
struct BitLines {
    std::int32_t pitch = 0, rows_n = 0, row_words = 0, col_words = 0;
    std::vector<std::uint64_t> rows, cols;

    /// False when `poll` fired (the lines are then incomplete).
    bool build(const detail::PaddedGrid& pg, WorkPoll& poll) {
        pitch = pg.pitch();
        rows_n = pg.size() / pitch;
        // + 2: a zero word before and after each line, read by the scans' shifts.
        row_words = (pitch + 63) / 64 + 2;
        col_words = (rows_n + 63) / 64 + 2;
        rows.assign(static_cast<std::size_t>(rows_n) * row_words, 0);
        cols.assign(static_cast<std::size_t>(pitch) * col_words, 0);
        for (std::int32_t y = 0; y < rows_n; ++y) {
            if (poll(pitch)) return false;
            pack_bits(pg.cells() + static_cast<std::size_t>(y) * pitch, pitch, row_mut(y));
        }
        std::uint64_t block[64];
        for (std::int32_t wy = 0; wy * 64 < rows_n; ++wy) {
            if (poll(std::int64_t{64} * pitch)) return false;
            const std::int32_t r_n = std::min(64, rows_n - wy * 64);
            for (std::int32_t wx = 0; wx * 64 < pitch; ++wx) {
                for (std::int32_t r = 0; r < 64; ++r) block[r] = r < r_n ? row(wy * 64 + r)[wx] : 0;
                transpose64(block);
                const std::int32_t c_n = std::min(64, pitch - wx * 64);
                for (std::int32_t c = 0; c < c_n; ++c) col_mut(wx * 64 + c)[wy] = block[c];
            }
        }
        return true;
    }
    const std::uint64_t* row(std::int32_t y) const {
        return rows.data() + static_cast<std::size_t>(y) * row_words + 1;
    }
    const std::uint64_t* col(std::int32_t x) const {
        return cols.data() + static_cast<std::size_t>(x) * col_words + 1;
    }
    std::uint64_t* row_mut(std::int32_t y) {
        return rows.data() + static_cast<std::size_t>(y) * row_words + 1;
    }
    std::uint64_t* col_mut(std::int32_t x) {
        return cols.data() + static_cast<std::size_t>(x) * col_words + 1;
    }
};

}  // namespace

struct JumpPointSearch::Workspace {
    detail::PaddedGrid grid;
    BitLines lines;
    std::uint64_t lines_version = ~std::uint64_t{0};
    // Read only where their mark names this query: a query touches what it explores.
    detail::JumpNodes nodes;
    // A large map's records in a table of 2 MiB instead (while they fit).
    detail::SparseJumpNodes sparse;
    bool sparse_records = false;
    detail::JumpOpenList open;
    std::vector<Cell> points;  // the path's jump points (finish_jump_search)

    /// False when `poll` fired during the set-up.
    bool prepare(const Grid& map, const MotionModel& /*motion*/, WorkPoll& poll) {
        if (!grid.assign_cells_cached(map, &poll)) return false;
        if (lines_version != grid.version()) {
            lines_version = ~std::uint64_t{0};
            if (!lines.build(grid, poll)) return false;
            lines_version = grid.version();
        }
        // Per-cell records once a query on this map has outgrown the table: their pages are
        // in place, and the next queries may well outgrow it too.
        const auto cells = static_cast<std::size_t>(grid.size());
        sparse_records = cells >= detail::SparseJumpNodes::kFromCells && nodes.size() != cells;
        if (sparse_records) {
            sparse.begin();
        } else {
            nodes.begin(cells);
        }
        open.clear();
        return true;
    }
};

namespace {

// One search under corner rule kRule (a template argument: the scans' word formulas are fixed
// per rule). Straight directions are even (0 E, 2 S, 4 W, 6 N), diagonals odd, d + 1 is 45
// degrees clockwise (motion.hpp). `free` has a blocked border, so no step leaves the map.
template <CornerRule kRule>
class Jumper {
  public:
    Jumper(const detail::PaddedGrid& pg, const BitLines& lines, std::int32_t goal)
        : pg_(pg), lines_(lines), goal_(goal), pitch_(pg.pitch()) {
        for (int d = 0; d < 8; ++d) off_[d] = pg.offset(d);
        goal_x_ = goal % pitch_;
        goal_y_ = goal / pitch_;
    }

    bool free(std::int32_t i) const { return pg_.free(i); }

    // The diagonal step from i in direction d (odd) under the corner rule.
    bool diagonal_ok(std::int32_t i, int d) const {
        if (!free(i + off_[d])) return false;
        if constexpr (kRule == CornerRule::Allow) return true;
        return corner_allows(kRule, free(i + off_[(d + 7) & 7]), free(i + off_[(d + 1) & 7]));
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
            if constexpr (kRule == CornerRule::NoCornerCutting) {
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
        if constexpr (kRule == CornerRule::NoCornerCutting) {
            (void)x;
            (void)d;
            return 0;
        } else {
            unsigned m = 0;
            const int a = (d + 7) & 7, b = (d + 1) & 7;  // the components of d
            if (!free(x - off_[a]) && diagonal_ok(x, (d + 2) & 7)) m |= 1u << ((d + 2) & 7);
            if (!free(x - off_[b]) && diagonal_ok(x, (d + 6) & 7)) m |= 1u << ((d + 6) & 7);
            return m;
        }
    }

    // Bits of word w of a line, shifted so that bit i holds position i - 1 or i + 1 (the line
    // has a zero word before and after it).
    static std::uint64_t minus1(const std::uint64_t* v, std::int32_t w) {
        return v[w] << 1 | v[w - 1] >> 63;
    }
    static std::uint64_t plus1(const std::uint64_t* v, std::int32_t w) {
        return v[w] >> 1 | v[w + 1] << 63;
    }
    // Position i - kDir (behind, along the direction of travel) or i + kDir (ahead).
    template <int kDir>
    static std::uint64_t behind(const std::uint64_t* v, std::int32_t w) {
        return kDir > 0 ? minus1(v, w) : plus1(v, w);
    }
    template <int kDir>
    static std::uint64_t ahead(const std::uint64_t* v, std::int32_t w) {
        return kDir > 0 ? plus1(v, w) : minus1(v, w);
    }

    // The first position beyond pos along line l (direction kDir, +1 or -1) that is blocked
    // (then -1), is goal_pos (kGoal: the goal is on the line), or has a forced neighbour, 64
    // positions a word; the lines on either side are l -+ stride. The same test as
    // forced_straight, in bits (checked against the cell-by-cell form by the tests).
    template <int kDir, bool kGoal>
    static std::int32_t scan(const std::uint64_t* l, std::ptrdiff_t stride, std::int32_t pos,
                             std::int32_t goal_pos) {
        const std::uint64_t* a = l - stride;
        const std::uint64_t* b = l + stride;
        std::int32_t w = (pos + kDir) >> 6;
        const int edge = (pos + kDir) & 63;
        // Only positions beyond pos count (the first word may be the next one).
        std::uint64_t keep =
            kDir > 0 ? ~std::uint64_t{0} << edge : ~std::uint64_t{0} >> (63 - edge);
        for (;; w += kDir, keep = ~std::uint64_t{0}) {
            const std::uint64_t lw = l[w];
            std::uint64_t forced;
            if constexpr (kRule == CornerRule::NoCornerCutting) {
                forced = (a[w] & ~behind<kDir>(a, w)) | (b[w] & ~behind<kDir>(b, w));
            } else {
                forced = (~a[w] & ahead<kDir>(a, w)) | (~b[w] & ahead<kDir>(b, w));
                if constexpr (kRule == CornerRule::AllowIfOneSideFree) forced &= ahead<kDir>(l, w);
            }
            std::uint64_t stop = ~lw | forced;
            if constexpr (kGoal) {
                if (w == goal_pos >> 6) stop |= std::uint64_t{1} << (goal_pos & 63);
            }
            stop &= keep;
            if (stop == 0) continue;
            const int bit = kDir > 0 ? std::countr_zero(stop) : 63 - std::countl_zero(stop);
            return ((lw >> bit) & 1u) ? w * 64 + bit : -1;
        }
    }
    // Straight scans from (cx, cy) along its row (E +1, W -1; l = row cy) or column (S +1,
    // N -1; l = column cx): the position of the jump point on the line, or -1.
    template <int kDir>
    std::int32_t scan_row(const std::uint64_t* l, std::int32_t cx, std::int32_t cy) const {
        return goal_y_ == cy ? scan<kDir, true>(l, lines_.row_words, cx, goal_x_)
                             : scan<kDir, false>(l, lines_.row_words, cx, 0);
    }
    template <int kDir>
    std::int32_t scan_col(const std::uint64_t* l, std::int32_t cx, std::int32_t cy) const {
        return goal_x_ == cx ? scan<kDir, true>(l, lines_.col_words, cy, goal_y_)
                             : scan<kDir, false>(l, lines_.col_words, cy, 0);
    }

    // The next jump point from x along straight d (x itself excluded), or -1.
    std::int32_t jump_straight(std::int32_t x, int d) const {
        const std::int32_t cx = x % pitch_, cy = x / pitch_;
        std::int32_t j;
        switch (d) {
            case 0:
                return (j = scan_row<1>(lines_.row(cy), cx, cy)) < 0 ? -1 : cy * pitch_ + j;
            case 4:
                return (j = scan_row<-1>(lines_.row(cy), cx, cy)) < 0 ? -1 : cy * pitch_ + j;
            case 2:
                return (j = scan_col<1>(lines_.col(cx), cx, cy)) < 0 ? -1 : j * pitch_ + cx;
            default:
                return (j = scan_col<-1>(lines_.col(cx), cx, cy)) < 0 ? -1 : j * pitch_ + cx;
        }
    }

    // The next jump point from x along diagonal kD, or -1. A cell is one when a straight line
    // from it along either component reaches a jump point; the walk keeps the cell's
    // coordinates, so the component scans start without a division.
    template <int kD>
    std::int32_t jump_diagonal(std::int32_t x) const {
        constexpr int dx = kDx[kD], dy = kDy[kD];
        const std::int32_t step = off_[kD];
        std::int32_t cx = x % pitch_, cy = x / pitch_;
        // The lines of the current cell, moved along with it.
        const std::uint64_t* row = lines_.row(cy);
        const std::uint64_t* col = lines_.col(cx);
        const std::ptrdiff_t row_step = dy * std::ptrdiff_t{lines_.row_words};
        const std::ptrdiff_t col_step = dx * std::ptrdiff_t{lines_.col_words};
        for (std::int32_t cur = x;;) {
            if (!diagonal_ok(cur, kD)) return -1;
            cur += step;
            cx += dx;
            cy += dy;
            row += row_step;
            col += col_step;
            if (cur == goal_ || forced_diagonal(cur, kD) != 0) return cur;
            if (scan_row<dx>(row, cx, cy) >= 0 || scan_col<dy>(col, cx, cy) >= 0) return cur;
        }
    }

    std::int32_t jump(std::int32_t x, int d) const {
        switch (d) {
            case 1:
                return jump_diagonal<1>(x);
            case 3:
                return jump_diagonal<3>(x);
            case 5:
                return jump_diagonal<5>(x);
            case 7:
                return jump_diagonal<7>(x);
            default:
                return jump_straight(x, d);
        }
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
    std::int32_t goal_;
    std::int32_t pitch_;
    std::int32_t goal_x_ = 0, goal_y_ = 0;
    std::int32_t off_[8];
};

// The per-cell records (JumpNodes) as the search reads them.
struct DenseNodes {
    detail::JumpNode* p;
    std::uint32_t open_mark, closed_mark;
    detail::JumpNode& operator[](std::int32_t i) const { return p[i]; }
    bool has_room(std::size_t) const { return true; }
    std::uint32_t open() const { return open_mark; }
    std::uint32_t closed() const { return closed_mark; }
};

// The table's records (SparseJumpNodes) as the search reads them.
struct SparseNodes {
    detail::SparseJumpNodes* t;
    detail::JumpNode& operator[](std::int32_t i) const { return (*t)[i]; }
    bool has_room(std::size_t more) const { return t->has_room(more); }
    std::uint32_t open() const { return t->open(); }
    std::uint32_t closed() const { return t->closed(); }
};

struct Progress {
    std::uint64_t expansions = 0, generated = 1;
    bool found = false;
    bool outgrown = false;  // the records' table is full: go on with per-cell records
};

// Expands the open list's nodes until the goal, an empty list, a stop or (table records) a full
// table, which it leaves before popping, so that the search goes on from the same state.
// Records and h come by value, so that the loop keeps them in registers (a store to a record
// could otherwise alias them).
template <CornerRule kRule, class Records, class H>
void expand(const Jumper<kRule>& shared_jumper, Records nodes, detail::JumpOpenList& open,
            std::int32_t goal, std::int32_t pitch, const H h, detail::SearchPoll& poll_stop,
            PlanResult& result, Progress& progress) {
    const Jumper<kRule> jumper = shared_jumper;
    const std::uint32_t open_mark = nodes.open(), closed_mark = nodes.closed();
    std::uint64_t expansions = progress.expansions, generated = progress.generated;
    const auto leave = [&] {
        progress.expansions = expansions;
        progress.generated = generated;
    };
    while (!open.empty()) {
        if (!nodes.has_room(8)) {  // a node has at most 8 successors
            progress.outgrown = true;
            return leave();
        }
        const std::int32_t u = open.pop().node();
        detail::JumpNode& nu = nodes[u];
        if ((nu.mark >> 4) == closed_mark) continue;  // a stale entry
        nu.mark |= 1u << 4;
        ++expansions;
        if (u == goal) {
            progress.found = true;
            return leave();
        }
        if (const auto why = poll_stop()) {
            result.stop_reason = *why;
            return leave();
        }
        const double gu = nu.g;
        for (unsigned m = jumper.successors(u, static_cast<int>(nu.mark & 15u)); m != 0;
             m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t v = jumper.jump(u, d);
            if (v < 0) continue;
            // The segment u -> v is a straight or diagonal line of k steps.
            const std::int32_t dx = std::abs(v % pitch - u % pitch);
            const std::int32_t dy = std::abs(v / pitch - u / pitch);
            const double gv = gu + static_cast<double>(std::max(dx, dy)) * step_length(d);
            if (!detail::reach(nodes[v], gv, u, d, open_mark, closed_mark)) continue;
            open.push({gv + h(v), gv, v});
            ++generated;
        }
    }
    leave();
}

// The search from problem.start to problem.goal on the prepared workspace, into result.
template <CornerRule kRule>
void search(JumpPointSearch::Workspace& ws, const Problem& problem, const PlanContext& context,
            PlanResult& result) {
    const detail::PaddedGrid& pg = ws.grid;
    const std::int32_t pitch = pg.pitch();
    const std::int32_t start = pg.index(problem.start);
    const std::int32_t goal = pg.index(problem.goal);
    const std::int32_t gx = problem.goal.x + 1, gy = problem.goal.y + 1;
    const auto h = [pitch, gx, gy](std::int32_t i) {
        const double ax = std::abs(i % pitch - gx), ay = std::abs(i / pitch - gy);
        return ax > ay ? ax + (kSqrt2 - 1.0) * ay : ay + (kSqrt2 - 1.0) * ax;
    };
    const Jumper<kRule> jumper(pg, ws.lines, goal);
    detail::JumpOpenList& open = ws.open;
    detail::SearchPoll poll_stop(context.stop, kPollEvery);
    result.stop_reason = StopReason::Completed;
    Progress progress;
    const auto dense = [&ws] {
        return DenseNodes{ws.nodes.data(), ws.nodes.open(), ws.nodes.closed()};
    };
    const auto first = [&](auto nodes) {
        nodes[start] = {0.0, -1, nodes.open() << 4 | static_cast<std::uint32_t>(kNone)};
        open.push({h(start), 0.0, start});
        expand(jumper, nodes, open, goal, pitch, h, poll_stop, result, progress);
    };
    bool on_table = ws.sparse_records;
    if (on_table) {
        first(SparseNodes{&ws.sparse});
        if (progress.outgrown) {
            // The same records, open list and counts, one record a cell from here on.
            ws.nodes.begin(static_cast<std::size_t>(pg.size()));
            ws.sparse.to_dense(ws.nodes);
            on_table = false;
            expand(jumper, dense(), open, goal, pitch, h, poll_stop, result, progress);
        }
    } else {
        first(dense());
    }
    result.stats.expansions = progress.expansions;
    result.stats.generated = progress.generated;

    const bool found = progress.found;
    if (on_table) {
        const detail::SparseJumpNodes& nodes = ws.sparse;
        detail::finish_jump_search(
            found, found ? nodes.at(goal).g : 0.0,
            [&nodes](std::int32_t v) { return nodes.at(v).parent; }, pg, goal, problem, ws.points,
            result);
    } else {
        const detail::JumpNode* nodes = ws.nodes.data();
        detail::finish_jump_search(
            found, found ? nodes[goal].g : 0.0, [nodes](std::int32_t v) { return nodes[v].parent; },
            pg, goal, problem, ws.points, result);
    }
}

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
    // Per padded cell: the node record (g, parent, state), the move mask (read by the warm
    // search; the cold one needs a byte less) and the padded grid's cell byte (the bit lines
    // add a quarter byte, left out); the open list holds jump points, a small share of the
    // cells (counted at one per 8 cells).
    const double padded =
        (static_cast<double>(shape.width) + 2.0) * (static_cast<double>(shape.height) + 2.0);
    // Warm: the jump table; cold on a large map: the records' hash table.
    const double table = uses_table(context, shape.width, shape.height)
                             ? detail::jump_table_bytes(shape.width, shape.height)
                         : padded >= static_cast<double>(detail::SparseJumpNodes::kFromCells)
                             ? static_cast<double>(detail::SparseJumpNodes::kBytes)
                             : 0.0;
    return padded * (sizeof(detail::JumpNode) + 2 + sizeof(OpenEntry) / 8.0) + table;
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
    const bool fallback = needs_fallback(problem);
    if (!fallback && uses_table(context, problem.grid.width(), problem.grid.height())) {
        // It checks the endpoints and times itself.
        if (!plus_) plus_ = std::make_unique<detail::JumpPlusSearch>();
        return plus_->plan(*this, problem, context);
    }
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return result;
    if (fallback) {
        if (!fallback_) fallback_ = std::make_unique<GridSearch>("jps", Heuristic::Octile);
        return fallback_->plan(problem, context);
    }
    WorkPoll poll(context.stop);
    Workspace* prepared = detail::prepare_workspace(*this, ws_, problem, context, poll);
    if (prepared == nullptr) return stopped_in_setup(result, context, t0);
    Workspace& ws = *prepared;
    result.stats.setup_ms = (steady_seconds() - t0) * 1000.0;
    switch (problem.motion.corner) {
        case CornerRule::NoCornerCutting:
            search<CornerRule::NoCornerCutting>(ws, problem, context, result);
            break;
        case CornerRule::AllowIfOneSideFree:
            search<CornerRule::AllowIfOneSideFree>(ws, problem, context, result);
            break;
        case CornerRule::Allow:
            search<CornerRule::Allow>(ws, problem, context, result);
            break;
    }
    result.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
    return result;
}

}  // namespace saco
