// The whole run's working-memory estimate (estimate_run_memory) and the readers' checks of it:
// every map reader refuses a map over the limit from its header, before the grid is allocated,
// and a PNG whose IDAT data cannot hold its declared size is refused before inflating.

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>
#include <zlib.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/planning_map.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
constexpr double kMiB = 1024.0 * 1024.0;

// --- PNG bytes ------------------------------------------------------------------------------

void put32(std::string& out, std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    put32(out, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                                                static_cast<uInt>(body.size()))));
}

/// A PNG with the given IHDR and one IDAT chunk of `idat` bytes as given (not checked).
std::string png_bytes(std::uint32_t w, std::uint32_t h, int depth, const std::string& idat) {
    std::string out = "\x89PNG\r\n\x1a\n";
    std::string ihdr;
    put32(ihdr, w);
    put32(ihdr, h);
    ihdr += static_cast<char>(depth);
    ihdr += std::string("\0\0\0\0", 4);  // gray, deflate, no filter, not interlaced
    chunk(out, "IHDR", ihdr);
    chunk(out, "IDAT", idat);
    chunk(out, "IEND", "");
    return out;
}

std::string zlib_bytes(const std::string& raw) {
    uLongf n = compressBound(raw.size());
    std::string out(n, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(out.data()), &n,
                        reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 9),
              Z_OK);
    out.resize(n);
    return out;
}

/// A legal gray PNG of w x h pixels, all `value` (all white: 1 at depth 1, 255 at depth 8),
/// compressed row by row as a zlib bomb is.
std::string uniform_png(std::uint32_t w, std::uint32_t h, int depth, unsigned char value) {
    const std::size_t row_bytes = (static_cast<std::size_t>(w) * depth + 7) / 8;
    std::string row(1 + row_bytes, static_cast<char>(value));
    row[0] = 0;  // filter: none
    z_stream z{};
    EXPECT_EQ(deflateInit(&z, 9), Z_OK);
    std::string out;
    std::vector<unsigned char> buf(1 << 16);
    for (std::uint32_t y = 0; y <= h; ++y) {
        const bool last = y == h;
        z.next_in = reinterpret_cast<Bytef*>(row.data());
        z.avail_in = last ? 0 : static_cast<uInt>(row.size());
        do {
            z.next_out = buf.data();
            z.avail_out = static_cast<uInt>(buf.size());
            deflate(&z, last ? Z_FINISH : Z_NO_FLUSH);
            out.append(reinterpret_cast<char*>(buf.data()), buf.size() - z.avail_out);
        } while (z.avail_out == 0);
    }
    deflateEnd(&z);
    return png_bytes(w, h, depth, out);
}

// --- memory -----------------------------------------------------------------------------------

/// The peak resident set since the last reset_peak(), bytes (Linux: /proc/self/status VmHWM,
/// reset through /proc/self/clear_refs); getrusage's maxrss when the reset is not available.
bool reset_peak() {
    std::ofstream f("/proc/self/clear_refs");
    f << "5";
    f.flush();
    return static_cast<bool>(f);
}
double status_kb(const char* key) {
    std::ifstream f("/proc/self/status");
    std::string line;
    while (std::getline(f, line)) {
        if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::strlen(key))) * 1024.0;
    }
    return 0.0;
}
double peak_bytes() {
    const double hwm = status_kb("VmHWM:");
    if (hwm > 0) return hwm;
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) * 1024.0;
}

/// How much the resident peak grows while `f` runs, bytes (0 growth when an earlier peak was
/// higher and cannot be reset: generous for "stays low" checks).
double peak_growth(const std::function<void()>& f) {
    const bool reset = reset_peak();
    const double before = reset ? status_kb("VmRSS:") : peak_bytes();
    f();
    return peak_bytes() - before;
}

/// A budget of max_mib MiB whose estimate records the largest total it was asked about.
MemoryBudget recording_budget(double max_mib, RunMemoryPlan plan, double* largest,
                              int* calls = nullptr) {
    MemoryBudget b = run_memory_budget(static_cast<std::int64_t>(max_mib * kMiB), plan);
    auto inner = b.estimate;
    b.estimate = [inner, largest, calls](std::int64_t w, std::int64_t h, std::int64_t free,
                                         double read) {
        const double e = inner(w, h, free, read);
        *largest = std::max(*largest, e);
        if (calls != nullptr) ++*calls;
        return e;
    };
    return b;
}

class MemoryEstimate : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() /
               ("saco_memory_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& bytes) {
        const std::string path = (dir_ / name).string();
        std::ofstream(path, std::ios::binary) << bytes;
        return path;
    }
    fs::path dir_;
};

// --- the estimate ---------------------------------------------------------------------------

TEST(RunMemory, GrowsWithTheMapTheReadAndThePlanner) {
    const auto astar = make_planner("astar");
    const auto saco_planner = make_planner("saco");
    PlanContext ctx;
    ctx.limits.max_memory_bytes = std::numeric_limits<std::int64_t>::max();
    ctx.limits.max_work = std::numeric_limits<double>::infinity();  // the estimate alone
    RunMemoryPlan none;
    RunMemoryPlan with_astar;
    with_astar.planner = planner_memory(*astar, ctx, {}, {});
    RunMemoryPlan with_saco;
    with_saco.planner = planner_memory(*saco_planner, ctx, {}, {});
    for (const RunMemoryPlan* plan : {&none, &with_astar, &with_saco}) {
        double last = 0.0;
        for (const std::int64_t side : {1, 10, 100, 1000, 10000}) {
            const double e = estimate_run_memory(side, side, 0, 0.0, *plan);
            EXPECT_GT(e, last) << side;
            EXPECT_LE(estimate_run_memory(side, side + 1, 0, 0.0, *plan),
                      estimate_run_memory(side, side + 2, 0, 0.0, *plan));
            // The read's own bytes, more free cells (a colony's rows): never less.
            EXPECT_LE(e, estimate_run_memory(side, side, 0, 1e9, *plan));
            EXPECT_LE(e, estimate_run_memory(side, side, side * side, 0.0, *plan));
            last = e;
        }
    }
    // A loaded map holds its grids, and the planner comes on top; no whole-map clearance field
    // is counted (the metrics compute the path's cells only).
    EXPECT_GE(estimate_run_memory(1000, 1000, 0, 0.0, none), kInflationBytesPerCell * 1e6);
    EXPECT_LT(estimate_run_memory(1000, 1000, 0, 0.0, none), kClearanceBytesPerCell * 1e6);
    EXPECT_GT(estimate_run_memory(1000, 1000, 0, 0.0, with_astar),
              kLoadedMapBytesPerCell * 1e6 + astar->memory_estimate({1000, 1000}, ctx) - 1.0);
    // The colony's rows grow with the free cells.
    EXPECT_GT(estimate_run_memory(1000, 1000, 1000000, 0.0, with_saco),
              estimate_run_memory(1000, 1000, 0, 0.0, with_saco));
    // A cost layer: its byte a cell held, and the inflation's distance transform beside the map.
    RunMemoryPlan costed = with_astar;
    costed.cost_layer = true;
    EXPECT_GE(estimate_run_memory(1000, 1000, 0, 0.0, costed),
              estimate_run_memory(1000, 1000, 0, 0.0, with_astar) + kCostLayerBytesPerCell * 1e6);
    EXPECT_GE(estimate_run_memory(1000, 1000, 0, 0.0, costed),
              (kLoadedMapBytesPerCell + kCostLayerBytesPerCell + kClearanceBytesPerCell) * 1e6);
    RunMemoryPlan picture = with_astar;
    picture.picture_px = 1600;
    EXPECT_GT(estimate_run_memory(10, 10, 0, 0.0, picture), kPictureBytesPerPixel * 1600 * 1600);
}

TEST(RunMemory, APlannerOverTheLimitAloneGivesItsOwnMessage) {
    const auto astar = make_planner("astar");
    PlanContext ctx;
    ctx.limits.max_memory_bytes = 1 << 20;
    RunMemoryPlan plan;
    plan.planner = planner_memory(*astar, ctx, {}, {});
    const MemoryBudget b = run_memory_budget(ctx.limits.max_memory_bytes, plan);
    try {
        b.check(1000, 1000, 0, 0.0, "m.map");
        FAIL() << "not refused";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("astar: needs about"), std::string::npos) << e.what();
    }
    // Under the planner's limit but not the run's: the run's message, naming the map and size.
    // A* on 1000 x 1000: 34 MB; with the loaded map (3 MB) over 34 MiB.
    ctx.limits.max_memory_bytes = 34 << 20;
    plan.planner = planner_memory(*astar, ctx, {}, {});
    const MemoryBudget run = run_memory_budget(ctx.limits.max_memory_bytes, plan);
    EXPECT_LT(astar->memory_estimate({1000, 1000}, ctx), 34 * kMiB);
    try {
        run.check(1000, 1000, 0, 0.0, "m.map");
        FAIL() << "not refused";
    } catch (const LimitError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("m.map: a 1000x1000 map needs about", 0), 0u) << m;
        EXPECT_NE(m.find("over the limit of 34 MiB"), std::string::npos) << m;
    }
}

// A colony's work bound is decided by the map's size alone: the budget refuses it from the
// header, with no memory limit too (the estimate runs whenever a planner is known), before a
// PNG of 8192 x 8192 pixels is inflated.
TEST_F(MemoryEstimate, WorkLimitIsCheckedFromTheHeaderWithoutAMemoryLimit) {
    const auto colony = make_planner("aco");
    PlanContext ctx;
    ctx.limits.max_memory_bytes = std::numeric_limits<std::int64_t>::max();
    ctx.limits.max_work = 1e9;
    RunMemoryPlan plan;
    plan.planner = planner_memory(*colony, ctx, {}, {});
    PlanningMapOptions o;
    o.read.memory = run_memory_budget(ctx.limits.max_memory_bytes, plan);
    EXPECT_FALSE(o.read.memory.limited());
    const std::string path = write("big.png", uniform_png(8192, 8192, 1, 1));
    const auto t0 = std::chrono::steady_clock::now();
    try {
        load_planning_map(path, o);
        FAIL() << "not refused";
    } catch (const LimitError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("big.png: aco: ants x iterations x cells = 40 x 60 x 67108864"),
                  std::string::npos)
            << m;
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
    // Under the bound, the same budget lets the map be read.
    ctx.limits.max_work = 1e12;
    plan.planner = planner_memory(*colony, ctx, {}, {});
    o.read.memory = run_memory_budget(ctx.limits.max_memory_bytes, plan);
    EXPECT_EQ(load_planning_map(write("small.png", uniform_png(64, 64, 1, 1)), o).width(), 64);
}

// The estimate is at least what a run takes: load_planning_map (inflated, clearance field) and
// a plan on a real map, measured by the resident peak's growth.
// Sanitizer runtimes add shadow memory and redzones to every allocation: resident growth there
// is not the program's, so the comparison with the estimate runs in uninstrumented builds.
using test::kInstrumented;

TEST(RunMemory, CoversARealRun) {
    if (kInstrumented) GTEST_SKIP() << "sanitizer build: resident memory includes shadow memory";
    for (const char* name : {"astar", "saco", "turn-astar"}) {
        ParamOverrides params;
        if (std::string(name) == "saco") params = {{"iterations", "5"}, {"ants", "10"}};
        const auto planner = make_planner(name, params);
        PlanContext ctx;
        RunMemoryPlan plan;
        plan.planner = planner_memory(*planner, ctx, {}, {});
        double estimate = 0.0;
        PlanningMapOptions options;
        options.inflate = 0.5;
        options.read.memory = recording_budget(1 << 20, plan, &estimate);
        const double grown = peak_growth([&] {
            const PlanningMap map =
                load_planning_map(test::map_path("movingai/Berlin_0_512.map"), options);
            Cell start{-1, -1}, goal{-1, -1};
            for (CellIndex i = 0; i < map.grid.size(); ++i) {
                if (!map.grid.is_free(map.grid.cell(i))) continue;
                if (start.x < 0) start = map.grid.cell(i);
                goal = map.grid.cell(i);
            }
            const Problem p{map.grid, start, goal, {}, {}};
            // Solved or not, the planner takes its tables (the endpoints are free).
            planner->plan(p, ctx);
        });
        EXPECT_GT(estimate, 0.0);
        std::printf("%s: estimate %.1f MiB, grew %.1f MiB\n", name, estimate / kMiB, grown / kMiB);
        EXPECT_GE(estimate, grown)
            << name << ": estimate " << estimate / kMiB << " MiB, grew " << grown / kMiB << " MiB";
    }
}

// --- the readers ------------------------------------------------------------------------------

TEST_F(MemoryEstimate, ReadMapRefusesAFileOverTheLimitBeforeReadingIt) {
    const std::string path = write("big.txt", std::string(3 << 20, '0'));
    MapReadOptions o;
    o.memory.max_bytes = 1 << 20;
    try {
        read_map(path, o);
        FAIL() << "not refused";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("the file (3145728 bytes) needs about"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(MemoryEstimate, EachReaderChecksTheExactSizeBeforeAllocating) {
    struct Case {
        const char* file;
        std::string bytes;
        std::int64_t w, h;
    };
    std::string matrix;
    for (int y = 0; y < 30; ++y) matrix += "0 1 0 0\n# a comment\n";
    std::string movingai = "type octile\nheight 3\nwidth 5\nmap\n";
    for (int y = 0; y < 3; ++y) movingai += ".....\n";
    const std::vector<Case> cases = {
        {"m.txt", matrix, 4, 30},
        {"m.map", movingai, 5, 3},
        {"p5.pgm", "P5\n6 2\n255\n" + std::string(12, '\xff'), 6, 2},
        {"p2.pgm", "P2\n2 2\n255\n0 0\n255 255\n", 2, 2},
        {"i.png", uniform_png(7, 3, 8, 255), 7, 3},
    };
    for (const Case& c : cases) {
        const std::string path = write(c.file, c.bytes);
        std::int64_t seen_w = 0, seen_h = 0;
        double seen_read = 0.0;
        MapReadOptions o;
        o.memory.max_bytes = 1 << 30;
        o.memory.estimate = [&](std::int64_t w, std::int64_t h, std::int64_t, double read) {
            if (w > 1) seen_w = w, seen_h = h, seen_read = read;  // not check_file's 1x1
            return read;
        };
        const LoadedMap m = read_map(path, o);
        EXPECT_EQ(seen_w, c.w) << c.file;
        EXPECT_EQ(seen_h, c.h) << c.file;
        // The reader counts the file it holds and the grid.
        EXPECT_GE(seen_read, static_cast<double>(c.bytes.size() + c.w * c.h)) << c.file;
        EXPECT_EQ(m.grid.width(), c.w) << c.file;
        // Over the limit: refused, naming the size.
        o.memory.estimate = [](std::int64_t, std::int64_t, std::int64_t, double read) {
            return read;
        };
        o.memory.max_bytes = static_cast<std::int64_t>(seen_read) - 1;
        try {
            read_map(path, o);
            ADD_FAILURE() << c.file << " not refused";
        } catch (const LimitError& e) {
            const std::string dims = std::to_string(c.w) + "x" + std::to_string(c.h) + " map";
            EXPECT_NE(std::string(e.what()).find(dims), std::string::npos) << e.what();
        }
    }
}

// A header declaring a huge map is refused from the header: the process's resident peak stays
// far below the grid's size.
TEST_F(MemoryEstimate, HugeDeclaredSizesAreRefusedBeforeTheGrid) {
    MapReadOptions o;
    o.max_cells = 2'000'000'000;
    o.memory.max_bytes = 64 << 20;
    const std::vector<std::pair<const char*, std::string>> files = {
        {"huge.map", "type octile\nheight 40000\nwidth 40000\nmap\n....\n"},
        {"huge.pgm", "P2\n40000 40000\n255\n0 0 0\n"},
        // 40000 x 40000 at 1 bit: 200 MB of samples, deflated legally (~200 KB).
        {"huge.png", uniform_png(40000, 40000, 1, 0xff)},
    };
    for (const auto& [file, bytes] : files) {
        const std::string path = write(file, bytes);
        std::string message;
        const double grown = peak_growth([&] {
            try {
                read_map(path, o);
            } catch (const LimitError& e) {
                message = e.what();
            }
        });
        EXPECT_NE(message.find("40000x40000 map needs about"), std::string::npos)
            << file << ": " << message;
        EXPECT_LT(grown, 32 * kMiB) << file;  // the grid alone would be 1.6 GB
    }
}

// IDAT data that cannot inflate to the declared size (deflate: at most 1032:1) is a forged or
// truncated file, refused before a row is decoded or the grid allocated, whatever the limits.
TEST_F(MemoryEstimate, APngItsDataCannotHoldIsRefusedBeforeInflating) {
    const std::string forged = png_bytes(8192, 8192, 8, zlib_bytes(std::string(16, '\0')));
    ASSERT_LT(forged.size(), 80u);
    std::string message;
    const double grown = peak_growth([&] {
        try {
            decode_png_occupancy(forged, "forged.png");
        } catch (const ParseError& e) {
            message = e.what();
        }
    });
    EXPECT_NE(message.find("truncated or forged PNG"), std::string::npos) << message;
    EXPECT_NE(message.find("8192x8192"), std::string::npos) << message;
    EXPECT_LT(grown, 32 * kMiB);  // the grid alone would be 64 MiB
    // A real zlib bomb of the same size is legal and decodes at about its grid's cost.
    const std::string bomb = uniform_png(8192, 8192, 8, 255);
    EXPECT_LT(bomb.size(), 100000u);
    double estimate = 0.0;
    MemoryBudget budget = recording_budget(4096, {false, nullptr, 0, 0.0}, &estimate);
    const double decoded = peak_growth([&] {
        const OccupancyImage image =
            decode_png_occupancy(bomb, "bomb.png", {}, kDefaultMaxCells, &budget);
        EXPECT_EQ(image.grid.blocked_count(), 0);
        EXPECT_TRUE(image.unknown.empty());
    });
    EXPECT_LT(decoded, 8192.0 * 8192.0 + 32 * kMiB);
    EXPECT_GE(estimate, decoded);
    // With a limit below that: refused from the header.
    budget.max_bytes = 32 << 20;
    EXPECT_THROW(decode_png_occupancy(bomb, "bomb.png", {}, kDefaultMaxCells, &budget), LimitError);
}

TEST_F(MemoryEstimate, LoadPlanningMapChecksScenesAndTheFreeCells) {
    // A scene: its declared extent and cell size, before rasterising.
    const std::string scene =
        write("s.json", R"({"cell_size": 0.01, "bounds": [0, 0, 100, 100], "obstacles": []})");
    PlanningMapOptions options;
    options.read.max_cells = 1'000'000'000;
    options.read.memory.max_bytes = 16 << 20;
    try {
        load_planning_map(scene, options);
        FAIL() << "not refused";
    } catch (const LimitError& e) {
        EXPECT_NE(std::string(e.what()).find("10000x10000 map needs about"), std::string::npos)
            << e.what();
    }
    // After the read, the free cells count: a colony's rows on an open map.
    const auto saco_planner = make_planner("saco");
    PlanContext ctx;
    RunMemoryPlan plan;
    plan.planner = planner_memory(*saco_planner, ctx, {}, {});
    std::vector<std::int64_t> free_seen;
    PlanningMapOptions o2;
    o2.read.memory = run_memory_budget(1 << 30, plan);
    auto inner = o2.read.memory.estimate;
    o2.read.memory.estimate = [&](std::int64_t w, std::int64_t h, std::int64_t free, double r) {
        free_seen.push_back(free);
        return inner(w, h, free, r);
    };
    load_planning_map(test::map_path("movingai/empty-48-48.map"), o2);
    ASSERT_FALSE(free_seen.empty());
    EXPECT_EQ(free_seen.back(), 48 * 48);
}

}  // namespace
}  // namespace saco
