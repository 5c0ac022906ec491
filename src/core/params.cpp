#include "saco/core/params.hpp"

#include <charconv>
#include <cmath>
#include <locale>
#include <sstream>
#include <string>

#include "saco/core/error.hpp"
#include "saco/core/real_text.hpp"
#include "saco/core/suggest.hpp"

namespace saco {
namespace {

std::string number_text(double v, ParamType type) {
    if (type == ParamType::Int || type == ParamType::Bool) {
        return std::to_string(static_cast<long long>(v));
    }
    std::ostringstream out;
    out.imbue(std::locale::classic());  // a host's global C++ locale must not group or comma it
    out.precision(15);
    out << v;
    return out.str();
}

std::string valid_keys(const std::vector<ParamSpec>& specs) {
    if (specs.empty()) return "none";
    std::string keys;
    for (const auto& s : specs) {
        if (!keys.empty()) keys += ", ";
        keys += s.key;
    }
    return keys;
}

}  // namespace

std::string ParamSpec::range_text() const {
    switch (type) {
        case ParamType::Bool:
            return "0|1";
        case ParamType::Choice: {
            std::string text;
            for (const auto& c : choices) text += (text.empty() ? "" : "|") + c;
            return text;
        }
        default:
            break;
    }
    const auto bound = [this](double v) {
        if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
        return number_text(v, type);
    };
    return "[" + bound(min) + ", " + bound(max) + "]";
}

std::string ParamSpec::default_text() const {
    if (type == ParamType::Choice) return choices.at(static_cast<std::size_t>(default_value));
    if (std::isinf(default_value)) return default_value > 0 ? "inf" : "-inf";
    return number_text(default_value, type);
}

double ParamValues::real(std::string_view key) const {
    const auto it = values_.find(key);
    if (it == values_.end())
        throw ConfigError("internal: parameter '" + std::string(key) + "' not set");
    return it->second;
}

const std::string& ParamValues::choice(std::string_view key) const {
    for (const auto& s : specs_) {
        if (s.key == key) return s.choices.at(static_cast<std::size_t>(real(key)));
    }
    throw ConfigError("internal: parameter '" + std::string(key) + "' not set");
}

void ParamValues::set(const ParamSpec& spec, double value) {
    if (values_.find(spec.key) == values_.end()) specs_.push_back(spec);
    values_[spec.key] = value;
}

ParamValues resolve_params(std::string_view owner, const std::vector<ParamSpec>& specs,
                           const ParamOverrides& overrides) {
    ParamValues values;
    for (const auto& s : specs) values.set(s, s.default_value);
    for (const auto& [key, text] : overrides) {
        const ParamSpec* spec = nullptr;
        for (const auto& s : specs) {
            if (s.key == key) spec = &s;
        }
        const std::string who = "planner '" + std::string(owner) + "'";
        if (spec == nullptr) {
            std::vector<std::string> keys;
            for (const auto& s : specs) keys.push_back(s.key);
            const std::string hint = did_you_mean(key, keys);
            throw ConfigError("unknown parameter '" + key + "' for " + who + " (" +
                              (hint.empty() ? "" : hint + " ") + "valid: " + valid_keys(specs) +
                              ")");
        }
        double v = 0.0;
        if (spec->type == ParamType::Choice) {
            bool found = false;
            for (std::size_t i = 0; i < spec->choices.size(); ++i) {
                if (spec->choices[i] == text) {
                    v = static_cast<double>(i);
                    found = true;
                }
            }
            if (!found) {
                throw ConfigError("invalid value '" + text + "' for parameter '" + key + "' of " +
                                  who + " (valid: " + spec->range_text() + ")");
            }
        } else {
            if (spec->type == ParamType::Bool && (text == "true" || text == "false")) {
                v = text == "true" ? 1.0 : 0.0;
            } else if (const RealText status = parse_real(text, v);
                       status == RealText::TooLarge || status == RealText::TooSmall) {
                throw ConfigError("invalid value for parameter '" + key + "' of " + who + ": " +
                                  real_text_problem(text, status) + " (range " +
                                  spec->range_text() + ")");
            } else if (status != RealText::Ok || !std::isfinite(v)) {
                throw ConfigError("invalid value '" + text + "' for parameter '" + key + "' of " +
                                  who + ": not a finite number (range " + spec->range_text() + ")");
            }
            if ((spec->type == ParamType::Int || spec->type == ParamType::Bool) &&
                v != std::floor(v)) {
                throw ConfigError("invalid value '" + text + "' for parameter '" + key + "' of " +
                                  who + ": not an integer (range " + spec->range_text() + ")");
            }
            if (v < spec->min || v > spec->max) {
                throw ConfigError("value " + text + " for parameter '" + key + "' of " + who +
                                  " is out of range " + spec->range_text());
            }
        }
        values.set(*spec, v);
        values.mark_given(key);
    }
    // Switches last, so the order of the overrides does not matter.
    for (const auto& s : specs) {
        if (s.implies_on.empty() && s.implies_off.empty()) continue;
        if (!values.given(s.key)) continue;
        for (const auto& [key, v] : values.flag(s.key) ? s.implies_on : s.implies_off) {
            if (values.given(key)) continue;
            for (const auto& t : specs) {
                if (t.key == key) values.set(t, v);
            }
        }
    }
    return values;
}

std::pair<std::string, std::string> split_param(std::string_view text) {
    const auto eq = text.find('=');
    if (eq == std::string_view::npos || eq == 0) {
        throw ConfigError("parameter '" + std::string(text) + "' is not of the form KEY=VALUE");
    }
    return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

}  // namespace saco
