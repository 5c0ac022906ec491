// Planning on fuzzed small maps: every registered planner, fuzzed start and goal (sometimes
// outside the map or blocked), connectivity, corner rule and turn limit. Oracles:
// - the status matches the endpoints (InvalidStart / InvalidGoal), nothing throws;
// - a Solved path passes check_path (endpoints, free cells, moves, corner rule, turn limit) and
//   respects max_length;
// - Dijkstra is the reference: when it finds no path no planner may find one, and the planners
//   the registry marks optimal return a path of Dijkstra's length (or its status). A Dijkstra
//   path longer than max_length is NotFound, and then no planner may find one either.
//
// Input layout: 8 header bytes, then the map as text rows (as in a matrix or MovingAI file):
//   [0] planner  [1] bits 0: 4/8-connected, 1-2: corner rule, 3-5: turn limit, 6: length limit
//   [2..3] start x, y  [4..5] goal x, y (signed bytes, so -1 and the far side are reachable)
//   [6] seed  [7] reserved
//   rows: '\n' ends a row; '1' '@' 'O' 'T' 'W' '#' block a cell; ' ' ',' '\t' '\r' are skipped;
//   any other byte is a free cell. At most kMaxSide x kMaxSide cells, ragged rows padded free.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"

namespace {

constexpr int kMaxSide = 24;

saco::Grid decode_grid(const std::uint8_t* data, std::size_t size) {
    std::vector<std::vector<bool>> rows(1);
    for (std::size_t i = 0; i < size; ++i) {
        const char c = static_cast<char>(data[i]);
        if (c == '\n') {
            if (rows.size() == kMaxSide) break;
            rows.emplace_back();
            continue;
        }
        if (c == ' ' || c == ',' || c == '\t' || c == '\r') continue;
        if (rows.back().size() == kMaxSide) continue;
        rows.back().push_back(c == '1' || c == '@' || c == 'O' || c == 'T' || c == 'W' || c == '#');
    }
    while (rows.size() > 1 && rows.back().empty()) rows.pop_back();
    std::size_t width = 1;
    for (const auto& r : rows) width = std::max(width, r.size());
    saco::Grid g(static_cast<std::int32_t>(width), static_cast<std::int32_t>(rows.size()));
    for (std::size_t y = 0; y < rows.size(); ++y) {
        for (std::size_t x = 0; x < rows[y].size(); ++x) {
            if (rows[y][x]) {
                g.set_blocked({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
            }
        }
    }
    return g;
}

/// Signed byte -> coordinate in [-1, side]: mostly inside, sometimes just outside.
std::int32_t coord(std::uint8_t b, std::int32_t side) {
    const int v = static_cast<std::int8_t>(b);
    return static_cast<std::int32_t>(((v % (side + 2)) + side + 2) % (side + 2)) - 1;
}

saco::PlanResult run(const saco::PlannerInfo& info, const saco::Problem& problem,
                     std::uint64_t seed) {
    saco::ParamOverrides overrides;
    // Small colonies keep an input fast; the search code is the same at any size.
    for (const auto& p : info.params) {
        if (p.key == "ants") overrides.emplace_back("ants", "3");
        if (p.key == "iterations") overrides.emplace_back("iterations", "3");
    }
    auto planner = saco::make_planner(info.name, overrides);
    saco::PlanContext context;
    context.seed = seed;
    return planner->plan(problem, context);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    if (size < 8) return 0;
    const auto& registry = planner_registry();
    const PlannerInfo& info = registry[data[0] % registry.size()];
    const Grid grid = decode_grid(data + 8, size - 8);

    MotionModel motion;
    motion.connectivity = (data[1] & 1) ? Connectivity::Four : Connectivity::Eight;
    motion.corner = static_cast<CornerRule>(((data[1] >> 1) & 3) % 3);
    Constraints constraints;
    constexpr double kTurns[8] = {180, 135, 90, 45, 0, 180, 180, 91};
    constraints.max_turn_deg = kTurns[(data[1] >> 3) & 7];
    if (data[1] & 64) constraints.max_length = static_cast<double>(data[7] % 40);
    const Cell start{coord(data[2], grid.width()), coord(data[3], grid.height())};
    const Cell goal{coord(data[4], grid.width()), coord(data[5], grid.height())};
    const Problem problem{grid, start, goal, motion, constraints};

    const PlanResult result = run(info, problem, data[6]);
    if (!grid.is_free(start)) {
        FUZZ_CHECK(result.status == PlanStatus::InvalidStart, "blocked/outside start not refused");
        return 0;
    }
    if (!grid.is_free(goal)) {
        FUZZ_CHECK(result.status == PlanStatus::InvalidGoal, "blocked/outside goal not refused");
        return 0;
    }
    FUZZ_CHECK(
        result.status != PlanStatus::InvalidStart && result.status != PlanStatus::InvalidGoal,
        "valid endpoint refused");

    const PlanResult reference = run(find_planner("dijkstra"), problem, 1);
    // With a length limit a too-long shortest path is NotFound ("not within the limits").
    FUZZ_CHECK(
        reference.status == PlanStatus::Solved || reference.status == PlanStatus::NoPath ||
            (reference.status == PlanStatus::NotFound && std::isfinite(constraints.max_length)),
        "dijkstra neither solved nor proved no path");
    if (result.status == PlanStatus::Solved) {
        const PathCheck check = check_path(problem, result.path);
        if (!check.ok) std::fprintf(stderr, "%s: %s\n", info.name.c_str(), check.problem.c_str());
        FUZZ_CHECK(check.ok, "solved path fails check_path");
        const double length = compute_metrics(std::span<const Cell>(result.path)).length;
        FUZZ_CHECK(length <= constraints.max_length + 1e-9, "path longer than max_length");
        FUZZ_CHECK(reference.status == PlanStatus::Solved, "path found where dijkstra found none");
        const double best = compute_metrics(std::span<const Cell>(reference.path)).length;
        FUZZ_CHECK(length >= best - 1e-9, "path shorter than dijkstra's");
        if (info.traits.optimal)
            FUZZ_CHECK(std::abs(length - best) <= 1e-9, "optimal planner is not");
        if (start == goal) FUZZ_CHECK(result.path.size() == 1, "start == goal is not one cell");
    } else if (info.traits.optimal) {
        FUZZ_CHECK(result.status == reference.status, "optimal planner disagrees with dijkstra");
    }
    return 0;
}
