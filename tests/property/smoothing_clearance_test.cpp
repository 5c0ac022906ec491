// Random maps: the smoothed path keeps the inflation margin from the obstacles as read, in exact
// distance, wherever the raw path does (KeepClearance); with an `overlap` inflation it already
// did, and the smoothing is bit for bit what it was without the check.

#include <gtest/gtest.h>

#include <cstdio>

#include "saco/core/rng.hpp"
#include "saco/map/inflation.hpp"
#include "saco/map/segment_clearance.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"
#include "saco/smoothing/smoothing.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

TEST(SmoothingClearanceProperty, TheSmoothedPathKeepsTheMargin) {
    auto astar = make_planner("astar");
    int solved = 0, changed = 0, closer_unchecked = 0;
    for (std::uint64_t seed = 1; seed <= 1000; ++seed) {
        Rng rng(seed);
        const int w = 12 + static_cast<int>(rng.below(40));
        const int h = 12 + static_cast<int>(rng.below(30));
        const double density = 0.02 + 0.06 * rng.uniform01();
        Grid read = test::random_grid(w, h, density, seed);
        // A few walls, so corridors run beside straight edges.
        for (int k = 0; k < 3; ++k) {
            const auto x0 = static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(w)));
            const auto y0 = static_cast<std::int32_t>(rng.below(static_cast<std::uint64_t>(h)));
            const auto len = static_cast<std::int32_t>(4 + rng.below(10));
            for (std::int32_t i = 0; i < len; ++i) {
                const Cell c = k % 2 == 0 ? Cell{x0 + i, y0} : Cell{x0, y0 + i};
                if (read.in_bounds(c)) read.set_blocked(c);
            }
        }
        const double margin = 0.3 + 2.5 * rng.uniform01();
        const InflationRule rule = seed % 3 == 0 ? InflationRule::Overlap : InflationRule::Centre;
        const Grid grid = inflate(read, margin, rule);
        const MotionModel motion{
            seed % 5 == 0 ? Connectivity::Four : Connectivity::Eight,
            seed % 7 == 0 ? CornerRule::AllowIfOneSideFree : CornerRule::NoCornerCutting};
        // Endpoints: free cells of the inflated map far apart.
        std::vector<Cell> free;
        for (std::int32_t y = 0; y < h; ++y)
            for (std::int32_t x = 0; x < w; ++x)
                if (grid.is_free({x, y})) free.push_back({x, y});
        if (free.size() < 2) continue;
        PlanResult r;
        Problem p{grid, free.front(), free.back(), motion};
        for (int attempt = 0; attempt < 6 && !r.solved(); ++attempt) {
            p.start = free[rng.below(free.size() / 3 + 1)];
            p.goal = free[free.size() - 1 - rng.below(free.size() / 3 + 1)];
            r = astar->plan(p, {});
        }
        if (!r.solved()) continue;
        ++solved;
        const KeepClearance keep{&read, margin};
        const std::vector<Point> raw = to_points(r.path);
        const double raw_clearance = polyline_obstacle_distance(read, raw, 1e9);
        const std::string what = "seed " + std::to_string(seed) + " margin " +
                                 std::to_string(margin) + " " + std::string(to_string(rule));
        for (const SmoothMode mode : {SmoothMode::Prune, SmoothMode::Curve}) {
            const std::vector<Point> kept = smooth(p, r.path, mode, {}, keep);
            const std::vector<Point> unchecked = smooth(p, r.path, mode);
            ASSERT_GE(kept.size(), 1u);
            EXPECT_EQ(kept.front(), raw.front());
            EXPECT_EQ(kept.back(), raw.back());
            const double clearance = polyline_obstacle_distance(read, kept, 1e9);
            EXPECT_GE(clearance, std::min(margin, raw_clearance) - 1e-9)
                << what << " " << to_string(mode);
            // Every segment still crosses only free cells.
            for (std::size_t i = 1; mode == SmoothMode::Prune && i < kept.size(); ++i) {
                EXPECT_TRUE(segment_is_free(grid, kept[i - 1], kept[i], motion)) << what;
            }
            // Never longer than the raw path.
            EXPECT_LE(compute_metrics(std::span<const Point>(kept)).length,
                      compute_metrics(std::span<const Point>(raw)).length + 1e-9)
                << what;
            if (polyline_obstacle_distance(read, unchecked, 1e9) <
                std::min(margin, raw_clearance) - 1e-9)
                ++closer_unchecked;
            if (rule == InflationRule::Overlap) {
                EXPECT_EQ(kept, unchecked) << what << " " << to_string(mode);
            } else if (kept != unchecked) {
                ++changed;
            }
        }
    }
    EXPECT_GT(solved, 500);
    // The check matters for `centre`: without it, smoothed paths come closer than the margin.
    EXPECT_GT(changed, 10);
    EXPECT_GT(closer_unchecked, 10);
    std::printf("  %d solved; %d smoothings changed by the check, %d closer without it\n", solved,
                changed, closer_unchecked);
}

}  // namespace
}  // namespace saco
