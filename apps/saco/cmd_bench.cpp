// `saco bench REQUEST.json --out DIR` and `saco bench --resume DIR`: a thin shell over
// saco/experiment, plus the SIGINT / SIGTERM handling that stops a bench cleanly.

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "commands.hpp"
#include "saco/core/error.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/experiment/bench_lock.hpp"
#include "saco/experiment/report.hpp"
#include "saco/io/atomic_file.hpp"

namespace saco::cli {
namespace {

struct BenchArgs {
    std::string request;
    std::string out;
    std::string resume;
    int threads = 0;
    bool no_pictures = false;
    bool dry_run = false;
    bool quiet = false;
};

/// A one-line progress bar on stderr, redrawn at most ~10 times a second.
class ProgressBar {
  public:
    explicit ProgressBar(bool enabled) : enabled_(enabled), start_(steady_seconds()) {}
    void update(std::size_t done, std::size_t total) {
        if (!enabled_) return;
        const double now = steady_seconds();
        if (done < total && now - last_ < 0.1) return;
        last_ = now;
        constexpr int kWidth = 30;
        const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(kWidth, '.');
        const double elapsed = now - start_;
        const double eta = done ? elapsed * double(total - done) / double(done) : 0.0;
        std::fprintf(stderr, "\r[%s] %zu/%zu runs  %.1f s  eta %.1f s ", bar.c_str(), done, total,
                     elapsed, eta);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }

  private:
    bool enabled_;
    double start_;
    double last_ = -1.0;
};

// Interruption: the handler only stores into lock-free atomics (async-signal-safe). The bench
// polls the flag: no new run starts and runs in progress are cancelled through their
// StopCondition. A second signal ends the process at once, as its default action, its
// temporary files removed (end_by_signal; the runs log still holds only whole lines, and
// --resume rewrites the rest).
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_interrupt(int sig) {
    if (g_interrupted.load(std::memory_order_relaxed)) end_by_signal(sig);
    g_signal.store(sig, std::memory_order_relaxed);
    g_interrupted.store(true, std::memory_order_relaxed);
}

void catch_interrupts() {
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    ::sigaction(SIGINT, &sa, nullptr);
    ::sigaction(SIGTERM, &sa, nullptr);
}

const char* signal_name(int sig) {
    return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

/// Refuses an empty folder name ("--out ''"), which would otherwise mean "not given".
CLI::Validator folder_name() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            return text.empty() ? "the folder name is empty (name a folder)" : "";
        },
        "DIR");
}

/// One line on stderr: what a resumed bench found in its folder before it runs anything.
void print_resume_found(const std::string& dir, const experiment::ResumeFound& f) {
    std::string line = "resume '" + dir + "': ";
    if (f.log_file.empty()) {
        line += "no runs log yet (stopped before its first run)";
    } else {
        const std::string log = f.log_file.substr(f.log_file.find_last_of('/') + 1);
        line += std::to_string(f.completed) + " of " + std::to_string(f.planned) +
                " runs completed in " + log;
    }
    line += ", " + std::to_string(f.pending) + " pending";
    if (f.cut_bytes > 0) {
        line += "; cut a partial last line (" + std::to_string(f.cut_bytes) +
                " bytes, a run cut off mid-write: it runs again)";
    }
    if (f.duplicates > 0) {
        line += "; dropped " + std::to_string(f.duplicates) + " duplicated run line" +
                (f.duplicates == 1 ? "" : "s") + " (the first line of each run kept)";
    }
    std::fprintf(stderr, "%s\n", line.c_str());
}

int run_bench_command(const BenchArgs& a) {
    const bool resume = !a.resume.empty();
    if (!resume && a.request.empty()) {
        throw ConfigError("bench needs a REQUEST file (or --resume DIR)");
    }
    // One process per folder: the lock is taken before anything in the folder is read or
    // checked, and held until this function returns (the summary printed). A resumed bench
    // takes it first, as its request is read from the folder.
    std::optional<experiment::BenchFolderLock> lock;
    if (resume) lock.emplace(a.resume, experiment::BenchFolderLock::Mode::Resume);
    // Everything is validated (planners, params, maps, problems, seeds) before any run starts.
    // A resumed bench reads the copy of its request kept in DIR unless REQUEST is given (then
    // the bench refuses it unless it is the same request).
    const experiment::Request request = resume && a.request.empty()
                                            ? experiment::read_bench_request(a.resume)
                                            : experiment::read_request(a.request);
    const auto runs = experiment::expand_runs(request);
    const int threads = experiment::effective_threads(request, runs.size(), a.threads);
    if (a.dry_run) {
        std::size_t problems = 0;
        for (const auto& m : request.maps) problems += m.problems.size();
        std::printf(
            "%s: %zu planner configurations x %zu problems on %zu maps x %zu seeds = %zu "
            "runs on %d threads\n",
            request.name.c_str(), request.planners.size(), problems, request.maps.size(),
            request.seeds.size(), runs.size(), threads);
        return kExitFound;
    }
    const std::string dir = resume ? a.resume : a.out;
    if (dir.empty()) throw ConfigError("bench needs --out DIR (or --dry-run)");
    if (dir == "-") {
        throw ConfigError(
            "the bench folder cannot be '-' (stdout): a bench writes a folder of files; name a "
            "folder");
    }
    // A fresh bench creates its folder and locks it once the request is valid (a refused
    // request leaves nothing behind).
    if (!resume) lock.emplace(dir, experiment::BenchFolderLock::Mode::Create);
    const bool show_bar = !a.quiet && ::isatty(STDERR_FILENO);
    ProgressBar bar(show_bar);
    experiment::BenchOptions options;
    options.out_dir = dir;
    options.threads = a.threads;
    options.pictures = !a.no_pictures;
    options.resume = resume;
    if (!a.quiet) {
        options.on_resume = [&dir](const experiment::ResumeFound& f) {
            print_resume_found(dir, f);
        };
    }
    options.cancel = &g_interrupted;
    options.on_progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    catch_interrupts();
    const experiment::BenchResult result = experiment::run_bench(request, options);
    if (!result.warning.empty()) std::fprintf(stderr, "warning: %s\n", result.warning.c_str());
    if (!a.quiet) {
        std::ostringstream md;
        experiment::write_summary_markdown(request, result.summary, md);
        std::cout << md.str();
        std::printf("%zu runs in %.2f s on %d threads", result.records.size() - result.resumed_runs,
                    result.wall_seconds, result.threads);
        if (result.resumed_runs) std::printf(" (%zu found done)", result.resumed_runs);
        std::printf("; wrote %zu files into %s\n", result.files.size(), dir.c_str());
        flush_stdout();  // the folder is complete; only the summary on stdout is lost
    }
    if (result.complete()) return kExitFound;
    // Interrupted: what completed is on disk and summarised; exit as a shell does for a signal.
    const int sig = g_signal.load(std::memory_order_relaxed);
    if (show_bar) std::fputc('\n', stderr);
    std::fprintf(stderr,
                 "interrupted by %s: %zu of %zu runs done, kept in %s; continue with 'saco bench "
                 "--resume %s'\n",
                 signal_name(sig), result.records.size(), result.planned_runs, dir.c_str(),
                 dir.c_str());
    return kExitSignalBase + (sig > 0 ? sig : SIGINT);
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "bench",
        "run an experiment request (planners x maps x problems x seeds) and write runs, "
        "summary tables and pictures (see docs/bench.md)");
    cmd->add_option("request", args->request,
                    "the request file (JSON; '-' reads it from standard input, its map paths "
                    "then relative to the working folder); with --resume, optional: checked "
                    "against the bench's own");
    auto* out =
        cmd->add_option("--out", args->out,
                        "output folder (created if missing; not '-': a bench writes many files)")
            ->check(folder_name());
    auto* resume =
        cmd->add_option("--resume", args->resume,
                        "continue the interrupted bench in DIR (its request is the copy kept "
                        "there): completed runs are kept, the others run, then the outputs are "
                        "written as for an uninterrupted bench");
    resume->option_text("DIR")->excludes(out)->check(folder_name());
    cmd->add_option("--threads", args->threads,
                    "worker threads over runs (default: the request's, else all cores); results "
                    "do not depend on it")
        ->check(CLI::Range(1, 256));
    cmd->add_flag("--no-pictures", args->no_pictures, "write no pictures");
    cmd->add_flag("--dry-run", args->dry_run,
                  "validate the request and print how many runs it has, run nothing")
        ->excludes(resume);
    cmd->add_flag("--quiet", args->quiet, "no progress bar, no summary on stdout");
    cmd->callback([args, &exit_code] {
        // A bench's folder holds the results of long runs: each file is synced before it is
        // renamed into place.
        set_sync_outputs(true);
        exit_code = run_bench_command(*args);
    });
}

}  // namespace saco::cli
