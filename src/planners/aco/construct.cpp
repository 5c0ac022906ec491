// One ant's walk from the start: the transition rule (Eq. 12, or Eq. 28 with the turning and
// safety factors), Ant Colony System's greedy choice with probability q0, the turn limit
// (Eq. 5), the range limit (Eq. 4), the taboo list, and steps back out of dead ends.

#include <algorithm>
#include <bit>
#include <limits>

#include "ant_rng.hpp"
#include "engine.hpp"
#include "saco/core/rng.hpp"

namespace saco::aco::detail {

void Engine::prepare_scratch(int threads) {
    const auto n = static_cast<std::size_t>(pg.size());
    scratch.resize(static_cast<std::size_t>(threads));
    for (auto& s : scratch) {
        s.stamp.assign(n, 0);
        s.mark = 0;
        s.used = 0;
        s.iteration = ~std::uint64_t{0};
    }
    ants.assign(static_cast<std::size_t>(cfg.ants), Ant{});
    fitness.assign(static_cast<std::size_t>(cfg.ants), 0.0);
}

// The inner loop: table lookups, multiply-adds and one roulette per move.
void Engine::construct(std::uint64_t seed, std::uint64_t iteration, int ant_index, int thread,
                       Ant& ant, double q0) {
    Scratch& s = scratch[static_cast<std::size_t>(thread)];
    if (s.iteration != iteration) {  // this thread's first ant of the iteration
        s.iteration = iteration;
        s.used = 0;
    }
    // Room for the longest simple path after the paths already in the arena (grown rarely:
    // the arena settles at what one thread's ants walk in an iteration).
    if (s.cells.size() < s.used + path_capacity) {
        const std::size_t size = std::max(s.used + path_capacity, 2 * s.cells.size());
        s.cells.resize(size);
        s.dirs.resize(size);
    }
    AntRng rng(derive_seed(seed, iteration, static_cast<std::uint64_t>(ant_index)));
    if (++s.mark == 0) {  // stamp wrap-around: clear once every 2^32 ants
        std::fill(s.stamp.begin(), s.stamp.end(), 0u);
        s.mark = 1;
    }
    const std::uint32_t mark = s.mark;
    std::uint32_t* stamp = s.stamp.data();
    const std::uint8_t* masks = mask.data();
    const std::int32_t* rows = row_of.data();
    const float* w_edge = weight.data();

    // The arena has room for the longest simple path, so the walk writes through raw pointers
    // and the counters stay in registers.
    std::int32_t* cells = s.cells.data() + s.used;
    std::uint8_t* moves = s.dirs.data() + s.used;
    double length = 0.0;
    int turned = 0;
    std::int64_t steps = 0;
    std::int64_t walked = 0;
    bool backtracked = false;
    bool reached = false;
    bool dead_end = false;
    const bool backtrack = cfg.backtrack;

    std::int32_t cur = start;
    int prev = -1;
    stamp[cur] = mark;
    cells[0] = cur;
    for (;;) {
        if (cur == goal) {
            reached = true;
            break;
        }
        if (walked >= max_steps) break;
        int dirs[8];
        int turns[8];
        int n = 0;
        for (unsigned m = masks[cur]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            if (stamp[cur + off[d]] == mark) continue;  // taboo list
            const int t = prev < 0 ? 0 : turn_units(prev, d);
            if (t > max_turn_units) continue;  // Eq. 5: theta_i <= theta_max
            dirs[n] = d;
            turns[n] = t;
            ++n;
        }
        if (n == 0) {
            if (!backtrack || steps == 0) {  // dead end: the ant stops (Eqs. 18-19 penalise it)
                dead_end = true;
                break;
            }
            // Backtracking: step back to the previous cell. The cell left stays on the taboo
            // list, so the ant never re-enters the dead end and the path stays simple.
            --steps;
            const int back = moves[steps];
            length -= step_length(back);
            cur = cells[steps];
            prev = steps > 0 ? moves[steps - 1] : -1;
            if (prev >= 0) turned -= turn_units(prev, back);
            ++walked;
            backtracked = true;
            continue;
        }
        int pick = 0;
        if (n > 1) {
            // Eq. 12 / Eq. 28: weight = tau^alpha eta^beta (cached per edge) * mu^gamma phi^eps.
            const double(*f)[9] = factor[prev < 0 ? 0 : 1];
            const float* row = w_edge + static_cast<std::size_t>(rows[cur]) * 8;
            double w[8];
            double total = 0.0;
            for (int k = 0; k < n; ++k) {
                w[k] = static_cast<double>(row[dirs[k]]) * f[turns[k]][n];
                total += w[k];
            }
            if (!(total > 0.0) || !(total < std::numeric_limits<double>::infinity())) {
                pick = static_cast<int>(rng.below(static_cast<std::uint64_t>(n)));
            } else if (q0 > 0.0 && rng.uniform01() < q0) {
                // ACS pseudo-random proportional rule: take the best candidate (first on ties).
                for (int k = 1; k < n; ++k) {
                    if (w[k] > w[pick]) pick = k;
                }
            } else {
                const double target = rng.uniform01() * total;
                double acc = 0.0;
                pick = -1;
                for (int k = 0; k < n; ++k) {
                    acc += w[k];
                    if (target < acc) {
                        pick = k;
                        break;
                    }
                }
                if (pick < 0) {  // rounding: the target fell past the last partial sum
                    pick = n - 1;
                    while (pick > 0 && w[pick] <= 0.0) --pick;
                }
            }
        }
        const int d = dirs[pick];
        moves[steps] = static_cast<std::uint8_t>(d);
        turned += turns[pick];
        length += step_length(d);
        cur += off[d];
        stamp[cur] = mark;
        ++steps;
        ++walked;
        cells[steps] = cur;
        prev = d;
        if (length > max_length) break;  // Eq. 4: over the range limit, failed
    }
    if (backtracked) {  // the same sum, in path order, as a walk without steps back would give
        length = 0.0;
        for (std::int64_t i = 0; i < steps; ++i) length += step_length(moves[i]);
    }
    ant.arena = static_cast<std::uint16_t>(thread);
    ant.offset = s.used;
    s.used += static_cast<std::size_t>(steps) + 1;
    ant.length = length;
    ant.turn_units = turned;
    ant.steps = static_cast<std::uint32_t>(steps);
    ant.walked = static_cast<std::uint32_t>(walked);
    ant.reached = reached;
    ant.dead_end = dead_end;
}

}  // namespace saco::aco::detail
