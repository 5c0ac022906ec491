#include "saco/map/cost_inflation.hpp"

#include <gtest/gtest.h>

#include "saco/core/error.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

// One lethal cell at (4, 4) of a 9 x 9 map, resolution 1.
Grid one_obstacle() {
    Grid g(9, 9);
    g.set_blocked({4, 4});
    return g;
}

TEST(CostInflation, ValuesAreNav2sFormulaTruncated) {
    // Hand-computed: 252 * exp(-1 * (d - 0.5)) at d = 1, sqrt 2, 2, sqrt 5, sqrt 8, 3 is
    // 152.85, 101.01, 56.23, 44.41, 24.56, 20.69; truncated, not rounded (152, not 153; 24,
    // not 25).
    const CostInflation p{2.5, 1.0, 0.5, 1.0};
    const CostLayer c = inflate_costs(one_obstacle(), {}, p);
    EXPECT_EQ(c.at({4, 4}), kLethalCost);
    EXPECT_EQ(c.at({5, 4}), 152);
    EXPECT_EQ(c.at({4, 3}), 152);
    EXPECT_EQ(c.at({5, 5}), 101);
    EXPECT_EQ(c.at({6, 4}), 56);
    EXPECT_EQ(c.at({6, 5}), 44);
    EXPECT_EQ(c.at({6, 6}), 24);
    // ceil(2.5 / 1) = 3 cells: distance 3 gets a cost although 3 > 2.5 (Nav2's cellDistance),
    // sqrt 10 > 3 does not.
    EXPECT_EQ(c.at({7, 4}), 20);
    EXPECT_EQ(c.at({7, 5}), 0);
    EXPECT_EQ(c.at({0, 0}), 0);
}

TEST(CostInflation, InscribedRadiusGivesInscribedCost) {
    const CostInflation p{2.5, 1.0, 1.0, 1.0};
    const CostLayer c = inflate_costs(one_obstacle(), {}, p);
    EXPECT_EQ(c.at({5, 4}), kInscribedCost);  // d = 1 <= 1
    EXPECT_EQ(c.at({5, 5}), 166);             // 252 exp(-(sqrt 2 - 1)) = 166.54
}

TEST(CostInflation, MapUnitsAndNav2BringupSettings) {
    // nav2_bringup: inflation_radius 0.70, cost_scaling_factor 3.0, robot_radius 0.22 at 0.05
    // m a cell. 0.70 / 0.05 is 13.999999999999998 in doubles: ceil gives 14 cells.
    const CostInflation p{0.70, 3.0, 0.22, 0.05};
    EXPECT_EQ(inflation_cells(p), 14);
    EXPECT_EQ(inflation_cost(0.0, p), kLethalCost);
    EXPECT_EQ(inflation_cost(4.0, p), kInscribedCost);  // 0.20 m <= 0.22 m
    EXPECT_EQ(inflation_cost(5.0, p), 230);             // 252 exp(-3 * 0.03) = 230.31
    EXPECT_EQ(inflation_cells(CostInflation{0.55, 10.0, 0.0, 0.05}), 11);
    EXPECT_EQ(inflation_cells(CostInflation{0.0, 10.0, 0.0, 0.05}), 0);
}

TEST(CostInflation, UnknownCellsKeep255AndInflateNothing) {
    const Grid g = test::grid_from_rows({"#....", "....."});
    // (0, 0) is blocked in the grid because it is unknown, not lethal.
    std::vector<std::uint8_t> unknown(10, 0);
    unknown[0] = 1;
    const CostLayer c = inflate_costs(g, unknown, CostInflation{3.0, 1.0, 0.0, 1.0});
    EXPECT_EQ(c.at({0, 0}), kUnknownCost);
    for (int x = 1; x < 5; ++x) EXPECT_EQ(c.at({x, 0}), 0) << x;
    // With a lethal cell beside it, the unknown cell still stays 255.
    Grid g2 = g;
    g2.set_blocked({1, 1});
    const CostLayer c2 = inflate_costs(g2, unknown, CostInflation{3.0, 1.0, 0.0, 1.0});
    EXPECT_EQ(c2.at({0, 0}), kUnknownCost);
    EXPECT_EQ(c2.at({1, 1}), kLethalCost);
    EXPECT_EQ(c2.at({1, 0}), 92);  // 252 exp(-1) = 92.71
}

TEST(CostInflation, NoObstaclesNoCost) {
    const CostLayer c = inflate_costs(Grid(4, 3), {}, CostInflation{3.0, 1.0, 0.5, 1.0});
    for (auto v : c.data()) EXPECT_EQ(v, 0);
}

TEST(CostInflation, BadParametersAreListed) {
    try {
        check_cost_inflation(CostInflation{-1.0, -2.0, 0.0, 0.0});
        FAIL();
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("inflation_radius"), std::string::npos) << what;
        EXPECT_NE(what.find("cost_scaling_factor"), std::string::npos) << what;
        EXPECT_NE(what.find("resolution"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace saco
