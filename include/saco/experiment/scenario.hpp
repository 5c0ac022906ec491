#pragma once
// Running a MovingAI scenario file: every problem with one planner, each result checked against
// the file's optimal length. `saco scen` is a shell over this.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "saco/core/problem.hpp"
#include "saco/io/map_io.hpp"
#include "saco/planners/planner.hpp"

namespace saco::experiment {

enum class ScenVerdict { Optimal, Suboptimal, Failed };
std::string_view to_string(ScenVerdict verdict);

struct ScenOutcome {
    std::size_t index = 0;  ///< 1-based position among the problems run
    ScenProblem problem;
    PlanStatus status = PlanStatus::NotFound;
    std::optional<double> length;  ///< of the grid path, when solved
    double runtime_ms = 0.0;
    ScenVerdict verdict = ScenVerdict::Failed;
};

struct ScenSummary {
    std::size_t problems = 0, optimal = 0, suboptimal = 0, failed = 0;
    double mean_ms = 0.0, median_ms = 0.0;
    /// Per-map tables the planner built for the warm maps (SearchStats::precompute_ms), apart
    /// from the per-problem times: their total time and the largest one's bytes.
    double precompute_ms = 0.0;
    std::uint64_t precompute_bytes = 0;
};

struct ScenOptions {
    std::string map_override;  ///< empty: the map each line names, found beside the .scen
    std::optional<int> bucket;
    std::size_t limit = 0;  ///< 0 = all
    MapReadOptions read;
    MotionModel motion;
    Constraints constraints;
    PlanContext context;  ///< run_scenario plans on warm maps (PlanContext::warm) when it is set
    double time_budget = 0.0;  ///< per problem, seconds (0 = none)
};

/// How far a length may be from a problem's stated optimum and still be it: half a unit of the
/// last digit the .scen file prints (0.5 for `2`, 0.5e-8 for `2.41421356`; the decimals are
/// counted in the file's text, ScenProblem::optimal_decimals), plus 2^-24 x max(1, optimum),
/// the rounding of single precision: MovingAI's 2011 scenario files summed their optima in
/// float, so a printed value can sit a float rounding off the exactly rounded one (and the MAPF
/// files' 8 decimals use sqrt(2) ~ 1.41421356). Far below the gap between two different
/// octile lengths of a grid path (> 1e-4 below length 10^4), so no other length class passes.
double stated_optimum_tolerance(const ScenProblem& problem);

/// Whether `length` is the problem's stated optimum: |length - optimum| <= the tolerance
/// (stated_optimum_tolerance). A stated `2` accepts 2.4, not 2.83.
bool matches_stated_optimum(double length, const ScenProblem& problem);

/// The problems of `scen_path` that `options` selects (bucket, limit), in file order.
std::vector<ScenProblem> select_scen_problems(const std::string& scen_path,
                                              const ScenOptions& options);

/// Plans every selected problem with `planner`; `on_outcome` sees each result as it comes.
/// The problems run map by map (the maps in the order the selection first names them, each
/// map's problems in file order), and only the map being run is in memory; ScenOutcome::index
/// is the problem's position in the selection. The verdict is matches_stated_optimum. Throws
/// ParseError when a problem names a map whose size differs from the file's.
ScenSummary run_scenario(const std::string& scen_path, Planner& planner, const ScenOptions& options,
                         const std::function<void(const ScenOutcome&)>& on_outcome = {});

}  // namespace saco::experiment
