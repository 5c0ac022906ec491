// The JSON reader of saco's input documents: typed getters, paths and the one message style.

#include "saco/io/json_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/motion.hpp"

namespace saco {
namespace {

using nlohmann::json;

/// The message of the ConfigError that reading `text` with `read` throws in a plan request's
/// FirstProblem mode; "no error" when none.
template <class F>
std::string error_of(const std::string& text, F read) {
    const json value = json::parse(text);
    JsonDocument doc("plan request");
    try {
        read(JsonReader(value, doc));
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "no error";
}

TEST(JsonReader, PathsNameTheValue) {
    const json v = json::parse(R"({"runs": [{"params": {"alpha": 1}}, {}, {"params": {}}]})");
    JsonDocument doc("d");
    const JsonReader r(v, doc);
    EXPECT_EQ(r.path(), "");
    EXPECT_EQ(r.at("runs")[2].at("params").at("alpha").path(), "runs[2].params.alpha");
    EXPECT_TRUE(r.at("runs")[0].at("params").at("alpha").present());
    EXPECT_FALSE(r.at("runs")[2].at("params").at("alpha").present());
    EXPECT_FALSE(r.at("runs")[7].present());
    EXPECT_FALSE(r.at("nothing").at("deeper")[0].present());
    EXPECT_EQ(r.at("runs").size(), 3u);
    // An absent value is no problem until it is required.
    EXPECT_EQ(r.at("seed").uint64(), std::nullopt);
    EXPECT_FALSE(doc.has_problems());
}

TEST(JsonReader, WrongValuesSayWhatWasExpectedAndWhatWasFound) {
    const auto number = [](const JsonReader& r) { r.at("x").number(); };
    EXPECT_EQ(error_of(R"({"x": "wide"})", number),
              "plan request: 'x' must be a number, not 'wide'");
    EXPECT_EQ(error_of(R"({"x": null})", number), "plan request: 'x' must be a number, not null");
    EXPECT_EQ(error_of(R"({"x": true})", number), "plan request: 'x' must be a number, not true");
    EXPECT_EQ(error_of(R"({"x": [1, 2]})", number),
              "plan request: 'x' must be a number, not an array [1,2]");
    EXPECT_EQ(error_of(R"({"x": []})", number),
              "plan request: 'x' must be a number, not an empty array");
    EXPECT_EQ(error_of(R"({"x": {"a": "a very long value that is not shown"}})", number),
              "plan request: 'x' must be a number, not an object");
    EXPECT_EQ(error_of(R"({"x": "0123456789012345678901234567890123456789more\n"})", number),
              "plan request: 'x' must be a number, not "
              "'0123456789012345678901234567890123456789...'");
    EXPECT_EQ(error_of(R"({"x": "a\tb"})", number),
              "plan request: 'x' must be a number, not 'a?b'");
    EXPECT_EQ(error_of(R"({"x": 1.5})", [](const JsonReader& r) { r.at("x").string(); }),
              "plan request: 'x' must be a string, not 1.5");
    EXPECT_EQ(error_of(R"({"x": 1})", [](const JsonReader& r) { r.at("x").boolean(); }),
              "plan request: 'x' must be true or false, not 1");
    EXPECT_EQ(error_of("[1]", [](const JsonReader& r) { r.object(); }),
              "plan request: the top level must be an object, not an array [1]");
}

TEST(JsonReader, RequiredKeysAndUnknownKeys) {
    EXPECT_EQ(error_of(R"({"b": 1})", [](const JsonReader& r) { r.required("map").string(); }),
              "plan request: 'map' is required");
    EXPECT_EQ(error_of(R"({"trace": {}})",
                       [](const JsonReader& r) { r.at("trace").required("every").integer(); }),
              "plan request: 'trace.every' is required");
    const std::vector<std::string> keys = {"connectivity", "corner", "max_turn"};
    EXPECT_EQ(error_of(R"({"motion": {"corne": "allow"}})",
                       [&](const JsonReader& r) { r.at("motion").check_keys(keys); }),
              "plan request: unknown key 'motion.corne' (did you mean 'corner'? valid: "
              "connectivity, corner, max_turn)");
    EXPECT_EQ(error_of(R"({"zzz": 1})", [&](const JsonReader& r) { r.check_keys(keys); }),
              "plan request: unknown key 'zzz' (valid: connectivity, corner, max_turn)");
    EXPECT_EQ(error_of(R"({"corner": 1})", [&](const JsonReader& r) { r.check_keys(keys); }),
              "no error");
}

TEST(JsonReader, IntegersInTheirRange) {
    const auto threads = [](const JsonReader& r) { r.at("x").integer(1, 256); };
    EXPECT_EQ(error_of(R"({"x": 300})", threads),
              "plan request: 'x' must be an integer in [1, 256], not 300");
    EXPECT_EQ(error_of(R"({"x": 2.5})", threads),
              "plan request: 'x' must be an integer in [1, 256], not 2.5");
    EXPECT_EQ(error_of(R"({"x": 4.0})", threads),
              "plan request: 'x' must be an integer in [1, 256], not 4.0");
    EXPECT_EQ(error_of(R"({"x": 18446744073709551615})", threads),
              "plan request: 'x' must be an integer in [1, 256], not 18446744073709551615");
    EXPECT_EQ(error_of(R"({"x": -1})", [](const JsonReader& r) { r.at("x").integer(0); }),
              "plan request: 'x' must be an integer >= 0, not -1");
    const json v = json::parse(R"({"a": -9223372036854775808, "b": 9223372036854775807})");
    JsonDocument doc("d");
    const JsonReader r(v, doc);
    EXPECT_EQ(r.at("a").integer(), std::numeric_limits<std::int64_t>::min());
    EXPECT_EQ(r.at("b").integer(), std::numeric_limits<std::int64_t>::max());
}

TEST(JsonReader, SeedsUpToTwoToTheSixtyFourMinusOneAlsoAsDecimalText) {
    const json v = json::parse(
        R"({"max": 18446744073709551615, "text": "18446744073709551615", "zero": 0,
            "neg": -1, "bad": "12x", "over": "18446744073709551616"})");
    JsonDocument doc("d", JsonDocument::Mode::Collect);
    const JsonReader r(v, doc);
    constexpr auto kMax = std::numeric_limits<std::uint64_t>::max();
    EXPECT_EQ(r.at("max").uint64(), kMax);
    EXPECT_EQ(r.at("zero").uint64(), 0u);
    EXPECT_EQ(r.at("text").uint64(0, kMax, DecimalText::Accepted), kMax);
    EXPECT_FALSE(doc.has_problems());
    EXPECT_EQ(r.at("text").uint64(), std::nullopt);  // text refused unless asked for
    EXPECT_EQ(r.at("neg").uint64(), std::nullopt);
    EXPECT_EQ(r.at("bad").uint64(0, kMax, DecimalText::Accepted), std::nullopt);
    EXPECT_EQ(r.at("over").uint64(0, kMax, DecimalText::Accepted), std::nullopt);
    EXPECT_EQ(r.at("max").uint64(1, 10), std::nullopt);
    ASSERT_EQ(doc.problems().size(), 5u);
    EXPECT_EQ(doc.problems()[0].message,
              "'text' must be an integer >= 0, not '18446744073709551615'");
    EXPECT_EQ(doc.problems()[1].message, "'neg' must be an integer >= 0, not -1");
    EXPECT_EQ(doc.problems()[4].message,
              "'max' must be an integer in [1, 10], not 18446744073709551615");
    EXPECT_EQ(doc.problems()[1].path, "neg");
}

TEST(JsonReader, FiniteNumbersInTheirRange) {
    EXPECT_EQ(error_of(R"({"x": 181})",
                       [](const JsonReader& r) { r.at("x").number(JsonRange::between(0, 180)); }),
              "plan request: 'x' must be a number in [0, 180], not 181");
    EXPECT_EQ(
        error_of(R"({"x": 0})", [](const JsonReader& r) { r.at("x").number(JsonRange::above(0)); }),
        "plan request: 'x' must be a number > 0, not 0");
    EXPECT_EQ(error_of(R"({"x": -0.5})",
                       [](const JsonReader& r) { r.at("x").number(JsonRange::at_least(0)); }),
              "plan request: 'x' must be a number >= 0, not -0.5");
    EXPECT_EQ(error_of(R"({"x": 0})",
                       [](const JsonReader& r) {
                           r.at("x").number({0.0, 1.0, true, false});
                       }),
              "plan request: 'x' must be a number in (0, 1], not 0");
    EXPECT_EQ(error_of(R"({"x": "1"})", [](const JsonReader& r) { r.at("x").number_or_null(); }),
              "plan request: 'x' must be a number or null, not '1'");
    const json v = json::parse(R"({"n": null, "i": 3, "big": 1e300})");
    JsonDocument doc("d");
    const JsonReader r(v, doc);
    EXPECT_TRUE(std::isnan(*r.at("n").number_or_null()));
    EXPECT_EQ(r.at("i").number(), 3.0);
    EXPECT_EQ(r.at("big").number(JsonRange::at_least(0)), 1e300);
    // An in-memory document may hold what no parsed one can: infinity is not finite.
    const json inf = {{"x", std::numeric_limits<double>::infinity()}};
    EXPECT_THROW(JsonReader(inf, doc).at("x").number(), ConfigError);
}

TEST(JsonReader, NamesWithDidYouMean) {
    const std::vector<std::string> rules = {"overlap", "centre"};
    EXPECT_EQ(
        error_of(R"({"rule": "centr"})", [&](const JsonReader& r) { r.at("rule").one_of(rules); }),
        "plan request: 'rule' must be overlap or centre, not 'centr' (did you mean "
        "'centre'?)");
    EXPECT_EQ(error_of(R"({"rule": 2})", [&](const JsonReader& r) { r.at("rule").one_of(rules); }),
              "plan request: 'rule' must be overlap or centre, not 2");
    EXPECT_EQ(error_of(R"({"f": "gif"})",
                       [&](const JsonReader& r) {
                           r.at("f").one_of({"png", "svg", "pdf"});
                       }),
              "plan request: 'f' must be png, svg or pdf, not 'gif'");
    const json v = json::parse(R"({"rule": "centre", "corner": "allow", "bad": "sideways"})");
    JsonDocument doc("d", JsonDocument::Mode::Collect);
    const JsonReader r(v, doc);
    EXPECT_EQ(r.at("rule").one_of(rules), 1u);
    // A name given to one of saco's parsers: its own message, after the path.
    EXPECT_EQ(r.at("corner").parsed(parse_corner_rule), CornerRule::Allow);
    EXPECT_EQ(r.at("bad").parsed(parse_corner_rule), std::nullopt);
    ASSERT_EQ(doc.problems().size(), 1u);
    EXPECT_EQ(doc.problems()[0].message.rfind("'bad': ", 0), 0u) << doc.problems()[0].message;
}

TEST(JsonReader, CellsAndArraysOfNumbers) {
    const json v = json::parse(R"({"start": [3, 4], "far": [2147483648, 0], "half": [1.5, 2],
                                   "bounds": [0, 0, 10, "x"], "short": [0, 0]})");
    JsonDocument doc("d", JsonDocument::Mode::Collect);
    const JsonReader r(v, doc);
    EXPECT_EQ(r.at("start").cell(), (Cell{3, 4}));
    EXPECT_EQ(r.at("far").cell(), std::nullopt);
    EXPECT_EQ(r.at("half").cell(), std::nullopt);
    EXPECT_EQ(r.at("start").numbers(2), (std::vector<double>{3, 4}));
    EXPECT_EQ(r.at("bounds").numbers(4), std::nullopt);
    EXPECT_EQ(r.at("short").numbers(4, JsonRange::any(), "[min_x, min_y, max_x, max_y]"),
              std::nullopt);
    ASSERT_EQ(doc.problems().size(), 4u);
    EXPECT_EQ(doc.problems()[0].message,
              "'far' must be a cell [x, y] of two integers, not an array [2147483648,0]");
    EXPECT_EQ(doc.problems()[1].message,
              "'half' must be a cell [x, y] of two integers, not an array [1.5,2]");
    EXPECT_EQ(doc.problems()[2].message, "'bounds[3]' must be a number, not 'x'");
    EXPECT_EQ(doc.problems()[3].message,
              "'short' must be [min_x, min_y, max_x, max_y], not an array [0,0]");
}

TEST(JsonReader, ObjectsOfKeyValueInTheOrderWritten) {
    const auto v = nlohmann::ordered_json::parse(
        R"({"params": {"rho": 0.5, "ants": 20, "elite": true, "mode": "fast", "bad": [1]}})");
    JsonDocument doc("d", JsonDocument::Mode::Collect);
    const OrderedJsonReader r(v, doc);
    std::vector<std::string> seen;
    for (const auto& [key, value] : r.at("params").members()) {
        if (const auto text = value.scalar_text()) seen.push_back(key + "=" + *text);
    }
    EXPECT_EQ(seen, (std::vector<std::string>{"rho=0.5", "ants=20", "elite=true", "mode=fast"}));
    ASSERT_EQ(doc.problems().size(), 1u);
    EXPECT_EQ(doc.problems()[0].message,
              "'params.bad' must be a number, a boolean or a string, not an array [1]");
    // Not an object: reported, no members.
    const auto list = nlohmann::ordered_json::parse("[1]");
    EXPECT_TRUE(OrderedJsonReader(list, doc).members().empty());
    EXPECT_EQ(doc.problems().size(), 2u);
}

TEST(JsonReader, ElementsOfArrays) {
    const json v = json::parse(R"({"list": [], "pts": [[0, 0], [1, 1]], "no": 3})");
    JsonDocument doc("d", JsonDocument::Mode::Collect);
    const JsonReader r(v, doc);
    const auto pts = r.at("pts").elements();
    ASSERT_EQ(pts.size(), 2u);
    EXPECT_EQ(pts[1].path(), "pts[1]");
    EXPECT_TRUE(r.at("list").elements().empty());
    EXPECT_FALSE(doc.has_problems());
    EXPECT_TRUE(r.at("list").elements(1).empty());
    EXPECT_TRUE(r.at("pts").elements(3, "an array of at least 3 points").empty());
    EXPECT_TRUE(r.at("no").elements().empty());
    ASSERT_EQ(doc.problems().size(), 3u);
    EXPECT_EQ(doc.problems()[0].message, "'list' must be a non-empty array, not an empty array");
    EXPECT_EQ(doc.problems()[1].message,
              "'pts' must be an array of at least 3 points, not an array [[0,0],[1,1]]");
    EXPECT_EQ(doc.problems()[2].message, "'no' must be an array, not 3");
}

TEST(JsonReader, NotesAndTheCallersOwnChecks) {
    const json v = json::parse(R"({"planners": [{"params": {"rho": 7}}]})");
    JsonDocument doc("bench request b.json", JsonDocument::Mode::Collect);
    const JsonReader r(v, doc);
    const JsonReader saco = r.at("planners")[0].noted("saco");
    saco.at("params").at("rho").number(JsonRange::between(0, 1));
    saco.fail("duplicate planner label 'saco'");
    r.fail("the request expands to 20000000 runs");
    ASSERT_EQ(doc.problems().size(), 3u);
    try {
        doc.raise_if_any();
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "bench request b.json: 'planners[0].params.rho' (saco) must be a number in [0, "
                  "1], not 7; 'planners[0]' (saco): duplicate planner label 'saco'; the request "
                  "expands to 20000000 runs");
    }
}

TEST(JsonDocument, FirstProblemThrowsCollectThrowsAllOrAtItsLimit) {
    const json v = json::parse(R"({"a": "x", "b": "y", "c": "z"})");
    {
        JsonDocument doc("d");
        EXPECT_THROW(JsonReader(v, doc).at("a").number(), ConfigError);
    }
    {
        JsonDocument doc("d", JsonDocument::Mode::Collect);
        const JsonReader r(v, doc);
        EXPECT_EQ(r.at("a").number(), std::nullopt);
        EXPECT_EQ(r.at("b").number(), std::nullopt);
        EXPECT_EQ(doc.joined(), "'a' must be a number, not 'x'; 'b' must be a number, not 'y'");
        EXPECT_THROW(doc.raise_if_any(), ConfigError);
    }
    {
        // A reader's own raise: here a ParseError with a line, as files with lines have.
        bool stopped_early = false;
        JsonDocument doc(
            "f.json", JsonDocument::Mode::Collect,
            [&](const JsonDocument& d, bool stopped) {
                stopped_early = stopped;
                throw ParseError(d.name(), 7, d.joined());
            },
            2);
        const JsonReader r(v, doc);
        r.at("a").number();
        try {
            r.at("b").number();
            FAIL() << "no error";
        } catch (const ParseError& e) {
            EXPECT_EQ(std::string(e.what()),
                      "f.json:7: 'a' must be a number, not 'x'; 'b' must be a number, not 'y'");
        }
        EXPECT_TRUE(stopped_early);
    }
    JsonDocument fine("d", JsonDocument::Mode::Collect);
    EXPECT_NO_THROW(fine.raise_if_any());
}

}  // namespace
}  // namespace saco
