#include "saco/planners/registry.hpp"

#include <string>

#include "saco/core/error.hpp"
#include "saco/core/suggest.hpp"
#include "saco/planners/astar.hpp"
#include "saco/planners/jps.hpp"
#include "saco/planners/turn_astar.hpp"

namespace saco {
namespace {

PlannerInfo grid_search(std::string name, std::string summary, Heuristic h, bool optimal,
                        bool cost_aware = false) {
    PlannerInfo info;
    info.name = name;
    info.summary = std::move(summary);
    info.traits.optimal = optimal;
    info.traits.cost_aware = cost_aware;
    info.make = [name, h](const ParamValues&) { return std::make_unique<GridSearch>(name, h); };
    return info;
}

std::vector<PlannerInfo> build_registry() {
    std::vector<PlannerInfo> r;
    r.push_back(grid_search("dijkstra", "Dijkstra's algorithm: uniform-cost search, optimal",
                            Heuristic::Zero, true, true));
    r.push_back(grid_search("astar", "A* with the octile heuristic: optimal", Heuristic::Octile,
                            true, true));
    r.push_back(grid_search("astar-manhattan",
                            "A* with the Manhattan heuristic (the paper's A*M): inadmissible with "
                            "diagonal moves, may return longer paths",
                            Heuristic::Manhattan, false));
    r.push_back(grid_search("astar-euclidean",
                            "A* with the Euclidean heuristic (the paper's A*E): optimal",
                            Heuristic::Euclidean, true));
    r.push_back(grid_search("astar-chebyshev",
                            "A* with the Chebyshev heuristic (the paper's A*C): optimal",
                            Heuristic::Chebyshev, true));
    {
        PlannerInfo info;
        info.name = "jps";
        info.summary =
            "jump point search: A* over jump points, optimal on 8-connected grids under every "
            "corner rule (4-connected and turn-limited problems: as astar)";
        info.traits.optimal = true;
        info.make = [](const ParamValues&) { return std::make_unique<JumpPointSearch>(); };
        r.push_back(std::move(info));
    }
    {
        PlannerInfo info;
        info.name = "turn-astar";
        info.summary =
            "exact search over (cell, heading): minimises length + w_turn * turning (radians) + "
            "w_count * turns, honouring max_turn_deg";
        info.params = {
            {"w_turn", ParamType::Real, 1.0, 0.0, 1000.0, "cost per radian of turning", {}, {}, {}},
            {"w_count",
             ParamType::Real,
             0.0,
             0.0,
             1000.0,
             "cost per turn (inflection point)",
             {},
             {},
             {}},
        };
        info.traits.cost_aware = true;
        info.make = [](const ParamValues& p) {
            return std::make_unique<TurnAStar>(
                TurnCostWeights{p.real("w_turn"), p.real("w_count")});
        };
        r.push_back(std::move(info));
    }
    register_colony_planners(r);
    return r;
}

}  // namespace

const std::vector<PlannerInfo>& planner_registry() {
    static const std::vector<PlannerInfo> registry = build_registry();
    return registry;
}

const PlannerInfo& find_planner(std::string_view name) {
    std::string names;
    std::vector<std::string> known;
    for (const auto& info : planner_registry()) {
        if (info.name == name) return info;
        names += (names.empty() ? "" : ", ") + info.name;
        known.push_back(info.name);
    }
    const std::string hint = did_you_mean(name, known);
    throw ConfigError("unknown planner '" + std::string(name) + "' (" +
                      (hint.empty() ? "" : hint + " ") + "valid: " + names + ")");
}

std::string cost_aware_planner_names() {
    std::string names;
    for (const auto& info : planner_registry())
        if (info.traits.cost_aware) names += (names.empty() ? "" : ", ") + info.name;
    return names;
}

void check_cost_support(std::string_view planner, bool cost_aware, double multiplier) {
    if (cost_aware || !(multiplier > 0.0)) return;
    throw ConfigError("planner '" + std::string(planner) +
                      "' does not take cell costs (cost_travel_multiplier > 0); planners "
                      "that do: " +
                      cost_aware_planner_names());
}

std::unique_ptr<Planner> make_planner(std::string_view name, const ParamOverrides& overrides) {
    const PlannerInfo& info = find_planner(name);
    return info.make(resolve_params(info.name, info.params, overrides));
}

}  // namespace saco
