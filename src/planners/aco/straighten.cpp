// Procedure step (5) of the paper's Section 4, read on the grid: the iteration's best path is
// straightened before it is compared with the best so far. A stretch between two of its cells
// is replaced by a straight-then-diagonal (or diagonal-then-straight) run of legal moves when
// that is shorter, or as long with fewer turns; the result stays a walk of the move graph the
// ants use (motion model, pocket rule, corridor), within the turn limit, and simple.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <unordered_set>

#include "engine.hpp"
#include "saco/planners/aco/heuristics.hpp"

namespace saco::aco::detail {

namespace {

// Direction of a unit step (motion.hpp: 0 E, 1 SE, 2 S, 3 SW, 4 W, 5 NW, 6 N, 7 NE; y down).
int dir_of(int sx, int sy) {
    static constexpr int kDir[3][3] = {{5, 6, 7}, {4, -1, 0}, {3, 2, 1}};  // [sy + 1][sx + 1]
    return kDir[sy + 1][sx + 1];
}

constexpr int kWindow = 64;  // farthest stretch tried from one cell: bounds the work on long paths

}  // namespace

bool Engine::straighten(std::vector<std::uint8_t>& dirs) const {
    const auto n = static_cast<std::int64_t>(dirs.size());
    if (n < 2) return false;
    std::vector<std::int32_t> cells(static_cast<std::size_t>(n) + 1);
    cells[0] = start;
    for (std::int64_t i = 0; i < n; ++i)
        cells[static_cast<std::size_t>(i) + 1] = cells[static_cast<std::size_t>(i)] + off[dirs[i]];

    const auto turns = [&](int a, int b) { return a < 0 || b < 0 ? 0 : int(turn_table[a][b]); };
    const auto legal_turn = [&](int a, int b) { return a < 0 || turns(a, b) <= max_turn_units; };
    // Two runs from a to b: `first` then `second` direction (counts na, nb); empty when illegal.
    std::vector<std::uint8_t> run;
    const auto try_run = [&](std::int32_t a, int da, int na, int db, int nb) -> bool {
        run.clear();
        std::int32_t c = a;
        for (int k = 0; k < na + nb; ++k) {
            const int d = k < na ? da : db;
            if (!((mask[static_cast<std::size_t>(c)] >> d) & 1u)) return false;
            run.push_back(static_cast<std::uint8_t>(d));
            c += off[d];
        }
        return true;
    };

    // Under costs a stretch is weighed by its cost (the colony's objective): a run replaces it
    // when it is cheaper, or as cheap with fewer turns.
    std::vector<double> cost_to;
    if (costed) {
        cost_to.assign(static_cast<std::size_t>(n) + 1, 0.0);
        for (std::int64_t k = 0; k < n; ++k)
            cost_to[static_cast<std::size_t>(k) + 1] =
                cost_to[static_cast<std::size_t>(k)] +
                move_cost(cells[static_cast<std::size_t>(k) + 1],
                          dirs[static_cast<std::size_t>(k)]);
    }
    const auto run_cost = [&](std::int32_t a) {
        double total = 0.0;
        for (const std::uint8_t d : run) total += move_cost(a += off[d], d);
        return total;
    };

    // Prefix sums, so a stretch's length and inner turns cost O(1) to look up.
    std::vector<double> len_to(static_cast<std::size_t>(n) + 1, 0.0);
    std::vector<int> turns_to(static_cast<std::size_t>(n) + 1, 0);  // turns between moves < k
    for (std::int64_t k = 0; k < n; ++k) {
        len_to[static_cast<std::size_t>(k) + 1] =
            len_to[static_cast<std::size_t>(k)] + step_length(dirs[static_cast<std::size_t>(k)]);
        turns_to[static_cast<std::size_t>(k) + 1] =
            turns_to[static_cast<std::size_t>(k)] +
            (k > 0 ? turns(dirs[static_cast<std::size_t>(k) - 1], dirs[static_cast<std::size_t>(k)])
                   : 0);
    }

    std::vector<std::uint8_t> out;
    out.reserve(dirs.size());
    bool changed = false;
    std::int64_t i = 0;
    while (i < n) {
        const int prev = out.empty() ? -1 : out.back();
        bool replaced = false;
        const Cell ci = pg.cell(cells[static_cast<std::size_t>(i)]);
        for (std::int64_t j = std::min(n, i + kWindow); j >= i + 2 && !replaced; --j) {
            const Cell cj = pg.cell(cells[static_cast<std::size_t>(j)]);
            const int dx = cj.x - ci.x, dy = cj.y - ci.y;
            const int ax = std::abs(dx), ay = std::abs(dy);
            const int sx = (dx > 0) - (dx < 0), sy = (dy > 0) - (dy < 0);
            const int diag = std::min(ax, ay), straight = std::max(ax, ay) - diag;
            const int dd = diag > 0 ? dir_of(sx, sy) : -1;
            const int ds = straight > 0 ? (ax > ay ? dir_of(sx, 0) : dir_of(0, sy)) : -1;
            // The stretch as it is: length and turns, the joins to the moves around it included.
            const double old_len =
                len_to[static_cast<std::size_t>(j)] - len_to[static_cast<std::size_t>(i)];
            const int next = j < n ? int(dirs[static_cast<std::size_t>(j)]) : -1;
            // Turns inside the stretch (between its moves), plus the joins at both ends.
            const int old_turns = turns_to[static_cast<std::size_t>(j)] -
                                  turns_to[static_cast<std::size_t>(i) + 1] +
                                  turns(prev, dirs[static_cast<std::size_t>(i)]) +
                                  turns(dirs[static_cast<std::size_t>(j) - 1], next);
            const double new_len = diag * std::sqrt(2.0) + straight;
            if (new_len > old_len + 1e-9) continue;  // the stretch is not an octile path anyway
            for (int order = 0; order < 2 && !replaced; ++order) {
                const bool ok = order == 0 ? try_run(cells[i], ds, straight, dd, diag)
                                           : try_run(cells[i], dd, diag, ds, straight);
                if (!ok) continue;
                int new_turns = turns(prev, run.front()) + turns(run.back(), next);
                bool within = legal_turn(prev, run.front()) && legal_turn(run.back(), next);
                for (std::size_t k = 1; k < run.size(); ++k) {
                    new_turns += turns(run[k - 1], run[k]);
                    within = within && legal_turn(run[k - 1], run[k]);
                }
                if (!within) continue;
                if (costed) {
                    const double old_cost =
                        cost_to[static_cast<std::size_t>(j)] - cost_to[static_cast<std::size_t>(i)];
                    const double new_cost = run_cost(cells[static_cast<std::size_t>(i)]);
                    const double tol = 1e-12 * std::max(1.0, old_cost);
                    if (new_cost > old_cost + tol) continue;
                    if (!(new_cost < old_cost - tol || new_turns < old_turns)) continue;
                    out.insert(out.end(), run.begin(), run.end());
                    i = j;
                    replaced = true;
                    changed = true;
                    continue;
                }
                if (new_len < old_len - 1e-9 || new_turns < old_turns) {
                    out.insert(out.end(), run.begin(), run.end());
                    i = j;
                    replaced = true;
                    changed = true;
                }
            }
        }
        if (!replaced) out.push_back(dirs[static_cast<std::size_t>(i++)]);
    }
    if (!changed) return false;
    // Keep the path simple: a run may cross the rest of the path.
    std::unordered_set<std::int32_t> seen;
    std::int32_t c = start;
    seen.insert(c);
    for (const std::uint8_t d : out) {
        c += off[d];
        if (!seen.insert(c).second) return false;
    }
    dirs.swap(out);
    return true;
}

}  // namespace saco::aco::detail
