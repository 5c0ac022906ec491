#include "saco/planners/aco/colony.hpp"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/rng.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/detail/padded_grid.hpp"

namespace saco::aco {

namespace {

constexpr int kMaxThreads = 64;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// A fixed set of workers created once per run() (so once per plan() call, not per iteration).
// run(count, job) runs job(begin, end, thread) over ranges that cover 0..count-1 once. Ranges
// are claimed guided-style: a claim takes 1/(2 x threads) of what is left, so the first claims
// are large (few atomic operations per iteration) and the last ones are single items (a core
// that finishes early waits for at most one ant, not for a block of a dozen: with 100 ants in
// 8 fixed blocks the tail cost ~10% of a 40x40 iteration). Ranges are claimed from a ticket
// that carries the dispatch generation: the caller (thread 0) works too and waits only for
// ranges already claimed, never for a worker that was not scheduled in time (a late worker finds
// a stale generation and goes back to waiting).
// Waits spin (pause) while they are short, as they are when each thread has a core: the gap
// between dispatches on the paper's maps is a few microseconds, an iteration ~70 us, and a futex
// wake-up costs as much. A wait over kCallerSpinSeconds means a thread is not running, usually
// because the scheduler put both on one core after another process ran: the caller then sleeps
// until its workers finish, and an idle worker yields between spins and sleeps after
// kSpinSeconds, so that neither keeps the other off a shared core for a whole time slice.
// Measured on 40x40 (M 100, T 4000, two threads): with a 30 ms process started beside the run,
// 455-490 ms against 540-590 ms for plain spinning; with a niced background job, 341-344 ms
// against 362-448 ms; undisturbed, the same.
class WorkerPool {
  public:
    explicit WorkerPool(int threads)
        : n_(threads),
          oversubscribed_(static_cast<unsigned>(threads) > std::thread::hardware_concurrency()) {
        for (int t = 1; t < n_; ++t) workers_.emplace_back([this, t] { loop(t); });
    }
    ~WorkerPool() {
        quit_.store(true);
        dispatch_.fetch_add(1);
        { std::lock_guard<std::mutex> lock(mutex_); }
        wake_.notify_all();
        for (auto& w : workers_) w.join();
    }
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int size() const { return n_; }

    template <class Job>
    void run(std::uint32_t count, Job& job) {
        if (n_ == 1 || count <= 1) {
            if (count > 0) job(0, count, 0);
            return;
        }
        generation_ = (generation_ + 1) & kGenMask;
        job_ = &job;
        call_ = [](void* j, std::uint32_t begin, std::uint32_t end, int t) {
            (*static_cast<Job*>(j))(begin, end, t);
        };
        done_.store(0, std::memory_order_relaxed);
        ticket_.store(generation_ << 40 | std::uint64_t{count} << 20, std::memory_order_release);
        dispatch_.fetch_add(1);  // seq_cst: ordered before the read of sleeping_ below
        if (sleeping_.load() > 0) {
            { std::lock_guard<std::mutex> lock(mutex_); }
            wake_.notify_all();
        }
        const std::uint32_t need = count - work(generation_, 0);
        const double t0 = steady_seconds();
        for (int spins = 1; done_.load(std::memory_order_acquire) != need; ++spins) {
            pause(spins, 4096);
            if ((spins & 63) == 0 && steady_seconds() - t0 > kCallerSpinSeconds) {
                // A worker holds a range but does not run: it shares this core or its core was
                // taken. Spinning would keep it off a shared core for a whole time slice.
                std::unique_lock<std::mutex> lock(mutex_);
                caller_waiting_.store(true);
                finished_.wait(lock, [&] { return done_.load() == need; });
                caller_waiting_.store(false);
                break;
            }
        }
    }

  private:
    // One short-wait step. Yielding hands the core to any runnable process, even a niced one,
    // for a whole time slice (measured: yielding in short waits made two threads 35% slower on
    // 40x40 beside a background job), so a pool that fits the cores only pauses; one with more
    // threads than cores yields after `patience` spins, so a descheduled thread gets the core it
    // waits for.
    void pause(int spins, int patience) const {
        if (oversubscribed_ && spins >= patience) {
            std::this_thread::yield();
        } else {
            cpu_relax();
        }
    }

    // The ticket alone decides: a range is claimed by a successful CAS on an open ticket of this
    // generation, so job_ and call_ are read only while the caller waits for that range. Returns
    // the number of items this thread ran; workers publish theirs in done_.
    std::uint32_t work(std::uint64_t gen, int t) {
        std::uint32_t ran = 0;
        std::uint64_t cur = ticket_.load(std::memory_order_acquire);
        const auto share = static_cast<std::uint64_t>(2 * n_);
        for (;;) {
            const std::uint64_t begin = cur & kField;
            const std::uint64_t count = (cur >> 20) & kField;
            if ((cur >> 40) != gen || begin >= count) break;
            const std::uint64_t take = std::max<std::uint64_t>(1, (count - begin) / share);
            if (!ticket_.compare_exchange_weak(cur, cur + take, std::memory_order_acq_rel,
                                               std::memory_order_acquire))
                continue;
            call_(job_, static_cast<std::uint32_t>(begin), static_cast<std::uint32_t>(begin + take),
                  t);
            ran += static_cast<std::uint32_t>(take);
            cur = ticket_.load(std::memory_order_acquire);
        }
        if (t != 0 && ran > 0) {
            done_.fetch_add(ran);  // seq_cst: ordered before the read of caller_waiting_
            if (caller_waiting_.load()) {
                { std::lock_guard<std::mutex> lock(mutex_); }
                finished_.notify_one();
            }
        }
        return ran;
    }

    void loop(int t) {
        std::uint64_t seen = 0;
        for (;;) {
            const double t0 = steady_seconds();
            for (int spins = 1; dispatch_.load(std::memory_order_acquire) == seen; ++spins) {
                pause(spins, 2048);
                if ((spins & 63) == 0) {
                    const double waited = steady_seconds() - t0;
                    if (waited > kSpinSeconds) break;
                    if (waited > kCallerSpinSeconds) std::this_thread::yield();
                }
            }
            if (dispatch_.load(std::memory_order_acquire) == seen) {
                std::unique_lock<std::mutex> lock(mutex_);
                sleeping_.fetch_add(1);
                wake_.wait(lock, [&] { return dispatch_.load() != seen; });
                sleeping_.fetch_sub(1);
            }
            seen = dispatch_.load(std::memory_order_acquire);
            if (quit_.load()) return;
            // The ticket's generation tells whether this dispatch is still open.
            const std::uint64_t gen = ticket_.load(std::memory_order_acquire) >> 40;
            work(gen, t);
        }
    }

    static constexpr std::uint64_t kField = (1u << 20) - 1;  // task index and count: 20 bits
    static constexpr std::uint64_t kGenMask = (1u << 24) - 1;
    static constexpr double kSpinSeconds = 2e-3;
    // The caller's wait at the end of a dispatch is normally the tail of one ant (1-5 us on
    // the paper's maps); far longer means the worker is not running.
    static constexpr double kCallerSpinSeconds = 100e-6;

    int n_;
    bool oversubscribed_;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable finished_;  // the caller's sleep at the end of a dispatch
    std::uint64_t generation_ = 0;      // written by the caller only
    // The caller writes the ticket, the workers claim from it and count into done_: separate
    // cache lines, so claiming does not invalidate the line the caller polls.
    alignas(64) std::atomic<std::uint64_t> dispatch_{0};
    alignas(64) std::atomic<std::uint64_t> ticket_{0};  // generation << 40 | count << 20 | next
    alignas(64) std::atomic<std::uint32_t> done_{0};
    alignas(64) std::atomic<int> sleeping_{0};
    std::atomic<bool> caller_waiting_{false};
    std::atomic<bool> quit_{false};
    // Published by the release store of ticket_, read by workers after claiming a task.
    void* job_ = nullptr;
    void (*call_)(void*, std::uint32_t, std::uint32_t, int) = nullptr;
};

// Per-ant random stream: xoshiro256** seeded by splitmix64 from derive_seed(seed, iteration,
// ant). Seeding mt19937_64 per ant (saco::Rng) costs more than a whole ant walk on the paper's
// maps; xoshiro is fully specified too, so a seed still means the same numbers everywhere.
class AntRng {
  public:
    explicit AntRng(std::uint64_t seed) {
        for (auto& w : s_) {
            seed += 0x9e3779b97f4a7c15ULL;
            w = mix64(seed);
        }
    }
    std::uint64_t next() {
        const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = std::rotl(s_[3], 45);
        return result;
    }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [0, n) (Lemire's multiply-shift).
    std::uint64_t below(std::uint64_t n) {
        __extension__ using U128 = unsigned __int128;
        return static_cast<std::uint64_t>((static_cast<U128>(next()) * n) >> 64);
    }

  private:
    std::uint64_t s_[4];
};

// What the caller reads of an ant, written only by the thread that walked it: 32 bytes, two to
// a cache line, since every line crosses from that core to the caller each iteration. The path
// itself lives in the walking thread's arena (Scratch) and stays in that core's cache; only the
// depositors' paths cross. Steps and walked fit 32 bits: grids stay below 2^31 cells and an
// ant leaves each cell at most twice.
struct alignas(32) Ant {
    double length = 0.0;
    std::uint64_t offset = 0;     // where in the arena the path starts
    std::uint32_t steps = 0;      // moves of the path (cells - 1)
    std::uint32_t walked = 0;     // moves made, steps back included (the work of the ant)
    std::int32_t turn_units = 0;  // total turning / 45 degrees (Eq. 9)
    std::uint16_t arena = 0;      // thread whose Scratch holds the path
    bool reached = false;
    bool dead_end = false;
};
static_assert(sizeof(Ant) == 32);

// Per thread; aligned so that one thread's mark never shares a cache line with another's.
struct alignas(64) Scratch {
    std::vector<std::uint32_t> stamp;  // visited stamps: the taboo list without clearing
    std::uint32_t mark = 0;
    // The paths of the ants this thread walked in `iteration`, back to back: cells (padded
    // indices, start first) and dirs (dirs[i] = move from cells[i] to cells[i + 1]).
    std::vector<std::int32_t> cells;
    std::vector<std::uint8_t> dirs;
    std::size_t used = 0;
    std::uint64_t iteration = ~std::uint64_t{0};
};

// The best path so far, owned by the caller.
struct BestPath {
    std::vector<std::int32_t> cells;
    std::vector<std::uint8_t> dirs;
    std::int64_t steps = 0;
    double length = 0.0;
    int turn_units = 0;
};

}  // namespace

struct Colony::Engine {
    explicit Engine(const ColonyConfig& c) : cfg(c) {}

    ColonyConfig cfg;
    detail::PaddedGrid pg;
    std::int32_t start = 0;
    std::int32_t goal = 0;
    bool reachable = false;
    int max_turn_units = 4;
    double max_length = std::numeric_limits<double>::infinity();
    std::int64_t max_steps = std::numeric_limits<std::int64_t>::max();
    double q_eff = 1.0;  // Q of Eq. 17, times d* when deposit_scale = Octile
    std::array<std::int32_t, 8> off{};

    std::vector<std::uint8_t> mask;    // allowed moves per cell (motion, pockets, pruning)
    std::vector<std::int32_t> active;  // cells with at least one allowed move
    std::vector<double> eta_pow;       // eta^beta per (cell, dir): Eq. 13 or Eq. 25
    std::vector<double> tau;           // pheromone per directed edge (cell, dir)
    std::vector<double> weight;        // cached tau^alpha * eta^beta per edge
    std::vector<double> dtau;          // deposits of the current update, zeroed by the sweep
    // The edges the sweep visits: an edge whose update left it unchanged and that received no
    // deposit is at a fixed point of Eqs. 15 / 20 (the update is a function of tau and dtau
    // alone), so it leaves the list until a deposit brings it back. After the first iterations
    // most edges sit at the floor tau_min, and the sweep costs what the paths deposit, not what
    // the map holds: the same values as a sweep of every edge, in less time.
    std::vector<std::uint32_t> live;
    std::vector<std::uint8_t> is_live;     // per edge: on `live`
    std::vector<std::uint32_t> live_kept;  // per sweep block: live edges it kept
    double factor[2][5][9] = {};           // [has previous move][turn units][candidates]:
                                           // mu^gamma (Eq. 27) * phi^epsilon (Eq. 24)
    std::vector<Scratch> scratch;
    std::vector<Ant> ants;
    std::vector<double> fitness;    // per ant, written by the caller's reduction only
    std::size_t path_capacity = 1;  // cells of the longest simple path, + 1

    double tau_pow(double t) const {
        const double a = cfg.alpha;
        if (a == 1.0) return t;
        if (a == 2.0) return t * t;
        if (a == 3.0) return t * t * t;
        if (a == 0.0) return 1.0;
        return det_pow(t, a);
    }

    void prepare(const Problem& problem, int threads);
    void construct(std::uint64_t seed, std::uint64_t iteration, int ant_index, int thread, Ant& ant,
                   double q0);
    const std::int32_t* cells_of(const Ant& a) const {
        return scratch[a.arena].cells.data() + a.offset;
    }
    const std::uint8_t* dirs_of(const Ant& a) const {
        return scratch[a.arena].dirs.data() + a.offset;
    }
    void deposit_path(const std::int32_t* cells, const std::uint8_t* dirs, std::int64_t steps,
                      double length);
    void make_live(std::size_t edge) {
        if (!is_live[edge]) {
            is_live[edge] = 1;
            live.push_back(static_cast<std::uint32_t>(edge));
        }
    }
    // Updates the live edges [begin, end) and compacts the ones still live to the front of the
    // range; returns how many it kept. join_live() closes the gaps between blocks.
    std::uint32_t sweep(std::size_t begin, std::size_t end);
    void join_live(std::uint32_t blocks);
    void sweep_all() {
        live_kept.assign(1, sweep(0, live.size()));
        join_live(1);
    }
};

// --- Preparation: everything the inner loop looks up, computed once per plan() call. ---------

void Colony::Engine::prepare(const Problem& problem, int threads) {
    pg.assign(problem.grid);
    const auto n = static_cast<std::size_t>(pg.size());
    if (n > std::numeric_limits<std::uint32_t>::max() / 8)  // live edges are 32-bit indices
        throw LimitError("colony: the map has more than 2^29 cells");
    start = pg.index(problem.start);
    goal = pg.index(problem.goal);
    for (int d = 0; d < 8; ++d) off[d] = pg.offset(d);
    max_turn_units = std::clamp(
        static_cast<int>(std::floor(problem.constraints.max_turn_deg / 45.0 + 1e-9)), 0, 4);
    max_length = problem.constraints.max_length;
    {
        const double dx = std::abs(problem.goal.x - problem.start.x);
        const double dy = std::abs(problem.goal.y - problem.start.y);
        const double octile = std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy);
        q_eff = cfg.deposit_scale == DepositScale::Octile ? cfg.q * std::max(octile, 1.0) : cfg.q;
    }
    max_steps = cfg.max_steps > 0 ? cfg.max_steps : std::numeric_limits<std::int64_t>::max();

    mask.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        if (pg.free(static_cast<std::int32_t>(i)))
            mask[i] = pg.moves(static_cast<std::int32_t>(i), problem.motion);
    }

    // Reachability (BFS on the plain move graph): lets run() report NoPath, which a stochastic
    // search could not prove on its own.
    {
        std::vector<std::int32_t> queue;
        std::vector<std::uint8_t> seen(n, 0);
        queue.reserve(n);
        queue.push_back(start);
        seen[start] = 1;
        reachable = false;
        for (std::size_t h = 0; h < queue.size(); ++h) {
            const std::int32_t u = queue[h];
            if (u == goal) {
                reachable = true;
                break;
            }
            for (unsigned m = mask[u]; m != 0; m &= m - 1) {
                const std::int32_t v = u + off[std::countr_zero(m)];
                if (!seen[v]) {
                    seen[v] = 1;
                    queue.push_back(v);
                }
            }
        }
    }

    // Eq. 26's pocket conditions on the grid (G = 1 blocked): a straight move into j is refused
    // when j's other three side neighbours i1..i3 are blocked; a diagonal move into j when both
    // cells continuing its components from j (i4, i5) are blocked. The goal is never refused.
    if (cfg.pocket_rule) {
        std::vector<std::uint8_t> refused(n, 0);
        for (std::size_t i = 0; i < n; ++i) {
            const auto u = static_cast<std::int32_t>(i);
            for (unsigned m = mask[i]; m != 0; m &= m - 1) {
                const int d = std::countr_zero(m);
                const std::int32_t j = u + off[d];
                if (j == goal) continue;
                bool pocket;
                if (!is_diagonal(d)) {
                    pocket = !pg.free(j + off[d]) && !pg.free(j + off[(d + 2) & 7]) &&
                             !pg.free(j + off[(d + 6) & 7]);
                } else {
                    pocket = !pg.free(j + off[d - 1]) && !pg.free(j + off[(d + 1) & 7]);
                }
                if (pocket) refused[i] |= static_cast<std::uint8_t>(1u << d);
            }
        }
        for (std::size_t i = 0; i < n; ++i) mask[i] &= static_cast<std::uint8_t>(~refused[i]);
    }

    // Eq. 26's straight rule taken to its fixed point: a cell (not start or goal) with at most
    // one neighbour can be on no simple start-goal path, so remove it and repeat. Lossless; on
    // a perfect maze it leaves only the solution corridor. Pockets refused above stay refused.
    if (cfg.prune_dead_ends) {
        std::vector<std::uint8_t> links(n, 0);  // symmetric adjacency before pocket refusals
        for (std::size_t i = 0; i < n; ++i) {
            if (pg.free(static_cast<std::int32_t>(i)))
                links[i] = pg.moves(static_cast<std::int32_t>(i), problem.motion);
        }
        std::vector<std::uint8_t> removed(n, 0);
        std::vector<std::int32_t> stack;
        for (std::size_t i = 0; i < n; ++i) {
            const auto u = static_cast<std::int32_t>(i);
            if (links[i] != 0 && u != start && u != goal && std::popcount(links[i]) <= 1)
                stack.push_back(u);
        }
        while (!stack.empty()) {
            const std::int32_t u = stack.back();
            stack.pop_back();
            if (removed[u]) continue;
            removed[u] = 1;
            for (unsigned m = links[u]; m != 0; m &= m - 1) {
                const int d = std::countr_zero(m);
                const std::int32_t v = u + off[d];
                const auto back = static_cast<std::uint8_t>(1u << ((d + 4) & 7));
                links[v] &= static_cast<std::uint8_t>(~back);
                mask[v] &= static_cast<std::uint8_t>(~back);
                if (v != start && v != goal && !removed[v] && std::popcount(links[v]) <= 1)
                    stack.push_back(v);
            }
            links[u] = 0;
            mask[u] = 0;
        }
    }

    active.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (mask[i] != 0) active.push_back(static_cast<std::int32_t>(i));
    }

    // eta^beta per edge: Eq. 13 (w_d = 1, lambda = 0) or Eq. 25 (d_je = Euclidean distance from
    // the candidate to the goal).
    const Cell g = problem.goal;
    eta_pow.assign(n * 8, 0.0);
    for (const std::int32_t u : active) {
        for (unsigned m = mask[u]; m != 0; m &= m - 1) {
            const int d = std::countr_zero(m);
            const Cell cj = pg.cell(u + off[d]);
            const double dx = cj.x - g.x;
            const double dy = cj.y - g.y;
            const double d_je = std::sqrt(dx * dx + dy * dy);
            // Guard: w_d = 0 would make the move onto the goal infinitely attractive.
            const double denom = std::max(cfg.w_d * step_length(d) + cfg.lambda * d_je, 1e-6);
            eta_pow[static_cast<std::size_t>(u) * 8 + d] = det_pow(1.0 / denom, cfg.beta);
        }
    }

    tau.assign(n * 8, cfg.tau0);
    weight.assign(n * 8, 0.0);
    const double tau0_pow = tau_pow(cfg.tau0);
    for (std::size_t e = 0; e < n * 8; ++e) weight[e] = tau0_pow * eta_pow[e];
    dtau.assign(n * 8, 0.0);
    // Every slot of an active cell starts live (at tau0, the sweep evaporates it).
    is_live.assign(n * 8, 0);
    live.clear();
    live.reserve(active.size() * 8);
    for (const std::int32_t u : active) {
        for (int d = 0; d < 8; ++d) make_live(static_cast<std::size_t>(u) * 8 + d);
    }

    // mu^gamma * phi^epsilon for every (turn, candidate count): Eqs. 27 and 24. The first move
    // has no previous direction: both terms are neutral (1) there.
    for (int u = 0; u < 5; ++u) {
        for (int c = 0; c < 9; ++c) {
            factor[0][u][c] = 1.0;
            const double mu = det_pow(mu_turn(u), cfg.gamma);
            const double phi =
                c == 0 ? 0.0 : det_pow(phi_safety(u == 0, c, cfg.r, cfg.zeta), cfg.epsilon);
            factor[1][u][c] = mu * phi;
        }
    }

    scratch.resize(static_cast<std::size_t>(threads));
    for (auto& s : scratch) {
        s.stamp.assign(n, 0);
        s.mark = 0;
        s.used = 0;
        s.iteration = ~std::uint64_t{0};
    }
    // Longest simple path: the start plus every cell some allowed move enters.
    std::vector<std::uint8_t> entered(n, 0);
    std::size_t bound = 1;
    for (const std::int32_t u : active) {
        for (unsigned m = mask[u]; m != 0; m &= m - 1) {
            const std::int32_t v = u + off[std::countr_zero(m)];
            if (!entered[v]) {
                entered[v] = 1;
                ++bound;
            }
        }
    }
    if (cfg.max_steps > 0) bound = std::min<std::size_t>(bound, cfg.max_steps + 1);
    path_capacity = bound + 1;
    ants.assign(static_cast<std::size_t>(cfg.ants), Ant{});
    fitness.assign(static_cast<std::size_t>(cfg.ants), 0.0);
}

// --- Ant construction: the inner loop. Table lookups, multiply-adds and one roulette. --------

void Colony::Engine::construct(std::uint64_t seed, std::uint64_t iteration, int ant_index,
                               int thread, Ant& ant, double q0) {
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
    const double* w_edge = weight.data();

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
            const double* row = w_edge + static_cast<std::size_t>(cur) * 8;
            double w[8];
            double total = 0.0;
            for (int k = 0; k < n; ++k) {
                w[k] = row[dirs[k]] * f[turns[k]][n];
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

// --- Pheromone update (Eqs. 15-17 / 20-21) ---------------------------------------------------

void Colony::Engine::deposit_path(const std::int32_t* cells, const std::uint8_t* dirs,
                                  std::int64_t steps, double length) {
    const double amount = deposit(q_eff, length);  // Eq. 17
    for (std::int64_t i = 0; i < steps; ++i) {
        const std::size_t edge = static_cast<std::size_t>(cells[i]) * 8 + dirs[i];
        dtau[edge] += amount;  // Eq. 16
        make_live(edge);
    }
}

std::uint32_t Colony::Engine::sweep(std::size_t begin, std::size_t end) {
    const double rho = cfg.rho;
    const double lo = cfg.tau_min;
    const double hi = cfg.tau_max;
    const bool adjusted = cfg.rule == PheromoneRule::Adjusted;
    std::uint32_t* edges = live.data();
    std::size_t kept = begin;
    for (std::size_t i = begin; i < end; ++i) {
        const std::uint32_t e = edges[i];
        const double old = tau[e];
        const double d = dtau[e];
        const double t = adjusted ? adjusted_update(old, d, rho, lo, hi)
                                  : std::min(hi, classic_update(old, d, rho, lo));
        if (t != old) {
            tau[e] = t;
            weight[e] = tau_pow(t) * eta_pow[e];
        }
        if (d != 0.0) dtau[e] = 0.0;
        if (t != old || d != 0.0) {
            edges[kept++] = e;
        } else {
            is_live[e] = 0;  // a fixed point: stays unchanged until a deposit
        }
    }
    return static_cast<std::uint32_t>(kept - begin);
}

void Colony::Engine::join_live(std::uint32_t blocks) {
    const std::size_t size = live.size();
    std::size_t to = live_kept[0];
    for (std::uint32_t b = 1; b < blocks; ++b) {
        const std::size_t from = size * b / blocks;
        std::copy(live.begin() + static_cast<std::ptrdiff_t>(from),
                  live.begin() + static_cast<std::ptrdiff_t>(from + live_kept[b]),
                  live.begin() + static_cast<std::ptrdiff_t>(to));
        to += live_kept[b];
    }
    live.resize(to);
}

// --- Colony -----------------------------------------------------------------------------------

Colony::Colony(ColonyConfig config) : config_(config) { validate(config_); }
Colony::~Colony() = default;
Colony::Colony(Colony&&) noexcept = default;
Colony& Colony::operator=(Colony&&) noexcept = default;

void Colony::prepare(const Problem& problem) {
    if (!engine_) engine_ = std::make_unique<Engine>(config_);
    engine_->prepare(problem, 1);
}

std::array<double, 8> Colony::transition_weights(Cell at, int prev_dir) const {
    std::array<double, 8> w{};
    if (!engine_) return w;
    const Engine& e = *engine_;
    const std::int32_t u = e.pg.index(at);
    int n = 0;
    for (int d = 0; d < 8; ++d) {
        if (((e.mask[u] >> d) & 1u) &&
            (prev_dir < 0 || turn_units(prev_dir, d) <= e.max_turn_units))
            ++n;
    }
    for (int d = 0; d < 8; ++d) {
        if (!((e.mask[u] >> d) & 1u)) continue;
        const int t = prev_dir < 0 ? 0 : turn_units(prev_dir, d);
        if (t > e.max_turn_units) continue;
        w[d] = e.weight[static_cast<std::size_t>(u) * 8 + d] * e.factor[prev_dir < 0 ? 0 : 1][t][n];
    }
    return w;
}

double Colony::pheromone(Cell at, int dir) const {
    return engine_->tau[static_cast<std::size_t>(engine_->pg.index(at)) * 8 + dir];
}

void Colony::set_pheromone(Cell at, int dir, double value) {
    Engine& e = *engine_;
    const std::size_t k = static_cast<std::size_t>(e.pg.index(at)) * 8 + dir;
    e.tau[k] = value;
    e.weight[k] = e.tau_pow(value) * e.eta_pow[k];
    e.make_live(k);
}

std::int64_t Colony::construct_one(std::uint64_t seed, std::uint64_t iteration, int ant,
                                   std::vector<Cell>* path) {
    Engine& e = *engine_;
    double q0 = config_.q0;
    if (config_.q0_schedule == Q0Schedule::Iaco)
        q0 = q0_iaco(static_cast<double>(iteration), config_.iterations, config_.q0_base,
                     config_.q0_amp, config_.q0_centre);
    Ant& a = e.ants[0];
    e.scratch[0].iteration = ~std::uint64_t{0};  // a fresh arena for each call
    e.construct(seed, iteration, ant, 0, a, q0);
    if (path != nullptr) {
        path->clear();
        const std::int32_t* cells = e.cells_of(a);
        for (std::int64_t i = 0; i <= a.steps; ++i) path->push_back(e.pg.cell(cells[i]));
    }
    return a.walked;
}

void Colony::update_pheromone(const std::vector<std::vector<Cell>>& paths) {
    Engine& e = *engine_;
    std::vector<std::int32_t> cells;
    std::vector<std::uint8_t> dirs;
    for (const auto& p : paths) {
        cells.clear();
        dirs.clear();
        double length = 0.0;
        for (std::size_t i = 0; i + 1 < p.size(); ++i) {
            const int d = direction_between(p[i], p[i + 1]);
            if (d < 0) throw ConfigError("update_pheromone: path is not an 8-connected walk");
            cells.push_back(e.pg.index(p[i]));
            dirs.push_back(static_cast<std::uint8_t>(d));
            length += step_length(d);
        }
        e.deposit_path(cells.data(), dirs.data(), static_cast<std::int64_t>(dirs.size()), length);
    }
    e.sweep_all();
}

PlanResult Colony::run(const Problem& problem, const PlanContext& context) {
    const double t0 = steady_seconds();
    PlanResult result;
    result.seed = context.seed;
    const auto finish = [&](PlanResult& r) -> PlanResult {
        r.stats.runtime_ms = (steady_seconds() - t0) * 1000.0;
        r.stats.expansions = r.stats.ant_steps;
        return std::move(r);
    };
    result.status = check_endpoints(problem);
    if (result.status != PlanStatus::Solved) return finish(result);
    if (problem.start == problem.goal) {
        result.path = {problem.start};
        return finish(result);
    }

    const ColonyConfig& cfg = config_;
    const int threads = std::clamp(context.threads, 1, std::min(kMaxThreads, cfg.ants));
    if (!engine_) engine_ = std::make_unique<Engine>(config_);
    Engine& e = *engine_;
    e.prepare(problem, threads);
    if (!e.reachable) {
        result.status = PlanStatus::NoPath;
        return finish(result);
    }
    result.status = PlanStatus::NotFound;

    const StopCondition* stop = context.stop;
    const auto stopped = [&]() -> bool { return stop != nullptr && stop->reached(); };
    const auto stop_reason = [&]() {
        return stop->cancelled() ? StopReason::Cancelled : StopReason::TimeBudget;
    };
    if (stopped()) {
        result.stop_reason = stop_reason();
        return finish(result);
    }

    WorkerPool pool(threads);
    const bool normalised = cfg.fitness == FitnessRule::Normalised;
    const FitnessWeights fw{cfg.w_length, cfg.w_turn, cfg.penalty};
    FitnessBounds bounds;
    const auto fitness_of = [&](double length, double turn_deg) {
        return normalised ? paper_fitness(true, length, turn_deg, bounds, fw) : length;
    };

    BestPath best;
    bool have_best = false;
    std::uint64_t best_at = 0;
    // Grows with the run: a stagnation stop usually ends it long before T.
    result.trace.reserve(static_cast<std::size_t>(std::min(cfg.iterations, 4096)));

    std::atomic<bool> abort{false};
    double q0 = cfg.q0;
    std::uint64_t k = 0;
    const std::uint64_t seed = context.seed;

    // Ants are claimed in shrinking ranges (WorkerPool). An ant's result depends only on
    // (seed, k, ant) and the read-only pheromone, never on the thread that runs it or on the split.
    const auto ants = static_cast<std::uint32_t>(cfg.ants);
    auto construct_job = [&](std::uint32_t begin, std::uint32_t end, int t) {
        for (std::uint32_t a = begin; a < end; ++a) {
            if (abort.load(std::memory_order_relaxed)) return;
            e.construct(seed, k, static_cast<int>(a), t, e.ants[a], q0);
            // Only the calling thread polls: a user clock need not be thread-safe.
            if (t == 0 && stopped()) abort.store(true, std::memory_order_relaxed);
        }
    };
    // The sweep (evaporation + deposit + cache refresh) of the live edges, in contiguous blocks.
    // A row swept by one core is a cache miss for the ants of the other, so short lists (the
    // tables of a small map fit one core's L2) are swept by the calling thread alone: on 40x40
    // that measured faster with two threads (0.41-0.46 s against 0.47-0.49 s, M 100, T 4000).
    constexpr std::size_t kMinSweepBlock = 65536;  // live edges
    constexpr std::size_t kSweepBlocksPerThread = 8;
    std::uint32_t sweep_blocks = 1;
    auto sweep_job = [&](std::uint32_t begin, std::uint32_t end, int) {
        const std::size_t size = e.live.size();
        for (std::uint32_t b = begin; b < end; ++b)
            e.live_kept[b] = e.sweep(size * b / sweep_blocks, size * (b + 1) / sweep_blocks);
    };

    result.stop_reason = StopReason::IterationLimit;
    for (k = 1; k <= static_cast<std::uint64_t>(cfg.iterations); ++k) {
        if (cfg.q0_schedule == Q0Schedule::Iaco)
            q0 = q0_iaco(static_cast<double>(k), cfg.iterations, cfg.q0_base, cfg.q0_amp,
                         cfg.q0_centre);
        pool.run(ants, construct_job);
        if (abort.load(std::memory_order_relaxed)) {  // the unfinished iteration is discarded
            result.stop_reason = stop_reason();
            break;
        }

        // Reduce in ant order: identical for any thread count.
        std::uint32_t successes = 0;
        for (const Ant& a : e.ants) {
            result.stats.ant_steps += static_cast<std::uint64_t>(a.walked);
            if (a.dead_end) ++result.stats.dead_end_ants;
            if (a.reached) {
                ++successes;
                if (normalised) bounds.add(a.length, 45.0 * a.turn_units);
            }
        }
        int iter_best = -1;
        double fit_sum = 0.0;
        for (std::size_t i = 0; i < e.ants.size(); ++i) {
            const Ant& a = e.ants[i];
            // Eqs. 18-19: an ant that missed the goal gets the penalty.
            const double f = a.reached ? fitness_of(a.length, 45.0 * a.turn_units) : cfg.penalty;
            e.fitness[i] = f;
            if (!a.reached) continue;
            fit_sum += f;
            if (iter_best < 0 || f < e.fitness[static_cast<std::size_t>(iter_best)])
                iter_best = static_cast<int>(i);
        }
        // The normalisation moves with the bounds: re-evaluate the best so far before comparing.
        double best_fit = have_best ? fitness_of(best.length, 45.0 * best.turn_units) : cfg.penalty;
        if (iter_best >= 0) {
            const Ant& ib = e.ants[static_cast<std::size_t>(iter_best)];
            const double ib_fit = e.fitness[static_cast<std::size_t>(iter_best)];
            if (!have_best || ib_fit < best_fit) {
                best.cells.assign(e.cells_of(ib), e.cells_of(ib) + ib.steps + 1);
                best.dirs.assign(e.dirs_of(ib), e.dirs_of(ib) + ib.steps);
                best.steps = ib.steps;
                best.length = ib.length;
                best.turn_units = ib.turn_units;
                best_fit = ib_fit;
                have_best = true;
                best_at = k;
            }
        }

        // Evaporate and deposit.
        switch (cfg.depositors) {
            case Depositors::AllSuccessful:
                for (const Ant& a : e.ants) {
                    if (a.reached) e.deposit_path(e.cells_of(a), e.dirs_of(a), a.steps, a.length);
                }
                break;
            case Depositors::IterationBest:
                if (iter_best >= 0) {
                    const Ant& a = e.ants[static_cast<std::size_t>(iter_best)];
                    e.deposit_path(e.cells_of(a), e.dirs_of(a), a.steps, a.length);
                }
                break;
            case Depositors::BestSoFar:
                if (have_best)
                    e.deposit_path(best.cells.data(), best.dirs.data(), best.steps, best.length);
                break;
        }
        sweep_blocks = static_cast<std::uint32_t>(
            threads == 1 ? 1
                         : std::clamp<std::size_t>(
                               e.live.size() / kMinSweepBlock, 1,
                               kSweepBlocksPerThread * static_cast<std::size_t>(threads)));
        e.live_kept.resize(sweep_blocks);
        pool.run(sweep_blocks, sweep_job);
        e.join_live(sweep_blocks);

        TracePoint tp;
        tp.iteration = k;
        tp.successful_ants = successes;
        tp.best_fitness =
            iter_best >= 0 ? e.fitness[static_cast<std::size_t>(iter_best)] : cfg.penalty;
        tp.mean_fitness = successes > 0 ? fit_sum / successes : cfg.penalty;
        tp.best_so_far_fitness = best_fit;
        if (iter_best >= 0) tp.best_length = e.ants[static_cast<std::size_t>(iter_best)].length;
        result.trace.push_back(tp);
        result.stats.iterations = k;

        if (cfg.stagnation > 0 && have_best &&
            k - best_at >= static_cast<std::uint64_t>(cfg.stagnation)) {
            result.stop_reason = StopReason::Stagnation;
            break;
        }
        if (stopped()) {
            result.stop_reason = stop_reason();
            break;
        }
    }

    if (have_best) {
        result.status = PlanStatus::Solved;
        result.path.reserve(best.cells.size());
        for (const std::int32_t c : best.cells) result.path.push_back(e.pg.cell(c));
        result.cost = fitness_of(best.length, 45.0 * best.turn_units);
        result.stats.best_found_at_iteration = best_at;
    }
    return finish(result);
}

ColonyPlanner::ColonyPlanner(std::string name, ColonyConfig config)
    : name_(std::move(name)), colony_(config) {}

void check_resources(std::string_view planner, const ColonyConfig& config, const Grid& grid,
                     int threads, const ResourceLimits& limits) {
    const double cells = static_cast<double>(grid.width()) * grid.height();
    const double work = static_cast<double>(config.ants) * config.iterations * cells;
    if (work > limits.max_work) {
        char text[200];
        std::snprintf(text, sizeof text,
                      ": ants x iterations x cells = %d x %d x %.0f = %.3g exceeds the work limit "
                      "%.3g (raise the max_work limit)",
                      config.ants, config.iterations, cells, work, limits.max_work);
        throw LimitError(std::string(planner) + text);
    }
    const double padded = (grid.width() + 2.0) * (grid.height() + 2.0);
    const double path_cells =
        std::min(cells + 2.0,
                 config.max_steps > 0 ? static_cast<double>(config.max_steps) + 2.0 : cells + 2.0);
    const int t = std::clamp(threads, 1, std::min(kMaxThreads, config.ants));
    if (padded * 8 > static_cast<double>(std::numeric_limits<std::uint32_t>::max()))
        throw LimitError(std::string(planner) +
                         ": the map has more than 2^29 cells, over what the colony engine indexes");
    const double bytes =
        padded * (1 + 4 * 8 * sizeof(double) + 8 * 5 + 4 + 3 + 4.0 * t)  // masks, per-edge tables
                                                                         // and live list, BFS
        + config.ants * (sizeof(Ant) + path_cells * 5.0)  // the paths of an iteration
        + static_cast<double>(config.iterations) * sizeof(TracePoint);
    check_memory(planner, bytes, limits);
}

void ColonyPlanner::check_limits(const Problem& problem, const PlanContext& context) const {
    check_resources(name_, colony_.config(), problem.grid, context.threads, context.limits);
}

PlanResult ColonyPlanner::plan(const Problem& problem, const PlanContext& context) {
    check_limits(problem, context);
    return colony_.run(problem, context);
}

}  // namespace saco::aco
