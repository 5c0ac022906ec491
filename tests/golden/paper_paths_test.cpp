// The paper's published paths (Tables 3, 5, 7) and their figures (Tables 4, 6, 8): the metric
// functions reproduce every row whose printed sequence matches its figures, and every published
// path is valid on the reconstructed maps.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

struct PaperRow {
    std::string map;
    std::string planner;
    int size;
    std::vector<Cell> path;
    nlohmann::json entry;
};

std::vector<PaperRow> paper_rows() {
    std::ifstream in(test::map_path("paper_paths.json"));
    const auto doc = nlohmann::json::parse(in);
    std::vector<PaperRow> rows;
    for (const auto& [map, m] : doc.at("maps").items()) {
        const int n = m.at("size").get<int>();
        for (const auto& [planner, p] : m.at("paths").items()) {
            PaperRow row{map, planner, n, {}, p};
            for (long long idx : p.at("indices").get<std::vector<long long>>()) {
                row.path.push_back(from_paper_index(idx, n));
            }
            rows.push_back(std::move(row));
        }
    }
    return rows;
}

TEST(PaperPaths, MetricsReproduceThePublishedFigures) {
    int matching = 0;
    for (const auto& row : paper_rows()) {
        SCOPED_TRACE(row.map + " " + row.planner);
        const PathMetrics m = compute_metrics(std::span<const Cell>(row.path));
        // The figures of the printed sequences, as the data file computed them.
        EXPECT_NEAR(m.length, row.entry.at("computed_length").get<double>(), 1e-4);
        EXPECT_EQ(m.inflection_points, row.entry.at("computed_inflection_points").get<int>());
        EXPECT_NEAR(m.turn_deg, row.entry.at("computed_turn_deg").get<double>(), 1e-9);
        if (row.entry.contains("note")) continue;  // the two rows with a misprint in the paper
        // The published table figures: length to the 2 printed decimals (the paper rounds most
        // rows and truncates some: 64.4264 is printed 64.42), and the inflection points.
        const auto& pub = row.entry.at("published");
        const double d = m.length - pub.at("length").get<double>();
        EXPECT_TRUE(std::abs(d) <= 0.005 + 1e-9 || (d >= 0 && d < 0.01)) << m.length;
        EXPECT_EQ(m.inflection_points, pub.at("inflection_points").get<int>());
        ++matching;
    }
    EXPECT_EQ(matching, 7);
}

TEST(PaperPaths, TurnsAreMultiplesOf45Degrees) {
    for (const auto& row : paper_rows()) {
        const auto pts = to_points(row.path);
        for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
            const double t = turn_angle_deg(pts[i - 1], pts[i], pts[i + 1]);
            EXPECT_NEAR(t / 45.0, std::round(t / 45.0), 1e-9);
        }
    }
}

TEST(PaperPaths, PublishedPathsAreValidOnTheReconstructedMaps) {
    for (const auto& row : paper_rows()) {
        SCOPED_TRACE(row.map + " " + row.planner);
        const std::string file = "paper/paper" + std::to_string(row.size) + "_recon.txt";
        const Grid g = read_map(test::map_path(file)).grid;
        ASSERT_EQ(g.width(), row.size);
        const Problem p{g, from_paper_index(1, row.size),
                        from_paper_index(static_cast<long long>(row.size) * row.size, row.size)};
        const auto check = check_path(p, row.path);
        EXPECT_TRUE(check.ok) << check.problem;
    }
}

}  // namespace
}  // namespace saco
