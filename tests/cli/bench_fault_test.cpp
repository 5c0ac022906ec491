// `saco bench` under faults: SIGINT / SIGTERM stop a bench cleanly (whole lines in the runs log,
// an interrupted summary, exit 128 + signal), kill -9 and cut lines are recovered, `--resume DIR`
// finishes the bench with the outputs of an uninterrupted one, and a folder of another request
// (or of none) is refused. Also the library side: reading a runs log back.
//
// Timing: a bench is signalled once its runs log holds a few runs (polled); nothing asserts on
// wall-clock time. The request has many short runs so runs are always left when the signal lands.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "saco/core/error.hpp"
#include "saco/experiment/run_log.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::CliRun;
using test::slurp;

// --- running saco as a child process -------------------------------------------------------------

struct Child {
    pid_t pid = -1;
    fs::path out, err;
};

/// Starts SACO_EXE with `args` in `cwd`, no shell, stdout / stderr to files in `capture`.
Child spawn_saco(const std::vector<std::string>& args, const fs::path& cwd,
                 const fs::path& capture) {
    Child c;
    c.out = capture / "child.stdout";
    c.err = capture / "child.stderr";
    c.pid = test::spawn_saco(args, c.out, c.err, cwd);
    if (c.pid < 0) c.pid = -1;
    return c;
}

/// Whether the child has ended; its wait status in *status.
bool exited(const Child& c, int* status) { return ::waitpid(c.pid, status, WNOHANG) == c.pid; }

/// Waits for the child; a generous limit so a hang fails the test instead of the suite.
CliRun wait_for(const Child& c, int status = -1) {
    CliRun r;
    if (status == -1) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
        while (!exited(c, &status)) {
            if (std::chrono::steady_clock::now() > deadline) {
                ::kill(c.pid, SIGKILL);
                ::waitpid(c.pid, &status, 0);
                r.err = "timed out\n";
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
    }
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    r.out = slurp(c.out);
    r.err += slurp(c.err);
    return r;
}

/// Complete run lines in the runs log of `dir` (the header line not counted).
std::size_t logged_runs(const fs::path& dir) {
    const std::string text = slurp(dir / "runs.jsonl.part");
    const auto lines = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    return lines > 0 ? lines - 1 : 0;
}

/// Runs `saco ARGS` in `cwd` and sends `sig` once its runs log in `out` holds `runs` runs.
/// Returns the result; `signalled` says whether the signal was sent before the bench ended.
CliRun interrupt_bench(const std::vector<std::string>& args, const fs::path& cwd,
                       const fs::path& out, int sig, const fs::path& capture,
                       std::size_t runs = 3) {
    const Child c = spawn_saco(args, cwd, capture);
    EXPECT_GT(c.pid, 0);
    if (c.pid <= 0) return {};
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int status = 0;
    while (logged_runs(out) < runs) {
        if (exited(c, &status)) return wait_for(c, status);  // ended first: the caller fails
        if (std::chrono::steady_clock::now() > deadline) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::kill(c.pid, sig);
    return wait_for(c);
}

// --- reading the outputs -------------------------------------------------------------------------

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) out.push_back(line);
    return out;
}

/// The run lines of a runs log by key, without their timing; expects whole JSON lines.
std::map<std::string, json> runs_by_key(const fs::path& file, std::size_t* lines = nullptr) {
    const std::string text = slurp(file);
    EXPECT_TRUE(text.empty() || text.back() == '\n') << file << " ends in a partial line";
    std::map<std::string, json> by_key;
    const auto all = lines_of(text);
    EXPECT_FALSE(all.empty()) << file;
    for (std::size_t i = 0; i < all.size(); ++i) {
        const json j = json::parse(all[i], nullptr, false);
        EXPECT_FALSE(j.is_discarded()) << file << ":" << i + 1 << " is not JSON";
        if (j.is_discarded()) continue;
        if (i == 0) {
            EXPECT_EQ(j.value("record", ""), "header") << file;
            continue;
        }
        EXPECT_EQ(j.value("record", ""), "run") << file << ":" << i + 1;
        EXPECT_NE(j.value("stop_reason", ""), "cancelled") << file << ":" << i + 1;
        json det = j;
        det["stats"].erase("runtime_ms");
        det["stats"].erase("setup_ms");
        for (const char* phase : {"load_ms", "smooth_ms", "metrics_ms"}) det["stats"].erase(phase);
        det.erase("cold_runtime_ms");  // which runs warm up depends on the workers' order
        EXPECT_TRUE(by_key.emplace(j.at("key").dump(), det).second)
            << file << ":" << i + 1 << ": run listed twice: " << j.at("key").dump();
    }
    if (lines) *lines = all.empty() ? 0 : all.size() - 1;
    return by_key;
}

/// summary.json without what depends on timing or on the session: the header (start time,
/// threads), wall time, resumed runs, runtime statistics, runtime improvements and the
/// runtime comparisons (their Holm family is runtime's alone, so the others stay comparable).
json deterministic_summary(const fs::path& dir) {
    json j = json::parse(slurp(dir / "summary.json"));
    for (const char* k : {"header", "wall_seconds", "resumed_runs"}) j.erase(k);
    for (auto& g : j["groups"]) {
        g["metrics"].erase("runtime_ms");
        g["metrics"].erase("runtime_ms_cold");
    }
    for (auto& i : j["improvements"]) i.erase("runtime_pct");
    for (const char* key : {"comparisons", "comparison_totals"}) {
        json kept = json::array();
        for (auto& c : j[key]) {
            if (c.at("metric") != "runtime_ms") kept.push_back(c);
        }
        j[key] = std::move(kept);
    }
    return j;
}

/// summary.csv without its runtime_ms_* columns.
std::vector<std::vector<std::string>> deterministic_csv(const fs::path& dir) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& line : lines_of(slurp(dir / "summary.csv"))) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) cells.push_back(cell);
        rows.push_back(std::move(cells));
    }
    if (rows.empty()) return rows;
    std::vector<std::vector<std::string>> out(rows.size());
    for (std::size_t c = 0; c < rows[0].size(); ++c) {
        if (rows[0][c].rfind("runtime_ms", 0) == 0) continue;
        for (std::size_t r = 0; r < rows.size(); ++r) {
            out[r].push_back(c < rows[r].size() ? rows[r][c] : "");
        }
    }
    return out;
}

bool has_temporary_files(const fs::path& dir) {
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
    }
    return false;
}

class BenchFault : public test::CliTest {
  protected:
    static std::string fault_request() { return test::data_path("bench/fault.json"); }
    static constexpr std::size_t kFaultRuns = 180;  // 3 planners x 1 problem x 60 seeds

    /// A small request (3 planners x 10 seeds) on the paper's 20x20 map, written into the folder.
    std::string small_request(const std::string& name, int seeds = 10) const {
        return file(name, R"({"name": "small", "planners": [
            {"planner": "aco", "label": "ACO", "params": {"ants": 6, "iterations": 20}},
            {"planner": "saco", "label": "SACO", "params": {"ants": 6, "iterations": 20}},
            "astar"],
          "maps": [{"file": ")" +
                              test::map_path("paper/paper20_recon.txt") +
                              R"(", "label": "p20"}],
          "seeds": {"count": )" +
                              std::to_string(seeds) + "}}");
    }

    /// Checks the folder of a bench interrupted by `sig` with exit code `code`.
    void expect_interrupted(const CliRun& r, const fs::path& out, int code, const char* name) {
        ASSERT_EQ(r.code, code) << "stdout: " << r.out << "\nstderr: " << r.err;
        EXPECT_NE(r.err.find(std::string("interrupted by ") + name), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("saco bench --resume " + out.string()), std::string::npos) << r.err;
        // The runs log: still the .part, whole JSON lines only, each run once, none cancelled.
        EXPECT_FALSE(fs::exists(out / "runs.jsonl"));
        std::size_t lines = 0;
        const auto runs = runs_by_key(out / "runs.jsonl.part", &lines);
        EXPECT_GE(runs.size(), 3u);
        EXPECT_LT(runs.size(), kFaultRuns);
        EXPECT_EQ(lines, runs.size());
        // The summaries cover what completed and say so.
        const json summary = json::parse(slurp(out / "summary.json"));
        EXPECT_EQ(summary.at("complete"), false);
        EXPECT_EQ(summary.at("completed_runs"), runs.size());
        EXPECT_EQ(summary.at("planned_runs"), kFaultRuns);
        const std::string note = "interrupted: " + std::to_string(runs.size()) + " of " +
                                 std::to_string(kFaultRuns) + " runs";
        EXPECT_EQ(summary.at("interrupted"), note);
        EXPECT_NE(slurp(out / "summary.md")
                      .find("**Interrupted: " + std::to_string(runs.size()) + " of " +
                            std::to_string(kFaultRuns) + " runs completed.**"),
                  std::string::npos);
        EXPECT_EQ(slurp(out / "summary.csv").rfind("planner,", 0), 0u);
        std::size_t solved = 0;
        for (const auto& g : summary.at("groups")) solved += g.at("runs").get<std::size_t>();
        EXPECT_EQ(solved, runs.size());
        // No pictures or OMPL logs for a partial bench, no temporary file left.
        EXPECT_FALSE(fs::exists(out / "paths_paper20.png"));
        EXPECT_FALSE(fs::exists(out / "ompl"));
        EXPECT_TRUE(fs::exists(out / "request.json"));
        EXPECT_FALSE(has_temporary_files(out));
    }

    void expect_refused(const CliRun& r, const std::string& fragment) const {
        EXPECT_EQ(r.code, 1) << r.out << r.err;
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
    }

    /// A finished bench of `req` in `out`, turned into an interrupted one: its runs.jsonl
    /// becomes a runs.jsonl.part holding the header, the first `keep` runs and, if `cut`, half
    /// of the next line without its newline (what a kill -9 mid-write leaves).
    void make_interrupted(const std::string& req, const fs::path& out, std::size_t keep, bool cut) {
        const CliRun r = saco("bench " + req + " --out " + out.string() + " --quiet --no-pictures");
        ASSERT_EQ(r.code, 0) << r.err;
        const auto lines = lines_of(slurp(out / "runs.jsonl"));
        ASSERT_GT(lines.size(), keep + 1);
        std::string text;
        for (std::size_t i = 0; i <= keep; ++i) text += lines[i] + "\n";
        if (cut) text += lines[keep + 1].substr(0, lines[keep + 1].size() / 2);
        std::ofstream(out / "runs.jsonl.part", std::ios::binary) << text;
        fs::remove(out / "runs.jsonl");
    }
};

// (a), (b): SIGINT and SIGTERM.
TEST_F(BenchFault, SigintStopsCleanlyAndKeepsCompletedRuns) {
    const fs::path out = dir_ / "out";
    const CliRun r =
        interrupt_bench({"bench", fault_request(), "--out", out.string()}, dir_, out, SIGINT, dir_);
    expect_interrupted(r, out, 130, "SIGINT");
}

TEST_F(BenchFault, SigtermStopsCleanlyAndKeepsCompletedRuns) {
    const fs::path out = dir_ / "out";
    const CliRun r = interrupt_bench(
        {"bench", fault_request(), "--out", out.string(), "--threads", "1", "--quiet"}, dir_, out,
        SIGTERM, dir_);
    expect_interrupted(r, out, 143, "SIGTERM");
    EXPECT_TRUE(r.out.empty()) << r.out;  // --quiet
}

// (c): an interrupted bench, resumed from another folder with the request's copy, ends as an
// uninterrupted one: each run once, the interrupted session's runs kept as they were, the same
// summary. The request uses relative paths, so the copy must resolve them as the first session.
TEST_F(BenchFault, ResumeFinishesWithTheSummaryOfAnUninterruptedBench) {
    fs::create_directories(dir_ / "maps");
    fs::create_directories(dir_ / "req");
    fs::copy_file(test::map_path("paper/paper20_recon.txt"), dir_ / "maps" / "m.txt");
    std::string text = slurp(fault_request());
    const std::string from = "../../../data/maps/paper/paper20_recon.txt";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "../maps/m.txt");
    file("req/r.json", text);

    const fs::path out = dir_ / "out", ref = dir_ / "ref";
    const CliRun first = interrupt_bench({"bench", "req/r.json", "--out", "out", "--threads", "2"},
                                         dir_, out, SIGINT, dir_);
    ASSERT_EQ(first.code, 130) << first.err;
    const auto before = runs_by_key(out / "runs.jsonl.part");
    const std::string part_before = slurp(out / "runs.jsonl.part");

    // Resume from the test's own working folder: only the folder is named.
    const CliRun resumed = saco("bench --resume " + out.string() + " --threads 2");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    // One line on stderr, what the resume found: the completed runs, none cut, the rest.
    EXPECT_EQ(resumed.err, "resume '" + out.string() + "': " + std::to_string(before.size()) +
                               " of " + std::to_string(kFaultRuns) +
                               " runs completed in runs.jsonl.part, " +
                               std::to_string(kFaultRuns - before.size()) + " pending\n");
    EXPECT_NE(resumed.out.find("(" + std::to_string(before.size()) + " found done)"),
              std::string::npos)
        << resumed.out;
    EXPECT_FALSE(fs::exists(out / "runs.jsonl.part"));
    std::size_t lines = 0;
    const auto after = runs_by_key(out / "runs.jsonl", &lines);
    EXPECT_EQ(after.size(), kFaultRuns);
    EXPECT_EQ(lines, kFaultRuns);
    // The completed runs were kept, not redone: the old log is the start of the new one.
    EXPECT_EQ(slurp(out / "runs.jsonl").rfind(part_before, 0), 0u);
    for (const auto& [key, run] : before) EXPECT_EQ(after.at(key), run) << key;

    const CliRun whole = wait_for(spawn_saco(
        {"bench", "req/r.json", "--out", "ref", "--threads", "2", "--quiet"}, dir_, dir_));
    ASSERT_EQ(whole.code, 0) << whole.err;
    EXPECT_EQ(runs_by_key(ref / "runs.jsonl"), after);
    EXPECT_EQ(deterministic_summary(out), deterministic_summary(ref));
    EXPECT_EQ(deterministic_csv(out), deterministic_csv(ref));
    EXPECT_EQ(deterministic_summary(out).at("groups")[0].at("map_file"), "maps/m.txt");
    EXPECT_EQ(json::parse(slurp(out / "summary.json")).at("complete"), true);
    EXPECT_EQ(slurp(out / "summary.md").find("Interrupted"), std::string::npos);
    for (const char* f : {"paths_paper20.png", "box_length_paper20.svg", "ompl/paper20.log"}) {
        EXPECT_TRUE(fs::exists(out / f)) << f;
    }
    EXPECT_FALSE(has_temporary_files(out));
}

// (d): a runs log whose last line was cut (kill -9 in the middle of a write).
TEST_F(BenchFault, ResumeDropsATruncatedLastLine) {
    const std::string req = small_request("small.json");
    const fs::path out = dir_ / "out", ref = dir_ / "ref";
    ASSERT_EQ(saco("bench " + req + " --out " + ref.string() + " --quiet --no-pictures").code, 0);
    make_interrupted(req, out, 7, true);
    const CliRun r = saco("bench --resume " + out.string() + " --no-pictures");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("7 of 30 runs completed in runs.jsonl.part, 23 pending; cut a partial "
                         "last line ("),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.out.find("23 runs in"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(7 found done)"), std::string::npos) << r.out;
    std::size_t lines = 0;
    const auto runs = runs_by_key(out / "runs.jsonl", &lines);
    EXPECT_EQ(runs.size(), 30u);
    EXPECT_EQ(lines, 30u);
    EXPECT_EQ(runs, runs_by_key(ref / "runs.jsonl"));
    EXPECT_EQ(deterministic_summary(out), deterministic_summary(ref));
}

// kill -9 at any moment: the log holds whole lines (at most the last one cut), and resumes.
TEST_F(BenchFault, ResumeAfterKill9) {
    const fs::path out = dir_ / "out";
    const CliRun r = interrupt_bench({"bench", fault_request(), "--out", out.string()}, dir_, out,
                                     SIGKILL, dir_);
    ASSERT_EQ(r.code, -SIGKILL) << r.err;
    const experiment::RunLog log = experiment::read_run_log((out / "runs.jsonl.part").string());
    EXPECT_GE(log.runs.size(), 3u);
    const CliRun resumed = saco("bench --resume " + out.string() + " --quiet --no-pictures");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(runs_by_key(out / "runs.jsonl").size(), kFaultRuns);
    EXPECT_EQ(json::parse(slurp(out / "summary.json")).at("completed_runs"), kFaultRuns);
}

// Resuming a finished bench runs nothing and writes the same outputs again.
TEST_F(BenchFault, ResumeOfAFinishedBenchRunsNothing) {
    const std::string req = small_request("small.json");
    const fs::path out = dir_ / "out";
    ASSERT_EQ(saco("bench " + req + " --out " + out.string() + " --quiet").code, 0);
    const std::string runs = slurp(out / "runs.jsonl");
    const json summary = deterministic_summary(out);
    const CliRun r = saco("bench " + req + " --resume " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("0 runs in"), std::string::npos) << r.out;
    EXPECT_EQ(slurp(out / "runs.jsonl"), runs);
    EXPECT_EQ(deterministic_summary(out), summary);
}

// (e): folders that hold no bench, or a bench of another request, are refused untouched.
TEST_F(BenchFault, ResumeRefusesAnotherRequestOrNoBench) {
    const std::string req = small_request("small.json");
    const fs::path out = dir_ / "out";
    make_interrupted(req, out, 5, false);
    const std::string part = slurp(out / "runs.jsonl.part");

    // Another request given on the command line.
    expect_refused(saco("bench " + small_request("other.json", 11) + " --resume " + out.string()),
                   "was written for another request (the requests differ at /seeds/count)");
    // The request copy in the folder edited since.
    std::string copy = slurp(out / "request.json");
    copy.replace(copy.find("\"count\": 10"), 11, "\"count\": 12");
    std::ofstream(out / "request.json", std::ios::binary) << copy;
    expect_refused(saco("bench --resume " + out.string()), "was written for another request");
    EXPECT_EQ(slurp(out / "runs.jsonl.part"), part);  // untouched

    // A fresh bench does not overwrite an interrupted one.
    expect_refused(saco("bench " + req + " --out " + out.string()),
                   "holds an interrupted bench (runs.jsonl.part)");
    EXPECT_EQ(slurp(out / "runs.jsonl.part"), part);

    // No bench at all, no folder, a corrupt line in the middle of a log.
    fs::create_directories(dir_ / "empty");
    expect_refused(saco("bench --resume " + (dir_ / "empty").string()), "holds no bench to resume");
    expect_refused(saco("bench " + req + " --resume " + (dir_ / "empty").string()),
                   "holds no bench to resume");
    expect_refused(saco("bench --resume " + (dir_ / "missing").string()), "no such folder");
    const fs::path bad = dir_ / "bad";
    make_interrupted(req, bad, 5, false);
    auto lines = lines_of(slurp(bad / "runs.jsonl.part"));
    lines[3] = "{\"record\": \"run\", \"key\": ";
    std::string text;
    for (const auto& l : lines) text += l + "\n";
    std::ofstream(bad / "runs.jsonl.part", std::ios::binary) << text;
    expect_refused(saco("bench --resume " + bad.string()), "runs.jsonl.part:4: not a JSON line");
    // Options that make no sense together.
    expect_refused(saco("bench " + req + " --out " + out.string() + " --resume " + out.string()),
                   "excludes");
    expect_refused(saco("bench"), "REQUEST");
}

TEST_F(BenchFault, TestRequestsAreValid) {
    for (const auto& e : fs::directory_iterator(test::data_path("bench"))) {
        const CliRun r = saco("bench " + e.path().string() + " --dry-run");
        EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    }
}

// --- the library: reading a runs log back --------------------------------------------------------

TEST(RunLog, KeepsCompleteLinesAndDropsATrailingFragment) {
    const std::string text =
        "{\"record\": \"header\", \"runs\": 2}\n"
        "{\"record\": \"run\", \"key\": 1}\n"
        "\n"
        "{\"record\": \"run\", \"key\": 2}\n"
        "{\"record\": \"run\", \"ke";
    const experiment::RunLog log = experiment::parse_run_log(text, "runs.jsonl.part");
    EXPECT_EQ(log.header.at("runs"), 2);
    ASSERT_EQ(log.runs.size(), 2u);
    EXPECT_EQ(log.runs[1].at("key"), 2);
    EXPECT_EQ(log.run_lines, (std::vector<std::int64_t>{2, 4}));
    EXPECT_TRUE(log.dropped_partial_line);
    EXPECT_EQ(log.complete_bytes, text.rfind('\n') + 1);

    const experiment::RunLog whole =
        experiment::parse_run_log(text.substr(0, text.rfind('\n') + 1), "x");
    EXPECT_FALSE(whole.dropped_partial_line);
    EXPECT_EQ(whole.runs.size(), 2u);

    // Nothing complete yet (killed while writing the header): no header, no runs.
    const experiment::RunLog empty = experiment::parse_run_log("{\"record\": \"hea", "x");
    EXPECT_TRUE(empty.header.is_null());
    EXPECT_TRUE(empty.runs.empty());
}

TEST(RunLog, RefusesWhatIsNotARunsLog) {
    const auto error_of = [](const std::string& text) {
        try {
            experiment::parse_run_log(text, "log");
        } catch (const ParseError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error_of("{\"record\": \"run\"}\n"),
              "log:1: not a saco bench runs log (no header record)");
    EXPECT_EQ(error_of("{\"record\": \"header\"}\n{\"record\": \"header\"}\n"),
              "log:2: not a run record");
    EXPECT_NE(error_of("{\"record\": \"header\"}\n{oops\n{\"record\": \"run\"}\n")
                  .find("log:2: not a JSON line"),
              std::string::npos);
}

TEST(RunLog, RunRecordsReadBackAsWritten) {
    const std::string text =
        R"({"planners": [{"planner": "aco", "params": {"ants": 5, "iterations": 5}}, "astar"],
            "maps": [{"file": ")" +
        test::map_path("classic/classic10.txt") + R"(", "label": "c10",
                      "problems": ["corners", {"id": "p", "start": [0, 0], "goal": [5, 5]}]}],
            "seeds": [1, 2]})";
    const experiment::Request req = experiment::parse_request(text, "");
    const auto runs = experiment::expand_runs(req);
    const auto records = experiment::run_experiment(req, runs);
    ASSERT_EQ(records.size(), 8u);
    const experiment::RunKeyIndex index(req, runs);
    for (const auto& rec : records) {
        const json line = json::parse(experiment::run_json(req, rec).dump());
        const auto i = index.find(line.at("key"));
        ASSERT_TRUE(i.has_value());
        EXPECT_EQ(*i, rec.spec.index);
        const experiment::RunRecord back = experiment::run_from_json(req, runs[*i], line);
        EXPECT_EQ(experiment::run_json(req, back), line);
        EXPECT_EQ(back.report.result.path, rec.report.result.path);
        EXPECT_EQ(back.report.result.trace.size(), rec.report.result.trace.size());
    }
    EXPECT_FALSE(
        index.find(json{{"planner", "aco"}, {"map", "c10"}, {"problem", "p"}, {"seed", 3}}));
    EXPECT_FALSE(index.find(json("aco")));
    json broken = experiment::run_json(req, records[0]);
    broken["status"] = "solvd";
    const auto error_of = [&](const json& record) {
        try {
            experiment::run_from_json(req, runs[0], record);
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_EQ(error_of(broken),
              "run record: 'status' must be solved, no_path, not_found, invalid_start or "
              "invalid_goal, not 'solvd' (did you mean 'solved'?)");
    broken = experiment::run_json(req, records[0]);
    broken.erase("stats");
    EXPECT_EQ(error_of(broken), "run record: 'stats' is required");
    broken = experiment::run_json(req, records[0]);
    broken["trace"][0]["iteration"] = -1;
    EXPECT_EQ(error_of(broken), "run record: 'trace[0].iteration' must be an integer >= 0, not -1");
}

TEST(RunLog, HeaderMustBeOfTheSameRequest) {
    const std::string text = R"({"planners": ["astar"], "maps": [{"file": ")" +
                             test::map_path("classic/classic10.txt") + R"("}], "seeds": [1, 2]})";
    const experiment::Request req = experiment::parse_request(text, "r.json");
    const json header = experiment::header_json(req, 2, 1, "2024-01-01T00:00:00Z");
    EXPECT_NO_THROW(experiment::check_run_log_header(req, 2, header, "log"));
    EXPECT_THROW(experiment::check_run_log_header(req, 3, header, "log"), ConfigError);
    json other = header;
    other["request"]["seeds"] = json::array({1, 3});
    try {
        experiment::check_run_log_header(req, 2, other, "log");
        ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("differ at /seeds/1"), std::string::npos) << e.what();
    }
    EXPECT_THROW(experiment::check_run_log_header(req, 2, json::object(), "log"), ConfigError);
}

}  // namespace
}  // namespace saco
