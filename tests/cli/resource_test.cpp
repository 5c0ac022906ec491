// Resource exhaustion (docs/hardening.md, "Faults"): saco run in a child under setrlimit
// (RLIMIT_AS as `ulimit -v`, RLIMIT_FSIZE as `ulimit -f`) ends with exit 0, or exit 1 and one
// `error:` line; never a signal or a hang, never a temporary file left behind, and a bench
// stopped by the limit can be resumed to the same runs.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
using test::slurp;

constexpr rlim_t kMiB = 1024 * 1024;

struct Limits {
    rlim_t address_space = RLIM_INFINITY;  ///< RLIMIT_AS, bytes
    rlim_t file_size = RLIM_INFINITY;      ///< RLIMIT_FSIZE, bytes
};

struct Outcome {
    int code = -1;   ///< exit code, -1 when killed
    int signal = 0;  ///< the signal that ended it
    bool hung = false;
    std::string out, err;
};

std::string describe(const std::vector<std::string>& args, const Limits& l) {
    std::string s = "saco";
    for (const auto& a : args) s += " " + a;
    if (l.address_space != RLIM_INFINITY) s += "  [AS " + std::to_string(l.address_space) + "]";
    if (l.file_size != RLIM_INFINITY) s += "  [FSIZE " + std::to_string(l.file_size) + "]";
    return s;
}

/// Runs `saco ARGS` in a child with the limits set between fork and exec (only async-signal-safe
/// calls there), stdout and stderr into files of `scratch`. A child still running after 10 s is
/// killed and reported as hung.
Outcome run_limited(const std::vector<std::string>& args, const Limits& limits,
                    const fs::path& scratch) {
    std::vector<std::string> argv_s{SACO_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    const std::string out = (scratch / ".out").string(), err = (scratch / ".err").string();
    rlimit stack{};
    ::getrlimit(RLIMIT_STACK, &stack);
    // Threads get stacks of RLIMIT_STACK's size: fixed here so the limits below mean the same
    // on every machine.
    stack.rlim_cur = std::min<rlim_t>(8 * kMiB, stack.rlim_max);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int in_fd = ::open("/dev/null", O_RDONLY);
        const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(126);
        ::dup2(in_fd, 0);
        ::dup2(out_fd, 1);
        ::dup2(err_fd, 2);
        ::setrlimit(RLIMIT_STACK, &stack);
        const rlimit as{limits.address_space, limits.address_space};
        const rlimit fsize{limits.file_size, limits.file_size};
        if (limits.address_space != RLIM_INFINITY) ::setrlimit(RLIMIT_AS, &as);
        if (limits.file_size != RLIM_INFINITY) ::setrlimit(RLIMIT_FSIZE, &fsize);
        ::signal(SIGXFSZ, SIG_DFL);  // as a shell leaves it: saco itself must ignore it
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    Outcome o;
    if (pid < 0) {
        o.err = std::string("fork failed: ") + std::strerror(errno);
        return o;
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    int status = 0;
    for (;;) {
        const pid_t r = ::waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (std::chrono::steady_clock::now() > deadline) {
            o.hung = true;
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (WIFEXITED(status)) o.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) o.signal = WTERMSIG(status);
    o.out = slurp(out);
    o.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return o;
}

/// Names under `dir` (recursively) that hold ".tmp-": temporary files left behind.
std::vector<std::string> temporaries(const fs::path& dir) {
    std::vector<std::string> left;
    if (!fs::exists(dir)) return left;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.find(".tmp-") != std::string::npos) left.push_back(name);
    }
    return left;
}

/// Exit 0, or exit 1 with exactly one line, "error: ..."; no signal, no hang, no 127 (the
/// loader failing: the limit is below what runs saco at all).
void expect_clean_end(const Outcome& o, const std::string& what) {
    EXPECT_FALSE(o.hung) << what << ": did not end within 10 s";
    EXPECT_EQ(o.signal, 0) << what << ": killed by signal " << o.signal << "\n" << o.err;
    EXPECT_TRUE(o.code == 0 || o.code == 1) << what << ": exit " << o.code << "\n" << o.err;
    if (o.code == 1) {
        EXPECT_EQ(o.err.rfind("error: ", 0), 0u) << what << "\n" << o.err;
        EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << what << "\n" << o.err;
    }
}

class Resource : public test::CliTest {
  protected:
    Outcome run(const std::vector<std::string>& args, const Limits& limits = {}) const {
        return run_limited(args, limits, dir_);
    }

    /// The smallest address space (whole MiB) in which `saco planners` runs: the floor under
    /// which the loader itself fails, different for every build.
    rlim_t address_space_floor() const {
        rlim_t lo = 1, hi = 1024;  // MiB: lo fails, hi works
        const auto works = [&](rlim_t mib) {
            return run({"planners"}, {mib * kMiB, RLIM_INFINITY}).code == 0;
        };
        if (!works(hi)) return 0;
        while (hi - lo > 1) {
            const rlim_t mid = (lo + hi) / 2;
            (works(mid) ? hi : lo) = mid;
        }
        return hi * kMiB;
    }

    std::string request() const {
        return file("req.json", R"({"name": "limits", "threads": 2, "planner_threads": 2,
            "planners": [{"planner": "aco", "label": "A", "params": {"ants": 8, "iterations": 20}},
                         "astar"],
            "maps": [{"file": ")" + test::map_path("classic/classic10.txt") +
                                    R"(", "label": "c10"}],
            "seeds": [1, 2, 3, 4]})");
    }

    /// Each run's key with its status and grid path, from the runs log of a finished bench.
    static std::map<std::string, std::string> runs_of(const fs::path& bench) {
        std::map<std::string, std::string> runs;
        std::istringstream in(slurp(bench / "runs.jsonl"));
        std::string line;
        while (std::getline(in, line)) {
            const auto j = nlohmann::json::parse(line);
            if (j.value("record", "") != "run") continue;
            runs[j.at("key").dump()] = j.at("status").dump() + " " + j.at("path").dump();
        }
        return runs;
    }

    /// A bench stopped by a limit is finished without one: resumed when it got as far as its
    /// header, else (nothing ran) started again with the same command. It then holds the
    /// same runs as `reference`. Returns the resume's stderr.
    std::string expect_resumable(const std::string& req, const fs::path& bench,
                                 const std::map<std::string, std::string>& reference,
                                 const std::string& what) const {
        const bool started = fs::exists(bench / "header.json");
        const Outcome r =
            started ? run({"bench", req, "--resume", bench.string(), "--no-pictures"})
                    : run({"bench", req, "--out", bench.string(), "--quiet", "--no-pictures"});
        EXPECT_EQ(r.code, 0) << what << ": " << (started ? "--resume" : "rerun") << "\n" << r.err;
        EXPECT_EQ(runs_of(bench), reference) << what;
        EXPECT_EQ(temporaries(bench), std::vector<std::string>{}) << what;
        return r.err;
    }
};

struct PlanCase {
    std::vector<std::string> args;
    rlim_t max_extra_mib, step_mib;  ///< the sweep above the floor
};

// The colonies on a small map with three threads: the first worker can start and the second not
// (that once left the first waiting forever), and then everything fits. The searches on a
// 281 x 209 map across it, whose tables (2 MiB for A*, 8 MiB for turn-astar) fail at some limit.
std::vector<PlanCase> plan_cases() {
    const std::string small = test::map_path("classic/classic10.txt");
    const std::string arena = test::map_path("movingai/arena2.map");
    std::vector<PlanCase> cases;
    for (const char* colony : {"aco", "iaco", "saco"})
        cases.push_back({{"plan", small, "--planner", colony, "--threads", "3"}, 32, 1});
    for (const char* search : {"astar", "jps", "turn-astar"}) {
        cases.push_back(
            {{"plan", arena, "--start", "275,206", "--goal", "4,98", "--planner", search}, 32, 1});
    }
    return cases;
}

// From the floor up: allocations fail at every point of a run (the map, the planner's tables,
// thread stacks, the JSON), and each failure is one error line.
TEST_F(Resource, AddressSpaceLimitIsAnErrorNeverAHang) {
    if (test::kInstrumented) {
        GTEST_SKIP() << "sanitizer build: RLIMIT_AS cannot hold the shadow memory";
    }
    const rlim_t floor = address_space_floor();
    ASSERT_GT(floor, 0u) << "saco planners fails even with 1 GiB of address space";
    for (const PlanCase& c : plan_cases()) {
        const std::string planner = c.args[c.args.size() - (c.args.back() == "3" ? 3 : 1)];
        bool failed = false, succeeded = false, thread_error = false;
        // Up to 4 MiB past the first success: more room changes nothing after that.
        rlim_t stop = c.max_extra_mib;
        for (rlim_t extra = 0; extra <= stop; extra += c.step_mib) {
            std::vector<std::string> args = c.args;
            args.insert(args.end(), {"--json", path("r.json")});
            const Limits limits{floor + extra * kMiB, RLIM_INFINITY};
            const Outcome o = run(args, limits);
            const std::string what = describe(args, limits);
            expect_clean_end(o, what);
            if (o.code == 0) {
                if (!succeeded) stop = std::min(stop, extra + 4);
                succeeded = true;
                EXPECT_TRUE(fs::exists(path("r.json"))) << what;
            }
            if (o.code == 1) failed = true;
            if (o.err.find("threads") != std::string::npos) thread_error = true;
            EXPECT_EQ(temporaries(dir_), std::vector<std::string>{}) << what;
            fs::remove(path("r.json"));
        }
        // The sweep covered both sides: what fails and, with room enough, a plan.
        EXPECT_TRUE(failed) << planner << ": never failed";
        EXPECT_TRUE(succeeded) << planner << ": never succeeded";
        if (c.args.back() == "3") {
            EXPECT_TRUE(thread_error) << planner << ": no thread error";
        }
    }
}

// A bench under a low address space: exit 0 or one error line, and the folder it leaves is
// finished by --resume (bench threads and colony threads both fail at some limit).
TEST_F(Resource, BenchUnderAddressSpaceLimitCanBeResumed) {
    if (test::kInstrumented) {
        GTEST_SKIP() << "sanitizer build: RLIMIT_AS cannot hold the shadow memory";
    }
    const std::string req = request();
    ASSERT_EQ(run({"bench", req, "--out", path("ref"), "--quiet", "--no-pictures"}).code, 0);
    const auto reference = runs_of(path("ref"));
    ASSERT_EQ(reference.size(), 8u);
    const rlim_t floor = address_space_floor();
    ASSERT_GT(floor, 0u);
    bool failed = false;
    for (rlim_t extra = 0; extra <= 40; extra += 4) {
        const std::string bench = path("b" + std::to_string(extra));
        const std::vector<std::string> args{"bench", req,       "--out",
                                            bench,   "--quiet", "--no-pictures"};
        const Limits limits{floor + extra * kMiB, RLIM_INFINITY};
        const Outcome o = run(args, limits);
        const std::string what = describe(args, limits);
        expect_clean_end(o, what);
        EXPECT_EQ(temporaries(bench), std::vector<std::string>{}) << what;
        if (o.code != 1) continue;
        failed = true;
        expect_resumable(req, bench, reference, what);
    }
    EXPECT_TRUE(failed) << "no limit made the bench fail";
}

// A PNG of 84 KB declaring 8192 x 8192 white pixels (a zlib stream of one repeated row): a
// colony plan over --max-work is refused from the header, in an address space far below what
// decoding it (64 MiB of grid, 512 MiB of clearance field) would take; so is a bench over its
// max_work and a scen run on it.
TEST_F(Resource, WorkLimitRefusesALargePngBeforeDecodingIt) {
    if (test::kInstrumented) {
        GTEST_SKIP() << "sanitizer build: RLIMIT_AS cannot hold the shadow memory";
    }
    const rlim_t floor = address_space_floor();
    ASSERT_GT(floor, 0u);
    const Limits limits{floor + 48 * kMiB, RLIM_INFINITY};
    const std::string png = test::data_path("cli_bad/png_8192_white.png");
    const std::vector<std::vector<std::string>> cases = {
        {"plan", png, "--planner", "aco", "--max-work", "1e9", "--json", path("r.json")},
        {"plan", png, "--max-work", "1e9", "--max-memory", "1e15"},
        {"bench", test::data_path("cli_bad/bench_png_8192.json"), "--out", path("b")},
        {"scen", test::map_path("movingai/arena.map.scen"), "--map", png, "--planner", "saco",
         "--max-work", "1e9"},
    };
    for (const auto& args : cases) {
        const auto t0 = std::chrono::steady_clock::now();
        const Outcome o = run(args, limits);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::string what = describe(args, limits);
        expect_clean_end(o, what);
        EXPECT_EQ(o.code, 1) << what;
        EXPECT_NE(o.err.find("png_8192_white.png"), std::string::npos) << what << "\n" << o.err;
        EXPECT_NE(o.err.find(" x 67108864 = "), std::string::npos) << what << "\n" << o.err;
        EXPECT_NE(o.err.find("exceeds the work limit 1e+09"), std::string::npos) << what << "\n"
                                                                                 << o.err;
        EXPECT_LT(seconds, 2.0) << what << ": not refused from the header";
    }
    EXPECT_EQ(temporaries(dir_), std::vector<std::string>{});
}

// `ulimit -f`: the write over the limit fails (SIGXFSZ ignored), is one error line naming the
// file, and its temporary file is removed.
TEST_F(Resource, FileSizeLimitIsAWriteError) {
    const std::vector<std::string> args{"plan",   test::map_path("classic/classic10.txt"),
                                        "--json", path("r.json"),
                                        "--png",  path("r.png")};
    const Limits limits{RLIM_INFINITY, 1024};
    const Outcome o = run(args, limits);
    expect_clean_end(o, describe(args, limits));
    EXPECT_EQ(o.code, 1);
    EXPECT_NE(o.err.find("cannot write '" + path("r.")), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(std::strerror(EFBIG)), std::string::npos) << o.err;
    EXPECT_EQ(leftovers(), std::vector<std::string>{});
}

// A bench whose files outgrow `ulimit -f` at different points (its header, the runs log
// mid-line, the summaries): one error line, no temporary file, and --resume finishes it to
// the same runs; a runs log cut mid-line is recognised as such.
TEST_F(Resource, BenchOverFileSizeLimitCanBeResumed) {
    const std::string req = request();
    ASSERT_EQ(run({"bench", req, "--out", path("ref"), "--quiet", "--no-pictures"}).code, 0);
    const auto reference = runs_of(path("ref"));
    ASSERT_EQ(reference.size(), 8u);
    const auto runs_log_bytes = static_cast<rlim_t>(fs::file_size(path("ref/runs.jsonl")));
    bool cut_line = false;
    for (const rlim_t bytes : {rlim_t{512}, rlim_t{4096}, runs_log_bytes / 3, runs_log_bytes / 2,
                               runs_log_bytes - 100}) {
        const std::string bench = path("b" + std::to_string(bytes));
        const std::vector<std::string> args{"bench", req,       "--out",
                                            bench,   "--quiet", "--no-pictures"};
        const Limits limits{RLIM_INFINITY, bytes};
        const Outcome o = run(args, limits);
        const std::string what = describe(args, limits);
        expect_clean_end(o, what);
        EXPECT_EQ(o.code, 1) << what;
        EXPECT_NE(o.err.find(std::strerror(EFBIG)), std::string::npos) << what << "\n" << o.err;
        EXPECT_EQ(temporaries(bench), std::vector<std::string>{}) << what;
        const std::string resumed = expect_resumable(req, bench, reference, what);
        if (resumed.find("cut a partial last line") != std::string::npos) cut_line = true;
    }
    EXPECT_TRUE(cut_line) << "no limit cut the runs log mid-line";
}

}  // namespace
}  // namespace saco
