#include "options.hpp"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/real_text.hpp"
#include "saco/planners/registry.hpp"

namespace saco::cli {

CLI::Validator real_number() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            double v = 0.0;
            const RealText status = parse_real(text, v);
            return status == RealText::Ok ? std::string() : real_text_problem(text, status);
        },
        "NUMBER");
}

CLI::Validator finite_number(bool positive) {
    return CLI::Validator(
        [positive](std::string& text) -> std::string {
            double v = 0.0;
            const RealText status = parse_real(text, v);
            if (status != RealText::Ok) return real_text_problem(text, status);
            if (!std::isfinite(v)) return "'" + text + "' is not a finite number";
            if (positive ? !(v > 0.0) : v < 0.0) {
                return "'" + text + "' must be " + (positive ? "> 0" : ">= 0");
            }
            return {};
        },
        positive ? "NUMBER > 0" : "NUMBER >= 0");
}

std::uint64_t parse_seed(const std::string& text) {
    std::uint64_t v = 0;
    const char* first = text.data();
    const char* last = first + text.size();
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (text.empty() || ec != std::errc() || ptr != last) {
        throw ConfigError("--seed '" + text + "' is not an integer in [0, 18446744073709551615]");
    }
    return v;
}

RequestOptions::RequestOptions() { r_.spelling = OptionSpelling::Cli; }

CLI::Option* RequestOptions::add_map_file(CLI::App& cmd, const std::string& description) {
    return cmd.add_option("map", r_.map, description);
}

void RequestOptions::add_map_options(CLI::App& cmd) {
    cmd.add_option("--format", r_.format,
                   "map format: auto, matrix, movingai, ros, pgm, png (auto detects by extension "
                   "and content; .json is a scene of obstacles)")
        ->capture_default_str();
    cmd.add_option("--unknown", r_.unknown, "ROS unknown cells: blocked or free")
        ->capture_default_str();
    cmd.add_flag("--strict", r_.strict,
                 "a ROS yaml key that would be a warning (a misspelt map_server key) is an error");
    cmd.add_option("--max-cells", r_.max_cells, "refuse maps with more cells than this")
        ->check(real_number())
        ->default_str(std::to_string(kDefaultMaxCells));
    inflate_opt_ =
        cmd.add_option("--inflate", inflate_,
                       "inflate obstacles by this margin in cells (second expansion; 0.5 = the "
                       "paper's l/2; default: a scene's own margin, else 0)")
            ->check(real_number());
    rule_opt_ =
        cmd.add_option(
               "--inflation-rule", inflation_rule_,
               "overlap: block cells whose square comes within the margin (the paper's rule); "
               "centre: block cells whose centre does")
            ->capture_default_str();
    resolution_opt_ = cmd.add_option("--resolution", resolution_,
                                     "map units per cell of a matrix, MovingAI, PGM or PNG map "
                                     "(a ROS yaml or a scene gives its own; default 1)")
                          ->check(real_number());
    origin_opt_ = cmd.add_option("--origin", origin_,
                                 "X,Y[,YAW]: world pose of the lower-left corner of the "
                                 "bottom-left cell, as a ROS yaml's origin (default 0,0,0)");
    robot_radius_opt_ =
        cmd.add_option("--robot-radius", robot_radius_,
                       "the vehicle's radius in map units: inflate by radius / resolution cells "
                       "(instead of --inflate)")
            ->check(real_number());
    inflation_radius_opt_ =
        cmd.add_option("--inflation-radius", inflation_radius_,
                       "Nav2's inflation layer: cells within this distance (map units) of an "
                       "obstacle get a cost 252 exp(-K (d - robot radius)); see "
                       "docs/environment.md")
            ->check(real_number());
    cost_scaling_factor_opt_ =
        cmd.add_option("--cost-scaling-factor", cost_scaling_factor_,
                       "Nav2's cost_scaling_factor K, per map unit (default 10, Nav2's)")
            ->check(real_number());
    costmap_opt_ = cmd.add_option("--costmap", costmap_,
                                  "a PGM or PNG of Nav2 costs (0-252 free, 253 inscribed, 254 "
                                  "lethal, 255 unknown) of the map's size, or a ROS map_server "
                                  "yaml naming one; give the same file as the map to plan on the "
                                  "costmap alone");
    cmd.add_option("--cost-travel-multiplier", r_.cost_travel_multiplier,
                   "Smac 2D's cost_travel_multiplier W: a move of length l into a cell of cost c "
                   "costs l (1 + W c / 252); 0 = every free cell alike; taken by " +
                       cost_aware_planner_names())
        ->check(real_number())
        ->capture_default_str();
}

void RequestOptions::add_motion_options(CLI::App& cmd) {
    cmd.add_option("--connectivity", r_.connectivity, "4 or 8 neighbours")->capture_default_str();
    cmd.add_option("--corner", r_.corner,
                   "diagonal moves past obstacle corners: no-corner-cutting, "
                   "allow-if-one-side-free, allow")
        ->capture_default_str();
    cmd.add_option("--max-turn", r_.max_turn,
                   "largest turn between consecutive moves, degrees (Eq. 5; 180 = none)")
        ->check(real_number())
        ->capture_default_str();
    cmd.add_option("--max-length", r_.max_length,
                   "range limit L_max in cells, in map units with --frame map (Eq. 4; 0 = none)")
        ->check(real_number())
        ->capture_default_str();
}

void RequestOptions::add_planner_options(CLI::App& cmd, const std::string& default_planner) {
    r_.planner = default_planner;
    cmd.add_option("--planner", r_.planner, "planner name (see 'saco planners')")
        ->capture_default_str();
    cmd.add_option("--param", params_,
                   "planner parameter KEY=VALUE, repeatable (see 'saco planners')")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd.add_option("--seed", seed_text_, "random seed, 0..2^64-1 (echoed in every output)")
        ->capture_default_str();
    cmd.add_option("--threads", r_.threads, "worker threads, 1..256; results do not depend on it")
        ->capture_default_str();
    cmd.add_option("--time-budget", r_.time_budget,
                   "stop planning after this many seconds (0 = none)")
        ->check(real_number())
        ->capture_default_str();
    cmd.add_option("--max-memory", r_.max_memory,
                   "refuse plans whose working memory is estimated above this many MiB")
        ->check(real_number())
        ->capture_default_str();
    cmd.add_option("--max-work", r_.max_work,
                   "colony planners: refuse ants x iterations x cells above this")
        ->check(real_number())
        ->capture_default_str();
}

void RequestOptions::add_endpoint_options(CLI::App& cmd) {
    start_opt_ = cmd.add_option(
        "--start", start_,
        "start X,Y: a cell (0-based column,row; default 0,0), or a point in map units with "
        "--frame map");
    goal_opt_ = cmd.add_option(
        "--goal", goal_,
        "goal X,Y: a cell (default: the bottom-right cell), or a point in map units with --frame "
        "map");
    cmd.add_option("--frame", r_.frame,
                   "grid: --start/--goal/--max-length in cells, row 0 at the top; map: in map "
                   "units with y up, as the map's frame (ROS yaml, scene, --resolution/--origin) "
                   "and Navigation2's Costmap2D; the JSON always has both")
        ->capture_default_str();
    start_index_opt_ = cmd.add_option("--start-index", start_index_,
                                      "start as the paper's 1-based row-major index");
    goal_index_opt_ =
        cmd.add_option("--goal-index", goal_index_, "goal as the paper's 1-based row-major index");
    cmd.add_option("--in-margin", r_.in_margin,
                   "a start or goal inside the inflation margin (free in the map as read): escape "
                   "(the path leaves the margin by its shortest way out through cells free in the "
                   "map, with a warning) or refuse (an error); one on an obstacle is an error")
        ->capture_default_str();
}

void RequestOptions::add_result_options(CLI::App& cmd) {
    cmd.add_option("--smooth", r_.smooth,
                   "smoothing of the best path: none, prune (line of sight), curve")
        ->capture_default_str();
    cmd.add_option("--waypoint-spacing", r_.waypoint_spacing,
                   "resample the output waypoints (JSON waypoints_map, --path-out) every D map "
                   "units (0 = as smoothed); refused when that makes more waypoints than "
                   "--max-memory allows at 512 bytes each (at most 10 million)")
        ->check(real_number());
}

PlanRequest RequestOptions::request() const {
    PlanRequest r = r_;
    r.seed = parse_seed(seed_text_);
    for (const auto& p : params_) r.params.push_back(split_param(p));
    if (inflate_opt_ != nullptr) {
        if (inflate_opt_->count() > 0) r.inflate = inflate_;
        if (rule_opt_->count() > 0) r.inflation_rule = inflation_rule_;
        if (resolution_opt_->count() > 0) r.resolution = resolution_;
        if (origin_opt_->count() > 0) {
            MapFrame f;
            parse_origin(origin_, f, "--origin");
            r.origin = std::vector<double>{f.origin_x, f.origin_y, f.origin_yaw};
        }
        if (robot_radius_opt_->count() > 0) r.robot_radius = robot_radius_;
        if (inflation_radius_opt_->count() > 0) r.inflation_radius = inflation_radius_;
        if (cost_scaling_factor_opt_->count() > 0) r.cost_scaling_factor = cost_scaling_factor_;
        if (costmap_opt_->count() > 0) r.costmap = costmap_;
    }
    if (start_opt_ != nullptr) {
        const bool map_frame = r.frame == "map";
        const auto endpoint = [&](CLI::Option* opt, const std::string& text, CLI::Option* index_opt,
                                  long long index,
                                  const char* what) -> std::optional<EndpointInput> {
            if (opt->count() > 0 && index_opt->count() > 0)
                throw ConfigError("give the " + std::string(what) +
                                  " either as X,Y or as an index, not both");
            if (index_opt->count() > 0) return EndpointInput::paper_index(index);
            if (opt->count() == 0) return std::nullopt;
            if (map_frame) {
                const Point p = parse_world_point(text, what);
                return EndpointInput::cell(p.x, p.y);
            }
            const Cell c = parse_cell(text, what);
            return EndpointInput::cell(c.x, c.y);
        };
        r.start = endpoint(start_opt_, start_, start_index_opt_, start_index_, "start");
        r.goal = endpoint(goal_opt_, goal_, goal_index_opt_, goal_index_, "goal");
    }
    return r;
}

}  // namespace saco::cli
