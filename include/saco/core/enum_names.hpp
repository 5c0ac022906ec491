#pragma once
// One table of names per enum, the spelling of the CLI, the JSON documents and the messages:
// each enum's to_string and parse read its table, so that a name is written once.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "saco/core/error.hpp"

namespace saco {

template <class E>
struct EnumName {
    E value;
    std::string_view name;
    bool listed = true;  ///< false: an accepted alias the "valid:" list of a message leaves out
};

template <class E, std::size_t N>
using EnumNames = std::array<EnumName<E>, N>;

/// The first name of `value` in `names`; `fallback` for a value the table lacks.
template <class E, std::size_t N>
constexpr std::string_view enum_name(const EnumNames<E, N>& names, E value,
                                     std::string_view fallback = "?") {
    for (const auto& n : names) {
        if (n.value == value) return n.name;
    }
    return fallback;
}

/// The value named `text`, if any.
template <class E, std::size_t N>
constexpr std::optional<E> find_enum_name(const EnumNames<E, N>& names, std::string_view text) {
    for (const auto& n : names) {
        if (n.name == text) return n.value;
    }
    return std::nullopt;
}

/// The listed names, comma separated: "a, b, c".
template <class E, std::size_t N>
std::string enum_name_list(const EnumNames<E, N>& names) {
    std::string out;
    for (const auto& n : names) {
        if (!n.listed) continue;
        if (!out.empty()) out += ", ";
        out += n.name;
    }
    return out;
}

/// The value named `text`; ConfigError "unknown <what> '<text>' (valid: <listed names>)".
template <class E, std::size_t N>
E parse_enum_name(const EnumNames<E, N>& names, std::string_view text, std::string_view what) {
    if (const auto value = find_enum_name(names, text)) return *value;
    throw ConfigError("unknown " + std::string(what) + " '" + std::string(text) +
                      "' (valid: " + enum_name_list(names) + ")");
}

}  // namespace saco
