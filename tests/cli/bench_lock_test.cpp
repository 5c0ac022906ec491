// `saco bench`: one process per folder. Two benches started on one `--out DIR`, or two
// `--resume DIR`, race for DIR/.lock: every time one is refused at once (exit 1, one `error:`
// line naming the winner's pid) and the other completes with the runs log of an undisturbed
// bench. Also: a stale lock file, a lock held under a dead pid, and what a resume reports
// (completed runs, a cut last line, duplicated run lines, pending runs).
//
// No timing: the two children are started back to back and either may win, but the winner
// cannot finish before the loser has tried. Each child's stdout is a pipe filled to the brim
// beforehand, so the winner blocks when it prints its summary (it holds the lock until its
// end, the summary included) until the test has seen the loser exit and drains the pipe.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "saco/experiment/run_log.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::CliRun;
using test::slurp;

constexpr std::size_t kRuns = 6;  // 2 planners x 1 problem x 3 seeds
constexpr int kRaces = 20;
constexpr auto kPatience = std::chrono::seconds(60);  // a hang fails the test, not the suite

// --- children whose stdout is a full pipe
// ---------------------------------------------------------

/// A pipe whose buffer is full: a child writing into it blocks until the test reads.
struct FullPipe {
    int read_fd = -1, write_fd = -1;
    std::size_t filler = 0;  ///< bytes in it before the child wrote any

    FullPipe() {
        int fds[2];
        if (::pipe2(fds, O_CLOEXEC) != 0) return;
        read_fd = fds[0];
        write_fd = fds[1];
        ::fcntl(write_fd, F_SETFL, O_NONBLOCK);
        const std::string block(4096, '#');
        for (std::size_t chunk : {block.size(), std::size_t{1}}) {
            for (;;) {
                const ssize_t n = ::write(write_fd, block.data(), chunk);
                if (n <= 0) break;
                filler += static_cast<std::size_t>(n);
            }
        }
        ::fcntl(write_fd, F_SETFL, 0);  // the child's writes block
    }
    ~FullPipe() {
        if (read_fd >= 0) ::close(read_fd);
        if (write_fd >= 0) ::close(write_fd);
    }
    FullPipe(const FullPipe&) = delete;
    FullPipe& operator=(const FullPipe&) = delete;
};

struct Child {
    pid_t pid = -1;
    FullPipe out;
    fs::path err;
    bool done = false;
    int status = 0;
};

/// Starts `saco ARGS` (no shell): no standard input, stdout the child's full pipe, stderr a file.
void start(Child& c, const std::vector<std::string>& args, const fs::path& err) {
    c.err = err;
    std::vector<std::string> argv_s{SACO_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, c.out.write_fd, 1);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&c.pid, SACO_EXE, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) c.pid = -1;
    ::close(c.out.write_fd);  // the child has its own: EOF once it ends
    c.out.write_fd = -1;
}

/// Whether the child is blocked writing into its full stdout (Linux: /proc/PID/wchan; false
/// where the kernel does not say, and the race then waits for the first exit alone).
bool parked(const Child& c) {
    return slurp("/proc/" + std::to_string(c.pid) + "/wchan").find("pipe_write") !=
           std::string::npos;
}

bool poll_exit(Child& c) {
    if (!c.done && ::waitpid(c.pid, &c.status, WNOHANG) == c.pid) c.done = true;
    return c.done;
}

/// Reads the child's stdout to its end; false when it does not end in time.
bool drain(Child& c, std::string& text, std::chrono::steady_clock::time_point deadline) {
    char buf[65536];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
            deadline - std::chrono::steady_clock::now());
        if (left.count() <= 0) return false;
        pollfd p{c.out.read_fd, POLLIN, 0};
        if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
        const ssize_t n = ::read(c.out.read_fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return true;
        text.append(buf, static_cast<std::size_t>(n));
    }
}

struct Outcome {
    pid_t pid = -1;
    CliRun run;
};

/// Starts two children back to back and lets them race. Returns them in start order.
std::pair<Outcome, Outcome> race(const std::vector<std::string>& args, const fs::path& capture) {
    Child a, b;
    start(a, args, capture / "a.stderr");
    start(b, args, capture / "b.stderr");
    EXPECT_GT(a.pid, 0);
    EXPECT_GT(b.pid, 0);
    const auto deadline = std::chrono::steady_clock::now() + kPatience;
    // The loser ends first: the winner blocks on its stdout until the pipes are drained. Both
    // blocked there means both got past the lock (then they are drained and both complete).
    while (a.pid > 0 && b.pid > 0 && !poll_exit(a) && !poll_exit(b) && !(parked(a) && parked(b)) &&
           std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::pair<Outcome, Outcome> out;
    Child* children[] = {&a, &b};
    Outcome* outcomes[] = {&out.first, &out.second};
    for (int i = 0; i < 2; ++i) {
        Child& c = *children[i];
        Outcome& o = *outcomes[i];
        o.pid = c.pid;
        if (c.pid <= 0) continue;
        std::string text;
        if (!drain(c, text, deadline)) {
            ::kill(c.pid, SIGKILL);
            o.run.err = "timed out\n";
        }
        if (!c.done) {
            ::waitpid(c.pid, &c.status, 0);
            c.done = true;
        }
        o.run.code = WIFEXITED(c.status) ? WEXITSTATUS(c.status) : -1;
        o.run.out = text.size() >= c.out.filler ? text.substr(c.out.filler) : text;
        o.run.err += slurp(c.err);
    }
    return out;
}

// --- the runs log
// ----------------------------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) out.push_back(line);
    return out;
}

/// The runs of a runs log by key, without their timing; every line whole JSON, each run once.
std::map<std::string, json> runs_by_key(const fs::path& file) {
    const std::string text = slurp(file);
    EXPECT_TRUE(!text.empty() && text.back() == '\n') << file << " ends in a partial line";
    const auto lines = lines_of(text);
    std::map<std::string, json> by_key;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const json j = json::parse(lines[i], nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << file << ":" << i + 1 << " is not JSON";
        if (j.is_discarded()) continue;
        EXPECT_EQ(j.value("record", ""), i == 0 ? "header" : "run") << file << ":" << i + 1;
        if (i == 0) continue;
        json det = j;
        det["stats"].erase("runtime_ms");
        det["stats"].erase("setup_ms");
        for (const char* phase : {"load_ms", "smooth_ms", "metrics_ms"}) det["stats"].erase(phase);
        det.erase("cold_runtime_ms");
        EXPECT_TRUE(by_key.emplace(j.at("key").dump(), det).second)
            << file << ":" << i + 1 << ": run listed twice";
    }
    EXPECT_EQ(by_key.size() + 1, lines.size()) << file;
    return by_key;
}

class BenchLock : public test::CliTest {
  protected:
    void SetUp() override {
        CliTest::SetUp();
        request_ = file("lock.json", R"({"name": "lock", "planners": [
            {"planner": "aco", "label": "ACO", "params": {"ants": 4, "iterations": 6}}, "astar"],
          "maps": [{"file": ")" + test::map_path("classic/classic10.txt") +
                                         R"(", "label": "c10"}],
          "seeds": {"count": 3}, "threads": 1,
          "outputs": {"pictures": false, "ompl": false}})");
        reference_ = dir_ / "ref";
        const CliRun r = saco("bench " + request_ + " --out " + reference_.string() + " --quiet");
        ASSERT_EQ(r.code, 0) << r.err;
        expected_ = runs_by_key(reference_ / "runs.jsonl");
        ASSERT_EQ(expected_.size(), kRuns);
    }

    /// A copy of the reference bench, interrupted: its runs log is a runs.jsonl.part holding
    /// the header, the first `keep` runs, then `extra` (e.g. half a line: a kill mid-write).
    void make_interrupted(const fs::path& out, std::size_t keep, const std::string& extra) const {
        fs::create_directories(out);
        for (const char* f : {"header.json", "request.json"})
            fs::copy_file(reference_ / f, out / f);
        const auto lines = lines_of(slurp(reference_ / "runs.jsonl"));
        std::string text;
        for (std::size_t i = 0; i <= keep; ++i) text += lines[i] + "\n";
        std::ofstream(out / "runs.jsonl.part", std::ios::binary) << text << extra;
    }
    std::string run_line(std::size_t k) const {
        return lines_of(slurp(reference_ / "runs.jsonl")).at(k + 1);
    }

    /// One is refused naming the other's pid, the other completes; the folder then holds the
    /// runs of an undisturbed bench.
    void expect_one_refused(const std::pair<Outcome, Outcome>& r, const fs::path& out,
                            int race) const {
        const bool first_won = r.first.run.code == 0;
        const Outcome& winner = first_won ? r.first : r.second;
        const Outcome& loser = first_won ? r.second : r.first;
        ASSERT_EQ(winner.run.code, 0) << "race " << race << ": " << winner.run.err;
        ASSERT_EQ(loser.run.code, 1)
            << "race " << race << ": neither was refused: " << loser.run.err;
        EXPECT_EQ(loser.run.err, "error: '" + out.string() +
                                     "' is in use by another saco bench (pid " +
                                     std::to_string(winner.pid) +
                                     "): wait for it to end or use another folder (--out)\n")
            << "race " << race;
        EXPECT_TRUE(loser.run.out.empty()) << loser.run.out;
        EXPECT_NE(winner.run.out.find("runs in"), std::string::npos) << winner.run.out;
        EXPECT_FALSE(fs::exists(out / "runs.jsonl.part")) << "race " << race;
        EXPECT_EQ(runs_by_key(out / "runs.jsonl"), expected_) << "race " << race;
        const json summary = json::parse(slurp(out / "summary.json"));
        EXPECT_EQ(summary.at("complete"), true);
        EXPECT_EQ(summary.at("completed_runs"), kRuns);
    }

    std::string request_;
    fs::path reference_;
    std::map<std::string, json> expected_;
};

// --- races ---------------------------------------------------------------------------------------

TEST_F(BenchLock, TwoBenchesOnOneFolderOneIsRefused) {
    for (int k = 0; k < kRaces; ++k) {
        const fs::path out = dir_ / ("race" + std::to_string(k));
        const auto r = race({"bench", request_, "--out", out.string(), "--no-pictures"}, dir_);
        expect_one_refused(r, out, k);
        if (HasFatalFailure()) return;
    }
}

TEST_F(BenchLock, TwoResumesOfOneFolderOneIsRefused) {
    const std::string cut = run_line(2).substr(0, run_line(2).size() / 2);
    for (int k = 0; k < kRaces; ++k) {
        const fs::path out = dir_ / ("resume" + std::to_string(k));
        make_interrupted(out, 2, cut);
        const std::string before = slurp(out / "runs.jsonl.part");
        const auto r = race({"bench", "--resume", out.string(), "--no-pictures"}, dir_);
        expect_one_refused(r, out, k);
        if (HasFatalFailure()) return;
        // The completed runs were kept as they were, the cut line dropped, the rest run once.
        const std::string log = slurp(out / "runs.jsonl");
        EXPECT_EQ(log.rfind(before.substr(0, before.size() - cut.size()), 0), 0u);
        const Outcome& winner = r.first.run.code == 0 ? r.first : r.second;
        EXPECT_EQ(winner.run.err, "resume '" + out.string() +
                                      "': 2 of 6 runs completed in runs.jsonl.part, 4 pending; "
                                      "cut a partial last line (" +
                                      std::to_string(cut.size()) +
                                      " bytes, a run cut off mid-write: it runs again)\n");
    }
}

// --- the lock file -------------------------------------------------------------------------------

/// The pid of a process that has ended (and been reaped).
pid_t dead_pid(const fs::path& scratch) {
    const pid_t pid =
        test::spawn_saco({"--version"}, scratch / "v.stdout", scratch / "v.stderr", {});
    int status = 0;
    ::waitpid(pid, &status, 0);
    return pid;
}

TEST_F(BenchLock, AStaleLockFileIsTakenOver) {
    // A lock file left by a bench that was killed: the kernel released its lock with it.
    const fs::path out = dir_ / "out";
    make_interrupted(out, 2, "");
    const pid_t dead = dead_pid(dir_);
    std::ofstream(out / ".lock") << dead << "\n";
    const CliRun r = saco("bench --resume " + out.string() + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(runs_by_key(out / "runs.jsonl"), expected_);
    EXPECT_TRUE(fs::exists(out / ".lock"));                        // never deleted
    EXPECT_NE(slurp(out / ".lock"), std::to_string(dead) + "\n");  // the new owner's pid
    // A fresh bench into the finished folder takes it too.
    EXPECT_EQ(saco("bench " + request_ + " --out " + out.string() + " --quiet").code, 0);
}

TEST_F(BenchLock, ALockHeldUnderADeadPidClaimsNoLiveHolder) {
    const fs::path out = dir_ / "out";
    make_interrupted(out, 2, "");
    const std::string part = slurp(out / "runs.jsonl.part");
    const int fd = ::open((out / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const auto holder_writes = [&](const std::string& text) {
        ASSERT_EQ(::ftruncate(fd, 0), 0);
        ASSERT_EQ(::pwrite(fd, text.data(), text.size(), 0), static_cast<ssize_t>(text.size()));
    };
    // The pid the file names has ended (held by a process that passed the descriptor on, or
    // one in another pid namespace): the message says so and names no live holder.
    const pid_t dead = dead_pid(dir_);
    holder_writes(std::to_string(dead) + "\n");
    for (const std::string& args :
         {"bench --resume " + out.string(), "bench " + request_ + " --out " + out.string()}) {
        const CliRun r = saco(args);
        EXPECT_EQ(r.code, 1) << r.err;
        EXPECT_EQ(r.err, "error: '" + out.string() +
                             "' is in use by another process: " + (out / ".lock").string() +
                             " is locked, but the pid it names (" + std::to_string(dead) +
                             ") is not running here (a saco bench on another machine or in "
                             "another container?)\n");
    }
    holder_writes("");
    EXPECT_NE(saco("bench --resume " + out.string()).err.find("it names no pid"),
              std::string::npos);
    // A running holder is named.
    holder_writes(std::to_string(::getpid()) + "\n");
    const CliRun r = saco("bench --resume " + out.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(
        r.err.find("is in use by another saco bench (pid " + std::to_string(::getpid()) + ")"),
        std::string::npos)
        << r.err;
    // Refused before anything in the folder was touched.
    EXPECT_EQ(slurp(out / "runs.jsonl.part"), part);
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    ::close(fd);  // released: the bench can go on
    EXPECT_EQ(saco("bench --resume " + out.string() + " --quiet").code, 0);
    EXPECT_EQ(runs_by_key(out / "runs.jsonl"), expected_);
}

TEST_F(BenchLock, AFolderThatHoldsNoBenchIsRefusedUntouched) {
    fs::create_directories(dir_ / "empty");
    const CliRun r = saco("bench --resume " + (dir_ / "empty").string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.err.find("holds no bench to resume"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::is_empty(dir_ / "empty"));
}

// --- what a resume finds -------------------------------------------------------------------------

TEST_F(BenchLock, ResumeDropsDuplicatedRunLinesAndSaysSo) {
    // What two benches writing one log (saco before the lock) left: runs listed twice.
    const fs::path out = dir_ / "out";
    make_interrupted(out, 3, run_line(1) + "\n" + run_line(0) + "\n" + run_line(1) + "\n");
    const CliRun r = saco("bench --resume " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "resume '" + out.string() +
                         "': 3 of 6 runs completed in runs.jsonl.part, 3 pending; dropped 3 "
                         "duplicated run lines (the first line of each run kept)\n");
    EXPECT_NE(r.out.find("3 runs in"), std::string::npos) << r.out;
    EXPECT_EQ(runs_by_key(out / "runs.jsonl"), expected_);
}

TEST_F(BenchLock, ResumeOfAFinishedBenchSaysNothingIsPending) {
    const fs::path out = dir_ / "out";
    ASSERT_EQ(saco("bench " + request_ + " --out " + out.string() + " --quiet").code, 0);
    const CliRun r = saco("bench --resume " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err,
              "resume '" + out.string() + "': 6 of 6 runs completed in runs.jsonl, 0 pending\n");
    EXPECT_TRUE(saco("bench --resume " + out.string() + " --quiet").err.empty());
}

TEST(RunLogText, KeepsWholeLinesWithoutTheDroppedRuns) {
    const std::string text =
        "{\"record\": \"header\"}\n"
        "{\"record\": \"run\", \"key\": 1}\n"
        "{\"record\": \"run\", \"key\": 2}\n"
        "{\"record\": \"run\", \"key\": 1}\n"
        "{\"record\": \"run\", \"key\": 3}\n"
        "{\"record\": \"run\", \"ke";
    const experiment::RunLog log = experiment::parse_run_log(text, "log");
    ASSERT_EQ(log.runs.size(), 4u);
    EXPECT_EQ(experiment::kept_run_log_text(text, log, {}), text.substr(0, text.rfind('\n') + 1));
    EXPECT_EQ(experiment::kept_run_log_text(text, log, {2}),
              "{\"record\": \"header\"}\n"
              "{\"record\": \"run\", \"key\": 1}\n"
              "{\"record\": \"run\", \"key\": 2}\n"
              "{\"record\": \"run\", \"key\": 3}\n");
    EXPECT_EQ(experiment::kept_run_log_text(text, log, {0, 3}),
              "{\"record\": \"header\"}\n"
              "{\"record\": \"run\", \"key\": 2}\n"
              "{\"record\": \"run\", \"key\": 1}\n");
}

}  // namespace
}  // namespace saco
