// The enum name tables (saco/core/enum_names.hpp): every value's name parses back to it, the
// messages for unknown names list the valid ones, aliases are accepted but not listed, and the
// corner rule is one function for every caller.

#include <gtest/gtest.h>

#include <string>

#include "saco/core/error.hpp"
#include "saco/core/motion.hpp"
#include "saco/io/image.hpp"
#include "saco/map/inflation.hpp"
#include "saco/planners/plan_result.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco {
namespace {

template <class Parse>
std::string message_of(Parse parse, const char* text) {
    try {
        parse(text);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "no error";
}

template <class E, std::size_t N, class Parse>
void expect_round_trip(const EnumNames<E, N>& names, Parse parse) {
    for (const auto& n : names) {
        EXPECT_EQ(parse(n.name), n.value) << n.name;
        if (n.listed) {
            EXPECT_EQ(to_string(n.value), n.name);
        }
    }
}

TEST(EnumNames, EveryNameParsesBackToItsValue) {
    expect_round_trip(kCornerRuleNames, parse_corner_rule);
    expect_round_trip(kSmoothModeNames, parse_smooth_mode);
    expect_round_trip(kInflationRuleNames, parse_inflation_rule);
    expect_round_trip(kOccupancyModeNames, parse_occupancy_mode);
}

TEST(EnumNames, UnknownNamesListTheValidOnes) {
    EXPECT_EQ(message_of(parse_corner_rule, "cut"),
              "unknown corner rule 'cut' (valid: no-corner-cutting, allow-if-one-side-free, "
              "allow)");
    EXPECT_EQ(message_of(parse_smooth_mode, "spline"),
              "unknown smoothing mode 'spline' (valid: none, prune, curve)");
    EXPECT_EQ(message_of(parse_inflation_rule, "edge"),
              "unknown inflation rule 'edge' (valid: overlap, centre)");
    EXPECT_EQ(message_of(parse_occupancy_mode, "bright"),
              "unknown occupancy mode 'bright' (valid: trinary, scale, raw)");
}

TEST(EnumNames, AliasesParseButNameTheCanonicalSpelling) {
    EXPECT_EQ(parse_inflation_rule("center"), InflationRule::Centre);
    EXPECT_EQ(to_string(InflationRule::Centre), "centre");
}

TEST(EnumNames, StatusesAndStopReasonsKeepTheirDocumentNames) {
    EXPECT_EQ(to_string(PlanStatus::Solved), "solved");
    EXPECT_EQ(to_string(PlanStatus::NoPath), "no_path");
    EXPECT_EQ(to_string(PlanStatus::NotFound), "not_found");
    EXPECT_EQ(to_string(PlanStatus::InvalidStart), "invalid_start");
    EXPECT_EQ(to_string(PlanStatus::InvalidGoal), "invalid_goal");
    EXPECT_EQ(to_string(StopReason::Completed), "completed");
    EXPECT_EQ(to_string(StopReason::IterationLimit), "iteration_limit");
    EXPECT_EQ(to_string(StopReason::Stagnation), "stagnation");
    EXPECT_EQ(to_string(StopReason::TimeBudget), "time_budget");
    EXPECT_EQ(to_string(StopReason::Cancelled), "cancelled");
}

TEST(CornerRule, OneRuleForTheMotionModel) {
    // Eq. 26 and its two relaxations, as the motion model, jps and the smoother apply them.
    for (bool a : {false, true}) {
        for (bool b : {false, true}) {
            EXPECT_EQ(corner_allows(CornerRule::NoCornerCutting, a, b), a && b);
            EXPECT_EQ(corner_allows(CornerRule::AllowIfOneSideFree, a, b), a || b);
            EXPECT_TRUE(corner_allows(CornerRule::Allow, a, b));
            // The move-mask loops' 0/1 form agrees.
            const unsigned ua = a ? 1u : 0u, ub = b ? 1u : 0u;
            EXPECT_EQ(corner_allows(CornerRule::NoCornerCutting, ua, ub), (a && b) ? 1u : 0u);
            EXPECT_EQ(corner_allows(CornerRule::AllowIfOneSideFree, ua, ub), (a || b) ? 1u : 0u);
        }
    }
}

}  // namespace
}  // namespace saco
