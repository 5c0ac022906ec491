#pragma once
// The planning options of `saco plan` and `saco scen`, bound into a PlanRequest
// (saco/setup/plan_request.hpp), which checks them: the CLI checks only the syntax CLI11 needs
// to convert a value, so its messages about values are the HTTP API's and Python's.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "saco/setup/plan_request.hpp"

namespace saco::cli {

/// A number as text (parse_real's syntax: no locale, no hex); its range is the request's check.
CLI::Validator real_number();
/// A finite number >= 0 (> 0 when `positive`), for options outside a plan request.
CLI::Validator finite_number(bool positive);

/// Parses a seed: a decimal integer in [0, 2^64 - 1]. Throws ConfigError otherwise.
std::uint64_t parse_seed(const std::string& text);

/// The options a command registers, and the request they fill (request(): after parsing).
class RequestOptions {
  public:
    RequestOptions();
    /// The positional map file.
    CLI::Option* add_map_file(CLI::App& cmd, const std::string& description);
    void add_map_options(CLI::App& cmd);
    void add_motion_options(CLI::App& cmd);
    void add_planner_options(CLI::App& cmd, const std::string& default_planner);
    /// `saco plan`'s endpoints (--start, --goal, --start-index, --goal-index, --frame,
    /// --in-margin) and results (--smooth, --waypoint-spacing).
    void add_endpoint_options(CLI::App& cmd);
    void add_result_options(CLI::App& cmd);

    /// The request as parsed, endpoints read in its frame. Throws ConfigError.
    PlanRequest request() const;

  private:
    PlanRequest r_;
    std::string seed_text_ = "1";
    std::vector<std::string> params_;
    double inflate_ = 0.0, resolution_ = 1.0, robot_radius_ = 0.0;
    std::string inflation_rule_ = "overlap", origin_;
    std::string start_, goal_;
    long long start_index_ = 0, goal_index_ = 0;
    CLI::Option* inflate_opt_ = nullptr;
    CLI::Option* rule_opt_ = nullptr;
    CLI::Option* resolution_opt_ = nullptr;
    CLI::Option* origin_opt_ = nullptr;
    CLI::Option* robot_radius_opt_ = nullptr;
    double inflation_radius_ = 0.0, cost_scaling_factor_ = 0.0;
    std::string costmap_;
    CLI::Option* inflation_radius_opt_ = nullptr;
    CLI::Option* cost_scaling_factor_opt_ = nullptr;
    CLI::Option* costmap_opt_ = nullptr;
    CLI::Option* start_opt_ = nullptr;
    CLI::Option* goal_opt_ = nullptr;
    CLI::Option* start_index_opt_ = nullptr;
    CLI::Option* goal_index_opt_ = nullptr;
};

}  // namespace saco::cli
