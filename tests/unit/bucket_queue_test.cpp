#include "search/bucket_queue.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace saco::detail {
namespace {

struct Item {
    double f;
    int id;
};
struct ItemLater {
    bool operator()(const Item& a, const Item& b) const {
        if (a.f != b.f) return a.f > b.f;
        return a.id > b.id;
    }
};

// The reference: a binary heap under the same total order pops the unique minimum each time.
class Reference {
  public:
    void push(const Item& e) {
        h_.push_back(e);
        std::push_heap(h_.begin(), h_.end(), ItemLater{});
    }
    Item pop() {
        std::pop_heap(h_.begin(), h_.end(), ItemLater{});
        const Item e = h_.back();
        h_.pop_back();
        return e;
    }
    bool empty() const { return h_.empty(); }

  private:
    std::vector<Item> h_;
};

// Drives both queues with the same operations: pushes near the last popped f (the A* pattern),
// some below it (inconsistent heuristics), some far ahead (the overflow list), ties on f.
void compare_with_heap(std::uint64_t seed, double width, double far_jump) {
    std::mt19937_64 rng(seed);
    const auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
    BucketQueue<Item, ItemLater> q(width);
    Reference ref;
    double last = 10.0;
    int next_id = 0;
    std::size_t size = 0;
    for (int step = 0; step < 20000; ++step) {
        const double u = unit();
        if (size == 0 || u < 0.55) {
            double f = last + 3.0 * unit();
            const double kind = unit();
            if (kind < 0.05)
                f = last - 2.0 * unit();  // below the current minimum
            else if (kind < 0.08)
                f = last + far_jump * unit();  // far ahead
            else if (kind < 0.30)
                f = last;  // a tie
            f = std::max(f, 0.0);
            const Item e{f, next_id++};
            q.push(e);
            ref.push(e);
            ++size;
        } else {
            const Item a = q.pop();
            const Item b = ref.pop();
            ASSERT_EQ(a.id, b.id) << "step " << step;
            ASSERT_EQ(a.f, b.f);
            last = a.f;
            --size;
        }
        ASSERT_EQ(q.size(), size);
    }
    while (!ref.empty()) {
        ASSERT_FALSE(q.empty());
        ASSERT_EQ(q.pop().id, ref.pop().id);
    }
    EXPECT_TRUE(q.empty());
}

TEST(BucketQueue, PopsInTheHeapOrderUnderEveryPushPattern) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) compare_with_heap(seed, 0.125, 50.0);
}

TEST(BucketQueue, NarrowAndWideBucketsGiveTheSameOrder) {
    compare_with_heap(11, 1.0 / 1024, 5.0);  // most pushes go to the overflow list
    compare_with_heap(12, 64.0, 1000.0);     // everything in one bucket: a plain heap
}

TEST(BucketQueue, ClearStartsAfresh) {
    BucketQueue<Item, ItemLater> q;
    q.push({100.0, 1});
    q.push({5000.0, 2});
    q.clear();
    EXPECT_TRUE(q.empty());
    q.push({3.0, 3});
    q.push({1.0, 4});
    EXPECT_EQ(q.pop().id, 4);
    EXPECT_EQ(q.pop().id, 3);
    EXPECT_TRUE(q.empty());
}

}  // namespace
}  // namespace saco::detail
