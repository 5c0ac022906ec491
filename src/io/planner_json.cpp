#include "saco/io/planner_json.hpp"

#include <cmath>
#include <string>

#include "saco/io/json.hpp"

namespace saco {
namespace {

std::string type_name(ParamType type) {
    switch (type) {
        case ParamType::Int:
            return "int";
        case ParamType::Real:
            return "real";
        case ParamType::Bool:
            return "bool";
        case ParamType::Choice:
            return "choice";
    }
    return "real";
}

/// A value of `spec`'s type as JSON: an integer, a number (null if not finite), true/false, or
/// the choice's name.
nlohmann::json typed_value(const ParamSpec& spec, double v) {
    switch (spec.type) {
        case ParamType::Int:
            return static_cast<long long>(v);
        case ParamType::Bool:
            return v != 0.0;
        case ParamType::Choice:
            return spec.choices.at(static_cast<std::size_t>(v));
        case ParamType::Real:
            break;
    }
    return json_number(v);
}

/// A switch's implied values, typed by the parameters they set.
nlohmann::json implied_json(const PlannerInfo& info,
                            const std::vector<std::pair<std::string, double>>& implied) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, v] : implied) {
        const ParamSpec* target = nullptr;
        for (const auto& s : info.params) {
            if (s.key == key) target = &s;
        }
        out[key] = target != nullptr ? typed_value(*target, v) : json_number(v);
    }
    return out;
}

nlohmann::json param_json(const PlannerInfo& info, const ParamSpec& spec) {
    const bool numeric = spec.type == ParamType::Int || spec.type == ParamType::Real;
    nlohmann::json p;
    p["key"] = spec.key;
    p["type"] = type_name(spec.type);
    p["default_value"] = typed_value(spec, spec.default_value);
    p["default_text"] = spec.default_text();
    // Bounds only for numbers, of the parameter's type; an infinite bound (none) is null.
    const auto bound = [&](double v) {
        if (!numeric || !std::isfinite(v)) return nlohmann::json();
        return typed_value(spec, v);
    };
    p["min"] = bound(spec.min);
    p["max"] = bound(spec.max);
    p["range_text"] = spec.range_text();
    p["choices"] = spec.choices;
    p["description"] = spec.description;
    p["implies_on"] = implied_json(info, spec.implies_on);
    p["implies_off"] = implied_json(info, spec.implies_off);
    return p;
}

}  // namespace

nlohmann::json planner_json(const PlannerInfo& info) {
    nlohmann::json p;
    p["name"] = info.name;
    p["summary"] = info.summary;
    p["optimal"] = info.traits.optimal;
    p["stochastic"] = info.traits.stochastic;
    p["iterative"] = info.traits.iterative;
    p["pheromone"] = info.traits.pheromone;
    p["threads"] = info.traits.threads;
    p["params"] = nlohmann::json::array();
    for (const auto& spec : info.params) p["params"].push_back(param_json(info, spec));
    return p;
}

nlohmann::json planners_json(const std::vector<const PlannerInfo*>& planners) {
    nlohmann::json doc;
    doc["schema_version"] = kJsonSchemaVersion;
    doc["planners"] = nlohmann::json::array();
    for (const PlannerInfo* info : planners) doc["planners"].push_back(planner_json(*info));
    return doc;
}

}  // namespace saco
