#pragma once
// The colony's worker pool: a fixed set of threads for one plan() call that run a job over
// ranges of items (the ants of an iteration, the blocks of a pheromone sweep).

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco::aco::detail {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// A fixed set of workers created once per run() (so once per plan() call, not per iteration).
// run(count, job) runs job(begin, end, thread) over items that cover 0..count-1 once. Each
// thread owns a contiguous share of the items (thread t the t-th of n equal shares) and claims
// them in shrinking blocks (an eighth of what is left) from its share's counter, a cache line of
// its own, so claiming costs a local atomic and no line moves between the cores while both have
// work; a thread whose share is done takes single items from the others' shares, so the tail is
// at most the owner's last block, itself a few ants. (Claims from
// one shared ticket moved its line between the cores at every claim, about twenty a dispatch
// with the guided sizes it needed for balance.) Each counter carries the dispatch generation:
// the caller (thread 0) works too and waits only for items already claimed, never for a worker
// that was not scheduled in time (a late worker finds a stale generation and goes back to
// waiting; the caller takes its share meanwhile).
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
    /// Throws LimitError when a thread cannot be started (no memory for its stack, a process
    /// limit), after stopping the ones that did: an error, not fewer threads, so a run never
    /// silently takes another shape than asked (its result would be the same at any count).
    explicit WorkerPool(int threads)
        : n_(threads),
          oversubscribed_(static_cast<unsigned>(threads) > std::thread::hardware_concurrency()),
          shares_(static_cast<std::size_t>(std::max(1, threads))) {
        try {
            workers_.reserve(static_cast<std::size_t>(std::max(0, n_ - 1)));
            for (int t = 1; t < n_; ++t) workers_.emplace_back([this, t] { loop(t); });
        } catch (const std::exception& e) {
            // The destructor does not run for a constructor that throws: the started workers
            // are stopped here, or they would wait forever on members being destroyed.
            stop();
            throw LimitError("cannot start " + std::to_string(n_) + " threads for the colony (" +
                             e.what() + "): use fewer threads (results do not depend on them)");
        }
    }
    ~WorkerPool() { stop(); }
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
        hand_.job = &job;
        hand_.call = [](void* j, std::uint32_t begin, std::uint32_t end, int t) {
            (*static_cast<Job*>(j))(begin, end, t);
        };
        done_.store(0, std::memory_order_relaxed);
        const auto n = static_cast<std::uint64_t>(n_);
        for (std::uint64_t b = 0; b < n; ++b) {
            const std::uint64_t begin = count * b / n;
            const std::uint64_t end = count * (b + 1) / n;
            shares_[b].state.store(generation_ << 40 | end << 20 | begin,
                                   std::memory_order_release);
        }
        hand_.dispatch.fetch_add(1);  // seq_cst: ordered before the read of sleeping_ below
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
        // Every range is done (or skipped once a job threw): the job's state is no longer in
        // use, so the first exception can go on to the caller.
        if (failed_.load()) {
            failed_.store(false);
            std::exception_ptr e = std::exchange(error_, nullptr);
            std::rethrow_exception(e);
        }
    }

  private:
    void stop() {
        quit_.store(true);
        hand_.dispatch.fetch_add(1);
        { std::lock_guard<std::mutex> lock(mutex_); }
        wake_.notify_all();
        for (auto& w : workers_) w.join();
    }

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

    // The counters alone decide: an item is claimed by a successful CAS on an open counter of
    // this generation, so the job is read only while the caller waits for that item. Own share
    // first, then the others' in turn. Returns the number of items this thread ran; workers
    // publish theirs in done_.
    std::uint32_t work(std::uint64_t gen, int t) {
        std::uint32_t ran = 0;
        for (int i = 0; i < n_; ++i) {
            std::atomic<std::uint64_t>& share =
                shares_[static_cast<std::size_t>((t + i) % n_)].state;
            std::uint64_t cur = share.load(std::memory_order_acquire);
            for (;;) {
                const std::uint64_t next = cur & kField;
                const std::uint64_t end = (cur >> 20) & kField;
                if ((cur >> 40) != gen || next >= end) break;
                // From the own share an eighth of what is left (a few local claims per share);
                // from another's one item, so that its owner is never left waiting for a block.
                const std::uint64_t take =
                    i == 0 ? std::max<std::uint64_t>(1, (end - next) / 8) : 1;
                if (!share.compare_exchange_weak(cur, cur + take, std::memory_order_acq_rel,
                                                 std::memory_order_acquire))
                    continue;
                // An exception (std::bad_alloc) must not leave a worker's thread function: it
                // would end the process. The first is kept for the caller; the items left are
                // counted as done without running, so the caller's wait ends.
                if (!failed_.load(std::memory_order_relaxed)) {
                    try {
                        hand_.call(hand_.job, static_cast<std::uint32_t>(next),
                                   static_cast<std::uint32_t>(next + take), t);
                    } catch (...) {
                        std::lock_guard<std::mutex> lock(mutex_);
                        if (!failed_.load()) error_ = std::current_exception();
                        failed_.store(true);
                    }
                }
                ran += static_cast<std::uint32_t>(take);
                cur = share.load(std::memory_order_acquire);
            }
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
            for (int spins = 1; hand_.dispatch.load(std::memory_order_acquire) == seen; ++spins) {
                pause(spins, 2048);
                if ((spins & 63) == 0) {
                    const double waited = steady_seconds() - t0;
                    if (waited > kSpinSeconds) break;
                    if (waited > kCallerSpinSeconds) std::this_thread::yield();
                }
            }
            if (hand_.dispatch.load(std::memory_order_acquire) == seen) {
                std::unique_lock<std::mutex> lock(mutex_);
                sleeping_.fetch_add(1);
                wake_.wait(lock, [&] { return hand_.dispatch.load() != seen; });
                sleeping_.fetch_sub(1);
            }
            seen = hand_.dispatch.load(std::memory_order_acquire);
            if (quit_.load()) return;
            // The own share's generation tells whether this dispatch is still open.
            const std::uint64_t gen =
                shares_[static_cast<std::size_t>(t)].state.load(std::memory_order_acquire) >> 40;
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
    // The line the workers spin on carries the job too: a dispatch moves one line to a waiting
    // core for the signal and the job, then each thread's share (its own line) and done_.
    struct alignas(64) Handoff {
        std::atomic<std::uint64_t> dispatch{0};
        // Published by the seq_cst increment of dispatch (after the shares' release stores),
        // read by a thread after claiming an item.
        void* job = nullptr;
        void (*call)(void*, std::uint32_t, std::uint32_t, int) = nullptr;
    };
    struct alignas(64) Share {
        std::atomic<std::uint64_t> state{0};  // generation << 40 | end << 20 | next
    };
    Handoff hand_;
    std::vector<Share> shares_;
    alignas(64) std::atomic<std::uint32_t> done_{0};
    alignas(64) std::atomic<int> sleeping_{0};
    std::atomic<bool> caller_waiting_{false};
    std::atomic<bool> quit_{false};
    std::atomic<bool> failed_{false};  // a job threw in this dispatch
    std::exception_ptr error_;         // its exception, written under mutex_
};

}  // namespace saco::aco::detail
