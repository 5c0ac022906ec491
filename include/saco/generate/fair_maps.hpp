#pragma once
// Benchmark maps that are not built around any published path (docs/fair-maps.md): random-obstacle
// grids and dam-site scenes, each a pure function of its parameters and seed. The numbers come
// from std::mt19937_64 through saco's own mapping (saco/core/rng.hpp) and the geometry is kept in
// whole centimetres, so a seed gives the same bytes on every machine and standard library.
//
// Every map comes with a start and a goal that are free and connected under the 8-connected
// motion with no corner cutting (saco's default), on the grid the planners see (a scene: after
// its margin's inflation). A draw that fails this is redrawn from a derived seed,
// derive_seed(seed, attempt - 1, stream), up to max_attempts times; the attempt that succeeded
// is part of the result and of the file written.

#include <cstdint>
#include <string>

#include "saco/core/cell.hpp"
#include "saco/core/grid.hpp"
#include "saco/map/inflation.hpp"

namespace saco {

/// A random-obstacle grid: exactly round(density x width x height) blocked cells, chosen
/// uniformly (a partial Fisher-Yates shuffle) among all cells but the start (top-left, (0, 0))
/// and the goal (bottom-right). An exact count, not a Bernoulli draw per cell, so every map of
/// a class has the same density.
struct RandomGridSpec {
    std::int32_t width = 30;
    std::int32_t height = 30;
    double density = 0.2;  ///< in [0, 1): the fraction of all cells that are blocked
    std::uint64_t seed = 1;
    int max_attempts = 1000;
};

/// A dam-site scene in metres (x east, y north): the dam face along the north edge, with gates
/// (recesses in the face), piers (buttresses standing out from it) and intake structures
/// (towers in front of the face, each with a pipe along the bed), and a basin with debris
/// (rocks, logs). A count below 0 takes the default for the basin's size (docs/fair-maps.md).
struct DamSpec {
    double width_m = 30.0;
    double height_m = 20.0;
    double cell_size = 1.0;  ///< metres per cell; the margin is half a cell (the paper's l/2)
    int gates = -1;
    int piers = -1;
    int intakes = -1;
    int rocks = -1;
    int logs = -1;
    std::uint64_t seed = 1;
    int max_attempts = 1000;
};

/// The stream (derive_seed's third argument) of each generator.
inline constexpr std::uint64_t kRandomGridStream = 0;
inline constexpr std::uint64_t kDamStream = 1;

struct GeneratedGrid {
    Grid grid;
    Cell start;
    Cell goal;
    std::int64_t blocked = 0;
    int attempt = 1;       ///< 1 = the first draw was connected
    std::string command;   ///< the `saco generate random ...` line that makes this map
    std::string text;      ///< the map in saco's matrix format, with a '#' header of the above
    std::string movingai;  ///< the map as a MovingAI .map (no header: the format has none)
};

struct GeneratedScene {
    Scene scene;
    Cell start;  ///< grid cell near the basin's south edge (the entrance)
    Cell goal;   ///< grid cell at the inspection point in front of a gate
    int attempt = 1;
    std::string command;  ///< the `saco generate dam ...` line that makes this scene
    std::string json;  ///< the scene file (saco/io/scene_io.hpp), start and goal in its description
};

/// Throws ConfigError for a size below 2 x 2 or above 4096 x 4096, a density outside [0, 1)
/// or one that leaves fewer than two free cells, max_attempts < 1; and when no draw of
/// max_attempts is connected (the density is too high for this size).
GeneratedGrid generate_random_grid(const RandomGridSpec& spec);

/// Throws ConfigError for a basin outside 10..1000 m a side, a cell size outside 0.05..5 m or a
/// grid above 4M cells, a count out of range (gates 1..20, piers 0..gates + 1, intakes 0..20,
/// rocks and logs 0..5000), max_attempts < 1, or no connected draw.
GeneratedScene generate_dam_scene(const DamSpec& spec);

/// True when `goal` can be reached from `start` on `grid` under the 8-connected motion with no
/// corner cutting (both free).
bool cells_connected(const Grid& grid, Cell start, Cell goal);

}  // namespace saco
