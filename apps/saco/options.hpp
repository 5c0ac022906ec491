#pragma once
// Options shared by the subcommands that plan: map reading, inflation, motion model, planner.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "saco/core/params.hpp"
#include "saco/core/problem.hpp"
#include "saco/setup/planning_map.hpp"
#include "saco/planners/planner.hpp"

namespace saco::cli {

/// Validators with one-line messages: a finite number >= 0 (> 0 when `positive`).
CLI::Validator finite_number(bool positive);

/// Parses a seed: a decimal integer in [0, 2^64 - 1]. Throws ConfigError otherwise.
std::uint64_t parse_seed(const std::string& text);

struct MapOptions {
    std::string format = "auto";
    std::string unknown = "blocked";
    bool strict = false;
    long long max_cells = kDefaultMaxCells;
    double inflate = 0.0;
    std::string inflation_rule = "overlap";
    CLI::Option* inflate_opt = nullptr;
    CLI::Option* rule_opt = nullptr;
    double resolution = 1.0;
    std::string origin;
    double robot_radius = 0.0;
    CLI::Option* resolution_opt = nullptr;
    CLI::Option* origin_opt = nullptr;
    CLI::Option* robot_radius_opt = nullptr;

    void add_to(CLI::App& cmd);
    PlanningMapOptions resolve() const;
};

struct MotionOptions {
    int connectivity = 8;
    std::string corner = "no-corner-cutting";
    double max_turn_deg = 180.0;
    double max_length = 0.0;  // 0 = no range limit

    void add_to(CLI::App& cmd);
    MotionModel motion() const;
    Constraints constraints() const;
};

struct PlannerOptions {
    std::string planner;
    std::vector<std::string> params;
    std::string seed_text = "1";
    std::uint64_t seed = 1;  ///< set by resolve()
    int threads = 1;
    double time_budget = 0.0;  // 0 = none
    double max_memory_mib = static_cast<double>(kDefaultMaxPlannerMemory >> 20);
    double max_work = kDefaultMaxWork;

    void add_to(CLI::App& cmd, const std::string& default_planner);
    ResourceLimits limits() const;
    ParamOverrides overrides() const;
    /// Checks the values CLI11 cannot (seed range); call before using `seed`.
    void resolve();
};

}  // namespace saco::cli
