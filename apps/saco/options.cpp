#include "options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/real_text.hpp"

namespace saco::cli {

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

void MapOptions::add_to(CLI::App& cmd) {
    cmd.add_option("--format", format,
                   "map format: auto, matrix, movingai, ros, pgm, png (auto detects by extension "
                   "and content; .json is a scene of obstacles)")
        ->capture_default_str();
    cmd.add_option("--unknown", unknown, "ROS unknown cells: blocked or free")
        ->check(CLI::IsMember({"blocked", "free"}))
        ->capture_default_str();
    cmd.add_flag("--strict", strict,
                 "a ROS yaml key that would be a warning (a misspelt map_server key) is an error");
    cmd.add_option("--max-cells", max_cells, "refuse maps with more cells than this")
        ->check(finite_number(true))
        ->capture_default_str();
    inflate_opt =
        cmd.add_option("--inflate", inflate,
                       "inflate obstacles by this margin in cells (second expansion; 0.5 = the "
                       "paper's l/2; default: a scene's own margin, else 0)");
    rule_opt =
        cmd.add_option(
               "--inflation-rule", inflation_rule,
               "overlap: block cells whose square comes within the margin (the paper's rule); "
               "centre: block cells whose centre does")
            ->check(CLI::IsMember({"overlap", "centre"}))
            ->capture_default_str();
    resolution_opt = cmd.add_option("--resolution", resolution,
                                    "map units per cell of a matrix, MovingAI, PGM or PNG map "
                                    "(a ROS yaml or a scene gives its own; default 1)")
                         ->check(finite_number(true));
    origin_opt = cmd.add_option("--origin", origin,
                                "X,Y[,YAW]: world pose of the lower-left corner of the bottom-left "
                                "cell, as a ROS yaml's origin (default 0,0,0)");
    robot_radius_opt =
        cmd.add_option("--robot-radius", robot_radius,
                       "the vehicle's radius in map units: inflate by radius / resolution cells "
                       "(instead of --inflate)")
            ->check(finite_number(false));
}

PlanningMapOptions MapOptions::resolve() const {
    if (!std::isfinite(inflate) || inflate < 0.0) {
        throw ConfigError("--inflate must be a finite margin >= 0 cells");
    }
    PlanningMapOptions o;
    o.read.format = parse_map_format(format);
    o.read.unknown_is_blocked = unknown == "blocked";
    o.read.max_cells = max_cells;
    o.read.strict = strict;
    if (inflate_opt->count() > 0) o.inflate = inflate;
    if (rule_opt->count() > 0) o.rule = parse_inflation_rule(inflation_rule);
    if (resolution_opt->count() > 0 || origin_opt->count() > 0) {
        MapFrame f;
        f.resolution = resolution;
        if (origin_opt->count() > 0) parse_origin(origin, f, "--origin");
        o.frame = f;
    }
    if (robot_radius_opt->count() > 0) o.robot_radius = robot_radius;
    return o;
}

void MotionOptions::add_to(CLI::App& cmd) {
    cmd.add_option("--connectivity", connectivity, "4 or 8 neighbours")
        ->check(CLI::IsMember({4, 8}))
        ->capture_default_str();
    cmd.add_option("--corner", corner,
                   "diagonal moves past obstacle corners: no-corner-cutting, "
                   "allow-if-one-side-free, allow")
        ->capture_default_str();
    cmd.add_option("--max-turn", max_turn_deg,
                   "largest turn between consecutive moves, degrees (Eq. 5; 180 = none)")
        ->capture_default_str();
    cmd.add_option("--max-length", max_length,
                   "range limit L_max in cells, in map units with --frame map (Eq. 4; 0 = none)")
        ->capture_default_str();
}

MotionModel MotionOptions::motion() const {
    return {connectivity == 4 ? Connectivity::Four : Connectivity::Eight,
            parse_corner_rule(corner)};
}

Constraints MotionOptions::constraints() const {
    if (!std::isfinite(max_turn_deg) || max_turn_deg < 0.0 || max_turn_deg > 180.0) {
        throw ConfigError("--max-turn must be in [0, 180] degrees");
    }
    if (!std::isfinite(max_length) || max_length < 0.0) {
        throw ConfigError("--max-length must be a finite length >= 0 (0 = no limit)");
    }
    Constraints c;
    c.max_turn_deg = max_turn_deg;
    if (max_length > 0.0) c.max_length = max_length;
    return c;
}

void PlannerOptions::add_to(CLI::App& cmd, const std::string& default_planner) {
    planner = default_planner;
    cmd.add_option("--planner", planner, "planner name (see 'saco planners')")
        ->capture_default_str();
    cmd.add_option("--param", params,
                   "planner parameter KEY=VALUE, repeatable (see 'saco planners')")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    cmd.add_option("--seed", seed_text, "random seed, 0..2^64-1 (echoed in every output)")
        ->capture_default_str();
    cmd.add_option("--threads", threads, "worker threads; results do not depend on it")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    cmd.add_option("--time-budget", time_budget, "stop planning after this many seconds (0 = none)")
        ->check(finite_number(false))
        ->capture_default_str();
    cmd.add_option("--max-memory", max_memory_mib,
                   "refuse plans whose working memory is estimated above this many MiB")
        ->check(finite_number(true))
        ->capture_default_str();
    cmd.add_option("--max-work", max_work,
                   "colony planners: refuse ants x iterations x cells above this")
        ->check(finite_number(true))
        ->capture_default_str();
}

ResourceLimits PlannerOptions::limits() const {
    ResourceLimits l;
    l.max_memory_bytes = memory_limit_bytes(max_memory_mib);
    l.max_work = max_work;
    return l;
}

void PlannerOptions::resolve() { seed = parse_seed(seed_text); }

ParamOverrides PlannerOptions::overrides() const {
    ParamOverrides out;
    for (const auto& p : params) out.push_back(split_param(p));
    return out;
}

}  // namespace saco::cli
