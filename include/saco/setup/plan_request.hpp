#pragma once
// One plan request, one path (the role of OMPL's SimpleSetup): everything `saco plan` takes as
// data, checked once with one set of messages, and run by one function. The CLI (`saco plan`),
// the viewer server's POST /api/plan and Python's Map.plan are adapters that fill a PlanRequest;
// what they say about a bad value is what check_plan_request says (ARCHITECTURE.md: the setup
// layer).
//
// Names: each field is the CLI long option with '-' as '_' (`--max-turn` -> max_turn), which is
// also the HTTP JSON key and the Python keyword. Messages name options in the spelling of the
// front-end that asked (OptionSpelling).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/core/enum_names.hpp"
#include "saco/core/frame.hpp"
#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/io/json.hpp"
#include "saco/planners/plan_report.hpp"
#include "saco/planners/planner.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/planning_map.hpp"

namespace saco {

/// How a front-end names an option in messages: `--max-turn` (Cli) or `max_turn` (Key: the
/// HTTP JSON key and the Python keyword).
enum class OptionSpelling { Cli, Key };

/// The option `key` (snake case, e.g. "max_turn") as `spelling` writes it.
std::string option_name(std::string_view key, OptionSpelling spelling);

/// A start or goal as given: a point (x, y) (a cell in the grid frame, which must then be
/// integers; map units in the map frame), or the paper's 1-based row-major index (grid frame).
struct EndpointInput {
    double x = 0.0;
    double y = 0.0;
    std::optional<long long> index;  ///< set: the paper's index, x and y unused

    static EndpointInput cell(double cx, double cy) { return {cx, cy, std::nullopt}; }
    static EndpointInput paper_index(long long i) { return {0.0, 0.0, i}; }
};

/// What a start or goal inside the inflation margin (free in the map as read, blocked after
/// inflation) does: leave it by its cheapest way out through cells free in the map as read, with
/// a warning (Escape, the default, as Navigation2's planners tolerate), or make the request an
/// error (Refuse, saco's behaviour before). An endpoint on an obstacle is an error either way.
enum class InMargin { Escape, Refuse };

inline constexpr EnumNames<InMargin, 2> kInMarginNames = {{
    {InMargin::Escape, "escape"},
    {InMargin::Refuse, "refuse"},
}};

/// The colony trace of a request: the best path and the pheromone every `every` iterations.
struct PlanTraceOptions {
    std::uint64_t every = 1;
    int pheromone_size = 64;  ///< the field is downsampled to at most this many cells a side
};
inline constexpr int kMaxTracePheromoneSize = 256;
/// Most numbers a trace may hold (frames x (pheromone cells + path cells)): about 100 MB of JSON.
inline constexpr double kMaxTraceValues = 8e6;

/// Everything `saco plan` takes (its outputs' file names aside), with the CLI's defaults.
struct PlanRequest {
    OptionSpelling spelling = OptionSpelling::Key;

    // --- the map: read from `map` and prepared (unused when a prepared map is given)
    std::string map;
    std::string format = "auto";      ///< auto, matrix, movingai, ros, pgm, png
    std::string unknown = "blocked";  ///< ROS unknown cells: blocked or free
    bool strict = false;
    double max_cells = static_cast<double>(kDefaultMaxCells);
    std::optional<double> inflate;  ///< cells; unset: a scene's own, else 0
    std::optional<std::string>
        inflation_rule;                ///< overlap or centre; unset: a scene's, else overlap
    std::optional<double> resolution;  ///< map units per cell (maps without a frame)
    std::optional<std::vector<double>> origin;  ///< x, y[, yaw] (maps without a frame)
    std::optional<double> robot_radius;         ///< map units (instead of inflate)
    /// Nav2's inflation layer (map units): a cost layer from the map's lethal cells.
    std::optional<double> inflation_radius;
    /// Nav2's cost_scaling_factor (per map unit); unset: Nav2's default, 10. Needs
    /// inflation_radius.
    std::optional<double> cost_scaling_factor;
    /// A cost image (PGM or PNG of Nav2 costs) beside the map, or the map itself when it is
    /// the map's own path (or the map is empty). Exclusive with inflation_radius.
    std::optional<std::string> costmap;
    /// Smac 2D's cost_travel_multiplier W >= 0: with a cost layer, a move of length l into a
    /// cell of cost c costs l * (1 + W c / 252). 0: binary planning.
    double cost_travel_multiplier = 0.0;
    /// The caller gives the cost layer itself (Python's costs= array, set on the map before
    /// planning): it counts as a layer for cost_travel_multiplier; exclusive with
    /// inflation_radius and costmap.
    bool cost_layer_given = false;

    // --- the endpoints
    std::string frame = "grid";          ///< grid: cells, row 0 at the top; map: map units, y up
    std::optional<EndpointInput> start;  ///< unset: 0,0
    std::optional<EndpointInput> goal;   ///< unset: the bottom-right cell
    std::string in_margin = "escape";    ///< an endpoint inside the margin: escape or refuse

    // --- the motion model and the path's limits
    long long connectivity = 8;
    std::string corner = "no-corner-cutting";
    double max_turn = 180.0;  ///< degrees (Eq. 5; 180 = none)
    double max_length = 0.0;  ///< Eq. 4's L_max in cells, map units in the map frame (0 = none)

    // --- the planner and its run
    std::string planner = "saco";
    ParamOverrides params;
    std::uint64_t seed = 1;
    long long threads = 1;
    double time_budget = 0.0;  ///< seconds for the whole request, reading the map included
    double max_memory = static_cast<double>(kDefaultMaxPlannerMemory >> 20);  ///< MiB
    double max_work = kDefaultMaxWork;

    // --- what comes back
    std::string smooth = "prune";
    double waypoint_spacing = 0.0;  ///< map units (0 = as smoothed)
    std::optional<PlanTraceOptions> trace;
    /// The longest side of a picture the caller draws after planning (0: none), for the
    /// memory estimate.
    int picture_px = 0;
};

/// A request checked: everything that can be resolved without the map.
struct PlanSetup {
    PlanRequest request;
    const PlannerInfo* info = nullptr;
    ParamValues params;
    SmoothMode smoothing = SmoothMode::Prune;
    MotionModel motion;
    Constraints constraints;  ///< max_length still in the request's frame (see plan_problem)
    bool map_frame = false;
    InMargin in_margin = InMargin::Escape;
    PlanningMapOptions map_options;  ///< stop and memory are set by prepare_plan_map
    ResourceLimits limits;
    /// The caller plans repeated queries on one map with reused planner objects (Python's Map,
    /// the server's cached maps): PlanContext::warm. Off for a one-shot `saco plan`.
    bool warm = false;

    /// The planner object this request runs (a new one each call).
    std::unique_ptr<Planner> make_planner() const { return info->make(params); }
    /// The context of the run: seed, threads, limits, `stop` and warm.
    PlanContext context(const StopCondition* stop) const;
};

/// Checks every field that can be checked before the map is read and resolves the planner, its
/// parameters, the motion model and the map options. Throws ConfigError with the message the
/// front-ends share.
PlanSetup check_plan_request(const PlanRequest& request);

/// Reads and prepares the request's map (`setup.request.map`) under `stop` (may be null), with
/// the whole run's memory budget checked from the map's header (`planner`'s estimate
/// included). `image_folder`: MapReadOptions::image_folder. Throws as load_planning_map.
PlanningMap prepare_plan_map(const PlanSetup& setup, const Planner& planner,
                             const StopCondition* stop, const std::string& image_folder = {});

/// The endpoints and limits on `map`: start and goal resolved (map units converted in the map
/// frame), max_length in cells. The returned Problem refers to map.grid. Throws ConfigError for
/// an endpoint outside the map or given twice.
Problem plan_problem(const PlanSetup& setup, const PlanningMap& map);

/// What a request's run gives: the description its documents echo, the problem's endpoints and
/// the report (metrics computed outside the planner, as for every planner).
struct PlanOutcome {
    RunDescription run;
    Cell start;
    Cell goal;
    MotionModel motion;
    Constraints constraints;
    PlanReport report;
    double cost_travel_multiplier = 0.0;  ///< the problem's W (0 without a cost layer)
    /// With request.trace on an iterative planner: [{"iteration", "best_path", "best_length",
    /// "pheromone": {"width", "height", "max", "values"}}]; else null.
    nlohmann::json iterations;

    Problem problem(const Grid& grid) const { return {grid, start, goal, motion, constraints}; }
};

/// Plans `setup` on the prepared `map` with `planner` (from setup.make_planner(), or one reused
/// for the same configuration) under `stop` (may be null: the request's time budget is the
/// caller's to arm on it). An endpoint outside the map or on an obstacle is a ConfigError
/// (describe_endpoint_problem, naming the point as the request gave it); one inside the margin
/// escapes it or is refused as setup.in_margin says; a map cut short by `stop` gives a
/// not_found report saying so.
PlanOutcome run_plan_request(const PlanSetup& setup, const PlanningMap& map, Planner& planner,
                             const StopCondition* stop);

/// `saco plan --json`'s document of an outcome on `map` (and "iterations" when traced), with
/// "costs": null without a cost layer, else {"source": "inflation" | "costmap" | "array",
/// "inflation_radius", "cost_scaling_factor", "inscribed_radius" (map units; null for a cost
/// image or an array), "costmap" (its path; null otherwise), "cost_travel_multiplier"}.
nlohmann::json plan_document(const PlanOutcome& outcome, const PlanningMap& map);
/// plan_document with its large arrays apart: what the document's text is written from
/// (PlanDocument::text, byte for byte dump_json of plan_document).
PlanDocument plan_document_parts(const PlanOutcome& outcome, const PlanningMap& map);

/// The request of a POST /api/plan body (docs/viewer.md): the keys are PlanRequest's field
/// names; "start" and "goal" are [x, y] (or "start_index", "goal_index"), "origin" [x, y] or
/// [x, y, yaw], "params" {KEY: number | bool | string}, "trace" {"every", "pheromone_size"};
/// "max_turn_deg" is kept as an alias of "max_turn". "map" is required. Throws ConfigError
/// naming the bad or unknown key; values are checked by check_plan_request.
PlanRequest plan_request_from_json(const nlohmann::json& body);

/// How plan_on_map treats an endpoint inside the margin and names the endpoints in its messages
/// and warnings.
struct EndpointHandling {
    InMargin in_margin = InMargin::Escape;
    /// Name points and lengths in map units (the map's frame) instead of cells.
    bool map_frame = false;
    /// The endpoints as given, in map units (map frame); unset: their cells' centres.
    std::optional<Point> start_point, goal_point;
    OptionSpelling spelling = OptionSpelling::Cli;  ///< how the messages name --in-margin
};

/// The planning step once the map is loaded and the endpoints resolved (run_plan_request's
/// core, for callers with their own Problem): the planner and the smoothing, or, when
/// context.stop already fired while the map was prepared, a not_found report saying so. The
/// smoothing keeps the margin (map.inflate) from the map as read (KeepClearance). An endpoint
/// inside the margin escapes it (run_planner's RunOptions::escape_through) with a warning in
/// report.warnings naming the point and the route's length, or, with InMargin::Refuse, is a
/// ConfigError. The metrics' clearance is that of the path's cells in the map as read
/// (LocalClearance); the stats carry map.load_ms.
PlanReport plan_on_map(const PlanningMap& map, Planner& planner, const Problem& problem,
                       const PlanContext& context, SmoothMode smoothing,
                       const EndpointHandling& endpoints = {});

}  // namespace saco
