#include "saco/io/scene_io.hpp"

#include <gtest/gtest.h>

#include <string>

#include "saco/core/error.hpp"
#include "saco/core/rng.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

/// The ParseError thrown by parse_scene(text), or fails the test.
ParseError parse_error(const std::string& text) {
    try {
        parse_scene(text, "t.json");
    } catch (const ParseError& e) {
        return e;
    }
    ADD_FAILURE() << "no ParseError for: " << text;
    return ParseError("", 0, "");
}

std::string message(const std::string& text) { return parse_error(text).what(); }

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

TEST(SceneIo, ParsesAllFields) {
    const Scene s = read_scene(test::data_path("scenes/small.json"));
    EXPECT_DOUBLE_EQ(s.cell_size, 0.5);
    EXPECT_DOUBLE_EQ(s.min_x, -1.0);
    EXPECT_DOUBLE_EQ(s.max_y, 2.0);
    ASSERT_EQ(s.polygons.size(), 1u);
    EXPECT_EQ(s.polygons[0].vertices.size(), 4u);
    ASSERT_EQ(s.circles.size(), 1u);
    EXPECT_DOUBLE_EQ(s.circles[0].centre.x, 3.0);
    EXPECT_DOUBLE_EQ(s.circles[0].radius, 0.25);
    EXPECT_EQ(s.margin, 0.25);
    EXPECT_EQ(s.inflation, InflationRule::Centre);
    EXPECT_DOUBLE_EQ(scene_margin_cells(s), 0.5);

    const Grid g = rasterize(s);
    EXPECT_EQ(g.width(), 10);
    EXPECT_EQ(g.height(), 6);
    // The unit square at x 0..1, y 0..1 covers columns 2-3 and rows 2-3 (y up from 2.0).
    EXPECT_EQ(g.blocked_count(), 4 + 4);
    EXPECT_TRUE(g.is_blocked({2, 2}));
    EXPECT_TRUE(g.is_blocked({3, 3}));
}

TEST(SceneIo, OptionalKeysMayBeAbsent) {
    const Scene s = parse_scene(R"({"cell_size": 2, "bounds": [0, 0, 10, 4]})", "t.json");
    EXPECT_TRUE(s.polygons.empty());
    EXPECT_FALSE(s.margin.has_value());
    EXPECT_FALSE(s.inflation.has_value());
    EXPECT_EQ(scene_grid_size(s).width, 5);
}

TEST(SceneIo, BundledDamSceneModels) {
    const Scene s = read_scene(SACO_SOURCE_DIR "/data/scenes/dam_inspection.json");
    const Environment env = model_environment(s, scene_margin_cells(s), scene_inflation_rule(s));
    EXPECT_EQ(env.original.width(), 30);
    EXPECT_EQ(env.original.height(), 20);
    EXPECT_GT(env.original.blocked_count(), 60);
    EXPECT_GT(env.inflated.blocked_count(), env.original.blocked_count());
    // The wall occupies the top rows, the south-west and south-east corners stay open.
    EXPECT_TRUE(env.original.is_blocked({15, 0}));
    EXPECT_TRUE(env.inflated.is_free({0, 19}));
    EXPECT_TRUE(env.inflated.is_free({29, 19}));
}

TEST(SceneIo, SyntaxErrorsNameTheLine) {
    try {
        read_scene(test::data_path("scenes/syntax_error.json"));
        FAIL();
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 4);
        EXPECT_TRUE(contains(e.what(), "syntax_error.json:4: invalid JSON")) << e.what();
        EXPECT_FALSE(contains(e.what(), "json.exception")) << e.what();
    }
    EXPECT_EQ(parse_error("").line(), 1);
    EXPECT_EQ(parse_error("{\n\n  \"cell_size\": 1,\n  ]").line(), 4);
}

TEST(SceneIo, ValueErrorsNameTheLineAndLocation) {
    try {
        read_scene(test::data_path("scenes/bad_radius.json"));
        FAIL();
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 7) << e.what();
        EXPECT_TRUE(contains(e.what(), "'obstacles[1].radius' must be a number > 0, not -2"))
            << e.what();
    }
}

TEST(SceneIo, UnknownKeysAreNamed) {
    try {
        read_scene(test::data_path("scenes/typo_key.json"));
        FAIL();
    } catch (const ParseError& e) {
        EXPECT_EQ(e.line(), 4);
        EXPECT_TRUE(contains(e.what(), "unknown key 'obstacle'")) << e.what();
        EXPECT_TRUE(contains(e.what(), "valid: cell_size, bounds, obstacles")) << e.what();
    }
    EXPECT_TRUE(contains(message(R"({"cell_size": 1, "bounds": [0, 0, 1, 1], "obstacles": [
        {"type": "circle", "center": [0, 0], "radius": 1, "colour": "red"}]})"),
                         "unknown key 'obstacles[0].colour'"));
}

TEST(SceneIo, RejectsBadValues) {
    const std::string head = R"({"cell_size": 1, "bounds": [0, 0, 10, 10], )";
    const struct {
        std::string body;
        std::string expect;
    } cases[] = {
        {R"("obstacles": [{"type": "square"}]})",
         "'obstacles[0].type' must be polygon or circle, not 'square'"},
        {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1]]}]})",
         "'obstacles[0].points' must be an array of at least 3 points"},
        {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [1e999, 2]]}]})",
         "number overflow"},  // nlohmann refuses it; values are checked for finiteness too
        {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [true, 2]]}]})",
         "'obstacles[0].points[2][0]' must be a number, not true"},
        {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [2]]}]})",
         "'obstacles[0].points[2]' must be a point [x, y], not an array [2]"},
        {R"("obstacles": [{"type": "circle", "center": [1, 1], "radius": 0}]})",
         "'obstacles[0].radius' must be a number > 0, not 0"},
        {R"("obstacles": [{"type": "circle", "radius": 1}]})", "'obstacles[0].center' is required"},
        {R"("obstacles": [7]})", "'obstacles[0]' must be an object, not 7"},
        {R"("obstacles": {}})", "'obstacles' must be an array, not an empty object"},
        {R"("margin": -1})", "'margin' must be a number >= 0, not -1"},
        {R"("margin": "big"})", "'margin' must be a number >= 0, not 'big'"},
        {R"("inflation": "round"})", "unknown inflation rule 'round'"},
        {R"("obstacles": [{"type": "polygon", "points": [[0, 0], [1, 1], [1e200, 2]]}]})",
         "too far from the map"},
    };
    for (const auto& c : cases) {
        const std::string msg = message(head + c.body);
        EXPECT_TRUE(contains(msg, c.expect)) << c.body << "\n  -> " << msg;
    }
    EXPECT_TRUE(contains(message(R"({"cell_size": 0, "bounds": [0, 0, 1, 1]})"),
                         "'cell_size' must be a number > 0, not 0"));
    EXPECT_TRUE(contains(message(R"({"cell_size": 1, "bounds": [0, 0, 1]})"),
                         "'bounds' must be [min_x, min_y, max_x, max_y], not an array [0,0,1]"));
    EXPECT_TRUE(
        contains(message(R"({"cell_size": 1, "bounds": [5, 0, 1, 1]})"), "max_x must be > min_x"));
    EXPECT_TRUE(contains(message(R"({"bounds": [0, 0, 1, 1]})"), "'cell_size' is required"));
    EXPECT_TRUE(contains(message("[1, 2]"), "must be a JSON object"));
}

TEST(SceneIo, ListsEveryViolation) {
    const std::string msg = message(R"({"cell_size": -1,
        "bounds": [0, 0, 10, 10],
        "obstacles": [{"type": "circle", "center": [1, 1], "radius": -1}],
        "typo": 1})");
    EXPECT_TRUE(contains(msg, "t.json:1: 'cell_size' must be a number > 0, not -1")) << msg;
    EXPECT_TRUE(contains(msg, "line 3: 'obstacles[0].radius'")) << msg;
    EXPECT_TRUE(contains(msg, "line 4: unknown key 'typo'")) << msg;
}

TEST(SceneIo, LimitsAndFiles) {
    EXPECT_THROW(parse_scene(R"({"cell_size": 1e-9, "bounds": [0, 0, 1e6, 1e6]})", "t.json"),
                 LimitError);
    EXPECT_THROW(parse_scene(R"({"cell_size": 1, "bounds": [0, 0, 100, 100]})", "t.json", 5000),
                 LimitError);
    EXPECT_THROW(read_scene(test::data_path("scenes/no_such_file.json")), IoError);
    std::string deep(10000, '[');
    EXPECT_TRUE(contains(message(deep), "JSON nested deeper than 64 levels"));
}

TEST(SceneIo, MangledInputOnlyThrowsSacoErrors) {
    const std::string base = R"({"cell_size": 1.0, "bounds": [0, 0, 30, 20], "margin": 0.5,
  "inflation": "overlap", "obstacles": [
    {"type": "polygon", "points": [[0, 17.6], [30, 18.4], [30, 20], [0, 20]]},
    {"type": "circle", "center": [5, 16.5], "radius": 0.8}]})";
    const std::string alphabet = "{}[]\",:-+.eE0123456789 \n\\atrue";
    Rng rng(99);
    int parsed = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        std::string text = base;
        const int edits = 1 + static_cast<int>(rng.below(4));
        for (int e = 0; e < edits; ++e) {
            const std::size_t pos = rng.below(text.size());
            switch (rng.below(3)) {
                case 0:
                    text[pos] = alphabet[rng.below(alphabet.size())];
                    break;
                case 1:
                    text.erase(pos, 1 + rng.below(3));
                    break;
                default:
                    text.insert(pos, 1, alphabet[rng.below(alphabet.size())]);
                    break;
            }
        }
        try {
            const Scene s = parse_scene(text, "m.json");
            (void)rasterize(s);
            ++parsed;
        } catch (const Error&) {
            // expected
        } catch (const std::exception& e) {
            ADD_FAILURE() << "non-saco exception " << e.what() << " for:\n" << text;
        }
    }
    EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace saco
