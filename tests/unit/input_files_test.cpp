// Hostile input files: FIFOs, devices and folders refused before they are opened, standard input
// as `-`, JSON depth and value caps, one-line errors for odd file names, readable numbers and
// strict ROS yaml keys.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <string>
#include <thread>

#include "saco/core/error.hpp"
#include "saco/experiment/request.hpp"
#include "saco/experiment/run_log.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/movingai.hpp"
#include "saco/io/scene_io.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

class InputFiles : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::path(::testing::TempDir()) /
               ("saco_input_files_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    std::string file(const std::string& name, const std::string& text) const {
        const fs::path p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string fifo(const std::string& name) const {
        const fs::path p = dir_ / name;
        EXPECT_EQ(::mkfifo(p.c_str(), 0600), 0) << p;
        return p.string();
    }
    fs::path dir_;
};

/// The message of the saco::Error `f` throws, run on a thread so that a read that blocks
/// (a FIFO without a writer) fails the test instead of hanging it.
template <class F>
std::string error_of(F f) {
    auto result = std::async(std::launch::async, [f]() -> std::string {
        try {
            f();
        } catch (const Error& e) {
            return e.what();
        }
        return "(no error)";
    });
    if (result.wait_for(std::chrono::seconds(10)) != std::future_status::ready) {
        ADD_FAILURE() << "the read blocked for 10 s";
        std::abort();  // the thread cannot be cancelled
    }
    return result.get();
}

bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

const char* kOkMap = "0 0 0\n0 1 0\n0 0 0\n";

// --- not a regular file ------------------------------------------------------------------------

TEST_F(InputFiles, FifoIsRefusedAtOnceByEveryReader) {
    const std::string map = fifo("map.txt");
    const std::string expected = "'" + map + "' is a FIFO, not a regular file";
    EXPECT_EQ(error_of([&] { read_file_limited(map, 1000); }), expected);
    EXPECT_EQ(error_of([&] { read_map(map); }), expected);
    EXPECT_TRUE(contains(error_of([&] { read_scen(fifo("x.scen")); }), "is a FIFO"));
    EXPECT_TRUE(contains(error_of([&] { read_scene(fifo("s.json")); }), "is a FIFO"));
    EXPECT_TRUE(contains(error_of([&] { experiment::read_request(fifo("r.json")); }), "is a FIFO"));
    EXPECT_TRUE(
        contains(error_of([&] { experiment::read_run_log(fifo("runs.jsonl")); }), "is a FIFO"));
}

TEST_F(InputFiles, RosImageFifoNamesTheYamlLine) {
    fifo("img.pgm");
    const std::string yaml =
        file("m.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n");
    const std::string msg = error_of([&] { read_map(yaml); });
    EXPECT_EQ(msg.rfind(yaml + ":1: image: '", 0), 0u) << msg;
    EXPECT_TRUE(contains(msg, "img.pgm' is a FIFO, not a regular file")) << msg;
}

TEST_F(InputFiles, DevicesAndFoldersAreRefused) {
    EXPECT_EQ(error_of([] { read_map("/dev/zero"); }),
              "'/dev/zero' is a character device, not a regular file");
    struct stat st {};
    if (::stat("/dev/urandom", &st) == 0 && S_ISCHR(st.st_mode)) {  // not in every sandbox
        EXPECT_EQ(error_of([] { read_file_limited("/dev/urandom", 10); }),
                  "'/dev/urandom' is a character device, not a regular file");
    }
    EXPECT_EQ(error_of([&] { read_map(dir_.string()); }),
              "'" + dir_.string() + "' is a directory, not a regular file");
    // A bench request whose map is /dev/zero: refused with the request's map named.
    const std::string req = file("r.json", R"({"planners": [{"planner": "astar"}],
        "maps": [{"file": "/dev/zero", "problems": [{"start": [0, 0], "goal": [1, 1]}]}]})");
    const std::string msg = error_of([&] { experiment::read_request(req); });
    EXPECT_TRUE(contains(msg, "'/dev/zero' is a character device, not a regular file")) << msg;
}

TEST_F(InputFiles, SymlinkToARegularFileIsRead) {
    const std::string target = file("ok.txt", kOkMap);
    const fs::path link = dir_ / "link.txt";
    fs::create_symlink(target, link);
    EXPECT_EQ(read_map(link.string()).grid.width(), 3);
    // A symbolic link to a FIFO is still a FIFO.
    const fs::path to_fifo = dir_ / "to_fifo.txt";
    fs::create_symlink(fifo("f"), to_fifo);
    EXPECT_TRUE(contains(error_of([&] { read_map(to_fifo.string()); }), "is a FIFO"));
}

TEST_F(InputFiles, SizeIsCheckedBeforeReading) {
    const std::string big = file("big.txt", std::string(5000, '0'));
    const std::string msg = error_of([&] { read_file_limited(big, 4999); });
    EXPECT_TRUE(contains(msg, "is too large (5000 bytes, the limit is 4999")) << msg;
    EXPECT_EQ(read_file_limited(big, 5000).size(), 5000u);
    EXPECT_EQ(read_file_head(big, 10), std::string(10, '0'));
}

// --- standard input ----------------------------------------------------------------------------

/// Runs f with standard input connected to a pipe that a thread fills with `text`.
template <class F>
auto with_stdin(const std::string& text, F f) {
    int fds[2];
    EXPECT_EQ(::pipe(fds), 0);
    const int saved = ::dup(STDIN_FILENO);
    ::dup2(fds[0], STDIN_FILENO);
    ::close(fds[0]);
    std::thread writer([&] {
        std::size_t done = 0;
        while (done < text.size()) {
            const ssize_t n = ::write(fds[1], text.data() + done, text.size() - done);
            if (n <= 0) break;  // the reader stopped (EPIPE)
            done += static_cast<std::size_t>(n);
        }
        ::close(fds[1]);
    });
    struct Restore {
        int saved;
        std::thread& writer;
        ~Restore() {
            ::dup2(saved, STDIN_FILENO);  // closes the pipe's read end: the writer gets EPIPE
            ::close(saved);
            writer.join();
        }
    } restore{saved, writer};
    return f();
}

TEST_F(InputFiles, DashReadsStandardInputWithFormatByContent) {
    ::signal(SIGPIPE, SIG_IGN);
    const LoadedMap m = with_stdin(kOkMap, [] { return read_map("-"); });
    EXPECT_EQ(m.format, MapFormat::Matrix);
    EXPECT_EQ(m.grid.width(), 3);
    EXPECT_TRUE(m.grid.is_blocked({1, 1}));
    const LoadedMap mai =
        with_stdin("type octile\nheight 1\nwidth 2\nmap\n.@\n", [] { return read_map("-"); });
    EXPECT_EQ(mai.format, MapFormat::MovingAI);
    // Errors name it <stdin>.
    const std::string msg = with_stdin("0 2\n", [] { return error_of([] { read_map("-"); }); });
    EXPECT_EQ(msg.rfind("<stdin>:1: bad cell '2'", 0), 0u) << msg;
}

TEST_F(InputFiles, StandardInputIsBoundedWhileReading) {
    ::signal(SIGPIPE, SIG_IGN);
    const std::string msg = with_stdin(
        std::string(1 << 20, '0'), [] { return error_of([] { read_file_limited("-", 1000); }); });
    EXPECT_EQ(msg,
              "<stdin> is too large (more than 1000 bytes, the limit is 1000 for this kind "
              "of file and --max-cells)");
}

// --- JSON caps ---------------------------------------------------------------------------------

std::string nested(int levels, const std::string& open = "[", const std::string& close = "]") {
    std::string s;
    for (int i = 0; i < levels; ++i) s += open;
    for (int i = 0; i < levels; ++i) s += close;
    return s;
}

TEST(JsonCaps, DepthIsCappedWithTheLine) {
    EXPECT_NO_THROW(parse_json(nested(kMaxJsonDepth), "x.json"));
    try {
        parse_json("\n\n" + nested(70000), "x.json");
        FAIL() << "no error";
    } catch (const JsonParseError& e) {
        EXPECT_EQ(std::string(e.what()), "x.json:3: JSON nested deeper than 64 levels");
        EXPECT_EQ(e.line(), 3);
    }
    EXPECT_THROW(parse_json(nested(kMaxJsonDepth + 1), "x.json"), JsonParseError);
    EXPECT_THROW(parse_ordered_json(nested(kMaxJsonDepth + 1, "{\"a\":", "}"), "x.json"),
                 JsonParseError);
    // Lines count from first_line (run logs parse line by line).
    try {
        parse_json("{", "log", {}, {}, 7);
        FAIL() << "no error";
    } catch (const JsonParseError& e) {
        EXPECT_EQ(e.line(), 7);
        EXPECT_EQ(e.problem().rfind("invalid JSON: ", 0), 0u) << e.problem();
    }
}

TEST(JsonCaps, ValuesAreCapped) {
    std::string list = "[";
    for (int i = 0; i < 100; ++i) list += (i ? ",1" : "1");
    list += "]";
    EXPECT_NO_THROW(parse_json(list, "x.json", {kMaxJsonDepth, 101}));
    try {
        parse_json(list, "x.json", {kMaxJsonDepth, 100});
        FAIL() << "no error";
    } catch (const LimitError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "x.json:1: JSON document has more than 100 values (the limit for this kind of "
                  "file)");
    }
}

TEST_F(InputFiles, DeepRequestSceneAndRunLogAreRefused) {
    // The request that crashed saco bench with SIGSEGV.
    const std::string deep = nested(70000);
    const std::string req = file("deep.json", deep);
    EXPECT_EQ(error_of([&] { experiment::read_request(req); }),
              req + ":1: JSON nested deeper than 64 levels");
    const std::string scene = file("deep_scene.json", "{\"obstacles\": " + nested(70000) + "}");
    EXPECT_EQ(error_of([&] { read_scene(scene); }),
              scene + ":1: JSON nested deeper than 64 levels");
    const std::string log = "{\"record\": \"header\"}\n" + nested(100) + "\n";
    EXPECT_EQ(error_of([&] { experiment::parse_run_log(log, "runs.jsonl"); }),
              "runs.jsonl:2: not a JSON line (JSON nested deeper than 64 levels)");
}

// --- scenes: streamed obstacles ----------------------------------------------------------------

TEST(SceneStreaming, ObstaclesAreReadAndWrongKeysFoundWithTheirLines) {
    std::string text = "{\"cell_size\": 1, \"bounds\": [0, 0, 100, 100], \"obstacles\": [\n";
    for (int i = 0; i < 2000; ++i) {
        text += "{\"type\": \"circle\", \"center\": [50, 50], \"radius\": 1},\n";
        text += "{\"type\": \"polygon\", \"points\": [[1, 1], [2, 1], [2, 2]]},\n";
    }
    text += "{\"type\": \"circle\", \"center\": [5, 5], \"radius\": 2}],\n\"margin\": \"wide\"}";
    try {
        parse_scene(text, "big.json");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_EQ(std::string(e.what()),
                  "big.json:4003: 'margin' must be a number >= 0, not 'wide'");
    }
    text.replace(text.rfind("\"wide\""), 6, "0.5");
    const Scene s = parse_scene(text, "big.json");
    EXPECT_EQ(s.circles.size(), 2001u);
    EXPECT_EQ(s.polygons.size(), 2000u);
    EXPECT_EQ(s.circles.back().radius, 2.0);
}

TEST(SceneStreaming, ManyBadObstaclesStopTheReadEarly) {
    std::string text = "{\"cell_size\": 1, \"bounds\": [0, 0, 10, 10], \"obstacles\": [\n";
    for (int i = 0; i < 1000; ++i) text += "{\"type\": \"square\"},\n";
    text += "{\"type\": \"square\"}]}";
    try {
        parse_scene(text, "bad.json");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        const std::string msg = e.what();
        EXPECT_EQ(
            msg.rfind("bad.json:2: 'obstacles[0].type' must be polygon or circle, not 'square'", 0),
            0u)
            << msg;
        EXPECT_TRUE(contains(msg, "line 51: 'obstacles[49].type'")) << msg;
        EXPECT_FALSE(contains(msg, "obstacles[50]")) << msg;
        EXPECT_TRUE(contains(msg, "(stopped after 50 problems)")) << msg;
    }
}

// --- one error, one line; readable numbers -----------------------------------------------------

TEST_F(InputFiles, FileNamesWithControlCharactersStayOnOneLine) {
    const std::string missing = (dir_ / "no\nsuch\tfile.txt").string();
    const std::string msg = error_of([&] { read_map(missing); });
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_TRUE(contains(msg, "no\\nsuch\\tfile.txt': No such file or directory")) << msg;

    const std::string bad = file("bad\nmap.txt", "0 2\n");
    const std::string msg2 = error_of([&] { read_map(bad); });
    EXPECT_EQ(msg2.find('\n'), std::string::npos) << msg2;
    EXPECT_TRUE(contains(msg2, "bad\\nmap.txt:1: bad cell '2'")) << msg2;

    const std::string scene = file("s\ncene.json", "{\"cell_size\": 0}");
    const std::string msg3 = error_of([&] { read_scene(scene); });
    EXPECT_EQ(msg3.find('\n'), std::string::npos) << msg3;
    EXPECT_TRUE(contains(msg3, "s\\ncene.json:1: ")) << msg3;

    const std::string req = file("r\neq.json", "[");
    const std::string msg4 = error_of([&] { experiment::read_request(req); });
    EXPECT_EQ(msg4.find('\n'), std::string::npos) << msg4;
    EXPECT_TRUE(contains(msg4, "r\\neq.json:1: invalid JSON")) << msg4;

    EXPECT_EQ(printable_path("a\\b\x01\x7f"), "a\\\\b\\x01\\x7f");
    EXPECT_EQ(quote_path("caf\xc3\xa9.txt"), "'caf\xc3\xa9.txt'");
    EXPECT_EQ(quote_path("-"), "<stdin>");
}

TEST(ReadableNumbers, TinyCellSizeAndShortestForms) {
    const std::string msg = error_of([] {
        parse_scene(R"({"cell_size": 1e-300, "bounds": [0, 0, 10, 10], "obstacles": []})",
                    "tiny.json");
    });
    EXPECT_EQ(msg,
              "tiny.json: scene width of 1e+301 cells exceeds the limit of 67108864 cells (raise "
              "it with --max-cells)");
    EXPECT_EQ(format_number(0.65), "0.65");
    EXPECT_EQ(format_number(1e-300), "1e-300");
    EXPECT_EQ(format_number(0.0500001), "0.0500001");
    EXPECT_EQ(format_number(123456789), "123456789");
    EXPECT_EQ(format_number(10 / 1e-300), "1e+301");
}

// --- strict ROS yaml ---------------------------------------------------------------------------

TEST_F(InputFiles, StrictTurnsMisspeltRosKeysIntoErrors) {
    file("img.pgm", "P2\n2 1\n255\n0 255\n");
    const std::string yaml = file(
        "m.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nocupied_thresh: 0.6\n");
    const LoadedMap lenient = read_map(yaml);
    ASSERT_EQ(lenient.warnings.size(), 1u);
    MapReadOptions strict;
    strict.strict = true;
    EXPECT_EQ(error_of([&] { read_map(yaml, strict); }),
              yaml +
                  ":4: unknown key 'ocupied_thresh' (did you mean 'occupied_thresh'?) (strict: "
                  "this is an error)");
    // A key of the user's own, far from map_server's, is not a warning, so not an error.
    const std::string own = file(
        "own.yaml", "image: img.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nfloor_name: lobby\n");
    EXPECT_NO_THROW(read_map(own, strict));
}

}  // namespace
}  // namespace saco
