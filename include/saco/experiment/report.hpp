#pragma once
// Writes the output folder of an experiment: header, runs, summary (JSON, Markdown, CSV),
// pictures (paths, convergence, box plots, pheromone heat maps) and OMPL logs.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "saco/experiment/summary.hpp"
#include "saco/io/plot.hpp"

namespace saco::experiment {

/// What a resumed bench found in its folder, reported before any run starts.
struct ResumeFound {
    std::string log_file;        ///< the runs log read; empty when there is none yet
    std::size_t planned = 0;     ///< runs of the request
    std::size_t completed = 0;   ///< distinct runs the log holds (kept, not run again)
    std::size_t pending = 0;     ///< runs left to run
    std::size_t cut_bytes = 0;   ///< length of a cut last line (a run cut off mid-write); 0: none
    std::size_t duplicates = 0;  ///< run lines of a run already listed: dropped, the first kept
};

struct BenchOptions {
    std::string out_dir;
    int threads = 0;       ///< 0 = the request's
    bool pictures = true;  ///< false overrides the request's outputs.pictures
    /// Called with (runs done, runs planned), counting the runs a resumed bench found done.
    std::function<void(std::size_t, std::size_t)> on_progress;
    /// Interruption (RunnerOptions::cancel): no new run starts, runs in progress are cancelled
    /// and dropped; what completed is kept and summarised.
    const std::atomic<bool>* cancel = nullptr;
    /// Continue the bench in out_dir: its completed runs are kept, only the others run.
    bool resume = false;
    /// Resumed: called once the runs log is read and checked, before any run starts.
    std::function<void(const ResumeFound&)> on_resume;
};

struct BenchResult {
    std::vector<RunRecord> records;  ///< every completed run (resumed ones too), canonical order
    Summary summary;
    std::vector<std::string> files;  ///< every file written, in order
    double wall_seconds = 0.0;       ///< of this session
    int threads = 1;
    std::size_t planned_runs = 0;
    std::size_t resumed_runs = 0;  ///< runs found completed in the folder (resume)
    /// Set when a resumed bench was started by another saco build (version or git commit).
    std::string warning;
    bool complete() const { return records.size() == planned_runs; }
};

/// Runs the experiment and writes into DIR: header.json; request.json (the request as written,
/// kept for --resume); runs.jsonl.part (the header record, then one line per run, each written
/// whole and flushed as its run completes), renamed to runs.jsonl once every run is in;
/// summary.{json,md,csv}; pictures and OMPL logs. Every file but the runs log is written to a
/// temporary name and renamed.
///
/// Interrupted (options.cancel): the completed runs stay in runs.jsonl.part, the summaries
/// cover them and say "interrupted: N of M runs"; no pictures or OMPL logs are written.
/// A fresh bench refuses a folder holding an interrupted one (ConfigError).
///
/// Resumed (options.resume): reads DIR's runs log (runs.jsonl.part, else runs.jsonl), drops a
/// trailing partial line and every later line of a run already listed (the first is kept),
/// checks its header against `request` (check_run_log_header), keeps its runs and runs the
/// rest; the outputs are those of an uninterrupted bench (same records, same order). Throws
/// ConfigError or ParseError when DIR holds no bench of this request, IoError when DIR cannot
/// be created or written.
///
/// One process at a time: the caller owns DIR (BenchFolderLock, bench_lock.hpp) for as long as
/// this runs; `saco bench` takes the lock before it reads anything in DIR.
BenchResult run_bench(const Request& request, const BenchOptions& options);

/// The request of the bench in `dir`, for `saco bench --resume DIR`: its request.json read as
/// the request file it copies (relative paths from the folder the bench was started in, so the
/// request is the same as in the first session). Throws ConfigError when `dir` holds no bench.
Request read_bench_request(const std::string& dir);

/// The pictures of one experiment (called by run_bench; exposed for tests). Returns the files.
std::vector<std::string> write_pictures(const Request& request,
                                        const std::vector<RunRecord>& records,
                                        const Summary& summary, const std::string& dir);

/// The safety/length trade-off figure of a summary with trade_offs (Summary::trade_offs): each
/// planner entry's W points (mean length against the mean, or with `mean_clearance` false the
/// minimum, clearance) joined as a curve, Smac 2D's W = 1 (its code) and W = 2 (its README's
/// trade-off) ringed, the maps' inflation layer settings in the subtitle. write_pictures writes
/// it as pareto_mean_clearance and pareto_min_clearance.
ParetoChart trade_off_chart(const Request& request, const Summary& summary, bool mean_clearance);

/// A file-name-safe form of a label: [A-Za-z0-9._-] kept, each run of other characters one '_',
/// dropped at the end ("SACO (paper)": "SACO_paper", "A*": "A"); never empty ("_").
std::string file_stem(const std::string& label);

}  // namespace saco::experiment
