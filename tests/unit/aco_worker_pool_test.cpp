// The colony's worker pool: every item of a dispatch runs exactly once, on a valid thread,
// whatever the count and the number of threads (shares of unequal sizes, fewer items than
// threads, many dispatches in a row), and a job's exception reaches the caller.
#include "planners/aco/worker_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace saco::aco::detail {
namespace {

TEST(WorkerPool, EveryItemRunsOnceAtAnyCount) {
    for (int threads : {1, 2, 3, 5}) {
        WorkerPool pool(threads);
        for (std::uint32_t count : {0u, 1u, 2u, 3u, 7u, 100u, 1001u}) {
            std::vector<std::atomic<int>> runs(count);
            std::atomic<int> bad_thread{0};
            auto job = [&](std::uint32_t begin, std::uint32_t end, int t) {
                if (t < 0 || t >= threads) bad_thread.fetch_add(1);
                for (std::uint32_t i = begin; i < end; ++i) runs[i].fetch_add(1);
            };
            for (int round = 0; round < 50; ++round) pool.run(count, job);
            for (std::uint32_t i = 0; i < count; ++i)
                ASSERT_EQ(runs[i].load(), 50) << threads << " threads, count " << count;
            EXPECT_EQ(bad_thread.load(), 0);
        }
    }
}

TEST(WorkerPool, AJobsExceptionReachesTheCallerAndThePoolGoesOn) {
    WorkerPool pool(3);
    auto bad = [](std::uint32_t begin, std::uint32_t, int) {
        if (begin == 5) throw std::runtime_error("item 5");
    };
    EXPECT_THROW(pool.run(10, bad), std::runtime_error);
    std::atomic<int> ran{0};
    auto good = [&](std::uint32_t begin, std::uint32_t end, int) {
        ran.fetch_add(static_cast<int>(end - begin));
    };
    pool.run(10, good);
    EXPECT_EQ(ran.load(), 10);
}

}  // namespace
}  // namespace saco::aco::detail
