#pragma once
// Writes the output folder of an experiment: header, runs, summary (JSON, Markdown, CSV),
// pictures (paths, convergence, box plots, pheromone heat maps) and OMPL logs.

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "saco/experiment/summary.hpp"

namespace saco::experiment {

struct BenchOptions {
    std::string out_dir;
    int threads = 0;       ///< 0 = the request's
    bool pictures = true;  ///< false overrides the request's outputs.pictures
    std::function<void(std::size_t, std::size_t)> on_progress;
    const std::atomic<bool>* cancel = nullptr;
};

struct BenchResult {
    std::vector<RunRecord> records;
    Summary summary;
    std::vector<std::string> files;  ///< every file written, in order
    double wall_seconds = 0.0;
    int threads = 1;
};

/// Runs the experiment and writes DIR/header.json, DIR/runs.jsonl (header record + one line per
/// run, streamed to runs.jsonl.part and renamed when complete), DIR/summary.{json,md,csv},
/// pictures and OMPL logs. Throws IoError when DIR cannot be created or written.
BenchResult run_bench(const Request& request, const BenchOptions& options);

/// The pictures of one experiment (called by run_bench; exposed for tests). Returns the files.
std::vector<std::string> write_pictures(const Request& request,
                                        const std::vector<RunRecord>& records,
                                        const Summary& summary, const std::string& dir);

/// A file-name-safe form of a label: [A-Za-z0-9._-], others become '_'.
std::string file_stem(const std::string& label);

}  // namespace saco::experiment
