#include "jps_plus.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <vector>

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

    /// False when `poll` fired. A table built here is reported in `stats`.
    bool prepare(const Grid& map, const MotionModel& motion, WorkPoll& poll, SearchStats& stats) {
        if (!grid.assign_cached(map, motion, &poll)) return false;
        if (table_version != grid.version() || table_rule != motion.corner) {
            const double t0 = steady_seconds();
            table_version = ~std::uint64_t{0};
            table.assign(static_cast<std::size_t>(grid.size()) * 8, 0);
            if (!TableBuilder(grid, motion.corner, table.data()).build(poll)) return false;
            table_version = grid.version();
            table_rule = motion.corner;
            stats.precompute_ms = (steady_seconds() - t0) * 1000.0;
            stats.precompute_bytes = table.size() * sizeof(std::int16_t);
        }
        nodes.begin(static_cast<std::size_t>(grid.size()));
        open.clear();
        return true;
    }
};

namespace {

// The query side: successors as the cold search prunes them (from the cached move masks), and
// each jump read from the table, stopped early at the goal.
class TableJumper {
  public:
    TableJumper(const PaddedGrid& pg, const std::int16_t* t, CornerRule rule, Cell goal)
        : pg_(pg), t_(t), rule_(rule), gx_(goal.x + 1), gy_(goal.y + 1) {
        for (int d = 0; d < 8; ++d) off_[d] = pg.offset(d);
    }

    // The cold search's successors(x, from), from x's move mask (and, for a straight arrival
    // without corner cutting, its predecessor's).
    unsigned successors(std::int32_t x, int from) const {
        const unsigned mx = pg_.cached_moves(x);
        if (from == kNone) return mx;
        if (from & 1) {
            unsigned m = mx & (bit(from) | bit(from + 7) | bit(from + 1));
            if (rule_ != CornerRule::NoCornerCutting) {
                // A blocked cell behind x on a component: the diagonal turning round it.
                if (!(mx & bit(from + 3))) m |= mx & bit(from + 2);
                if (!(mx & bit(from + 5))) m |= mx & bit(from + 6);
            }
            return m;
        }
        unsigned m = mx & bit(from);
        const unsigned mp =
            rule_ == CornerRule::NoCornerCutting ? pg_.cached_moves(x - off_[from]) : 0u;
        for (const int side : {from + 6, from + 2}) {
            const unsigned diag = side == from + 6 ? bit(from + 7) : bit(from + 1);
            if (rule_ == CornerRule::NoCornerCutting) {
                if ((mx & bit(side)) && !(mp & bit(side))) m |= bit(side) | (mx & diag);
            } else if (!(mx & bit(side))) {
                m |= mx & diag;
            }
        }
        return m;
    }

    // The steps of the jump from u = (ux, uy) along d (0: none): the table's jump point, or the
    // goal when the line reaches it first.
    std::int32_t jump(std::int32_t u, std::int32_t ux, std::int32_t uy, int d) const {
        const std::int32_t t = entry(u, d);
        if (!(d & 1)) {
            std::int32_t gd = 0;  // steps to the goal along the line, 0 when it is not on it
            if (d == 0 || d == 4) {
                if (gy_ == uy) gd = d == 0 ? gx_ - ux : ux - gx_;
            } else if (gx_ == ux) {
                gd = d == 2 ? gy_ - uy : uy - gy_;
            }
            if (t > 0) return gd > 0 && gd < t ? gd : t;
            return gd > 0 && gd <= -t ? gd : 0;
        }
        std::int32_t k = t > 0 ? t : 0;
        const std::int32_t range = t > 0 ? t : -t;
        // The goal ahead in d's quadrant: the diagonal meets its row or column after
        // min(dx, dy) steps, a jump point when the straight line from there reaches it.
        const std::int32_t sx = (d == 1 || d == 7) ? 1 : -1, sy = d < 4 ? 1 : -1;
        const std::int32_t dx = (gx_ - ux) * sx, dy = (gy_ - uy) * sy;
        if (dx > 0 && dy > 0) {
            const std::int32_t kg = std::min(dx, dy);
            if (kg <= range && (k == 0 || kg < k)) {
                if (dx == dy) return kg;  // the goal itself
                const std::int32_t c = u + kg * off_[d];
                const int comp = dx > dy ? (sx > 0 ? 0 : 4) : (sy > 0 ? 2 : 6);
                const std::int32_t s = entry(c, comp);
                if (std::abs(dx - dy) <= (s > 0 ? s : -s)) return kg;
            }
        }
        return k;
    }

    std::int32_t offset(int d) const { return off_[d]; }

  private:
    std::int32_t entry(std::int32_t i, int d) const {
        return t_[static_cast<std::size_t>(i) * 8 + static_cast<std::size_t>(d)];
    }

    const PaddedGrid& pg_;
    const std::int16_t* t_;
    CornerRule rule_;
    std::int32_t gx_, gy_;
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
    if (!ws.prepare(problem.grid, problem.motion, poll, result.stats)) {
        return stopped_in_setup(result, context, t0);
    }
    // The table's build is reported apart: the per-query times leave it out.
    const double pre_s = result.stats.precompute_ms / 1000.0;
    result.stats.setup_ms = (steady_seconds() - t0 - pre_s) * 1000.0;
    const PaddedGrid& pg = ws.grid;
    const std::int32_t pitch = pg.pitch();
    const std::int32_t start = pg.index(problem.start);
    const std::int32_t goal = pg.index(problem.goal);
    const std::int32_t gx = problem.goal.x + 1, gy = problem.goal.y + 1;
    // From coordinates: a query divides an index once per expansion, not per successor.
    const auto h = [gx, gy](std::int32_t x, std::int32_t y) {
        const std::int32_t ax = std::abs(x - gx), ay = std::abs(y - gy);
        return static_cast<double>(std::max(ax, ay)) +
               (kSqrt2 - 1.0) * static_cast<double>(std::min(ax, ay));
    };
    static constexpr std::int32_t kDx[8] = {1, 1, 0, -1, -1, -1, 0, 1};
    static constexpr std::int32_t kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
    const TableJumper jumper(pg, ws.table.data(), problem.motion.corner, problem.goal);
    JumpNode* const nodes = ws.nodes.data();
    const std::uint32_t open_mark = ws.nodes.open(), closed_mark = ws.nodes.closed();
    JumpOpenList& open = ws.open;

    nodes[start] = {0.0, -1, open_mark << 4 | static_cast<std::uint32_t>(kNone)};
    open.push({h(problem.start.x + 1, problem.start.y + 1), 0.0, start});
    std::uint64_t expansions = 0, generated = 1;
    bool found = false;
    SearchPoll poll_stop(context.stop, kPollEvery);
    result.stop_reason = StopReason::Completed;
    while (!open.empty()) {
        const std::int32_t u = open.pop().node();
        JumpNode& nu = nodes[u];
        if ((nu.mark >> 4) == closed_mark) continue;  // a stale entry
        nu.mark |= 1u << 4;
        ++expansions;
        if (u == goal) {
            found = true;
            break;
        }
        if (const auto why = poll_stop()) {
            result.stop_reason = *why;
            break;
        }
        const double gu = nu.g;
        const std::int32_t ux = u % pitch, uy = u / pitch;
        for (unsigned m = jumper.successors(u, static_cast<int>(nu.mark & 15u)); m != 0;
             m &= m - 1) {
            const int d = std::countr_zero(m);
            const std::int32_t k = jumper.jump(u, ux, uy, d);
            if (k == 0) continue;
            const std::int32_t v = u + k * jumper.offset(d);
            const double gv = gu + static_cast<double>(k) * step_length(d);
            if (!reach(nodes[v], gv, u, d, open_mark, closed_mark)) continue;
            open.push({gv + h(ux + k * kDx[d], uy + k * kDy[d]), gv, v});
            ++generated;
        }
    }
    result.stats.expansions = expansions;
    result.stats.generated = generated;

    detail::finish_jump_search(
        found, found ? nodes[goal].g : 0.0, [nodes](std::int32_t v) { return nodes[v].parent; }, pg,
        goal, problem, ws.points, result);
    result.stats.runtime_ms = (steady_seconds() - t0 - pre_s) * 1000.0;
    return result;
}

}  // namespace saco::detail
