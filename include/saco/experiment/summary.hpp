#pragma once
// Statistics of an experiment: per planner and map, the success rate and the median, quartiles
// (type 7), min, max and mean of each metric over the runs; the paper's Eq. 23 fitness compared
// across planners; tables in Markdown and CSV laid out like the paper's, with the percentage
// improvements it quotes; and the OMPL benchmark log export.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/experiment/runner.hpp"

namespace saco::experiment {

/// Order statistics of one metric over runs (n = 0: every other field is NaN).
struct Stat {
    std::size_t n = 0;
    double median = 0.0, q1 = 0.0, q3 = 0.0, min = 0.0, max = 0.0, mean = 0.0;
};
Stat make_stat(const std::vector<double>& values);

/// The metrics summarised, in table order.
enum class Metric {
    Length,            ///< raw grid path, Eq. 7
    InflectionPoints,  ///< raw grid path
    TurnDeg,           ///< raw grid path, Eq. 9
    SmoothedLength,
    SmoothedInflectionPoints,
    SmoothedTurnDeg,
    MinClearance,
    RuntimeMs,          ///< over all runs, solved or not
    ConvergenceIter,    ///< iteration the best path was found (colony planners)
    Fitness,            ///< Eq. 23 with bounds over the experiment's runs of the same problem
    LengthOverOptimal,  ///< length / the .scen optimal length
    RuntimeMsCold,      ///< the warm-up runs' times (a fresh planner object per worker and map)
};
inline constexpr int kMetricCount = 12;
const char* metric_key(Metric m);  ///< snake_case JSON / CSV name

struct GroupSummary {
    std::size_t planner = 0;  ///< index into Request::planners
    std::size_t map = 0;      ///< index into Request::maps
    std::size_t runs = 0;
    std::size_t solved = 0;
    Stat stats[kMetricCount];
    std::optional<std::size_t> best_run;  ///< index into the records: shortest, fewest turns
    double best_length = 0.0;
    int best_inflection_points = 0;
    const Stat& operator[](Metric m) const { return stats[static_cast<int>(m)]; }
    double success_rate() const { return runs ? double(solved) / double(runs) : 0.0; }
};

struct Summary {
    std::vector<GroupSummary> groups;  ///< planner-major, request order
    /// Eq. 23 fitness of each record (same order as the records), NaN when unsolved.
    std::vector<double> fitness;
    std::size_t planned_runs = 0;    ///< runs the request expands to
    std::size_t completed_runs = 0;  ///< runs summarised (fewer than planned: interrupted)
    const GroupSummary* find(std::size_t planner, std::size_t map) const;
    bool complete() const { return completed_runs >= planned_runs; }
    /// "interrupted: 37 of 120 runs" for an incomplete summary, "" for a complete one.
    std::string interrupted_note() const;
};

/// Eq. 23 across planners: for each (map, problem), the min-max bounds of raw length and total
/// turning are taken over all solved runs of every planner, and each run is scored with them.
/// `records` may be a subset of the request's runs (an interrupted bench): the summary says so.
Summary summarise(const Request& request, const std::vector<RunRecord>& records);

/// The percentage by which `ref` is lower than `other`: (other - ref) / other * 100, the form of
/// the paper's "SACO shorter than ACO by x%". NaN when other is 0 or either is NaN.
double improvement_pct(double ref, double other);

nlohmann::json summary_json(const Request& request, const Summary& summary);
void write_summary_markdown(const Request& request, const Summary& summary, std::ostream& out);
void write_summary_csv(const Request& request, const Summary& summary, std::ostream& out);

/// The run of (planner, map, problem) a picture shows: "best" = shortest raw path (then fewest
/// inflection points, then lowest seed); "median" = the run of median length (lower median).
/// Index into `records`; nullopt when no run of the group solved it.
std::optional<std::size_t> representative_run(const Request& request,
                                              const std::vector<RunRecord>& records,
                                              std::size_t planner, std::size_t map,
                                              std::size_t problem);

/// One OMPL benchmark log (the format ompl_benchmark_statistics.py reads into Planner Arena's
/// database) for the runs of one (map, problem): one "planner" per configured planner.
void write_ompl_log(const Request& request, const std::vector<RunRecord>& records, std::size_t map,
                    std::size_t problem, const nlohmann::json& header, double total_seconds,
                    std::ostream& out);

}  // namespace saco::experiment
