#include "support/test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "saco/core/rng.hpp"
#include "saco/planners/registry.hpp"

namespace saco::test {

std::string data_path(const std::string& relative) {
    return std::string(SACO_TEST_DATA_DIR) + "/" + relative;
}

std::string read_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    EXPECT_TRUE(in.good()) << path;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string map_path(const std::string& relative) {
    return std::string(SACO_MAPS_DIR) + "/" + relative;
}

Grid random_grid(std::int32_t width, std::int32_t height, double density, std::uint64_t seed) {
    Grid g(width, height);
    Rng rng(seed);
    for (std::int32_t y = 0; y < height; ++y) {
        for (std::int32_t x = 0; x < width; ++x) {
            if (rng.uniform01() < density) g.set_blocked({x, y});
        }
    }
    g.set_blocked({0, 0}, false);
    g.set_blocked({width - 1, height - 1}, false);
    return g;
}

Grid grid_from_rows(const std::vector<std::string>& rows) {
    Grid g(static_cast<std::int32_t>(rows.at(0).size()), static_cast<std::int32_t>(rows.size()));
    for (std::size_t y = 0; y < rows.size(); ++y) {
        for (std::size_t x = 0; x < rows[y].size(); ++x) {
            if (rows[y][x] == '#') {
                g.set_blocked({static_cast<std::int32_t>(x), static_cast<std::int32_t>(y)});
            }
        }
    }
    return g;
}

std::vector<std::string> planner_names() {
    std::vector<std::string> names;
    for (const auto& info : planner_registry()) names.push_back(info.name);
    return names;
}

}  // namespace saco::test
