// `saco bench REQUEST.json --out DIR`: a thin shell over saco/experiment.

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "saco/core/error.hpp"
#include "saco/experiment/report.hpp"
#include "saco/planners/stop_condition.hpp"

namespace saco::cli {
namespace {

struct BenchArgs {
    std::string request;
    std::string out;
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

int run_bench_command(const BenchArgs& a) {
    // Everything is validated (planners, params, maps, problems, seeds) before any run starts.
    const experiment::Request request = experiment::read_request(a.request);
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
    if (a.out.empty()) throw ConfigError("bench needs --out DIR (or --dry-run)");
    ProgressBar bar(!a.quiet && ::isatty(STDERR_FILENO));
    experiment::BenchOptions options;
    options.out_dir = a.out;
    options.threads = a.threads;
    options.pictures = !a.no_pictures;
    options.on_progress = [&bar](std::size_t done, std::size_t total) { bar.update(done, total); };
    const experiment::BenchResult result = experiment::run_bench(request, options);
    if (!a.quiet) {
        std::ostringstream md;
        experiment::write_summary_markdown(request, result.summary, md);
        std::cout << md.str();
        std::printf("%zu runs in %.2f s on %d threads; wrote %zu files into %s\n",
                    result.records.size(), result.wall_seconds, result.threads, result.files.size(),
                    a.out.c_str());
    }
    return kExitFound;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "bench",
        "run an experiment request (planners x maps x problems x seeds) and write runs, "
        "summary tables and pictures (see docs/bench.md)");
    cmd->add_option("request", args->request, "the request file (JSON)")->required();
    cmd->add_option("--out", args->out, "output folder (created if missing)");
    cmd->add_option("--threads", args->threads,
                    "worker threads over runs (default: the request's, else all cores); results "
                    "do not depend on it")
        ->check(CLI::Range(1, 256));
    cmd->add_flag("--no-pictures", args->no_pictures, "write no pictures");
    cmd->add_flag("--dry-run", args->dry_run,
                  "validate the request and print how many runs it has, run nothing");
    cmd->add_flag("--quiet", args->quiet, "no progress bar, no summary on stdout");
    cmd->callback([args, &exit_code] { exit_code = run_bench_command(*args); });
}

}  // namespace saco::cli
