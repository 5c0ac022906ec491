#pragma once
// A priority queue for best-first grid search that pops in exactly the order of a binary heap
// under the same total order, but keeps most entries out of the heap.
//
// Entries are filed by bucket b = floor(f / width). Later buckets are plain arrays; the lowest
// non-empty one is sorted once when it becomes the lowest and popped from its end, and the few
// entries pushed into it after that wait in a small heap beside it (a pop takes the earlier of
// the two fronts). With a consistent
// heuristic a successor's f exceeds its parent's by at most two step costs, so almost every push
// is an append to a near bucket and the heap holds a small slice of the frontier. An entry whose
// bucket is at or below the current one (an inconsistent heuristic) joins the current heap, which
// keeps the order exact for any f; buckets too far ahead wait in an overflow list.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace saco::detail {

/// `Entry` has a `double f`; `Later(a, b)` is true when a pops after b (a strict total order
/// consistent with f: a.f > b.f implies Later(a, b)).
template <class Entry, class Later>
class BucketQueue {
  public:
    static constexpr std::size_t kRing = 64;  // buckets kept as arrays (a power of two)

    explicit BucketQueue(double width = 0.125) : inv_width_(1.0 / width), ring_(kRing) {}

    bool empty() const { return size_ == 0; }
    std::size_t size() const { return size_; }

    void clear() {
        for (auto& b : ring_) b.clear();
        overflow_.clear();
        late_.clear();
        size_ = 0;
        started_ = false;
    }

    void push(const Entry& e) {
        const std::int64_t b = bucket_of(e.f);
        if (!started_) {
            started_ = true;
            cur_ = b;
            overflow_min_ = kNone;
        }
        ++size_;
        if (b <= cur_) {
            late_.push_back(e);
            std::push_heap(late_.begin(), late_.end(), Later{});
        } else if (b < cur_ + static_cast<std::int64_t>(kRing)) {
            ring_[slot(b)].push_back(e);
        } else {
            overflow_.push_back(e);
            overflow_min_ = std::min(overflow_min_, b);
        }
    }

    /// The first entry in the total order; the queue must not be empty.
    Entry pop() {
        auto* h = &ring_[slot(cur_)];
        while (h->empty() && late_.empty()) {
            advance();
            h = &ring_[slot(cur_)];
        }
        --size_;
        // The sorted bucket's end and the late heap's top: the earlier of the two.
        if (!late_.empty() && (h->empty() || Later{}(h->back(), late_.front()))) {
            std::pop_heap(late_.begin(), late_.end(), Later{});
            const Entry e = late_.back();
            late_.pop_back();
            return e;
        }
        const Entry e = h->back();
        h->pop_back();
        return e;
    }

  private:
    static constexpr std::int64_t kNone = INT64_MAX;

    std::int64_t bucket_of(double f) const {
        return static_cast<std::int64_t>(std::floor(f * inv_width_));
    }
    static std::size_t slot(std::int64_t b) {
        return static_cast<std::size_t>(static_cast<std::uint64_t>(b) & (kRing - 1));
    }

    // Moves to the next bucket that can hold entries (jumping when only the overflow is left),
    // pulls in the overflow entries that now fit the ring, and heapifies the new current bucket.
    void advance() {
        bool ring_empty = true;
        for (std::int64_t b = cur_ + 1; b < cur_ + static_cast<std::int64_t>(kRing); ++b) {
            if (!ring_[slot(b)].empty()) {
                ring_empty = false;
                break;
            }
        }
        cur_ = ring_empty && overflow_min_ != kNone ? overflow_min_ : cur_ + 1;
        if (overflow_min_ < cur_ + static_cast<std::int64_t>(kRing)) {
            std::int64_t rest_min = kNone;
            std::size_t kept = 0;
            for (const Entry& e : overflow_) {
                const std::int64_t b = bucket_of(e.f);
                if (b < cur_ + static_cast<std::int64_t>(kRing)) {
                    ring_[slot(std::max(b, cur_))].push_back(e);
                } else {
                    overflow_[kept++] = e;
                    rest_min = std::min(rest_min, b);
                }
            }
            overflow_.resize(kept);
            overflow_min_ = rest_min;
        }
        // Latest first, so that the earliest is at the end.
        auto& h = ring_[slot(cur_)];
        std::sort(h.begin(), h.end(), Later{});
    }

    double inv_width_;
    std::vector<std::vector<Entry>> ring_;
    std::vector<Entry> overflow_;
    std::vector<Entry> late_;  // pushed into the current bucket after it was sorted: a heap
    std::int64_t cur_ = 0;
    std::int64_t overflow_min_ = kNone;
    std::size_t size_ = 0;
    bool started_ = false;
};

}  // namespace saco::detail
