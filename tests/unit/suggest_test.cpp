// Edit distance and the did-you-mean suggestions of error messages.

#include "saco/core/suggest.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace saco {
namespace {

TEST(EditDistance, CountsEditsAndSwaps) {
    EXPECT_EQ(edit_distance("", ""), 0u);
    EXPECT_EQ(edit_distance("plan", ""), 4u);
    EXPECT_EQ(edit_distance("", "plan"), 4u);
    EXPECT_EQ(edit_distance("plan", "plan"), 0u);
    EXPECT_EQ(edit_distance("plan", "PLAN"), 0u);       // case-insensitive
    EXPECT_EQ(edit_distance("pln", "plan"), 1u);        // insertion
    EXPECT_EQ(edit_distance("plann", "plan"), 1u);      // deletion
    EXPECT_EQ(edit_distance("plen", "plan"), 1u);       // substitution
    EXPECT_EQ(edit_distance("palns", "plan"), 2u);      // swap + deletion
    EXPECT_EQ(edit_distance("--sede", "--seed"), 1u);   // adjacent swap
    EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook case
    EXPECT_EQ(edit_distance("ca", "abc"), 3u);          // OSA, not full Damerau (2)
}

TEST(ClosestNames, BestMatchesWithinAThirdOfTheWord) {
    const std::vector<std::string> commands{"plan", "scen", "planners", "bench"};
    EXPECT_EQ(closest_names("plna", commands), std::vector<std::string>{"plan"});
    EXPECT_EQ(closest_names("planer", commands), (std::vector<std::string>{"plan", "planners"}));
    EXPECT_EQ(closest_names("frobnicate", commands), std::vector<std::string>{});
    EXPECT_EQ(closest_names("x", commands), std::vector<std::string>{});
    EXPECT_EQ(closest_names("plan", commands), std::vector<std::string>{"planners"});  // prefix
    const std::vector<std::string> options{"--seed", "--threads", "--planner", "--param", "-h"};
    EXPECT_EQ(closest_names("--planer", options), std::vector<std::string>{"--planner"});
    EXPECT_EQ(closest_names("-planner", options), std::vector<std::string>{"--planner"});
    EXPECT_EQ(closest_names("--sed", options), std::vector<std::string>{"--seed"});
    EXPECT_EQ(closest_names("--para", options), (std::vector<std::string>{"--param"}));
    // Ties: all of them, in the candidates' order.
    EXPECT_EQ(closest_names("ab", {"ac", "xx", "bb"}), (std::vector<std::string>{"ac", "bb"}));
}

TEST(ClosestNames, PrefixesAfterTheCloseOnesAtMostFive) {
    const std::vector<std::string> planners{
        "astar", "astar-manhattan", "astar-euclidean", "astar-chebyshev", "jps", "turn-astar"};
    EXPECT_EQ(closest_names("astr", planners), std::vector<std::string>{"astar"});
    EXPECT_EQ(closest_names("astar-", planners),
              (std::vector<std::string>{"astar", "astar-manhattan", "astar-euclidean",
                                        "astar-chebyshev"}));
    const std::vector<std::string> many{"ab1", "ab2", "ab3", "ab4", "ab5", "ab6", "ab7"};
    EXPECT_EQ(closest_names("ab", many).size(), 5u);
}

TEST(DidYouMean, Sentence) {
    EXPECT_EQ(did_you_mean("astr", {"astar", "jps"}), "did you mean 'astar'?");
    EXPECT_EQ(did_you_mean("ab", {"ac", "bb"}), "did you mean 'ac' or 'bb'?");
    EXPECT_EQ(did_you_mean("ab", {"ac", "bb", "cb"}), "did you mean 'ac', 'bb' or 'cb'?");
    EXPECT_EQ(did_you_mean("zzzz", {"astar", "jps"}), "");
    EXPECT_EQ(did_you_mean("astar", {"astar"}), "");
}

}  // namespace
}  // namespace saco
