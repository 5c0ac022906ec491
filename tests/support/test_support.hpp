#pragma once

#include <array>
#include <cstdint>
#include <numeric>
#include <string>
#include <vector>

#include "saco/core/grid.hpp"

namespace saco::test {

/// True in sanitizer builds: their runtimes take shadow memory (RLIMIT_AS and resident-memory
/// checks do not describe the program there) and run several times slower.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kInstrumented = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
inline constexpr bool kInstrumented = true;
#else
inline constexpr bool kInstrumented = false;
#endif
#else
inline constexpr bool kInstrumented = false;
#endif

/// Absolute path of a file under tests/data.
std::string data_path(const std::string& relative);

/// Absolute path of a bundled map under data/maps (e.g. "movingai/arena.map").
std::string map_path(const std::string& relative);

/// The bytes of a file (a failed expectation when it cannot be read).
std::string read_bytes(const std::string& path);

/// A random map with the given obstacle density; start (0,0) and goal (w-1,h-1) kept free.
Grid random_grid(std::int32_t width, std::int32_t height, double density, std::uint64_t seed);

/// A grid from rows of '.' (free) and '#' (blocked).
Grid grid_from_rows(const std::vector<std::string>& rows);

/// Unnormalised move weights (Colony::transition_weights) as probabilities.
inline std::array<double, 8> probabilities(const std::array<double, 8>& w) {
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    std::array<double, 8> p{};
    for (std::size_t d = 0; d < 8; ++d) p[d] = w[d] / total;
    return p;
}

/// The names of every registered planner, for suites instantiated over all of them.
std::vector<std::string> planner_names();

/// A planner name as a test name ("turn-astar" -> "turn_astar"); for INSTANTIATE_TEST_SUITE_P.
struct PlannerTestName {
    template <class ParamInfo>
    std::string operator()(const ParamInfo& info) const {
        std::string n = info.param;
        for (char& c : n) {
            if (c == '-') c = '_';
        }
        return n;
    }
};

}  // namespace saco::test
