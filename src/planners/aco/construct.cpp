// One ant's walk from the start: the transition rule (Eq. 12, or Eq. 28 with the turning and
// safety factors), Ant Colony System's greedy choice with probability q0, the turn limit
// (Eq. 5), the range limit (Eq. 4), the taboo list, and steps back out of dead ends.

#include <algorithm>
#include <array>
#include <bit>
#include <limits>

#include "ant_rng.hpp"
#include "engine.hpp"
#include "saco/core/rng.hpp"

namespace saco::aco::detail {

namespace {

// The eight neighbours of a cell on the taboo list, as direction bits (motion.hpp: 0 E, 1 SE,
// 2 S, 3 SW, 4 W, 5 NW, 6 N, 7 NE; y grows southwards), without branches: a blocked neighbour's
// stamp is never an ant's mark, and its move is not in the mask anyway. Eight scalar loads at
// fixed displacements from the rows above and below: a wide load over the 3x3 block would
// cover the cells written in the last steps and wait for their stores (measured: 20% slower on
// 40x40 despite fewer instructions).
inline unsigned taboo_bits(const std::uint32_t* stamp, std::int32_t cur, std::int32_t pitch,
                           std::uint32_t mark) {
    const std::uint32_t* c = stamp + cur;
    const std::uint32_t* up = c - pitch;
    const std::uint32_t* dn = c + pitch;
    return static_cast<unsigned>(c[1] == mark) | static_cast<unsigned>(dn[1] == mark) << 1 |
           static_cast<unsigned>(dn[0] == mark) << 2 | static_cast<unsigned>(dn[-1] == mark) << 3 |
           static_cast<unsigned>(c[-1] == mark) << 4 | static_cast<unsigned>(up[-1] == mark) << 5 |
           static_cast<unsigned>(up[0] == mark) << 6 | static_cast<unsigned>(up[1] == mark) << 7;
}

// Bits set in a byte (std::popcount is a library call without -mpopcnt).
constexpr std::array<std::uint8_t, 256> kBits = [] {
    std::array<std::uint8_t, 256> t{};
    for (int i = 0; i < 256; ++i)
        t[static_cast<std::size_t>(i)] =
            static_cast<std::uint8_t>(std::popcount(static_cast<unsigned>(i)));
    return t;
}();

}  // namespace

void Engine::prepare_scratch(int threads) {
    const auto n = static_cast<std::size_t>(pg.size());
    scratch.resize(static_cast<std::size_t>(threads));
    for (auto& s : scratch) {
        s.stamp.reset_zero(n);
        s.mark = 0;
        s.used = 0;
        s.iteration = ~std::uint64_t{0};
        // The arena's room for one longest path, taken here between set-up polls rather than
        // by the first ant (megabytes of first-touched pages on a large map).
        if (s.dirs.size() < path_capacity &&
            !assign_polled(s.dirs, path_capacity, std::uint8_t{0}, setup_poll))
            return;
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
    if (s.dirs.size() < s.used + path_capacity) {
        const std::size_t size = std::max(s.used + path_capacity, 2 * s.dirs.size());
        s.dirs.resize(size);
    }
    AntRng rng(derive_seed(seed, iteration, static_cast<std::uint64_t>(ant_index)));
    if (++s.mark == 0) {  // stamp wrap-around: clear once every 2^32 ants
        std::fill(s.stamp.data(), s.stamp.data() + s.stamp.size(), 0u);
        s.mark = 1;
    }
    const std::uint32_t mark = s.mark;
    std::uint32_t* stamp = s.stamp.data();
    const std::uint8_t* masks = mask.data();
    const std::int32_t* rows = row_of.data();
    const float* w_edge = weight.data();

    // The arena has room for the longest simple path, so the walk writes through raw pointers
    // and the counters stay in registers.
    std::uint8_t* moves = s.dirs.data() + s.used;
    double length = 0.0;
    int turned = 0;
    std::int64_t steps = 0;
    std::int64_t walked = 0;
    bool backtracked = false;
    bool reached = false;
    bool dead_end = false;
    const bool backtrack = cfg.backtrack;

    // Turn units from the previous move (row 8: no previous move) and the moves Eq. 5 allows.
    const std::uint8_t(*turn)[8] = turn_table;
    const std::uint8_t* turn_ok = turn_allowed;
    std::int32_t o[8];
    for (int d = 0; d < 8; ++d) o[d] = off[static_cast<std::size_t>(d)];
    const std::int32_t pitch = pg.pitch();

    std::int32_t cur = start;
    int prev = 8;
    stamp[cur] = mark;
    for (;;) {
        if (cur == goal) {
            reached = true;
            break;
        }
        if (walked >= max_steps) break;
        // Candidates: legal moves into cells not on the taboo list, within the turn limit.
        const unsigned taboo = taboo_bits(stamp, cur, pitch, mark);
        const unsigned cand = masks[cur] & turn_ok[prev] & ~taboo;
        if (cand == 0) {
            if (!backtrack || steps == 0) {  // dead end: the ant stops (Eqs. 18-19 penalise it)
                dead_end = true;
                break;
            }
            // Backtracking: step back to the previous cell. The cell left stays on the taboo
            // list, so the ant never re-enters the dead end and the path stays simple.
            --steps;
            const int back = moves[steps];
            length -= step_length(back);
            cur -= o[back];
            prev = steps > 0 ? moves[steps - 1] : 8;
            if (prev != 8) turned -= turn[prev][back];
            ++walked;
            backtracked = true;
            continue;
        }
        int d;
        if ((cand & (cand - 1)) == 0) {
            d = std::countr_zero(cand);  // one candidate: no choice to draw
        } else {
            // Eq. 12 / Eq. 28: weight = tau^alpha eta^beta (the row) * mu^gamma phi^epsilon,
            // over all eight directions at once (0 where there is no candidate): the sums and
            // the partial sums of the roulette are those of the candidates alone, in the same
            // order, since adding 0 changes no sum.
            const int n = kBits[cand];
            const double* f = move_factor[n][prev];  // mu^gamma phi^epsilon of each move
            const float* row = w_edge + static_cast<std::size_t>(rows[cur]) * 8;
            double w[8];
            for (int c = 0; c < 8; ++c)
                w[c] = ((cand >> c) & 1u) ? static_cast<double>(row[c]) * f[c] : 0.0;
            double total = 0.0;
            for (int c = 0; c < 8; ++c) total += w[c];
            if (!(total > 0.0) || !(total < std::numeric_limits<double>::infinity())) {
                // No usable weight: a uniform pick among the candidates.
                unsigned m = cand;
                for (auto k = rng.below(static_cast<std::uint64_t>(n)); k > 0; --k) m &= m - 1;
                d = std::countr_zero(m) & 7;  // m != 0: k < n
            } else {
                // One uniform serves both draws: below q0 it takes Ant Colony System's greedy
                // move (the best candidate); above, (u - q0) / (1 - q0) is again uniform on
                // [0, 1) and spins the roulette. Ties for the best are broken by u / q0, itself
                // uniform on [0, 1): a fixed order (E, SE, S first) would pull every greedy ant
                // the same way on a symmetric map.
                const double u = rng.uniform01();
                if (u < q0) {
                    double top = 0.0;
                    for (int c = 0; c < 8; ++c) top = std::max(top, w[c]);
                    unsigned tied = 0;
                    for (int c = 0; c < 8; ++c)
                        tied |= static_cast<unsigned>(w[c] == top && top > 0.0) << c;
                    const int ties = kBits[tied & 0xffu];
                    if (ties <= 1) {
                        d = std::countr_zero(tied | 0x100u) & 7;
                    } else {
                        auto k = std::min(static_cast<int>(u / q0 * ties), ties - 1);
                        unsigned m = tied;
                        for (; k > 0; --k) m &= m - 1;
                        d = std::countr_zero(m) & 7;
                    }
                } else {
                    const double target = (q0 > 0.0 ? (u - q0) / (1.0 - q0) : u) * total;
                    double acc = 0.0;
                    d = -1;
                    for (int c = 0; c < 8; ++c) {
                        acc += w[c];
                        if (target < acc) {
                            d = c;
                            break;
                        }
                    }
                    if (d < 0) {  // rounding: the target fell past the last partial sum
                        d = 7;
                        while (d > 0 && w[d] <= 0.0) --d;
                    }
                }
            }
        }
        moves[steps] = static_cast<std::uint8_t>(d);
        turned += turn[prev][d];
        length += step_length(d);
        cur += o[d];
        stamp[cur] = mark;
        ++steps;
        ++walked;
        prev = d;
        if (length > max_length) break;  // Eq. 4: over the range limit, failed
    }
    if (backtracked) {  // the same sum, in path order, as a walk without steps back would give
        length = 0.0;
        for (std::int64_t i = 0; i < steps; ++i) length += step_length(moves[i]);
    }
    // Under costs a path that reached the goal is weighed by its cost from here on (fitness,
    // deposits, the best); the walk's length served Eq. 4 and the diagnosis of the others.
    if (costed && reached) length = objective_of(moves, steps);
    ant.arena = static_cast<std::uint16_t>(thread);
    ant.offset = s.used;
    s.used += static_cast<std::size_t>(steps);
    ant.length = length;
    ant.turn_units = turned;
    ant.steps = static_cast<std::uint32_t>(steps);
    ant.walked = static_cast<std::uint32_t>(walked);
    ant.reached = reached;
    ant.dead_end = dead_end;
}

}  // namespace saco::aco::detail
