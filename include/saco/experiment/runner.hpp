#pragma once
// Runs the expanded runs of a request on a pool of worker threads. Each worker owns its planner
// objects (planners keep scratch memory and are not thread-safe); each run depends only on
// (planner, params, map, problem, seed), never on which worker ran it or when.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/experiment/request.hpp"
#include "saco/planners/plan_report.hpp"

namespace saco::experiment {

/// The outcome of one run.
struct RunRecord {
    RunSpec spec;
    PlanReport report;
    /// The runtime of the same run on a fresh planner object (its worker's first of this
    /// planner and map, the warm-up), when one was run for this record.
    std::optional<double> cold_runtime_ms;
    /// Set when the planner refused the run's configuration (its ConfigError, e.g. a planner
    /// that does not weigh costs given cost_travel_multiplier > 0): the run is recorded as an
    /// error, not solved, and the bench goes on. The report is then empty (not_found).
    std::string error;
};

struct RunnerOptions {
    int threads = 0;  ///< 0 = the request's threads (0 there = all cores)
    /// Called once per completed run, serialised (never concurrently), in completion order.
    std::function<void(const RunRecord&)> on_run;
    /// Called after each completed run with (done, total); serialised like on_run.
    std::function<void(std::size_t, std::size_t)> on_progress;
    /// Once true: no new run starts, runs in progress are stopped through their StopCondition's
    /// cancel flag, and a run that ends after the flag went up is dropped (not returned, no
    /// on_run), so every record is of a run that completed undisturbed.
    const std::atomic<bool>* cancel = nullptr;
};

/// Worker threads a request will use: min(runs, requested or hardware cores), at least 1.
int effective_threads(const Request& request, std::size_t runs, int override_threads = 0);

/// Runs every run of `runs` and returns the records in the order of `runs`. Runs not started or
/// dropped because of cancellation are absent (the returned vector only holds completed runs, in
/// order).
std::vector<RunRecord> run_experiment(const Request& request, const std::vector<RunSpec>& runs,
                                      const RunnerOptions& options = {});

/// Runs one run on the calling thread with a fresh planner (used to re-run a representative run
/// for its pheromone field). `pheromone`, when given, receives the colony's pheromone per cell
/// (the largest on its legal outgoing edges, Planner::cell_pheromone; NaN on blocked cells) after
/// the run.
RunRecord run_one(const Request& request, const RunSpec& spec,
                  std::vector<double>* pheromone = nullptr);

/// The self-contained JSON line of one run: keyed by (planner label, map, problem id, seed).
/// Beside the result: "cost_travel_multiplier", the map's "costs" (null without a cost layer,
/// else {source, inflation_radius, cost_scaling_factor, inscribed_radius, costmap}), the
/// escape's "warnings" ([] when none) and "error" (null, or the refusal; "status": "error").
nlohmann::json run_json(const Request& request, const RunRecord& record);

/// Build, machine and request description: the header record of runs.jsonl and header.json
/// (with the request file as given and the folder the bench started in, so it can be resumed).
/// `start_time` is an ISO 8601 UTC time stamp.
nlohmann::json header_json(const Request& request, std::size_t runs, int threads,
                           const std::string& start_time);

/// The current time as ISO 8601 UTC ("2024-05-01T12:00:00Z").
std::string utc_now();

}  // namespace saco::experiment
