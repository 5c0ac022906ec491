#include "saco/io/map_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <typeinfo>

#include "saco/core/error.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string temp_dir() {
    const fs::path dir = fs::path(::testing::TempDir()) / "saco_map_io_test";
    fs::create_directories(dir);
    return dir.string();
}

std::string write_temp(const std::string& name, const std::string& text) {
    const std::string path = (fs::path(temp_dir()) / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

/// "ParseError", "LimitError", "IoError", "ConfigError" or "Error".
std::string kind(const Error& e) {
    if (dynamic_cast<const ParseError*>(&e)) return "ParseError";
    if (dynamic_cast<const LimitError*>(&e)) return "LimitError";
    if (dynamic_cast<const IoError*>(&e)) return "IoError";
    if (dynamic_cast<const ConfigError*>(&e)) return "ConfigError";
    return "Error";
}

/// The kind and message of the saco::Error `f` throws ("" when it does not throw).
template <class F>
std::pair<std::string, std::string> error_of(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return {kind(e), e.what()};
    }
    return {"", ""};
}

// --- formats ---------------------------------------------------------------------------------

TEST(MapFormat, NamesRoundTrip) {
    for (const auto f : {MapFormat::Auto, MapFormat::Matrix, MapFormat::MovingAI,
                         MapFormat::RosYaml, MapFormat::Pgm, MapFormat::Png}) {
        EXPECT_EQ(parse_map_format(to_string(f)), f);
    }
    EXPECT_EQ(to_string(MapFormat::RosYaml), "ros");
    const auto [k, msg] = error_of([] { parse_map_format("yaml2"); });
    EXPECT_EQ(k, "ConfigError");
    EXPECT_NE(msg.find("'yaml2'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("auto, matrix, movingai, ros, pgm, png"), std::string::npos) << msg;
}

// --- bundled maps ----------------------------------------------------------------------------

TEST(BundledMaps, Classic10) {
    const LoadedMap m = read_map(test::map_path("classic/classic10.txt"));
    EXPECT_EQ(m.format, MapFormat::Matrix);
    EXPECT_EQ(m.grid.width(), 10);
    EXPECT_EQ(m.grid.height(), 10);
    EXPECT_TRUE(m.grid.is_blocked({7, 0}));
    EXPECT_TRUE(m.grid.is_blocked({7, 1}));
    EXPECT_TRUE(m.grid.is_free({0, 0}));
    EXPECT_TRUE(m.grid.is_free({6, 0}));
    EXPECT_DOUBLE_EQ(m.resolution, 1.0);
}

TEST(BundledMaps, MatrixFilesAgreeWithTheirText) {
    struct Case {
        const char* file;
        int size;
    };
    for (const Case c : {Case{"classic/classic10.txt", 10}, Case{"classic/classic20.txt", 20},
                         Case{"paper/paper20_recon.txt", 20}, Case{"paper/paper30_recon.txt", 30},
                         Case{"paper/paper40_recon.txt", 40}}) {
        const std::string path = test::map_path(c.file);
        const Grid g = read_map(path).grid;
        EXPECT_EQ(g.width(), c.size) << c.file;
        EXPECT_EQ(g.height(), c.size) << c.file;
        // Independent count: every '1' outside comment lines is a blocked cell.
        std::int64_t ones = 0;
        std::istringstream in(slurp(path));
        for (std::string line; std::getline(in, line);) {
            if (!line.empty() && line[0] == '#') continue;
            ones += std::count(line.begin(), line.end(), '1');
        }
        EXPECT_EQ(g.blocked_count(), ones) << c.file;
    }
    // The paper's problems start top-left and end bottom-right.
    for (const char* f :
         {"paper/paper20_recon.txt", "paper/paper30_recon.txt", "paper/paper40_recon.txt"}) {
        const Grid g = read_map(test::map_path(f)).grid;
        EXPECT_TRUE(g.is_free({0, 0})) << f;
        EXPECT_TRUE(g.is_free({g.width() - 1, g.height() - 1})) << f;
    }
}

TEST(BundledMaps, MovingAIMapsMatchTheirHeaders) {
    struct Case {
        const char* file;
        int width, height;
    };
    const Case cases[] = {
        {"movingai/arena.map", 49, 49},
        {"movingai/arena2.map", 281, 209},
        {"movingai/den312d.map", 65, 81},
        {"movingai/empty-48-48.map", 48, 48},
        {"movingai/maze-32-32-2.map", 32, 32},
        {"movingai/maze512-1-0.map", 512, 512},
        {"movingai/hrt201d.map", 297, 272},
        {"movingai/Berlin_0_512.map", 512, 512},
        {"movingai/16room_000.map", 512, 512},
        {"movingai/random512-20-0.map", 512, 512},
        {"movingai/random-32-32-10.map", 32, 32},
        {"movingai/room-32-32-4.map", 32, 32},
        {"movingai/warehouse-10-20-10-2-1.map", 161, 63},
        {"peers/pmp51x31.map", 51, 31},
    };
    std::set<std::string> seen;
    for (const Case& c : cases) {
        const std::string path = test::map_path(c.file);
        const LoadedMap m = read_map(path);
        EXPECT_EQ(m.format, MapFormat::MovingAI) << c.file;
        EXPECT_EQ(m.grid.width(), c.width) << c.file;
        EXPECT_EQ(m.grid.height(), c.height) << c.file;
        // Independent count of blocked characters after the `map` line.
        const std::string text = slurp(path);
        // Berlin_0_512 has CRLF line ends.
        std::size_t body = text.find("\nmap\n");
        std::size_t skip = 5;
        if (body == std::string::npos) {
            body = text.find("\nmap\r\n");
            skip = 6;
        }
        ASSERT_NE(body, std::string::npos) << c.file;
        std::int64_t blocked = 0;
        for (std::size_t i = body + skip; i < text.size(); ++i) {
            const char ch = text[i];
            blocked += ch == '@' || ch == 'O' || ch == 'T' || ch == 'W';
        }
        EXPECT_EQ(m.grid.blocked_count(), blocked) << c.file;
        seen.insert(fs::path(path).filename().string());
    }
    // Every bundled .map is covered above.
    for (const auto& e : fs::directory_iterator(test::map_path("movingai"))) {
        if (e.path().extension() == ".map") {
            EXPECT_TRUE(seen.count(e.path().filename().string())) << e.path();
        }
    }
    const Grid empty = read_map(test::map_path("movingai/empty-48-48.map")).grid;
    EXPECT_EQ(empty.blocked_count(), 0);
}

TEST(BundledMaps, PeerMapHasBorderWallsAndFreeEndpoints) {
    const Grid g = read_map(test::map_path("peers/pmp51x31.map")).grid;
    for (std::int32_t x = 0; x < g.width(); ++x) {
        EXPECT_TRUE(g.is_blocked({x, 0}));
        EXPECT_TRUE(g.is_blocked({x, g.height() - 1}));
    }
    for (std::int32_t y = 0; y < g.height(); ++y) {
        EXPECT_TRUE(g.is_blocked({0, y}));
        EXPECT_TRUE(g.is_blocked({g.width() - 1, y}));
    }
    EXPECT_TRUE(g.is_free({5, 5}));
    EXPECT_TRUE(g.is_free({45, 25}));
}

TEST(BundledScenarios, EveryScenParsesAndFitsItsMap) {
    int files = 0;
    for (const auto& e : fs::directory_iterator(test::map_path("movingai"))) {
        if (e.path().extension() != ".scen") continue;
        ++files;
        const std::string scen = e.path().string();
        const std::vector<ScenProblem> problems = read_scen(scen);
        std::int64_t non_blank = 0;
        std::istringstream in(slurp(scen));
        for (std::string line; std::getline(in, line);) {
            if (line.find_first_not_of(" \t\r") != std::string::npos) ++non_blank;
        }
        EXPECT_EQ(static_cast<std::int64_t>(problems.size()), non_blank - 1) << scen;
        ASSERT_FALSE(problems.empty()) << scen;
        EXPECT_EQ(problems.front().line, 2) << scen;

        const std::string map_path = resolve_scen_map(scen, problems.front().map);
        ASSERT_TRUE(fs::exists(map_path)) << map_path;
        const Grid g = read_map(map_path).grid;
        for (const ScenProblem& p : problems) {
            ASSERT_EQ(p.map_width, g.width()) << scen << ":" << p.line;
            ASSERT_EQ(p.map_height, g.height()) << scen << ":" << p.line;
            EXPECT_TRUE(g.is_free(p.start)) << scen << ":" << p.line;
            EXPECT_TRUE(g.is_free(p.goal)) << scen << ":" << p.line;
            EXPECT_GE(p.optimal_length, 0.0);
            EXPECT_GE(p.optimal_decimals, 0);
        }
    }
    EXPECT_EQ(files, 20);
}

TEST(BundledScenarios, FirstProblemOfArena2) {
    const auto problems = read_scen(test::map_path("movingai/arena2.map.scen"));
    ASSERT_FALSE(problems.empty());
    const ScenProblem& p = problems.front();
    EXPECT_EQ(p.bucket, 0);
    EXPECT_EQ(p.map, "maps/dao/arena2.map");
    EXPECT_EQ(p.map_width, 281);
    EXPECT_EQ(p.map_height, 209);
    EXPECT_EQ(p.start, (Cell{100, 41}));
    EXPECT_EQ(p.goal, (Cell{98, 44}));
    EXPECT_DOUBLE_EQ(p.optimal_length, 3.82843);
    EXPECT_EQ(p.optimal_decimals, 5);
}

TEST(Scen, ResolveMapByBaseName) {
    EXPECT_EQ(resolve_scen_map("/data/maps/movingai/arena2.map.scen", "maps/dao/arena2.map"),
              "/data/maps/movingai/arena2.map");
    EXPECT_EQ(resolve_scen_map("arena2.map.scen", "maps/dao/arena2.map"), "arena2.map");
    EXPECT_EQ(resolve_scen_map("d/x.scen", "maps\\dao\\arena2.map"), "d/arena2.map");
    EXPECT_EQ(resolve_scen_map("d/x.scen", "den312d.map"), "d/den312d.map");
    const std::string scen = test::map_path("movingai/arena2.map.scen");
    EXPECT_TRUE(fs::exists(resolve_scen_map(scen, "maps/dao/arena2.map")));
}

TEST(Scen, AcceptsVersionOneDotZeroSpacesAndBlankLines) {
    const auto p = parse_scen("version 1.0\r\n\r\n1 a.map 10 20 1 2 3 4 5.5\r\n\n\n", "s.scen");
    ASSERT_EQ(p.size(), 1u);
    EXPECT_EQ(p[0].line, 3);
    EXPECT_EQ(p[0].bucket, 1);
    EXPECT_EQ(p[0].map, "a.map");
    EXPECT_EQ(p[0].map_width, 10);
    EXPECT_EQ(p[0].map_height, 20);
    EXPECT_EQ(p[0].start, (Cell{1, 2}));
    EXPECT_EQ(p[0].goal, (Cell{3, 4}));
    EXPECT_DOUBLE_EQ(p[0].optimal_length, 5.5);
    EXPECT_EQ(p[0].optimal_decimals, 1);
    // A map name with a space works in tab-separated files.
    const auto q = parse_scen("version 1\n0\tmy map.map\t4\t4\t0\t0\t3\t3\t4.24264069\n", "s");
    ASSERT_EQ(q.size(), 1u);
    EXPECT_EQ(q[0].map, "my map.map");
    EXPECT_EQ(q[0].optimal_decimals, 8);
    EXPECT_TRUE(parse_scen("version 1\n", "s").empty());
}

TEST(Scen, RejectsBadFields) {
    const auto bad = [](const std::string& line) {
        return error_of([&] { parse_scen("version 1\n" + line + "\n", "s.scen"); });
    };
    for (const char* line : {
             "0\ta.map\t10\t10\t1\t1\t2\t2\t-1",           // negative optimal
             "0\ta.map\t10\t10\t1\t1\t2\t2\tinf",          // infinite optimal
             "0\ta.map\t10\t10\t1\t1\t2\t2\t1e999",        // overflowing optimal
             "-1\ta.map\t10\t10\t1\t1\t2\t2\t1",           // negative bucket
             "0\ta.map\t0\t10\t1\t1\t2\t2\t1",             // zero width
             "0\ta.map\t10\t10\t-1\t1\t2\t2\t1",           // negative x
             "0\ta.map\t10\t10\t1\t1\t2\t10\t1",           // goal outside
             "0\ta.map\t10\t10\t1\t1\t2\t99999999999\t1",  // huge
             "0\ta.map\t10\t10\t1\t1\t2\t2\t1\textra",
             "0\t\t10\t10\t1\t1\t2\t2\t1",         // empty map field
             "0\ta.map\t10\t10\t1.5\t1\t2\t2\t1",  // non-integer coordinate
         }) {
        const auto [k, msg] = bad(line);
        EXPECT_EQ(k, "ParseError") << line;
        EXPECT_EQ(msg.rfind("s.scen:2: ", 0), 0u) << msg;
    }
    EXPECT_EQ(error_of([] { parse_scen("", "e.scen"); }).first, "ParseError");
    EXPECT_EQ(error_of([] { parse_scen("version 2\n", "e.scen"); }).first, "ParseError");
}

// --- matrix ----------------------------------------------------------------------------------

TEST(Matrix, SeparatorsCommentsAndLineEndings) {
    const Grid expected = test::grid_from_rows({"..#", "#..", ".#."});
    for (const char* text : {
             "0 0 1\n1 0 0\n0 1 0\n",
             "0 0 1\n1 0 0\n0 1 0",  // no final newline
             "0,0,1\r\n1,0,0\r\n0,1,0\r\n",
             "0,0,1,\n1,0,0,\n0,1,0,\n",  // trailing commas
             "# header\n\n0\t0\t1\n  1 ,0, 0  # a row comment\n\n0 1\t,0\n# end\n",
             "0, 0, 1\n1, 0, 0\n0, 1, 0\n",
         }) {
        EXPECT_EQ(parse_matrix(text, "m.txt"), expected) << text;
    }
    EXPECT_EQ(parse_matrix("\xEF\xBB\xBF"
                           "0 0 1\n1 0 0\n0 1 0\n",
                           "bom.txt"),
              expected);
    EXPECT_EQ(parse_matrix("1", "one").size(), 1);
    EXPECT_TRUE(parse_matrix("1", "one").is_blocked({0, 0}));
}

TEST(Matrix, Errors) {
    const auto err = [](std::string_view text) {
        return error_of([&] { parse_matrix(text, "m.txt"); });
    };
    EXPECT_EQ(err("").first, "ParseError");
    EXPECT_EQ(err("\n\n# c\n").second, "m.txt: no map rows (the file is empty or only comments)");
    EXPECT_EQ(err("0 0\n0 0 0\n").second,
              "m.txt:2: row 1 has more than 2 cells, expected 2 (as "
              "on line 1)");
    EXPECT_EQ(err("0 0 0\n0 0\n").second, "m.txt:2: row 1 has 2 cells, expected 3 (as on line 1)");
    EXPECT_EQ(err("0 x 0\n").second, "m.txt:1: bad cell 'x' at column 3 (expected 0 or 1)");
    EXPECT_EQ(err("00 1\n").second, "m.txt:1: bad cell '00' at column 1 (expected 0 or 1)");
    EXPECT_EQ(err(",0\n").second, "m.txt:1: empty cell before the comma at column 1");
    // NUL bytes and long tokens are shown escaped and cut short.
    EXPECT_EQ(err(std::string_view("0 \0 1\n", 6)).second,
              "m.txt:1: bad cell '\\x00' at column 3 (expected 0 or 1)");
    const std::string long_token(1000, '7');
    const std::string msg = err("0 " + long_token).second;
    EXPECT_LT(msg.size(), 120u) << msg;
    EXPECT_NE(msg.find("...'"), std::string::npos) << msg;
}

TEST(Matrix, TooManyCellsIsALimitError) {
    // 4x4 = 16 cells > 10: refused while reading the rows, at the row that goes over, naming
    // the whole map's size (its rows counted), not the rows read so far.
    const std::string text = "0 0 0 0\n0 0 0 0\n0 0 0 0\n0 0 0 0\n";
    const auto [k, msg] = error_of([&] { parse_matrix(text, "big.txt", 10); });
    EXPECT_EQ(k, "LimitError");
    EXPECT_EQ(msg.rfind("big.txt:3: map size 4x4 exceeds the limit of 10 cells", 0), 0u) << msg;
    // One long row alone: all of its cells.
    std::string row;
    for (int i = 0; i < 50; ++i) row += "0 ";
    const auto [rk, rmsg] = error_of([&] { parse_matrix(row + "\n# c\n" + row, "row.txt", 10); });
    EXPECT_EQ(rk, "LimitError");
    EXPECT_EQ(rmsg.rfind("row.txt:1: map size 50x2 exceeds", 0), 0u) << rmsg;
    EXPECT_EQ(parse_matrix(text, "ok.txt", 16).size(), 16);
}

TEST(Matrix, RoundTrip) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const Grid g = test::random_grid(7 + static_cast<std::int32_t>(seed), 5, 0.3, seed);
        std::ostringstream out;
        write_matrix(g, out);
        EXPECT_EQ(parse_matrix(out.str(), "rt"), g);
    }
    std::ostringstream out;
    write_matrix(test::grid_from_rows({".#", "#."}), out);
    EXPECT_EQ(out.str(), "0 1\n1 0\n");
}

// --- MovingAI --------------------------------------------------------------------------------

TEST(MovingAI, TerrainCharactersAndHeaderOrder) {
    const std::string body = "map\r\n.GS@\r\nOTW.\r\n\r\n";
    const Grid a = parse_movingai_map("type octile\r\nheight 2\r\nwidth 4\r\n" + body, "a.map");
    const Grid b = parse_movingai_map("type octile\nwidth 4\nheight 2\n" + body, "b.map");
    EXPECT_EQ(a, test::grid_from_rows({"...#", "###."}));
    EXPECT_EQ(a, b);
}

TEST(MovingAI, RoundTrip) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const Grid g = test::random_grid(9, 4 + static_cast<std::int32_t>(seed), 0.25, seed);
        std::ostringstream out;
        write_movingai_map(g, out);
        EXPECT_EQ(parse_movingai_map(out.str(), "rt.map"), g);
    }
    std::ostringstream out;
    write_movingai_map(test::grid_from_rows({".#"}), out);
    EXPECT_EQ(out.str(), "type octile\nheight 1\nwidth 2\nmap\n.@\n");
}

TEST(MovingAI, Errors) {
    const auto err = [](std::string_view text, std::int64_t max = kDefaultMaxCells) {
        return error_of([&] { parse_movingai_map(text, "x.map", max); });
    };
    EXPECT_EQ(err("").second, "x.map: empty file (expected 'type octile')");
    EXPECT_EQ(err("type octile\n").second, "x.map:2: file ends before the 'height N' line");
    EXPECT_EQ(err("type octile\nheight 2\nheight 2\n").second,
              "x.map:3: expected 'width N', found 'height 2'");
    EXPECT_EQ(err("type octile\nheight -2\nwidth 2\nmap\n").second,
              "x.map:2: height must be positive, found -2");
    EXPECT_EQ(err("type octile\nheight 2\nwidth 2\nmap\n..\n").second,
              "x.map:6: file ends after 1 of 2 map rows (header says height 2)");
    EXPECT_EQ(err("type octile\nheight 2\nwidth 2\nmap\n..\n.\n").second,
              "x.map:6: map row 1 has 1 cells, expected 2 (header says width 2)");
    // Only octile grids: another MovingAI type must not be planned on as if it were one.
    EXPECT_EQ(err("type hex\nheight 1\nwidth 1\nmap\n.\n").second,
              "x.map:1: map type 'hex' is not supported (only 'type octile')");
    EXPECT_EQ(err("type Octile\nheight 1\nwidth 1\nmap\n.\n").first, "ParseError");
    EXPECT_EQ(err("type octile\nheight 1\nwidth 1\nmap\n.\n").first, "");
    const auto [k, msg] = err("type octile\nheight 5\nwidth 5\nmap\n", 24);
    EXPECT_EQ(k, "LimitError");
    EXPECT_EQ(msg.rfind("x.map:3: map size 5x5 exceeds the limit of 24 cells", 0), 0u) << msg;
}

// --- read_map --------------------------------------------------------------------------------

TEST(ReadMap, MissingFileFolderAndOptions) {
    const std::string missing = test::data_path("maps_bad/no_such_file.map");
    const auto [k, msg] = error_of([&] { read_map(missing); });
    EXPECT_EQ(k, "IoError");
    EXPECT_EQ(msg, "cannot open '" + missing + "': No such file or directory");

    const std::string dir = test::data_path("maps_bad");
    const auto [k2, msg2] = error_of([&] { read_map(dir); });
    EXPECT_EQ(k2, "IoError");
    EXPECT_EQ(msg2, "'" + dir + "' is a directory, not a regular file");

    MapReadOptions bad;
    bad.max_cells = 0;
    EXPECT_EQ(error_of([&] { read_map(test::map_path("classic/classic10.txt"), bad); }).first,
              "ConfigError");
    EXPECT_EQ(error_of([] { read_scen("/no/such/file.scen"); }).first, "IoError");
}

TEST(ReadMap, DetectsByContentAndHonoursTheFormatOption) {
    const std::string movingai =
        write_temp("noext_movingai", "type octile\nheight 1\nwidth 2\nmap\n.@\n");
    EXPECT_EQ(read_map(movingai).format, MapFormat::MovingAI);
    EXPECT_EQ(read_map(movingai).grid, test::grid_from_rows({".#"}));
    const std::string matrix = write_temp("matrix.dat", "0 1\n");
    EXPECT_EQ(read_map(matrix).format, MapFormat::Matrix);
    const std::string pgm = write_temp("image.bin", "P2 2 1 255 0 255\n");
    EXPECT_EQ(read_map(pgm).format, MapFormat::Pgm);
    EXPECT_EQ(read_map(pgm).grid, test::grid_from_rows({"#."}));
    const std::string png =
        write_temp("image.img", slurp(test::data_path("ros/pattern_gray8.png")));
    EXPECT_EQ(read_map(png).format, MapFormat::Png);

    // A matrix in a .map file: the extension says MovingAI, the option overrides it.
    const std::string mislabelled = write_temp("matrix.map", "0 1\n1 0\n");
    EXPECT_EQ(error_of([&] { read_map(mislabelled); }).first, "ParseError");
    MapReadOptions opt;
    opt.format = MapFormat::Matrix;
    const LoadedMap m = read_map(mislabelled, opt);
    EXPECT_EQ(m.format, MapFormat::Matrix);
    EXPECT_EQ(m.grid, test::grid_from_rows({".#", "#."}));
    EXPECT_EQ(m.file, mislabelled);
}

TEST(ReadMap, RefusesFilesLargerThanAnyMapOfTheLimit) {
    const std::string path = test::map_path("classic/classic10.txt");
    const auto [k, msg] = error_of([&] { read_file_limited(path, 10); });
    EXPECT_EQ(k, "LimitError");
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_EQ(read_file_limited(path, 1 << 20), slurp(path));
    // A map over max_cells is a LimitError, not a parse of part of it.
    MapReadOptions small;
    small.max_cells = 50;
    EXPECT_EQ(error_of([&] { read_map(path, small); }).first, "LimitError");
    EXPECT_EQ(error_of([&] { read_map(test::map_path("movingai/arena.map"), small); }).first,
              "LimitError");
}

TEST(ReadMap, WrittenFilesReadBack) {
    const Grid g = test::random_grid(13, 6, 0.3, 42);
    std::ostringstream a, b;
    write_matrix(g, a);
    write_movingai_map(g, b);
    EXPECT_EQ(read_map(write_temp("rt.txt", a.str())).grid, g);
    EXPECT_EQ(read_map(write_temp("rt.map", b.str())).grid, g);
}

// --- the catalogue of broken files -----------------------------------------------------------

struct BadCase {
    std::string file;
    std::string exception;
    std::string fragment;
};

std::string strip_ticks(std::string s) {
    const auto b = s.find_first_not_of(" `");
    const auto e = s.find_last_not_of(" `");
    return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<BadCase> read_catalogue() {
    std::vector<BadCase> cases;
    std::istringstream in(slurp(test::data_path("maps_bad/README.md")));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| `", 0) != 0) continue;
        std::vector<std::string> cols;
        std::size_t start = 1;
        while (true) {
            const std::size_t bar = line.find(" | ", start);
            if (bar == std::string::npos) {
                cols.push_back(line.substr(start, line.rfind('|') - start));
                break;
            }
            cols.push_back(line.substr(start, bar - start));
            start = bar + 3;
        }
        if (cols.size() != 3) {
            ADD_FAILURE() << "bad catalogue row: " << line;
            continue;
        }
        cases.push_back({strip_ticks(cols[0]), strip_ticks(cols[1]), strip_ticks(cols[2])});
    }
    return cases;
}

TEST(BadMaps, EveryCatalogueEntryFailsAsDocumented) {
    const std::vector<BadCase> cases = read_catalogue();
    ASSERT_GE(cases.size(), 30u);
    std::set<std::string> listed;
    for (const BadCase& c : cases) {
        listed.insert(c.file);
        const std::string path = test::data_path("maps_bad/" + c.file);
        ASSERT_TRUE(fs::exists(path)) << path;
        const auto [k, msg] = error_of([&] {
            if (fs::path(path).extension() == ".scen") {
                read_scen(path);
            } else {
                read_map(path);
            }
        });
        EXPECT_EQ(k, c.exception) << c.file << ": " << msg;
        EXPECT_NE(msg.find(c.fragment), std::string::npos)
            << c.file << "\n  message:  " << msg << "\n  fragment: " << c.fragment;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
    for (const auto& e : fs::directory_iterator(test::data_path("maps_bad"))) {
        const std::string name = e.path().filename().string();
        if (name == "README.md") continue;
        EXPECT_TRUE(listed.count(name)) << name << " is not in maps_bad/README.md";
    }
}

TEST(BadMaps, MissingImageNamesThePath) {
    const std::string yaml = test::data_path("maps_bad/ros_image_not_found.yaml");
    const auto [k, msg] = error_of([&] { read_map(yaml); });
    EXPECT_EQ(k, "IoError");
    EXPECT_NE(msg.find("no_such_image.pgm': No such file or directory"), std::string::npos) << msg;
}

// --- robustness: every prefix and some byte flips of every fixture --------------------------

TEST(Robustness, TruncatedAndFlippedInputsThrowOnlySacoErrors) {
    std::vector<std::string> files;
    for (const char* dir : {"maps_bad", "ros"}) {
        for (const auto& e : fs::directory_iterator(test::data_path(dir))) {
            if (e.path().extension() != ".py" && e.path().extension() != ".md") {
                files.push_back(e.path().string());
            }
        }
    }
    files.push_back(test::map_path("classic/classic10.txt"));
    files.push_back(test::map_path("movingai/room-32-32-4.map"));
    const auto parse_all = [](std::string_view bytes) {
        for (int which = 0; which < 5; ++which) {
            try {
                switch (which) {
                    case 0:
                        parse_matrix(bytes, "f", 1 << 16);
                        break;
                    case 1:
                        parse_movingai_map(bytes, "f", 1 << 16);
                        break;
                    case 2:
                        parse_scen(bytes, "f");
                        break;
                    case 3:
                        parse_pgm(bytes, "f", {}, 1 << 16);
                        break;
                    case 4:
                        decode_png(bytes, "f", {}, 1 << 16);
                        break;
                }
            } catch (const Error&) {
            }
        }
    };
    for (const std::string& f : files) {
        const std::string bytes = slurp(f);
        for (std::size_t n = 0; n <= std::min<std::size_t>(bytes.size(), 400); ++n) {
            parse_all(std::string_view(bytes).substr(0, n));
        }
        std::string flipped = bytes;
        for (std::size_t i = 0; i < std::min<std::size_t>(flipped.size(), 200); ++i) {
            flipped[i] = static_cast<char>(flipped[i] ^ 0x5a);
            parse_all(flipped);
            flipped[i] = bytes[i];
        }
    }
    SUCCEED();
}

}  // namespace
}  // namespace saco
