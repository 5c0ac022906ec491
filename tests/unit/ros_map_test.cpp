#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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
// raw.pgm: 0 100 50 255 / 10 70 19 20 as occupancy percent: >= 65 blocked, above 100 unknown,
// the rest free (1..64 a scaled cost).
const std::vector<std::string> kRaw = {".#.?", ".#.."};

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

namespace fs = std::filesystem;

std::string temp_dir() {
    const fs::path dir = fs::path(::testing::TempDir()) / "saco_ros_map_test";
    fs::create_directories(dir);
    return dir.string();
}

std::string write_temp(const std::string& name, const std::string& text) {
    const std::string path = (fs::path(temp_dir()) / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

/// The cells of a one-row map as map_server classes: O occupied, F free, U unknown, S scaled.
/// Checks that the masks agree with the grid: unknown cells are blocked exactly when
/// `unknown_blocked`, scaled cells are free, and a mask is empty when no cell is in it.
std::string classes(const LoadedMap& m, bool unknown_blocked) {
    std::string out;
    bool any_unknown = false;
    bool any_scaled = false;
    for (std::int32_t y = 0; y < m.grid.height(); ++y) {
        for (std::int32_t x = 0; x < m.grid.width(); ++x) {
            const Cell c{x, y};
            const bool unknown = m.is_unknown(c);
            const bool scaled = m.is_scaled(c);
            any_unknown = any_unknown || unknown;
            any_scaled = any_scaled || scaled;
            EXPECT_FALSE(unknown && scaled) << x << "," << y;
            if (unknown) {
                EXPECT_EQ(m.grid.is_blocked(c), unknown_blocked) << x << "," << y;
                out += 'U';
            } else if (scaled) {
                EXPECT_FALSE(m.grid.is_blocked(c)) << x << "," << y;
                out += 'S';
            } else {
                out += m.grid.is_blocked(c) ? 'O' : 'F';
            }
        }
        if (y + 1 < m.grid.height()) out += '/';
    }
    const auto cells = static_cast<std::size_t>(m.grid.size());
    EXPECT_EQ(m.unknown.size(), any_unknown ? cells : 0);
    EXPECT_EQ(m.scaled.size(), any_scaled ? cells : 0);
    return out;
}

/// Writes `image` and a yaml naming it with the given extra lines; reads it both ways and
/// returns the classes (checking both reads agree).
std::string mode_classes(const std::string& stem, const std::string& image,
                         const std::string& extra) {
    write_temp(stem + ".pgm", image);
    const std::string yaml = write_temp(
        stem + ".yaml", "image: " + stem + ".pgm\nresolution: 1\norigin: [0, 0, 0]\n" + extra);
    const std::string blocked = classes(read_with(yaml, true), true);
    EXPECT_EQ(classes(read_with(yaml, false), false), blocked) << stem;
    return blocked;
}

// 7x1, maxval 1000 (shade = v / 1000): occ = 1 - shade is 1, .651, .649, .5, .197, .195, 0.
const std::string kModePgm = "P2\n7 1\n1000\n0 349 351 500 803 805 1000\n";
// 7x1, 8-bit: raw percents 0 1 64 65 100 101 255.
const std::string kRawPgm = "P2\n7 1\n255\n0 1 64 65 100 101 255\n";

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
    EXPECT_EQ(classes(read_map(test::data_path("ros/raw.yaml")), true), "FOSU/SOSS");
}

TEST(RosYaml, ScaleModeTreatsTranslucentPixelsAsUnknown) {
    // pattern_rgba8.png: pixel (1, 0) (free, 254) is fully transparent: unknown. In-between
    // values are free with a scaled cost: 100 (occ .61, cost 91) and 180 (occ .29, cost 22);
    // 205 (occ .19608, just above free .196) has cost 0: free. The unknown key is ignored as
    // ROS does, without a warning (it is close to no key saco reads).
    const std::string yaml = test::data_path("ros/scale_rgba.yaml");
    const LoadedMap m = read_map(yaml);
    EXPECT_EQ(classes(m, true), "OUFS/FOSF");
    EXPECT_EQ(classes(read_with(yaml, false), false), "OUFS/FOSF");
    EXPECT_DOUBLE_EQ(m.resolution, 0.5);
    EXPECT_TRUE(m.warnings.empty());
}

TEST(RosYaml, TrinaryMode) {
    // occ > .65 occupied, < .196 free, else unknown (the thresholds themselves are unknown).
    EXPECT_EQ(mode_classes("trinary_mode", kModePgm, "mode: trinary\n"), "OOUUUFF");
    // The default mode.
    EXPECT_EQ(mode_classes("default_mode", kModePgm, ""), "OOUUUFF");
}

TEST(RosYaml, TrinaryNegated) {
    // occ = shade: 0, .349, .351, .5, .803, .805, 1.
    EXPECT_EQ(mode_classes("trinary_negate", kModePgm, "negate: 1\n"), "FUUUOOO");
    EXPECT_EQ(mode_classes("trinary_negate_bool", kModePgm, "negate: true\n"), "FUUUOOO");
}

TEST(RosYaml, ScaleMode) {
    // In between: map_server's cost rint((occ - free) / (occupied - free) * 100): .649 -> 100
    // (occupied, as map_server publishes it), .5 -> 67 (scaled), .197 -> 0 (free).
    EXPECT_EQ(mode_classes("scale_mode", kModePgm, "mode: scale\n"), "OOOSFFF");
    // Negated: .349 -> 34, .351 -> 34, .5 -> 67.
    EXPECT_EQ(mode_classes("scale_negate", kModePgm, "mode: scale\nnegate: 1\n"), "FSSSOOO");
    // Other thresholds move the cells: occupied .5, free .1 -> .5 is not above .5 (cost 100).
    EXPECT_EQ(mode_classes("scale_thresholds", kModePgm,
                           "mode: scale\noccupied_thresh: 0.5\nfree_thresh: 0.1\n"),
              "OOOOSSF");
}

TEST(RosYaml, RawModeCells) {
    // The value is the occupancy percent: >= occupied_thresh * 100 blocked, > 100 unknown,
    // 0 free, 1..64 a scaled cost (free). Negate is ignored, as map_server does.
    EXPECT_EQ(mode_classes("raw_mode", kRawPgm, "mode: raw\n"), "FSSOOUU");
    EXPECT_EQ(mode_classes("raw_negate", kRawPgm, "mode: raw\nnegate: 1\n"), "FSSOOUU");
    EXPECT_EQ(mode_classes("raw_thresh", kRawPgm, "mode: raw\noccupied_thresh: 1\n"), "FSSSOUU");
    // A 16-bit raw image: percent = round(v * 255 / 65535).
    EXPECT_EQ(mode_classes("raw_16bit", "P2 3 1 65535 0 16705 65535\n", "mode: raw\n"), "FOU");
}

TEST(RosYaml, UnknownMaskOfTrinaryMap) {
    const LoadedMap m = read_map(test::data_path("ros/trinary.yaml"));
    // 0 254 205 100 / 255 50 180 230: unknown at (2,0), (3,0), (2,1).
    std::vector<std::uint8_t> expected(8, 0);
    expected[2] = expected[3] = expected[6] = 1;
    EXPECT_EQ(m.unknown, expected);
    EXPECT_TRUE(m.scaled.empty());
    EXPECT_TRUE(m.is_unknown({2, 1}));
    EXPECT_FALSE(m.is_unknown({1, 1}));
    EXPECT_FALSE(m.is_unknown({9, 0}));
    // Same mask when unknown cells are free; the grid differs.
    const LoadedMap f = read_with(test::data_path("ros/trinary.yaml"), false);
    EXPECT_EQ(f.unknown, expected);
    EXPECT_FALSE(f.grid.is_blocked({2, 1}));
    EXPECT_TRUE(m.grid.is_blocked({2, 1}));
    // Direct image reads fill the mask too; a map without unknown cells has an empty one.
    EXPECT_EQ(read_map(test::data_path("ros/pattern_p5.pgm")).unknown, expected);
    EXPECT_EQ(read_map(test::data_path("ros/pattern_gray8.png")).unknown, expected);
    EXPECT_TRUE(read_map(test::data_path("ros/interlaced_9x7_plain.pgm")).unknown.empty());
    EXPECT_TRUE(read_map(test::map_path("classic/classic10.txt")).unknown.empty());
}

TEST(RosYaml, BlockStyleQuotingAndComments) {
    const LoadedMap m = read_map(test::data_path("ros/block_style.yaml"));
    EXPECT_DOUBLE_EQ(m.resolution, 0.05);
    EXPECT_DOUBLE_EQ(m.origin_x, -10.0);
    EXPECT_DOUBLE_EQ(m.origin_y, 2.5);
    EXPECT_DOUBLE_EQ(m.origin_yaw, 0.0);
    EXPECT_EQ(m.grid, expect_grid(kTrinary, true));
    EXPECT_TRUE(m.warnings.empty());
}

TEST(RosYaml, FlowBlockAnchorsAndQuotes) {
    const auto info = [](const std::string& text) { return parse_ros_map_info(text, "m.yaml"); };
    // An anchor on the resolution, used again as the origin's x.
    RosMapInfo a = info("image: m.pgm\nresolution: &r 0.25\norigin: [*r, -2, 0.5]\n");
    EXPECT_DOUBLE_EQ(a.resolution, 0.25);
    EXPECT_DOUBLE_EQ(a.origin_x, 0.25);
    EXPECT_DOUBLE_EQ(a.origin_y, -2.0);
    EXPECT_DOUBLE_EQ(a.origin_yaw, 0.5);
    // A whole list aliased, block style.
    a = info("defaults: &o\n  - 1\n  - 2\n  - 3\nimage: m.pgm\nresolution: 1\norigin: *o\n");
    EXPECT_DOUBLE_EQ(a.origin_x, 1.0);
    EXPECT_DOUBLE_EQ(a.origin_yaw, 3.0);
    // A flow list over lines, with comments.
    a = info("image: m.pgm\nresolution: 1\norigin: [ 4,  # x\n  5,  # y\n  6 ]\n");
    EXPECT_DOUBLE_EQ(a.origin_x, 4.0);
    EXPECT_DOUBLE_EQ(a.origin_y, 5.0);
    // Quoting: double quotes with escapes, single quotes with '', quoted numbers and mode.
    a = info(
        "image: \"dir/a \\\"b\\\".pgm\"\nresolution: '0.5'\norigin: ['1', \"2\", 3]\n"
        "mode: 'raw'\nnegate: \"1\"\n");
    EXPECT_EQ(a.image, "dir/a \"b\".pgm");
    EXPECT_DOUBLE_EQ(a.resolution, 0.5);
    EXPECT_DOUBLE_EQ(a.origin_y, 2.0);
    EXPECT_EQ(a.thresholds.mode, OccupancyMode::Raw);
    EXPECT_TRUE(a.thresholds.negate);
    a = info("image: 'it''s a map.pgm'\nresolution: 1 # m\norigin: [0, 0, 0] # c\n# end\n");
    EXPECT_EQ(a.image, "it's a map.pgm");
    // A byte order mark, CRLF line ends, a document start and a second document (not read).
    a = info(
        "\xEF\xBB\xBF---\r\nimage: m.pgm\r\nresolution: 2\r\norigin: [0,0,0]\r\n---\r\nx: [\r\n");
    EXPECT_DOUBLE_EQ(a.resolution, 2.0);
}

TEST(RosYaml, MisspeltKeysWarn) {
    const std::string image = test::data_path("ros/pattern_p5.pgm");
    const std::string text = "image: " + image +
                             "\nresolution: 1\norigin: [0, 0, 0]\nocupied_thresh: 0.9\n"
                             "negat: 1\nResolution: 3\nfree_threshold: 0.1\n"
                             "elevation_image: e.pgm\nmin_height: 0\nunknown_key_ros_ignores: 1\n";
    const LoadedMap m = parse_ros_yaml(text, "m.yaml", {});
    const std::vector<std::string> expected = {
        "m.yaml:4: unknown key 'ocupied_thresh' (did you mean 'occupied_thresh'?)",
        "m.yaml:5: unknown key 'negat' (did you mean 'negate'?)",
        "m.yaml:6: unknown key 'Resolution' (did you mean 'resolution'?)",
        "m.yaml:7: unknown key 'free_threshold' (did you mean 'free_thresh'?)",
    };
    EXPECT_EQ(m.warnings, expected);
    // The misspelt keys are ignored, as map_server ignores them: defaults and the real keys.
    EXPECT_DOUBLE_EQ(m.resolution, 1.0);
    EXPECT_EQ(m.grid, expect_grid(kTrinary, true));
    EXPECT_EQ(parse_ros_map_info(text, "m.yaml").warnings, expected);
    // No warning without a misspelling.
    EXPECT_TRUE(read_map(test::data_path("ros/trinary.yaml")).warnings.empty());
    // A merge key is not supported: said so.
    const RosMapInfo merged = parse_ros_map_info(
        "base: &b {resolution: 1}\n<<: *b\nimage: m.pgm\nresolution: 2\norigin: [0,0,0]\n",
        "m.yaml");
    ASSERT_EQ(merged.warnings.size(), 1u);
    EXPECT_EQ(merged.warnings[0].rfind("m.yaml:2: merge key '<<' is not supported", 0), 0u)
        << merged.warnings[0];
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
    const std::string ok = ok_image + "resolution: 1\norigin: [0,0,0]\n";
    // A missing key: the line where the mapping starts.
    EXPECT_EQ(err(ok_image + "origin: [0, 0, 0]\n"),
              "m.yaml:1: missing required key 'resolution' (metres per cell)");
    EXPECT_EQ(err("# comment\n\n" + ok_image + "resolution: 0.1\n"),
              "m.yaml:3: missing required key 'origin' ([x, y, yaw] of the lower-left pixel)");
    EXPECT_EQ(err(""), "m.yaml: missing required key 'image' (the occupancy image file)");
    EXPECT_EQ(err(ok_image + "resolution: fast\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution 'fast' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: .inf\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution '.inf' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: 0\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution must be positive, found '0'");
    EXPECT_EQ(err(ok_image + "resolution:\n  -0.5\norigin: [0, 0, 0]\n"),
              "m.yaml:3: resolution must be positive, found '-0.5'");
    EXPECT_EQ(err(ok_image + "resolution: [1]\norigin: [0, 0, 0]\n"),
              "m.yaml:2: resolution must be a number, found a list");
    EXPECT_EQ(err(ok_image + "resolution:\norigin: [0, 0, 0]\n"),
              "m.yaml:2: empty value for 'resolution'");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0, nan, 0]\n"),
              "m.yaml:3: origin value 'nan' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin:\n  - 0\n  - 1\n  - x\n"),
              "m.yaml:6: origin value 'x' is not a finite number");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: 0 0 0\n"),
              "m.yaml:3: origin must be a list [x, y, yaw], found '0 0 0'");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: {x: 0, y: 0, yaw: 0}\n"),
              "m.yaml:3: origin must be a list [x, y, yaw], found a mapping");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin:\n  - 0\n"),
              "m.yaml:3: origin must have 3 values [x, y, yaw], found 1");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0, 0, 0, 0]\n"),
              "m.yaml:3: origin must have 3 values [x, y, yaw], found 4");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0, [1], 0]\n"),
              "m.yaml:3: origin value must be a number, found a list");
    EXPECT_EQ(err(ok + "negate: 2\n"), "m.yaml:4: negate must be 0 or 1, found '2'");
    EXPECT_EQ(err(ok + "occupied_thresh: 1.5\n"),
              "m.yaml:4: occupied_thresh must be in [0, 1], found '1.5'");
    EXPECT_EQ(err(ok + "free_thresh: -0.1\n"),
              "m.yaml:4: free_thresh must be in [0, 1], found '-0.1'");
    EXPECT_EQ(err(ok + "occupied_thresh: 0.5\nfree_thresh: 0.5\n"),
              "m.yaml:5: free_thresh 0.5 equals occupied_thresh 0.5 (it must be below)");
    EXPECT_EQ(err(ok + "occupied_thresh: 0.1\n"),
              "m.yaml:4: free_thresh 0.196 is above occupied_thresh 0.1");
    EXPECT_EQ(err(ok + "mode: Scale\n"),
              "m.yaml:4: unknown occupancy mode 'Scale' (valid: trinary, scale, raw)");
    EXPECT_EQ(err(ok + "mode: [raw]\n"),
              "m.yaml:4: mode must be trinary, scale or raw, found a list");
    EXPECT_EQ(err("image: [a.pgm]\nresolution: 1\norigin: [0,0,0]\n"),
              "m.yaml:1: image must be a file name, found a list");
    EXPECT_EQ(err("image: ''\nresolution: 1\norigin: [0,0,0]\n"),
              "m.yaml:1: empty value for 'image'");
    EXPECT_EQ(err(ok_image + "resolution: 1\nresolution: 2\n"),
              "m.yaml:3: duplicate key 'resolution' (first on line 2)");
    EXPECT_EQ(err("image \"x.pgm\"\n"), "m.yaml:1: expected 'key: value', found 'image \"x.pgm\"'");
    EXPECT_EQ(err("- image: x.pgm\n"), "m.yaml:1: expected 'key: value' lines, found a list");
    EXPECT_EQ(err("image: \"x.pgm\n"), "m.yaml:1: unterminated quoted value '\"x.pgm'");
    EXPECT_EQ(err(ok + "mode: 'raw\nnegate: 1\n"),
              "m.yaml:4: unterminated quoted value '\\x27raw'");
    // Syntax errors: yaml-cpp's message at its line and column.
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin: [0, 0, 0\nmode: raw\n"),
              "m.yaml:4: YAML syntax error at column 5: end of sequence flow not found");
    EXPECT_EQ(err(ok_image + "resolution: 1\n  origin: [0, 0, 0]\n"),
              "m.yaml:3: YAML syntax error at column 9: illegal map value");
    EXPECT_EQ(err(ok_image + "resolution: 1\norigin:\n\t- 0\n"),
              "m.yaml:4: YAML syntax error at column 2: illegal block entry");
    EXPECT_EQ(err(ok_image + "resolution: *nowhere\n"),
              "m.yaml:2: YAML syntax error at column 13: the referenced anchor is not defined");
    const std::string bmp = test::data_path("maps_bad/README.md");
    EXPECT_EQ(err("image: " + bmp + "\nresolution: 1\norigin: [0,0,0]\n"),
              "m.yaml:1: unsupported image format '" + bmp + "' (saco reads PGM and PNG)");
    // An image that cannot be decoded: the yaml's line, then the image's own message.
    const std::string broken = write_temp("broken.pgm", "P2\n2 1\n255\n0 x\n");
    EXPECT_EQ(err("resolution: 1\norigin: [0,0,0]\nimage: " + broken + "\n"),
              "m.yaml:3: image: " + broken + ":4: expected pixel value, found 'x'");
}

TEST(RosYaml, ImageErrorsNameTheYamlLine) {
    const auto what = [](const std::string& yaml) -> std::string {
        try {
            read_map(yaml);
        } catch (const Error& e) {
            return e.what();
        }
        return "(no error)";
    };
    const std::string missing =
        write_temp("missing_image.yaml", "resolution: 1\norigin: [0,0,0]\nimage: nope.pgm\n");
    EXPECT_EQ(what(missing).rfind(missing + ":3: image: cannot open '", 0), 0u) << what(missing);
    write_temp("huge.pgm", "P5\n100000 100000\n255\n");
    const std::string huge =
        write_temp("huge_image.yaml", "image: huge.pgm\nresolution: 1\norigin: [0,0,0]\n");
    EXPECT_NE(what(huge).find(huge + ":1: image: "), std::string::npos) << what(huge);
    EXPECT_NE(what(huge).find("map size 100000x100000 exceeds the limit"), std::string::npos);
    EXPECT_THROW(read_map(huge), LimitError);
}

TEST(RosYaml, BrokenTextThrowsOnlyParseErrors) {
    // Every prefix and single-byte change of the yaml fixtures: a RosMapInfo or a ParseError.
    std::vector<std::string> texts;
    for (const char* dir : {"ros", "maps_bad", "cli_bad"}) {
        for (const auto& e : fs::directory_iterator(test::data_path(dir))) {
            if (e.path().extension() == ".yaml") texts.push_back(slurp(e.path().string()));
        }
    }
    ASSERT_GE(texts.size(), 10u);
    int parsed = 0;
    int refused = 0;
    const auto parse = [&](std::string_view text) {
        try {
            const RosMapInfo info = parse_ros_map_info(text, "f.yaml");
            EXPECT_GT(info.resolution, 0.0);
            EXPECT_LT(info.thresholds.free_thresh, info.thresholds.occupied_thresh);
            ++parsed;
        } catch (const ParseError&) {
            ++refused;
        }
    };
    for (const std::string& t : texts) {
        for (std::size_t n = 0; n <= t.size(); ++n) parse(std::string_view(t).substr(0, n));
        std::string changed = t;
        for (std::size_t i = 0; i < changed.size(); ++i) {
            for (const char c : {'\0', '[', '"', '\'', ':', '&', '*', '\t', '\xff'}) {
                changed[i] = c;
                parse(changed);
            }
            changed[i] = t[i];
        }
    }
    EXPECT_GT(parsed, 0);
    EXPECT_GT(refused, 0);
}

TEST(Images, EveryPngVariantDecodesThePattern) {
    for (const char* f :
         {"pattern_gray8.png", "pattern_gray16.png", "pattern_rgb8.png", "pattern_palette4.png",
          "pattern_p2.pgm", "pattern_p5.pgm", "pattern_p5_16bit.pgm"}) {
        const std::string path = test::data_path(std::string("ros/") + f);
        const LoadedMap m = read_map(path);
        EXPECT_EQ(m.grid, expect_grid(kTrinary, true)) << f;
        EXPECT_EQ(read_with(path, false).grid, expect_grid(kTrinary, false)) << f;
        EXPECT_DOUBLE_EQ(m.resolution, 1.0);
    }
}

TEST(Images, TrinaryAveragesTheAlphaChannelIn) {
    // map_server's trinary mode takes the alpha channel as a fourth channel of the mean, so an
    // opaque pixel v reads as (3 v + 255) / 4: 0 -> 63.75 (occupied), 205 -> 217.5 (free),
    // 50 -> 101.25 (unknown), 100 -> 138.75 (unknown), 180 -> 198.75 (unknown). The
    // transparent 254 of pattern_rgba8.png reads as 190.5: unknown.
    EXPECT_EQ(classes(read_map(test::data_path("ros/pattern_gray_alpha8.png")), true), "OFFU/FUUF");
    EXPECT_EQ(classes(read_map(test::data_path("ros/pattern_rgba8.png")), true), "OUFU/FUUF");
    EXPECT_EQ(classes(read_with(test::data_path("ros/pattern_rgba8.png"), false), false),
              "OUFU/FUUF");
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
    // Raw: percent 65 is blocked (>=), 64 and 19 free (a scaled cost), 255 unknown.
    OccupancyThresholds raw = free_unknown;
    raw.mode = OccupancyMode::Raw;
    EXPECT_TRUE(pixel_blocked(65, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(64, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(19, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(255, 255, true, raw));
    raw.unknown_is_blocked = true;
    EXPECT_TRUE(pixel_blocked(255, 255, true, raw));
    EXPECT_FALSE(pixel_blocked(64, 255, true, raw));
    EXPECT_EQ(classify_pixel(64, 255, std::nullopt, raw), PixelClass::Scaled);
    EXPECT_EQ(classify_pixel(0, 255, std::nullopt, raw), PixelClass::Free);
    EXPECT_EQ(classify_pixel(101, 255, std::nullopt, raw), PixelClass::Unknown);
    // Scale: a translucent pixel is unknown whatever its value; trinary averages alpha in.
    OccupancyThresholds scale = t;
    scale.mode = OccupancyMode::Scale;
    EXPECT_EQ(classify_pixel(0, 255, 254.0, scale), PixelClass::Unknown);
    EXPECT_EQ(classify_pixel(0, 255, 255.0, scale), PixelClass::Occupied);
    EXPECT_EQ(classify_pixel(0, 255, 255.0, t), PixelClass::Occupied);  // (0 + 255) / 4
    EXPECT_EQ(classify_pixel(205, 255, std::nullopt, t), PixelClass::Unknown);
    EXPECT_EQ(classify_pixel(205, 255, 255.0, t), PixelClass::Free);
    EXPECT_EQ(parse_occupancy_mode("scale"), OccupancyMode::Scale);
    EXPECT_THROW(parse_occupancy_mode("Scale"), ConfigError);
}

TEST(RosImageFolder, AnImageOutsideTheFolderIsRefusedBeforeItIsOpened) {
    const fs::path base =
        fs::temp_directory_path() / ("saco_ros_folder_" + std::to_string(::getpid()));
    fs::remove_all(base);
    fs::create_directories(base / "maps" / "sub");
    fs::create_directories(base / "out");
    const std::string pgm = "P2\n2 1\n255\n255 0\n";
    std::ofstream(base / "maps" / "a.pgm") << pgm;
    std::ofstream(base / "maps" / "sub" / "b.pgm") << pgm;
    std::ofstream(base / "out" / "c.pgm") << pgm;
    fs::create_symlink(base / "out" / "c.pgm", base / "maps" / "link.pgm");
    const auto yaml = [](const std::string& image) {
        return "image: " + image + "\nresolution: 1\norigin: [0, 0, 0]\n";
    };
    const std::string yaml_path = (base / "maps" / "m.yaml").string();
    MapReadOptions confined;
    confined.image_folder = (base / "maps").string();
    // Inside the folder (a subfolder too): read as without the option.
    for (const char* image : {"a.pgm", "sub/b.pgm", "./sub/../a.pgm"}) {
        SCOPED_TRACE(image);
        const LoadedMap m = parse_ros_yaml(yaml(image), yaml_path, confined);
        EXPECT_EQ(m.grid.width(), 2);
        EXPECT_TRUE(m.grid.is_blocked({1, 0}));
    }
    // Outside, through a link, missing or not: one message, and no file is opened.
    std::vector<std::string> messages;
    for (const std::string& image :
         {(base / "out" / "c.pgm").string(), std::string("../out/c.pgm"), std::string("link.pgm"),
          std::string("/nonexistent/x.pgm"), std::string("/proc/self/environ"),
          std::string("/etc/passwd"), std::string("/root"), std::string(".")}) {
        SCOPED_TRACE(image);
        try {
            parse_ros_yaml(yaml(image), yaml_path, confined);
            ADD_FAILURE() << "read";
        } catch (const ParseError& e) {
            std::string m = e.what();
            const std::size_t at = m.find("'" + image + "'");
            ASSERT_NE(at, std::string::npos) << m;
            m.replace(at, image.size() + 2, "IMAGE");
            messages.push_back(m);
        }
    }
    for (const std::string& m : messages) EXPECT_EQ(m, messages.front());
    EXPECT_NE(messages.front().find(":1: image IMAGE is not a file in the map's folder"),
              std::string::npos)
        << messages.front();
    // Without the option, a yaml names any image (the CLI's reading).
    EXPECT_EQ(parse_ros_yaml(yaml("../out/c.pgm"), yaml_path).grid.width(), 2);
    fs::remove_all(base);
}

}  // namespace
}  // namespace saco
