#include "saco/core/params.hpp"

#include <gtest/gtest.h>

#include "saco/core/error.hpp"
#include "saco/planners/registry.hpp"

namespace saco {
namespace {

const std::vector<ParamSpec> kSpecs = {
    {"ants", ParamType::Int, 40, 1, 100000, "M", {}, {}, {}},
    {"rho", ParamType::Real, 0.5, 0.0, 1.0, "evaporation", {}, {}, {}},
    {"mode", ParamType::Choice, 0, 0, 1, "mode", {"fast", "slow"}, {}, {}},
    {"pocket", ParamType::Bool, 1, 0, 1, "pocket rule", {}, {}, {}},
};

std::string error_of(const ParamOverrides& o) {
    try {
        resolve_params("p", kSpecs, o);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}

TEST(Params, DefaultsAndOverrides) {
    const auto v =
        resolve_params("p", kSpecs, {{"ants", "12"}, {"mode", "slow"}, {"pocket", "false"}});
    EXPECT_EQ(v.integer("ants"), 12);
    EXPECT_EQ(v.real("rho"), 0.5);
    EXPECT_EQ(v.choice("mode"), "slow");
    EXPECT_FALSE(v.flag("pocket"));
}

TEST(Params, ErrorsNameTheProblemAndTheValidChoices) {
    EXPECT_NE(error_of({{"antz", "3"}}).find("valid: ants, rho, mode, pocket"), std::string::npos);
    EXPECT_NE(error_of({{"ants", "0"}}).find("out of range [1, 100000]"), std::string::npos);
    EXPECT_NE(error_of({{"ants", "2.5"}}).find("not an integer"), std::string::npos);
    EXPECT_NE(error_of({{"rho", "nan"}}).find("not a finite number"), std::string::npos);
    EXPECT_NE(error_of({{"rho", "inf"}}).find("not a finite number"), std::string::npos);
    EXPECT_NE(error_of({{"rho", "1.5"}}).find("out of range"), std::string::npos);
    EXPECT_NE(error_of({{"rho", ""}}).find("not a finite number"), std::string::npos);
    EXPECT_NE(error_of({{"mode", "quick"}}).find("valid: fast|slow"), std::string::npos);
    EXPECT_THROW(split_param("novalue"), ConfigError);
    EXPECT_THROW(split_param("=3"), ConfigError);
    EXPECT_EQ(split_param("a=b=c").second, "b=c");
}

TEST(Registry, KnowsThePapersBaselines) {
    for (const char* name : {"dijkstra", "astar", "astar-manhattan", "astar-euclidean",
                             "astar-chebyshev", "turn-astar"}) {
        EXPECT_NO_THROW(find_planner(name)) << name;
    }
    try {
        find_planner("bogus");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("astar"), std::string::npos);
    }
    EXPECT_THROW(make_planner("turn-astar", {{"w_turn", "-1"}}), ConfigError);
}

}  // namespace
}  // namespace saco
