#pragma once
// Exact shortest-path lengths on a grid, and seeded problems between far-apart cells: the
// queries a user of a site map asks (across the map, around everything in the way), with their
// optimal lengths, for maps that come without a scenario file.

#include <cstdint>
#include <vector>

#include "saco/core/grid.hpp"
#include "saco/core/motion.hpp"

namespace saco {

/// Shortest-path length (straight moves 1, diagonal sqrt 2, under `motion`) from `source` to
/// every cell, row-major (y * width + x); +inf where unreachable or blocked. Exact, linear time.
std::vector<double> shortest_distances(const Grid& grid, Cell source, const MotionModel& motion);

struct SampledProblem {
    Cell start;
    Cell goal;
    double optimal_length = 0.0;
};

/// `count` problems between far-apart free cells of the largest connected region (under
/// `motion`). For each, the start is drawn uniformly from the region and the goal uniformly from
/// the region's cells at least `min_fraction` of the largest distance from that start. The same
/// (grid, motion, count, seed, min_fraction) give the same problems on every machine. Empty when
/// the map has no two connected free cells.
std::vector<SampledProblem> far_apart_problems(const Grid& grid, const MotionModel& motion,
                                               int count, std::uint64_t seed,
                                               double min_fraction = 0.7);

}  // namespace saco
