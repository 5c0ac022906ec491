// Quality of the paper's SACO as printed (saco-paper, Table 2's parameters) on the fair random
// maps (data/maps/fair/, docs/fair-maps.md), over fixed seeds: the fraction of runs that find a
// path and the median length over the optimum (A* octile; an unsolved run counts as +inf, so
// failures raise the median rather than leave it). The thresholds were set from a run on the
// tuning instances (measured values below) and are checked on the evaluation instances too, so
// a threshold fitted to the tuning maps alone would show. No wall-clock assertions.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/io/map_io.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/registry.hpp"

namespace saco {
namespace {

// Measured on the tuning instances (random 20x20 at 10/20/30%, instances 1-4: 12 maps, seeds
// 1-5, 60 runs): solved 60/60, median length/optimum 1.033, class medians 1.042 (10%), 1.018
// (20%), 1.033 (30%). saco-paper's runs are deterministic per seed, so the margins can be
// narrow: solve rate 0.9 (6 failures of 60), median 1.05 (+0.017), per class 1.08 (+0.04). On
// the evaluation instances (15 maps, 75 runs) the same thresholds met 73/75, 1.020 and at
// most 1.057 per class. Seen failing: beta's sign flipped (29/60 solved) and Eq. 25's goal
// term zeroed (lambda 0: median 1.061 on the tuning maps, 62/75 solved on the evaluation ones).
constexpr double kMinSolveRate = 0.9;
constexpr double kMaxMedianRatio = 1.05;
constexpr double kMaxClassMedianRatio = 1.08;
constexpr std::uint64_t kSeeds = 5;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Table 2's parameters for a map of size n, as bench/experiments/paper_table{4,6}_*.json set them.
ParamOverrides paper_params(int n) {
    ParamOverrides p = {{"stagnation", "0"}, {"alpha", "2"},   {"beta", "7"}, {"q", "1"},
                        {"rho", "0.5"},      {"epsilon", "2"}, {"gamma", "3"}};
    if (n == 20) {
        p.emplace_back("ants", "40");
        p.emplace_back("iterations", "60");
    } else {
        p.emplace_back("ants", "100");
        p.emplace_back("iterations", "150");
    }
    return p;
}

struct Measured {
    int runs = 0;
    int solved = 0;
    std::vector<double> ratios;                            // every run, +inf when unsolved
    std::vector<std::pair<std::string, double>> by_class;  // class, median ratio
};

/// saco-paper on every random 20x20 instance of `set`, seeds 1..kSeeds.
Measured measure(const std::string& set) {
    std::ifstream in(std::string(SACO_SOURCE_DIR) + "/data/maps/fair/manifest.json");
    const auto manifest = nlohmann::json::parse(in);
    Measured m;
    std::vector<std::pair<std::string, std::vector<double>>> classes;
    for (const auto& e : manifest.at("instances")) {
        if (e.at("kind") != "random" || e.at("set") != set) continue;
        const int n = e.at("width").get<int>();
        if (n > 20) continue;  // 30x30 (M 100, T 150) takes 10 times as long a run
        const std::string cls = e.at("class").get<std::string>();
        if (classes.empty() || classes.back().first != cls) classes.push_back({cls, {}});
        const Grid grid = read_map(std::string(SACO_SOURCE_DIR) + "/data/maps/fair/" +
                                   e.at("file").get<std::string>())
                              .grid;
        const Problem problem{grid, {0, 0}, {n - 1, n - 1}};
        const PlanResult best = make_planner("astar")->plan(problem, {});
        EXPECT_TRUE(best.solved()) << e.at("file");
        const auto planner = make_planner("saco-paper", paper_params(n));
        for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
            PlanContext ctx;
            ctx.seed = seed;
            const PlanResult r = planner->plan(problem, ctx);
            ++m.runs;
            double ratio = std::numeric_limits<double>::infinity();
            if (r.solved()) {
                ++m.solved;
                ratio = compute_metrics(std::span<const Cell>(r.path)).length / best.cost;
            }
            m.ratios.push_back(ratio);
            classes.back().second.push_back(ratio);
        }
    }
    for (auto& [cls, ratios] : classes) m.by_class.emplace_back(cls, median(ratios));
    return m;
}

void check(const Measured& m, const std::string& set) {
    ASSERT_GT(m.runs, 0) << "no " << set << " instances in the manifest";
    const double rate = static_cast<double>(m.solved) / m.runs;
    const double med = median(m.ratios);
    std::printf("saco-paper on the fair %s maps: solved %d/%d (%.3f), median length/optimum %.4f\n",
                set.c_str(), m.solved, m.runs, rate, med);
    for (const auto& [cls, c] : m.by_class) std::printf("  %-18s median %.4f\n", cls.c_str(), c);
    EXPECT_GE(rate, kMinSolveRate) << set;
    EXPECT_LE(med, kMaxMedianRatio) << set;
    for (const auto& [cls, c] : m.by_class)
        EXPECT_LE(c, kMaxClassMedianRatio) << set << ": " << cls;
}

TEST(SacoPaperFair, SolvesTheTuningMapsNearTheOptimum) { check(measure("tuning"), "tuning"); }

TEST(SacoPaperFair, TheSameThresholdsHoldOnTheEvaluationMaps) {
    check(measure("evaluation"), "evaluation");
}

}  // namespace
}  // namespace saco
