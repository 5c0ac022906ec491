#pragma once
// One parameter table per planner drives --param parsing, range checks, `saco planners`,
// the JSON echo and the docs, so each parameter is written once.

#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace saco {

enum class ParamType { Int, Real, Bool, Choice };

struct ParamSpec {
    std::string key;
    ParamType type = ParamType::Real;
    double default_value = 0.0;
    double min = 0.0;  ///< inclusive
    double max = 0.0;  ///< inclusive
    std::string description;
    std::vector<std::string> choices;  ///< for Choice: value = index into choices
    /// A switch over a set of other keys (Bool only): given explicitly as 1 or 0, it sets each
    /// key of `implies_on` or `implies_off` to its value, except keys the user gave too. So one
    /// key turns a feature set on or off and the resolved values (echoed in every output) say
    /// what ran.
    std::vector<std::pair<std::string, double>> implies_on;
    std::vector<std::pair<std::string, double>> implies_off;

    /// "[min, max]", "0|1" or "a|b|c", as printed by `saco planners`.
    std::string range_text() const;
    /// The default value as it would be written on the command line.
    std::string default_text() const;
};

/// Key = value pairs as given by the user, in order (a later key overrides an earlier one).
using ParamOverrides = std::vector<std::pair<std::string, std::string>>;

/// Resolved parameter values of one planner (every key of its table present).
class ParamValues {
  public:
    ParamValues() = default;
    double real(std::string_view key) const;
    long long integer(std::string_view key) const { return static_cast<long long>(real(key)); }
    bool flag(std::string_view key) const { return real(key) != 0.0; }
    /// The choice name for a Choice parameter.
    const std::string& choice(std::string_view key) const;
    void set(const ParamSpec& spec, double value);
    /// True when the user gave the key (not its default, not set by a switch).
    bool given(std::string_view key) const { return given_.count(std::string(key)) > 0; }
    void mark_given(std::string_view key) { given_.insert(std::string(key)); }
    const std::map<std::string, double, std::less<>>& values() const { return values_; }
    const std::vector<ParamSpec>& specs() const { return specs_; }

  private:
    std::map<std::string, double, std::less<>> values_;
    std::vector<ParamSpec> specs_;
    std::set<std::string> given_;
};

/// Defaults of `specs` with `overrides` applied. Throws ConfigError naming the owner, the bad key
/// or value, and the valid keys or range. Reals must be finite; ints integral.
ParamValues resolve_params(std::string_view owner, const std::vector<ParamSpec>& specs,
                           const ParamOverrides& overrides);

/// Splits "key=value"; throws ConfigError when there is no '=' or the key is empty.
std::pair<std::string, std::string> split_param(std::string_view text);

}  // namespace saco
