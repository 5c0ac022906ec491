#pragma once
// Statistics of an experiment: per planner and map, the success rate and the median, quartiles
// (type 7), min, max and mean of each metric over the runs; the paper's Eq. 23 fitness compared
// across planners; tables in Markdown and CSV laid out like the paper's, with the percentage
// improvements it quotes; and the OMPL benchmark log export. On top of those descriptive
// figures, what a reviewer asks for (statistics.hpp, docs/bench.md "Statistics"): a Wilson
// interval of each success rate, bootstrap intervals of the medians, a median over all runs
// that counts a failed run instead of dropping it, and paired comparisons of the planners
// (Wilcoxon signed-rank, Holm-corrected, with A12). The aggregation is src/experiment/summary.cpp;
// each output format has its file: summary_json.cpp, summary_markdown.cpp, summary_csv.cpp and
// summary_ompl.cpp.

#include <cstdint>
#include <iosfwd>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/experiment/runner.hpp"
#include "saco/statistics/statistics.hpp"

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
    MeanClearance,      ///< raw grid path: mean distance to the obstacles as read (cells)
    PathCost,  ///< raw grid path: Smac 2D's traversal cost with the run's W (maps with costs)
};
inline constexpr int kMetricCount = 14;
/// The metrics of summary.csv's first columns, which keep their places: the ones after these
/// come after the interval columns.
inline constexpr int kCsvLeadingMetrics = 12;
const char* metric_key(Metric m);  ///< snake_case JSON / CSV name

/// The path-quality metrics (lower is better) that get a bootstrap interval of their median and
/// a median over all runs: raw length, inflection points and turning, smoothed length, fitness,
/// length / optimal.
bool is_quality_metric(Metric m);

/// A quality metric's median over every run of a group that it applies to, a failed run counted
/// as worse than every solved run (+inf), so that failures move the figure instead of vanishing
/// from it. A run it does not apply to (length / optimal without an optimal length, smoothed
/// length without smoothing) is not counted.
struct AllRunsMedian {
    std::size_t n = 0;       ///< runs counted
    std::size_t failed = 0;  ///< of those, failed (+inf)
    /// +inf when half or more of the n runs failed; NaN when n = 0.
    double median = std::numeric_limits<double>::quiet_NaN();
    stats::Interval ci;  ///< bootstrap 95%; high is +inf when enough resamples draw failures
};

/// Convergence of an iterative planner (the paper's Figs. 7, 9, 11): at each recorded iteration
/// k = 1, 2, ..., the median over every run of its best-so-far raw path length, a run without a
/// path by then counted as +inf (so the median never rises, and is +inf until more than half
/// the runs have a path), beside the number of runs with a path by then. A run that stopped
/// before k (stagnation, time budget) keeps its final best; a run without a trace counts by its
/// result at every iteration.
struct Convergence {
    std::vector<std::uint64_t> iteration;    ///< 1, 2, ..., the longest trace's length
    std::vector<double> median_best_length;  ///< +inf where half or more have no path yet
    std::vector<std::size_t> solved;         ///< runs with a path by that iteration
    std::size_t runs = 0;                    ///< runs counted
};

/// The convergence of `planner`'s runs on `map`: over the runs of one problem, or with no
/// problem given over every run of the map (every problem and seed pooled, as the group's
/// other medians are).
Convergence convergence(const std::vector<RunRecord>& records, std::size_t planner, std::size_t map,
                        std::optional<std::size_t> problem = std::nullopt);

struct GroupSummary {
    std::size_t planner = 0;  ///< index into Request::planners
    std::size_t map = 0;      ///< index into Request::maps
    std::size_t runs = 0;
    std::size_t solved = 0;
    /// Runs whose configuration the planner refused (RunRecord::error), counted in runs (not
    /// solved); `error` is the first one's message.
    std::size_t errors = 0;
    std::string error;
    Stat stats[kMetricCount];
    stats::Interval success_ci{0.0, 1.0};  ///< Wilson 95% interval of solved / runs
    /// Bootstrap 95% interval of stats[k].median (the solved runs) for the quality metrics;
    /// NaN for the others and when stats[k].n = 0.
    stats::Interval median_ci[kMetricCount];
    AllRunsMedian all_runs[kMetricCount];  ///< quality metrics only (n = 0 for the others)
    std::optional<std::size_t> best_run;   ///< index into the records: shortest, fewest turns
    double best_length = 0.0;
    int best_inflection_points = 0;
    /// Iterative planners only (PlannerConfig::iterative), over every run of the group.
    std::optional<Convergence> convergence;
    const Stat& operator[](Metric m) const { return stats[static_cast<int>(m)]; }
    double success_rate() const { return runs ? double(solved) / double(runs) : 0.0; }
};

/// The metrics the pairwise comparisons test, in their order within a pair.
inline constexpr Metric kComparedMetrics[] = {Metric::Length, Metric::InflectionPoints,
                                              Metric::RuntimeMs};
/// Significance level of the comparisons' verdicts (on Holm-adjusted p-values).
inline constexpr double kComparisonAlpha = 0.05;
/// Without a reference, every pair of planners is compared up to this many planners; beyond,
/// no comparison is made (the summary says so) rather than a table of thousands of rows.
inline constexpr std::size_t kMaxAllPairsPlanners = 20;

/// Planner A against planner B on one map and metric, paired by (problem, seed). Lower is
/// better for every compared metric; a failed run is +inf on the quality metrics (two failed
/// runs tie) and counts on runtime with its runtime.
struct Comparison {
    std::size_t map = 0;
    std::size_t planner_a = 0;  ///< the reference, when the request has one
    std::size_t planner_b = 0;
    Metric metric = Metric::Length;
    std::size_t n_pairs = 0;  ///< (problem, seed) both ran; 0 = not compared (interrupted)
    std::size_t wins = 0;     ///< pairs where A is lower
    std::size_t ties = 0;
    std::size_t losses = 0;      ///< pairs where A is higher
    double median_diff = 0.0;    ///< median of A - B over the pairs (+-inf possible)
    stats::WilcoxonResult test;  ///< on the differences A - B
    /// Holm over every comparison of this metric in the summary; NaN when n_pairs = 0.
    double p_holm = 0.0;
    /// P(A better than B) + P(tie) / 2: Vargha-Delaney A12 within each problem (over its
    /// seeds), averaged over the problems weighted by their pairs (plain A12 with one problem,
    /// and the spread between problems does not dilute it with several).
    double a12 = 0.0;
    stats::Magnitude magnitude = stats::Magnitude::Negligible;
    /// +1: A significantly better (p_holm < kComparisonAlpha and a12 > 0.5); -1: B; 0: neither.
    int verdict() const;
};

/// Over the maps of the request, how often A was significantly better or worse than B on one
/// metric (Comparison::verdict), for a results page.
struct ComparisonTotal {
    std::size_t planner_a = 0;
    std::size_t planner_b = 0;
    Metric metric = Metric::Length;
    std::size_t maps = 0;  ///< maps with at least one pair
    std::size_t better = 0;
    std::size_t worse = 0;
    std::size_t neither = 0;
};

/// The metrics a claim may name (ClaimSpec::metric), lower is better on each: a failed run is
/// +inf on all but runtime (which counts its own time, as in Comparison).
/// path_cost is lower-is-better with the run's own W (so compare configurations of one W);
/// clearance, higher-is-better, is not a claim metric.
inline constexpr Metric kClaimMetrics[] = {
    Metric::Length,          Metric::InflectionPoints, Metric::TurnDeg, Metric::RuntimeMs,
    Metric::ConvergenceIter, Metric::Fitness,          Metric::PathCost};

/// A claim tested over a set of maps: the claim's planner against its baseline on its metric,
/// paired by (map, problem, seed), with the statistics of Comparison.
struct ClaimTest {
    std::string group;  ///< the map group; "" = every map of the request
    std::size_t maps = 0;
    std::size_t n_pairs = 0, wins = 0, ties = 0, losses = 0;  ///< wins: the planner is lower
    std::size_t planner_solved = 0, baseline_solved = 0;      ///< of the paired runs
    stats::WilcoxonResult test;                               ///< on planner - baseline
    /// Holm over the summary's family: the pooled tests of every claim, or the group tests of
    /// every claim and group. NaN when n_pairs = 0.
    double p_holm = std::numeric_limits<double>::quiet_NaN();
    double a12 = std::numeric_limits<double>::quiet_NaN();  ///< within (map, problem), weighted
    stats::Magnitude magnitude = stats::Magnitude::Negligible;
    /// The size of the effect: the median over the pairs of (planner - baseline) / baseline in
    /// percent (negative: the planner is lower), with its bootstrap 95% interval. Path metrics
    /// count the pairs that both solved (n_effect of n_pairs); runtime counts every pair.
    double effect_pct = std::numeric_limits<double>::quiet_NaN();
    stats::Interval effect_ci;
    std::size_t n_effect = 0;
    /// +1: the planner significantly lower (p_holm < kComparisonAlpha, a12 > 0.5); -1: the
    /// baseline significantly lower; 0: neither.
    int verdict() const;
};

/// One claim of the request (Request::claims) put to the test over every map and per group.
struct ClaimResult {
    std::size_t claim = 0;  ///< index into Request::claims
    Metric metric = Metric::Length;
    ClaimTest pooled;
    std::vector<ClaimTest> groups;  ///< in the order the groups first appear among the maps
    /// "supported" (pooled +1), "reversed" (pooled -1), "not supported" (pooled 0), or "mixed"
    /// when one group supports the claim significantly and another reverses it.
    std::string verdict;
};

/// One configuration on a safety/length trade-off curve.
struct TradeOffPoint {
    std::size_t planner = 0;  ///< index into Request::planners
    double cost_travel_multiplier = 0.0;
    std::size_t runs = 0, solved = 0, errors = 0;
    std::string error;  ///< the first refusal's message (errors > 0)
    /// Means over the curve's paired runs (TradeOff::paired), in map units when
    /// TradeOff::map_units, else cells; NaN without paired runs or (path cost) without costs.
    double length = std::numeric_limits<double>::quiet_NaN();
    double min_clearance = std::numeric_limits<double>::quiet_NaN();
    double mean_clearance = std::numeric_limits<double>::quiet_NaN();
    /// Smac 2D's traversal cost of the raw path at W = 1 (its default), the same yardstick for
    /// every W (path_cost weighs each run's own W), in the unit of length.
    double cost_at_w1 = std::numeric_limits<double>::quiet_NaN();
};

/// The safety/length trade-off of one planner entry of the request (its configurations, which
/// differ in cost_travel_multiplier W), over every map: each point is the means of one W over
/// the (map, problem, seed) runs that every configuration of the entry that ran solved, so the
/// points of a curve are over the same queries. Built when some configuration has W > 0.
struct TradeOff {
    std::string entry;                  ///< PlannerConfig::entry_label
    std::string planner;                ///< registry name
    std::vector<TradeOffPoint> points;  ///< ascending W
    std::size_t paired = 0;             ///< the runs each point's means are over
    bool map_units = false;             ///< every map has a frame: lengths in map units
};

struct Summary {
    std::vector<GroupSummary> groups;  ///< planner-major, request order
    std::vector<TradeOff> trade_offs;  ///< request order of the entries; empty without W > 0
    /// Map-major, then pair (the reference against each planner in request order, else every
    /// pair (i, j), i < j), then kComparedMetrics' order.
    std::vector<Comparison> comparisons;
    std::vector<ComparisonTotal> comparison_totals;  ///< pair-major, then metric
    std::string comparisons_note;                    ///< why there are none; "" otherwise
    std::vector<ClaimResult> claims;                 ///< Request::claims' order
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
/// Also the intervals and the pairwise comparisons above (docs/bench.md, "Statistics").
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
