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
};

struct ScenOptions {
    std::string map_override;  ///< empty: the map each line names, found beside the .scen
    std::optional<int> bucket;
    std::size_t limit = 0;  ///< 0 = all
    MapReadOptions read;
    MotionModel motion;
    Constraints constraints;
    PlanContext context;
    double time_budget = 0.0;  ///< per problem, seconds (0 = none)
};

/// The problems of `scen_path` that `options` selects (bucket, limit), in file order.
std::vector<ScenProblem> select_scen_problems(const std::string& scen_path,
                                              const ScenOptions& options);

/// Plans every selected problem with `planner`; `on_outcome` sees each result as it comes.
/// Throws ParseError when a problem names a map whose size differs from the file's.
ScenSummary run_scenario(const std::string& scen_path, Planner& planner, const ScenOptions& options,
                         const std::function<void(const ScenOutcome&)>& on_outcome = {});

}  // namespace saco::experiment
