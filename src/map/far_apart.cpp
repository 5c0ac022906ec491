#include "saco/map/far_apart.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "saco/core/rng.hpp"
#include "search/bucket_dijkstra.hpp"
#include "search/padded_grid.hpp"

namespace saco {

namespace {

struct PaddedSearch {
    detail::PaddedGrid pg;
    std::vector<std::uint8_t> masks;
    std::array<std::int32_t, 8> off{};
    detail::BucketDijkstra<double> search;
    std::vector<double> dist;

    PaddedSearch(const Grid& grid, const MotionModel& motion) {
        pg.assign(grid);
        masks.assign(static_cast<std::size_t>(pg.size()), 0);
        for (std::int32_t i = 0; i < pg.size(); ++i) {
            if (pg.free(i)) masks[static_cast<std::size_t>(i)] = pg.moves(i, motion);
        }
        for (int d = 0; d < 8; ++d) off[static_cast<std::size_t>(d)] = pg.offset(d);
    }
    void run(Cell source) {
        search.run(
            dist, masks.size(), pg.index(source),
            [this](std::int32_t u) { return masks[static_cast<std::size_t>(u)]; }, off);
    }
    double at(Cell c) const { return dist[static_cast<std::size_t>(pg.index(c))]; }
};

}  // namespace

std::vector<double> shortest_distances(const Grid& grid, Cell source, const MotionModel& motion) {
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> out(static_cast<std::size_t>(grid.size()), inf);
    if (!grid.is_free(source)) return out;
    PaddedSearch s(grid, motion);
    s.run(source);
    for (int y = 0; y < grid.height(); ++y) {
        for (int x = 0; x < grid.width(); ++x)
            out[static_cast<std::size_t>(y) * grid.width() + x] = s.at({x, y});
    }
    return out;
}

std::vector<SampledProblem> far_apart_problems(const Grid& grid, const MotionModel& motion,
                                               int count, std::uint64_t seed, double min_fraction) {
    std::vector<SampledProblem> problems;
    if (count <= 0) return problems;
    PaddedSearch s(grid, motion);
    // The largest connected region: label components by BFS in row-major order of their first
    // cell (ties go to the first), so the choice does not depend on anything but the map.
    const auto n = static_cast<std::size_t>(s.pg.size());
    std::vector<std::int32_t> component(n, -1);
    std::vector<std::int32_t> queue;
    std::int32_t best = -1;
    std::size_t best_size = 0;
    std::vector<std::int32_t> best_cells;
    for (std::size_t i = 0; i < n; ++i) {
        if (!s.pg.free(static_cast<std::int32_t>(i)) || component[i] >= 0) continue;
        const auto id = static_cast<std::int32_t>(i);
        queue.assign(1, id);
        component[i] = id;
        for (std::size_t h = 0; h < queue.size(); ++h) {
            const std::int32_t u = queue[h];
            for (unsigned m = s.masks[static_cast<std::size_t>(u)]; m != 0; m &= m - 1) {
                const std::int32_t v = u + s.off[static_cast<std::size_t>(std::countr_zero(m))];
                if (component[static_cast<std::size_t>(v)] < 0) {
                    component[static_cast<std::size_t>(v)] = id;
                    queue.push_back(v);
                }
            }
        }
        if (queue.size() > best_size) {
            best_size = queue.size();
            best = id;
            best_cells = queue;
        }
    }
    if (best < 0 || best_size < 2) return problems;
    std::sort(best_cells.begin(), best_cells.end());    // row-major: independent of BFS order
    Rng rng(derive_seed(seed, 0x6661722d61706172ULL));  // "far-apar"
    std::vector<std::int32_t> far;
    for (int k = 0; k < count; ++k) {
        const std::int32_t a = best_cells[rng.below(best_cells.size())];
        const Cell start = s.pg.cell(a);
        s.run(start);
        double top = 0.0;
        for (const std::int32_t c : best_cells)
            top = std::max(top, s.dist[static_cast<std::size_t>(c)]);
        far.clear();
        for (const std::int32_t c : best_cells) {
            if (s.dist[static_cast<std::size_t>(c)] >= min_fraction * top && c != a)
                far.push_back(c);
        }
        if (far.empty()) continue;
        const std::int32_t b = far[rng.below(far.size())];
        problems.push_back({start, s.pg.cell(b), s.dist[static_cast<std::size_t>(b)]});
    }
    return problems;
}

}  // namespace saco
