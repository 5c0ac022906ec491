#include "jps_plus.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "jump_path.hpp"
#include "search/lazy_array.hpp"
#include "search/open_entry.hpp"
#include "search/padded_grid.hpp"
#include "search_poll.hpp"

namespace saco::detail {

namespace {

constexpr std::uint32_t kPollEvery = 256;  // as the cold search
constexpr int kNone = 8;                   // the start has no direction of arrival
constexpr std::int64_t kMaxSide = 32000;   // padded sides stay below 2^15: jumps fit 16 bits

constexpr unsigned bit(int d) { return 1u << (d & 7); }

// The jump table: 8 entries per padded cell, one per direction (motion.hpp's numbering). An
// entry k > 0: the cell k steps along the direction is the next jump point (what the cold
// search's jump finds with no goal in the way); k <= 0: the line runs -k free steps and meets a
// wall (or a forbidden corner) without one.
class TableBuilder {
  public:
    TableBuilder(const PaddedGrid& pg, CornerRule rule, std::int16_t* t)
        : pg_(pg), rule_(rule), t_(t), pitch_(pg.pitch()) {
        for (int d = 0; d < 8; ++d) off_[d] = pg.offset(d);
    }

    bool build(WorkPoll& poll) {
        const std::int32_t rows = pg_.size() / pitch_;
        // Rows one at a time: E and W depend on their row only.
        for (std::int32_t y = 1; y + 1 < rows; ++y) {
            if (poll(2 * pitch_)) return false;
            const std::int32_t row = y * pitch_;
            for (std::int32_t x = pitch_ - 2; x >= 1; --x) straight(row + x, 0);
            for (std::int32_t x = 1; x + 1 < pitch_; ++x) straight(row + x, 4);
        }
        // S and the southward diagonals read the row below, done first; N and the northward
        // diagonals the row above.
        for (std::int32_t y = rows - 2; y >= 1; --y) {
            if (poll(3 * pitch_)) return false;
            const std::int32_t row = y * pitch_;
            for (std::int32_t x = 1; x + 1 < pitch_; ++x) {
                straight(row + x, 2);
                diagonal(row + x, 1);
                diagonal(row + x, 3);
            }
        }
        for (std::int32_t y = 1; y + 1 < rows; ++y) {
            if (poll(3 * pitch_)) return false;
            const std::int32_t row = y * pitch_;
            for (std::int32_t x = 1; x + 1 < pitch_; ++x) {
                straight(row + x, 6);
                diagonal(row + x, 5);
                diagonal(row + x, 7);
            }
        }
        return true;
    }

  private:
    bool free(std::int32_t i) const { return pg_.free(i); }
    bool ok(std::int32_t i, int d) const { return (pg_.cached_moves(i) >> d) & 1u; }
    std::int16_t& at(std::int32_t i, int d) {
        return t_[static_cast<std::size_t>(i) * 8 + static_cast<std::size_t>(d)];
    }
    // One step further than the entry of the next cell.
    static std::int16_t extend(std::int16_t next) {
        return static_cast<std::int16_t>(next > 0 ? next + 1 : next - 1);
    }

    // The cold scan's stop at free cell n reached by straight d (jps.cpp, Jumper::scan): a side
    // cell opened behind a wall (no corner cutting), or a blocked side cell with a free one
    // ahead (and, unless corners may always be cut, a free cell ahead).
    bool forced_straight(std::int32_t n, int d) const {
        for (const int s : {(d + 2) & 7, (d + 6) & 7}) {
            if (rule_ == CornerRule::NoCornerCutting) {
                if (free(n + off_[s]) && !free(n - off_[d] + off_[s])) return true;
            } else if (!free(n + off_[s]) && free(n + off_[d] + off_[s]) &&
                       (rule_ == CornerRule::Allow || free(n + off_[d]))) {
                return true;
            }
        }
        return false;
    }
    // The cold search's forced_diagonal(n, d) != 0.
    bool forced_diagonal(std::int32_t n, int d) const {
        if (rule_ == CornerRule::NoCornerCutting) return false;
        const int a = (d + 7) & 7, b = (d + 1) & 7;
        return (!free(n - off_[a]) && ok(n, (d + 2) & 7)) ||
               (!free(n - off_[b]) && ok(n, (d + 6) & 7));
    }

    void straight(std::int32_t c, int d) {
        if (!free(c)) return;  // entries of blocked cells stay 0, never read
        const std::int32_t n = c + off_[d];
        if (!free(n)) {
            at(c, d) = 0;
        } else {
            at(c, d) = forced_straight(n, d) ? std::int16_t{1} : extend(at(n, d));
        }
    }
    // A diagonal stops where it may not step on, or at a cell where a forced neighbour or a
    // jump point along a component makes it one (the cold jump_diagonal).
    void diagonal(std::int32_t c, int d) {
        if (!free(c)) return;
        if (!ok(c, d)) {
            at(c, d) = 0;
            return;
        }
        const std::int32_t n = c + off_[d];
        const bool stop = forced_diagonal(n, d) || at(n, (d + 7) & 7) > 0 || at(n, (d + 1) & 7) > 0;
        at(c, d) = stop ? std::int16_t{1} : extend(at(n, d));
    }

    const PaddedGrid& pg_;
    CornerRule rule_;
    std::int16_t* t_;
    std::int32_t pitch_;
    std::int32_t off_[8];
};

}  // namespace

bool jump_table_fits(std::int64_t width, std::int64_t height) {
    return width + 2 <= kMaxSide && height + 2 <= kMaxSide;
}

double jump_table_bytes(std::int64_t width, std::int64_t height) {
    if (!jump_table_fits(width, height)) return 0.0;
    return (static_cast<double>(width) + 2.0) * (static_cast<double>(height) + 2.0) * 8.0 *
           sizeof(std::int16_t);
}

struct JumpPlusSearch::Workspace {
    PaddedGrid grid;
    std::vector<std::int16_t> table;
    std::uint64_t table_version = ~std::uint64_t{0};
    CornerRule table_rule = CornerRule::NoCornerCutting;
    JumpNodes nodes;
    JumpOpenList open;
    std::vector<Cell> points;  // the path's jump points (finish_jump_search)

    /// False when `poll` fired. A table built here is reported in `stats`, with the rest of
    /// the set-up of the query that built it (from `t0`: the padded copy of the map and its
    /// move masks, the node records with their pages in), all made once per map.
    bool prepare(const Grid& map, const MotionModel& motion, WorkPoll& poll, SearchStats& stats,
                 double t0) {
        if (!grid.assign_cached(map, motion, &poll)) return false;
        if (table_version != grid.version() || table_rule != motion.corner) {
            table_version = ~std::uint64_t{0};
            table.assign(static_cast<std::size_t>(grid.size()) * 8, 0);
            if (!TableBuilder(grid, motion.corner, table.data()).build(poll)) return false;
            table_version = grid.version();
            table_rule = motion.corner;
            nodes.allocate(static_cast<std::size_t>(grid.size()));
            stats.precompute_ms = (steady_seconds() - t0) * 1000.0;
            stats.precompute_bytes = table.size() * sizeof(std::int16_t);
        }
        nodes.begin(static_cast<std::size_t>(grid.size()));
        open.clear();
        return true;
    }
};

namespace {

// The moves of a free cell from its table line (bits 0-7), and the directions with a jump point
// (bits 8-15): an entry is 0 exactly where the cell's move mask has no bit (a blocked straight
// neighbour, a diagonal the corner rule forbids), so a query reads one line per expansion and
// never the separate masks, and > 0 where the jump ends at a jump point.
inline unsigned line_masks(const std::int16_t* line) {
#if defined(__SSE2__)
    const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(line));
    const __m128i zero = _mm_cmpeq_epi16(v, _mm_setzero_si128());
    const __m128i ahead = _mm_cmpgt_epi16(v, _mm_setzero_si128());
    return static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(zero, ahead))) ^ 0xffu;
#else
    unsigned m = 0;
    for (int d = 0; d < 8; ++d) {
        m |= static_cast<unsigned>(line[d] != 0) << d | static_cast<unsigned>(line[d] > 0)
                                                            << (d + 8);
    }
    return m;
#endif
}
inline unsigned line_moves(const std::int16_t* line) { return line_masks(line) & 0xffu; }

// The one direction whose jump may stop at the goal, as a mask, from the goal's offset (rx, ry)
// from a node: its line or its diagonal's quadrant (none for the goal itself).
inline unsigned goal_direction(std::int32_t rx, std::int32_t ry) {
    // Indexed by rx > 0, rx < 0, ry > 0, ry < 0 (bits 0-3), from the signs without a branch
    // (|rx|, |ry| < 2^15).
    static constexpr std::uint8_t kMask[16] = {0, 1, 16, 0, 4, 2, 8, 0, 64, 128, 32, 0, 0, 0, 0, 0};
    const auto x = static_cast<std::uint32_t>(rx), y = static_cast<std::uint32_t>(ry);
    const unsigned i = (-x >> 31) | (x >> 30 & 2u) | (-y >> 29 & 4u) | (y >> 28 & 8u);
    return kMask[i];
}

// The smaller of two coordinates' differences (|a|, |b| < 2^30) by arithmetic: std::min became
// a branch here, mispredicted at every other node.
inline std::int32_t min_of(std::int32_t a, std::int32_t b) {
    const std::int32_t d = a - b;
    return b + (d & (d >> 31));
}

// Masks turned so that direction `by` becomes 0, and back.
inline unsigned turn(unsigned m, int by) { return ((m | m << 8) >> by) & 0xffu; }
inline unsigned unturn(unsigned m, int by) {
    const unsigned w = m << by;
    return (w | w >> 8) & 0xffu;
}

// The query side of one corner rule: successors as the cold search prunes them, and each jump
// read from the table, stopped early at the goal. Open entries carry a node's padded
// coordinates (y << 16 | x: sides below 2^15, and ordered like the index), so an expansion
// needs no division.
template <CornerRule R>
class TableQuery {
  public:
    TableQuery(const PaddedGrid& pg, const std::int16_t* t, JumpNode* nodes, JumpOpenList& open,
               Cell goal, std::uint32_t open_mark, std::uint32_t closed_mark)
        : t_(t),
          nodes_(nodes),
          open_(open),
          pitch_(pg.pitch()),
          gx_(goal.x + 1),
          gy_(goal.y + 1),
          open_mark_(open_mark),
          closed_mark_(closed_mark) {
        for (int d = 0; d < 8; ++d) off_[d] = pg.offset(d);
    }

    static std::uint32_t pack(std::int32_t x, std::int32_t y) {
        return static_cast<std::uint32_t>(y) << 16 | static_cast<std::uint32_t>(x);
    }
    // One step along d in packed coordinates, modulo 2^32.
    static constexpr std::uint32_t packed_step(int d) {
        return static_cast<std::uint32_t>(kDy[static_cast<std::size_t>(d)]) * 65536u +
               static_cast<std::uint32_t>(kDx[static_cast<std::size_t>(d)]);
    }
    double h(std::int32_t x, std::int32_t y) const {
        const std::int32_t ax = std::abs(x - gx_), ay = std::abs(y - gy_);
        const std::int32_t lo = min_of(ax, ay);
        return static_cast<double>(ax + ay - lo) + (kSqrt2 - 1.0) * static_cast<double>(lo);
    }

    // The cold search's successors(x, from) from x's moves mx (and, for a straight arrival
    // without corner cutting, its predecessor's), turned so that `from` is direction 0.
    unsigned successors(std::int32_t x, unsigned mx, int from) const {
        if (from == kNone) return mx;
        const unsigned r = turn(mx, from);
        unsigned m;
        if (from & 1) {
            m = r & 0x83u;  // on, and its two components
            if constexpr (R != CornerRule::NoCornerCutting) {
                // A blocked cell behind x on a component: the diagonal turning round it.
                m |= r & ((~r & 0x08u) >> 1 | (~r & 0x20u) << 1);
            }
        } else if constexpr (R == CornerRule::NoCornerCutting) {
            // A side cell free here but not behind: it and the diagonal towards it.
            const unsigned forced = r & ~turn(line_moves(line(x - off_[from])), from) & 0x44u;
            m = (r & 0x01u) | forced | (r & ((forced & 0x04u) >> 1 | (forced & 0x40u) << 1));
        } else {
            // A blocked side cell: the diagonal past it.
            m = (r & 0x01u) | (r & ((~r & 0x04u) >> 1 | (~r & 0x40u) << 1));
        }
        return unturn(m, from);
    }

    // The jump from u along d, the goal's direction, when the goal is (rx, ry) away: the goal
    // when the line reaches it before the table's jump point (or its wall), else the table's.
    std::int32_t goal_jump(std::int32_t u, int d, std::int32_t rx, std::int32_t ry,
                           std::int32_t t) const {
        const std::int32_t range = t > 0 ? t : -t;
        const std::int32_t k = t > 0 ? t : 0;
        if (!(d & 1)) {
            const std::int32_t gd = std::abs(rx + ry);  // along the line: the other one is 0
            return gd <= range ? gd : k;
        }
        // The diagonal meets the goal's row or column after min(dx, dy) steps, a jump point
        // when the straight line from there reaches it.
        const std::int32_t dx = std::abs(rx), dy = std::abs(ry);
        const std::int32_t kg = min_of(dx, dy);
        if (kg > range || (k != 0 && kg >= k)) return k;
        if (dx == dy) return kg;  // the goal itself
        const int comp = dx > dy ? (rx > 0 ? 0 : 4) : (ry > 0 ? 2 : 6);
        const std::int32_t s = line(u + kg * off_[d])[comp];
        return std::abs(dx - dy) <= (s > 0 ? s : -s) ? kg : k;
    }

    // Reaches the node k > 0 steps from u (padded coordinates packed as pu) along d, from cost
    // gu, and pushes it: 1 when it was pushed. The packed coordinates are linear in x and y
    // (y * 2^16 + x), so one multiply moves both; x stays >= 0, so no borrow crosses.
    [[gnu::always_inline]] inline unsigned jump_to(std::int32_t u, std::uint32_t pu, double gu,
                                                   int d, std::int32_t k) {
        const std::int32_t v = u + k * off_[d];
        static constexpr double kStep[8] = {step_length(0), step_length(1), step_length(2),
                                            step_length(3), step_length(4), step_length(5),
                                            step_length(6), step_length(7)};  // no branch
        static constexpr std::uint32_t kPacked[8] = {packed_step(0), packed_step(1), packed_step(2),
                                                     packed_step(3), packed_step(4), packed_step(5),
                                                     packed_step(6), packed_step(7)};
        const double gv = gu + static_cast<double>(k) * kStep[d];
        if (!reach(nodes_[v], gv, u, d, open_mark_, closed_mark_)) return 0;
        const std::uint32_t pv = pu + static_cast<std::uint32_t>(k) * kPacked[d];
        open_.push(
            {gv + h(static_cast<std::int32_t>(pv & 0xffffu), static_cast<std::int32_t>(pv >> 16)),
             gv, static_cast<std::int32_t>(pv)});
        return 1;
    }

    // Runs the search from start; the number of nodes generated (the start included) and
    // whether the goal was reached.
    bool run(std::int32_t start, Cell start_cell, const StopCondition* stop, PlanResult& result) {
        SearchPoll poll_stop(stop, kPollEvery);  // local: its count stays in a register
        const std::int32_t sx = start_cell.x + 1, sy = start_cell.y + 1;
        nodes_[start] = {0.0, -1, open_mark_ << 4 | static_cast<std::uint32_t>(kNone)};
        open_.push({h(sx, sy), 0.0, static_cast<std::int32_t>(pack(sx, sy))});
        const std::uint32_t goal = pack(gx_, gy_);
        std::uint64_t expansions = 0, generated = 1;
        bool found = false;
        result.stop_reason = StopReason::Completed;
        while (!open_.empty()) {
            const auto p = static_cast<std::uint32_t>(open_.pop().node());
            const auto ux = static_cast<std::int32_t>(p & 0xffffu);
            const auto uy = static_cast<std::int32_t>(p >> 16);
            const std::int32_t u = uy * pitch_ + ux;
            JumpNode& nu = nodes_[u];
            if ((nu.mark >> 4) == closed_mark_) continue;  // a stale entry
            nu.mark |= 1u << 4;
            ++expansions;
            if (p == goal) {
                found = true;
                break;
            }
            if (const auto why = poll_stop()) {
                result.stop_reason = *why;
                break;
            }
            const double gu = nu.g;
            const std::int16_t* lu = line(u);
            // Only the jumps that end somewhere are taken: those to a jump point, and the one
            // towards the goal (which may stop there); each direction has its own code. The
            // order of the pushes does not matter: the open list's order is total.
            const unsigned masks = line_masks(lu);
            const unsigned m = successors(u, masks & 0xffu, static_cast<int>(nu.mark & 15u));
            const std::int32_t rx = gx_ - ux, ry = gy_ - uy;
            const unsigned mg = m & goal_direction(rx, ry);
            const unsigned mj = m & (masks >> 8) & ~mg;
            for (unsigned j = mj; j != 0; j &= j - 1) {
                const int d = std::countr_zero(j);
                generated += jump_to(u, p, gu, d, lu[d]);
            }
            if (mg != 0) {
                const int d = std::countr_zero(mg);
                const std::int32_t k = goal_jump(u, d, rx, ry, lu[d]);
                if (k != 0) generated += jump_to(u, p, gu, d, k);
            }
        }
        result.stats.expansions = expansions;
        result.stats.generated = generated;
        return found;
    }

  private:
    const std::int16_t* line(std::int32_t i) const { return t_ + static_cast<std::size_t>(i) * 8; }

    const std::int16_t* t_;
    JumpNode* nodes_;
    JumpOpenList& open_;
    std::int32_t pitch_, gx_, gy_;
    std::uint32_t open_mark_, closed_mark_;
    std::int32_t off_[8];
};

}  // namespace

JumpPlusSearch::JumpPlusSearch() = default;
JumpPlusSearch::~JumpPlusSearch() = default;

PlanResult JumpPlusSearch::plan(const Planner& owner, const Problem& problem,
                                const PlanContext& context) {
    const double t0 = steady_seconds();
    PlanResult result;
    if (!open_plan(problem, context, result)) return result;
    WorkPoll poll(context.stop);
    // On this path the owner's limits depend on the map's size and the memory limit alone (the
    // table's size included): a query that matches the last one checked passes as it did.
    const Limits checked{problem.grid.width(), problem.grid.height(),
                         context.limits.max_memory_bytes};
    if (!(checked == checked_)) {
        checked_ = {};
        owner.check_limits(problem, context);
        checked_ = checked;
    }
    if (!ws_) ws_ = std::make_unique<Workspace>();
    Workspace& ws = *ws_;
    if (!ws.prepare(problem.grid, problem.motion, poll, result.stats, t0)) {
        return stopped_in_setup(result, context, t0);
    }
    // The table's build is reported apart: the per-query times leave it out. A query on a map
    // whose tables are made builds nothing: its setup_ms is 0, without a clock read (26 ns on
    // the virtual machines saco runs on, 1.5% of a warm query on den312d).
    const double pre_s = result.stats.precompute_ms / 1000.0;
    if (pre_s > 0.0) result.stats.setup_ms = (steady_seconds() - t0 - pre_s) * 1000.0;
    const PaddedGrid& pg = ws.grid;
    const std::int32_t start = pg.index(problem.start);
    const std::int32_t goal = pg.index(problem.goal);
    JumpNode* const nodes = ws.nodes.data();
    const auto run = [&]<CornerRule R>() {
        return TableQuery<R>(pg, ws.table.data(), nodes, ws.open, problem.goal, ws.nodes.open(),
                             ws.nodes.closed())
            .run(start, problem.start, context.stop, result);
    };
    bool found = false;
    switch (problem.motion.corner) {
        case CornerRule::NoCornerCutting:
            found = run.template operator()<CornerRule::NoCornerCutting>();
            break;
        case CornerRule::AllowIfOneSideFree:
            found = run.template operator()<CornerRule::AllowIfOneSideFree>();
            break;
        case CornerRule::Allow:
            found = run.template operator()<CornerRule::Allow>();
            break;
    }

    detail::finish_jump_search(
        found, found ? nodes[goal].g : 0.0, [nodes](std::int32_t v) { return nodes[v].parent; }, pg,
        goal, problem, ws.points, result);
    result.stats.runtime_ms = (steady_seconds() - t0 - pre_s) * 1000.0;
    return result;
}

}  // namespace saco::detail
