#pragma once
// The records of a cold jump point search on a large map, kept by cell in a small hash table:
// a search reaches a few thousand jump points of a map's million cells, and a record a cell
// (JumpNodes, 16 bytes) would be pages of memory for the system to zero on first touch, 22 MB on
// a 1.38 M-cell map for a query that writes 100 KB of it. The table is one 2 MiB page; a search
// that outgrows it goes on with the per-cell records (to_dense), and so do the map's later
// queries on the same planner.

#include <cstdint>
#include <limits>

#include "jump_path.hpp"
#include "search/lazy_array.hpp"

namespace saco::detail {

class SparseJumpNodes {
  public:
    /// Maps of at least this many padded cells (a 512x512 map) take the table on a cold query,
    /// until one of their queries outgrows it.
    static constexpr std::size_t kFromCells = std::size_t{1} << 18;
    static constexpr std::size_t kSlots = std::size_t{1} << 16;  // 32 bytes each: 2 MiB
    /// Records a query may hold (the table at most half full, so probes stay short).
    static constexpr std::size_t kLimit = kSlots / 2;
    /// The table's size (held beside the per-cell records once a query outgrows it).
    static constexpr std::size_t kBytes = kSlots * 32;

    /// Starts a query: no record of an earlier one is seen again (the slots carry their query).
    void begin() {
        if (slots_.size() != kSlots || query_ >= kLastQuery) {
            slots_.reset_zero(kSlots, true);
            query_ = 0;
        }
        ++query_;
        count_ = 0;
    }
    /// False when `more` new records would pass kLimit.
    bool has_room(std::size_t more) const { return count_ + more <= kLimit; }

    /// The record of padded cell i. A cell this query has not reached gets a fresh record that
    /// reads as open at an infinite g, so the search's reach() treats it as an unreached one.
    /// The caller has checked has_room() for it.
    JumpNode& operator[](std::int32_t i) {
        for (std::size_t s = slot_of(i);; s = (s + 1) & (kSlots - 1)) {
            Slot& slot = slots_[s];
            if (slot.query != query_) {
                slot = {{std::numeric_limits<double>::infinity(), -1, open() << 4}, i, query_, {}};
                ++count_;
                return slot.node;
            }
            if (slot.key == i) return slot.node;
        }
    }
    /// The record of a cell this query has reached.
    const JumpNode& at(std::int32_t i) const {
        for (std::size_t s = slot_of(i);; s = (s + 1) & (kSlots - 1)) {
            const Slot& slot = slots_[s];
            if (slot.query == query_ && slot.key == i) return slot.node;
        }
    }
    std::uint32_t open() const { return query_ << 1; }
    std::uint32_t closed() const { return query_ << 1 | 1u; }

    /// This query's records written into `dense` (begun for the map), open or closed there as
    /// here, for a search that goes on with them.
    void to_dense(JumpNodes& dense) const {
        JumpNode* out = dense.data();
        for (std::size_t s = 0; s < kSlots; ++s) {
            const Slot& slot = slots_[s];
            if (slot.query != query_) continue;
            const bool is_closed = (slot.node.mark >> 4) == closed();
            const std::uint32_t state = is_closed ? dense.closed() : dense.open();
            out[slot.key] = {slot.node.g, slot.node.parent, state << 4 | (slot.node.mark & 15u)};
        }
    }

  private:
    struct Slot {
        JumpNode node;
        std::int32_t key;
        std::uint32_t query;  // the query that wrote the slot (0: none yet)
        std::uint64_t pad;    // 32 bytes: a slot never straddles a cache line
    };
    static_assert(sizeof(Slot) * kSlots == kBytes);
    static constexpr std::uint32_t kLastQuery = (1u << 27) - 1;

    static std::size_t slot_of(std::int32_t i) {
        // Fibonacci hashing: neighbouring cells land far apart, rows and columns alike.
        return static_cast<std::size_t>((static_cast<std::uint32_t>(i) * 2654435769u) >> 16);
    }

    LazyArray<Slot> slots_;
    std::uint32_t query_ = 0;
    std::size_t count_ = 0;
};

}  // namespace saco::detail
