#pragma once
// Experiment requests for `saco bench`: planners with parameters (and parameter sweeps), maps
// with problems, seeds, budget and smoothing, read from a JSON file and validated as a whole
// before any run starts. The format is documented in docs/bench.md.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/io/movingai.hpp"
#include "saco/planners/aco/heuristics.hpp"
#include "saco/planners/planner.hpp"
#include "saco/setup/plan_request.hpp"
#include "saco/setup/planning_map.hpp"
#include "saco/smoothing/smoothing.hpp"

namespace saco::experiment {

inline constexpr int kRequestSchemaVersion = 1;

/// One configured planner of the experiment (a sweep expands into several).
struct PlannerConfig {
    std::string label;    ///< unique within the request; the key of its runs
    std::string planner;  ///< registry name
    ParamOverrides overrides;
    ParamValues params;  ///< resolved against the planner's table
    /// The planner's declared traits (PlannerTraits): a convergence trace and iterations
    /// columns for an iterative one, a pheromone picture for one with a field.
    bool stochastic = false;
    bool iterative = false;
    bool pheromone = false;
    bool cost_aware = false;  ///< PlannerTraits::cost_aware: takes cost_travel_multiplier > 0
    /// Smac 2D's cost_travel_multiplier W of the runs on a map with a cost layer (0: binary
    /// planning; on a map without one, W > 0 is refused when the request is read).
    double cost_travel_multiplier = 0.0;
    /// The label of the request's planner entry this configuration came from (before a sweep's
    /// "key=value" suffixes): the configurations of one entry that differ in W are one curve of
    /// the safety/length trade-off (Summary::trade_offs).
    std::string entry_label;
};

/// One start/goal query on a map.
struct ProblemSpec {
    std::string id;  ///< unique within its map: the key of its runs
    Cell start;
    Cell goal;
    std::optional<double> optimal_length;  ///< from a .scen file
    int bucket = -1;                       ///< .scen bucket, -1 otherwise
};

struct MapSpec {
    std::string label;  ///< unique within the request
    /// The class the map belongs to (e.g. "random 30x30 20%"): claims are also tested per
    /// group. Defaults to the label.
    std::string group;
    std::string file;        ///< as resolved (relative paths: against the request's folder)
    std::string file_given;  ///< as written in the request
    PlanningMapOptions options;
    std::vector<ProblemSpec> problems;
    std::shared_ptr<const PlanningMap> map;  ///< loaded and inflated while validating
    /// The map's "params": planner parameters for the runs on this map, over each planner's own,
    /// for every planner whose table has the key (a larger map given a larger colony).
    ParamOverrides params;
    /// Per planner (Request::planners' order): its resolved parameters on this map, or nullopt
    /// when the map's params touch none of its keys (then PlannerConfig::params).
    std::vector<std::optional<ParamValues>> planner_params;
};

struct OutputOptions {
    bool pictures = true;
    bool png = true;
    bool svg = true;
    bool heat_map = false;  ///< pheromone field of each colony planner's representative run
    bool ompl = true;       ///< OMPL benchmark logs (Planner Arena)
    std::string picture_run = "best";  ///< "best" or "median": which run a map picture shows
    int max_path_pictures = 3;         ///< per map: path pictures of the first N problems
};

/// Published figures of the paper for one planner label, shown beside saco's numbers.
struct PublishedRow {
    std::string label;
    std::optional<double> length, inflection_points, turn_deg, runtime_s, iterations, fitness;
};

struct Published {
    std::string source;  ///< e.g. "Table 4"
    std::string map;     ///< map label the rows belong to (empty = every map)
    std::string note;
    std::vector<PublishedRow> rows;
};

/// A claim the experiment puts to the test: `planner` is better (lower) than `baseline` on
/// `metric`, over the runs of every map paired by (map, problem, seed), and within each map
/// group (summary.hpp ClaimResult).
struct ClaimSpec {
    std::string claim;         ///< the claim in words, e.g. "fewer turns"
    std::size_t planner = 0;   ///< index into Request::planners
    std::size_t baseline = 0;  ///< index into Request::planners
    std::string metric;        ///< a metric key of kClaimMetrics (summary.hpp)
};

struct Request {
    std::string file;  ///< the request file ("" when parsed from text)
    /// A problem's start or goal inside the inflation margin (free as read, blocked after
    /// inflation or by the cost layer's inscribed cells): Escape leaves it by its shortest way
    /// out, as `saco plan`, with a warning in the run's record; Refuse refuses the request.
    InMargin in_margin = InMargin::Escape;
    std::string name;
    std::string description;
    std::vector<PlannerConfig> planners;
    std::vector<MapSpec> maps;
    MotionModel motion;
    Constraints constraints;
    std::vector<std::uint64_t> seeds;
    int threads = 0;           ///< worker threads over runs; 0 = all cores
    int planner_threads = 1;   ///< PlanContext::threads of each run
    double time_budget = 0.0;  ///< seconds per run; 0 = none
    /// Each worker runs its first run of every (planner, map) once more before the one it
    /// records, so recorded times are warm (tables built, pages in); the first run's time is
    /// kept apart as that record's cold time.
    bool warmup = true;
    ResourceLimits limits;  ///< every run's; checked for each planner and map when parsed
    SmoothMode smoothing = SmoothMode::Prune;
    std::optional<std::string> reference;  ///< label whose improvements over the others are quoted
    std::string sort_by;                   ///< "" (request order), "fitness", "length"
    aco::FitnessWeights weights;           ///< Eq. 23 weights for the cross-planner fitness
    OutputOptions outputs;
    std::vector<Published> published;
    std::vector<ClaimSpec> claims;
    nlohmann::json echo;  ///< the request as read, for the header record
    std::string text;     ///< the request as written: the copy a bench folder keeps for --resume
};

/// How parse_request opens the files a request names (maps, scenario files). The defaults read
/// the file system; the fuzz target replaces the loaders so a fuzzed request opens no file.
struct RequestFiles {
    /// The folder relative paths are opened from ("" = the current one). Paths are still
    /// resolved against the request's folder and reported as written: a resumed bench opens
    /// the maps from the folder it was started in and its outputs name them as the first session
    /// did.
    std::string working_dir;
    std::function<PlanningMap(const std::string& path, const PlanningMapOptions& options)>
        load_map;  ///< default: load_planning_map
    std::function<std::vector<ScenProblem>(const std::string& path)>
        read_scen;  ///< default: read_scen
};

/// Parses and validates a request. `file` names it in errors (ParseError file:line for JSON
/// syntax) and anchors relative map and scenario paths. Loads every map and checks every
/// problem, planner, parameter and seed: throws ConfigError, ParseError, IoError or LimitError
/// naming the mistake, so nothing runs unless the whole request is sound.
/// The parameters planner `planner` runs with on map `map`: the map's params over its own.
const ParamValues& planner_params(const Request& request, std::size_t planner, std::size_t map);

Request parse_request(std::string_view text, const std::string& file,
                      const RequestFiles& files = {});
/// Reads the file and parses it (parse_request).
Request read_request(const std::string& path);

/// Planner configurations a request may expand to (a sweep is refused as soon as it would pass
/// this, before its configurations are built).
inline constexpr std::size_t kMaxPlannerConfigs = 10'000;

/// The runs of a request in their canonical order: planner, map, problem, seed.
struct RunSpec {
    std::size_t index = 0;  ///< position in the canonical order
    std::size_t planner = 0;
    std::size_t map = 0;
    std::size_t problem = 0;
    std::uint64_t seed = 0;
};
std::vector<RunSpec> expand_runs(const Request& request);

}  // namespace saco::experiment
