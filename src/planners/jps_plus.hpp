#pragma once
// Internal: jump point search over pre-computed jump distances (JPS+, Harabor and Grastien,
// ICAPS 2014) for a warm map, one that a caller plans many queries on (PlanContext::warm).
// The table costs a pass over the map and 16 bytes a cell, paid once per map and corner rule;
// a query then reads each jump's length instead of scanning for it. It finds the jump points
// the cold search finds, in the same order, so it returns the same paths.

#include <cstdint>
#include <memory>

#include "saco/planners/planner.hpp"

namespace saco::detail {

/// Whether a width x height map can have a jump table: its jumps (at most a side of the padded
/// map) must fit the table's 16-bit entries. Larger maps are searched cold.
bool jump_table_fits(std::int64_t width, std::int64_t height);

/// Bytes of the jump table of a width x height map (its padded cells x 8 directions x 2 bytes);
/// 0 when the map has none (jump_table_fits).
double jump_table_bytes(std::int64_t width, std::int64_t height);

/// jps on a warm map, 8-connected and without a turn limit, of a size jump_table_fits. The table
/// is built on the first query and rebuilt whenever the grid or the corner rule changes; the
/// build (with the rest of that query's set-up: the padded copy, the node records) is reported
/// in SearchStats::precompute_ms and precompute_bytes (the table's), apart from runtime_ms.
class JumpPlusSearch {
  public:
    JumpPlusSearch();
    ~JumpPlusSearch();
    JumpPlusSearch(const JumpPlusSearch&) = delete;
    JumpPlusSearch& operator=(const JumpPlusSearch&) = delete;

    /// `owner` checks the limits (its memory estimate counts the table), once per map size and
    /// memory limit.
    PlanResult plan(const Planner& owner, const Problem& problem, const PlanContext& context);

    struct Workspace;

  private:
    struct Limits {
        std::int64_t width = -1, height = -1, max_memory = -1;
        friend bool operator==(const Limits&, const Limits&) = default;
    };
    Limits checked_;  // the last query that passed the owner's check_limits
    std::unique_ptr<Workspace> ws_;
};

}  // namespace saco::detail
