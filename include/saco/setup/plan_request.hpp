#pragma once
// One plan request as data: `saco plan`'s options (the viewer server's POST /api/plan body,
// docs/viewer.md) and the run that answers it with `saco plan --json`'s document.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/planner.hpp"
#include "saco/setup/planning_map.hpp"

namespace saco {

/// The colony trace of a request: the best path and the pheromone every `every` iterations.
struct PlanTraceOptions {
    std::uint64_t every = 1;
    int pheromone_size = 64;  ///< the field is downsampled to at most this many cells a side
};
inline constexpr int kMaxTracePheromoneSize = 256;
/// Most numbers a trace may hold (frames x (pheromone cells + path cells)): about 100 MB of JSON.
inline constexpr double kMaxTraceValues = 8e6;

struct PlanQuery {
    std::string map;  ///< the map's name (the caller loads it; run_plan_query does not read it)
    std::optional<double> inflate;                ///< for the caller's map load
    std::optional<InflationRule> inflation_rule;  ///< for the caller's map load
    std::string planner = "saco";
    ParamOverrides params;
    std::uint64_t seed = 1;
    int threads = 1;
    std::string smooth = "prune";
    std::optional<Cell> start;  ///< unset: 0,0 (as the CLI)
    std::optional<Cell> goal;   ///< unset: the bottom-right cell (as the CLI)
    MotionModel motion;
    Constraints constraints;
    double time_budget = 0.0;  ///< seconds, 0 = none
    ResourceLimits limits;
    std::optional<PlanTraceOptions> trace;
};

/// Reads a request {"map", "start": [x, y], "goal", "planner", "params": {key: value}, "seed",
/// "threads", "smooth", "inflate", "inflation_rule", "connectivity", "corner", "max_turn_deg",
/// "max_length" (0 = none), "time_budget", "trace": {"every", "pheromone_size"}}; "map" is
/// required. Throws ConfigError naming the bad or unknown key. Does not check the planner, its
/// parameters or the endpoints (run_plan_query does, with the CLI's messages).
PlanQuery plan_query_from_json(const nlohmann::json& request);

/// The planning step of `saco plan` once the map is loaded and the endpoints resolved: the
/// planner and the smoothing (run_planner with the map's clearance), or, when context.stop
/// already fired while the map was prepared, a not_found report saying so. An endpoint outside
/// the map or blocked is a ConfigError (describe_endpoint_problem).
PlanReport plan_on_map(const PlanningMap& map, Planner& planner, const Problem& problem,
                       const PlanContext& context, SmoothMode smoothing);

/// Runs `query` on `map` under `stop` (may be null; the query's time_budget is the caller's to
/// arm on it): `saco plan --json`'s document for the same options, and with query.trace on a
/// colony planner one more key "iterations": [{"iteration", "best_path", "best_length",
/// "pheromone": {"width", "height", "max", "values"}}]. Throws ConfigError (planner, parameters,
/// endpoints), LimitError.
nlohmann::json run_plan_query(const PlanningMap& map, const PlanQuery& query,
                              const StopCondition* stop);

}  // namespace saco
