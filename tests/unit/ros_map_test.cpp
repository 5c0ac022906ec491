#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The 4x2 pattern of tests/data/ros (see make_fixtures.py): gray levels
//   0 254 205 100 / 255 50 180 230
// Trinary defaults: occupied (#), free (.), unknown (?).
const std::vector<std::string> kTrinary = {"#.??", ".#?."};
const std::vector<std::string> kNegated = {".##?", "#?##"};
// raw.pgm: 0 100 50 255 / 10 70 19 20 as occupancy percent.
const std::vector<std::string> kRaw = {".#??", ".#.?"};

Grid expect_grid(const std::vector<std::string>& pattern, bool unknown_blocked) {
    std::vector<std::string> rows = pattern;
    for (auto& r : rows) {
        for (char& c : r) {
            if (c == '?') c = unknown_blocked ? '#' : '.';
        }
    }
    return test::grid_from_rows(rows);
}

LoadedMap read_with(const std::string& path, bool unknown_blocked) {
    MapReadOptions o;
    o.unknown_is_blocked = unknown_blocked;
    return read_map(path, o);
}

TEST(RosYaml, TrinaryPgmP2) {
    const std::string yaml = test::data_path("ros/trinary.yaml");
    const LoadedMap m = read_map(yaml);
    EXPECT_EQ(m.format, MapFormat::RosYaml);
    EXPECT_EQ(m.file, yaml);
    EXPECT_DOUBLE_EQ(m.resolution, 0.05);
    EXPECT_DOUBLE_EQ(m.origin_x, -1.5);
    EXPECT_DOUBLE_EQ(m.origin_y, 2.0);
    EXPECT_DOUBLE_EQ(m.origin_yaw, 0.0);
    EXPECT_EQ(m.grid, expect_grid(kTrinary, true));
    EXPECT_EQ(read_with(yaml, false).grid, expect_grid(kTrinary, false));
}

TEST(RosYaml, NegateQuotedImageAndComment) {
    const LoadedMap m = read_map(test::data_path("ros/negate.yaml"));
    EXPECT_DOUBLE_EQ(m.resolution, 0.1);
    EXPECT_EQ(m.grid, expect_grid(kNegated, true));
    EXPECT_EQ(read_with(test::data_path("ros/negate.yaml"), false).grid,
              expect_grid(kNegated, false));
}

TEST(RosYaml, CrlfAnd16BitP5) {
    const LoadedMap m = read_map(test::data_path("ros/crlf_16bit.yaml"));
    EXPECT_DOUBLE_EQ(m.resolution, 0.025);
    EXPECT_DOUBLE_EQ(m.origin_x, 1.0);
    EXPECT_DOUBLE_EQ(m.origin_y, -2.5);
    EXPECT_DOUBLE_EQ(m.origin_yaw, 0.5);
    EXPECT_EQ(m.grid, expect_grid(kTrinary, true));
}

TEST(RosYaml, RawMode) {
    EXPECT_EQ(read_map(test::data_path("ros/raw.yaml")).grid, expect_grid(kRaw, true));
    EXPECT_EQ(read_with(test::data_path("ros/raw.yaml"), false).grid, expect_grid(kRaw, false));
}

TEST(RosYaml, ScaleModeTreatsTranslucentPixelsAsUnknown) {
    // pattern_rgba8.png: pixel (1, 0) (free, 254) is fully transparent; the unknown key is
    // ignored as ROS does.
    const std::vector<std::string> scale = {"#???", ".#?."};
    const std::string yaml = test::data_path("ros/scale_rgba.yaml");
    EXPECT_EQ(read_map(yaml).grid, expect_grid(scale, true));
    EXPECT_EQ(read_with(yaml, false).grid, expect_grid(scale, false));
    EXPECT_DOUBLE_EQ(read_map(yaml).resolution, 0.5);
}

TEST(RosYaml, PngImage) {
    EXPECT_EQ(read_map(test::data_path("ros/png.yaml")).grid, expect_grid(kTrinary, true));
}

TEST(RosYaml, AbsoluteImagePathAndDefaults) {
    const std::string image = test::data_path("ros/pattern_p5.pgm");
    const std::string text = "image: '" + image + "'\nresolution: 2\norigin: [0,0,0]\n";
    const LoadedMap m = parse_ros_yaml(text, "/nowhere/in/particular.yaml", {});
    EXPECT_EQ(m.grid, expect_grid(kTrinary, true));
    EXPECT_DOUBLE_EQ(m.resolution, 2.0);
}

TEST(RosYaml, Errors) {
    const std::string image = test::data_path("ros/pattern_p5.pgm");
    const auto err = [&](const std::string& text) -> std::string {
        try {
            parse_ros_yaml(text, "m.yaml", {});
        } catch (const ParseError& e) {
            return e.what();
        }
        return "(no ParseError)";
    };
    const std::string ok_image = "image: " + image + "\n";
    EXPECT_EQ(err(ok_image + "origin: [0, 0, 0]\n"),
              "m.yaml: missing required key 'resolution' (metres per cell)");
    EXPECT_EQ(err(ok_image + "resolution: 0.1\n"),
              "m.yaml: missing required key 'origin' ([x, y, yaw] of the lower-left pixel)");
    EXPECT_EQ(err(ok_image + "resolution: fast\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution 'fast' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: 0\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution must be positive, found '0'");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0, nan, 0]\n"),
              "m.yaml:3: origin value 'nan' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: 0 0 0\n"),
              "m.yaml:3: origin must be a list [x, y, yaw], found '0 0 0'");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0,0,0]\nnegate: 2\n"),
              "m.yaml:4: negate must be 0 or 1, found '2'");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0,0,0]\noccupied_thresh: 1.5\n"),
              "m.yaml:4: occupied_thresh must be in [0, 1], found '1.5'");
    EXPECT_EQ(err(ok_image + "resolution: 1\nresolution: 2\n"),
              "m.yaml:3: duplicate key 'resolution' (first on line 2)");
    EXPECT_EQ(err(ok_image + "origin:\n  - 0\n"),
              "m.yaml:3: expected a flat 'key: value' line, found '  - 0' (nested values are not "
              "supported)");
    EXPECT_EQ(err("image \"x.pgm\"\n"), "m.yaml:1: expected 'key: value', found 'image \"x.pgm\"'");
    EXPECT_EQ(err("image: \"x.pgm\n"), "m.yaml:1: unterminated quoted value '\"x.pgm'");
    const std::string bmp = test::data_path("maps_bad/README.md");
    EXPECT_EQ(err("image: " + bmp + "\nresolution: 1\norigin: [0,0,0]\n"),
              "m.yaml:1: unsupported image format '" + bmp + "' (saco reads PGM and PNG)");
}

TEST(Images, EveryPngVariantDecodesThePattern) {
    for (const char* f : {"pattern_gray8.png", "pattern_gray16.png", "pattern_rgb8.png",
                          "pattern_rgba8.png", "pattern_gray_alpha8.png", "pattern_palette4.png",
                          "pattern_p2.pgm", "pattern_p5.pgm", "pattern_p5_16bit.pgm"}) {
        const std::string path = test::data_path(std::string("ros/") + f);
        const LoadedMap m = read_map(path);
        EXPECT_EQ(m.grid, expect_grid(kTrinary, true)) << f;
        EXPECT_EQ(read_with(path, false).grid, expect_grid(kTrinary, false)) << f;
        EXPECT_DOUBLE_EQ(m.resolution, 1.0);
    }
}

TEST(Images, InterlacedPngEqualsPlainImage) {
    const Grid interlaced = read_map(test::data_path("ros/interlaced_9x7.png")).grid;
    const Grid plain = read_map(test::data_path("ros/interlaced_9x7_plain.pgm")).grid;
    EXPECT_EQ(interlaced.width(), 9);
    EXPECT_EQ(interlaced.height(), 7);
    EXPECT_EQ(interlaced, plain);
    EXPECT_GT(plain.blocked_count(), 0);
    EXPECT_TRUE(plain.is_blocked({1, 1}));
    EXPECT_TRUE(plain.is_free({0, 0}));
}

TEST(Images, SizeIsCheckedBeforeDecoding) {
    const std::string png = slurp(test::data_path("ros/pattern_gray8.png"));
    EXPECT_THROW(decode_png(png, "p.png", {}, 7), LimitError);
    EXPECT_EQ(decode_png(png, "p.png", {}, 8).size(), 8);
    const std::string pgm = slurp(test::data_path("ros/pattern_p5.pgm"));
    EXPECT_THROW(parse_pgm(pgm, "p.pgm", {}, 7), LimitError);
}

TEST(Images, PgmHeaderForms) {
    // Comments anywhere in the header, any whitespace, maxval below 255.
    const Grid g = parse_pgm("P2#c\n2#c\n 1\t# c\n15\n0 15", "a.pgm");
    EXPECT_EQ(g, test::grid_from_rows({"#."}));
    EXPECT_THROW(parse_pgm("P2 2 1 0 0 0", "z.pgm"), ParseError);      // maxval 0
    EXPECT_THROW(parse_pgm("P2 2 1 65536 0 0", "z.pgm"), ParseError);  // maxval too big
    EXPECT_THROW(parse_pgm("P2 2 1 255 0 x", "z.pgm"), ParseError);
    EXPECT_THROW(parse_pgm("P5 2 1 255", "z.pgm"), ParseError);  // no data
    EXPECT_THROW(parse_pgm("P5 0 1 255\n", "z.pgm"), LimitError);
    EXPECT_THROW(parse_pgm("P", "z.pgm"), ParseError);
    EXPECT_THROW(parse_pgm("P2x", "z.pgm"), ParseError);
}

TEST(Images, PixelThresholds) {
    const OccupancyThresholds t;  // occupied 0.65, free 0.196, trinary
    EXPECT_TRUE(pixel_blocked(0, 255, true, t));
    EXPECT_FALSE(pixel_blocked(255, 255, true, t));
    // p = 0.65 exactly is not "> occupied": unknown (blocked by default).
    OccupancyThresholds free_unknown = t;
    free_unknown.unknown_is_blocked = false;
    EXPECT_FALSE(pixel_blocked(255 * 0.35, 255, true, free_unknown));
    EXPECT_TRUE(pixel_blocked(255 * 0.34, 255, true, free_unknown));
    // p just below free is free either way.
    EXPECT_FALSE(pixel_blocked(255 * 0.81, 255, true, t));
    // Raw: percent 65 is blocked (>=), 19 free, 255 unknown.
    OccupancyThresholds raw = free_unknown;
    raw.mode = OccupancyMode::Raw;
    EXPECT_TRUE(pixel_blocked(65, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(64, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(19, 255, true, raw));
    raw.unknown_is_blocked = true;
    EXPECT_TRUE(pixel_blocked(255, 255, true, raw));
    EXPECT_TRUE(pixel_blocked(64, 255, true, raw));
    EXPECT_EQ(parse_occupancy_mode("scale"), OccupancyMode::Scale);
    EXPECT_THROW(parse_occupancy_mode("Scale"), ConfigError);
}

}  // namespace
}  // namespace saco
