#include "saco/io/json_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "saco/core/format.hpp"
#include "saco/core/suggest.hpp"
#include "saco/io/map_io.hpp"  // format_number

namespace saco {
namespace {

constexpr std::size_t kMaxQuoted = 40;  // characters of a string value quoted in a message
constexpr std::size_t kMaxShown = 24;   // a short array or object is shown as written
constexpr std::size_t kMaxPath = 200;   // a path of absurd keys is cut

/// Control characters as '?', so one problem stays on one line.
std::string one_line(std::string_view s, std::size_t max) {
    std::string out(s.substr(0, max));
    for (char& c : out) {
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    }
    if (s.size() > max) out += "...";
    return out;
}

/// "a", "a or b", "a, b or c".
std::string alternatives(const std::vector<std::string>& names) {
    std::string text;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
        text += names[i];
    }
    return text;
}

std::string integer_text(std::int64_t lo, std::int64_t hi, bool lo_min, bool hi_max) {
    if (lo_min && hi_max) return "an integer";
    if (hi_max) return "an integer >= " + std::to_string(lo);
    if (lo_min) return "an integer <= " + std::to_string(hi);
    return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace

// --- JsonDocument --------------------------------------------------------------------------------

JsonDocument::JsonDocument(std::string name, Mode mode, Raise raise, std::size_t max_problems)
    : name_(std::move(name)), mode_(mode), raise_(std::move(raise)), max_problems_(max_problems) {}

void JsonDocument::report(std::string path, std::string message) {
    const std::int64_t line = locate_ ? locate_(path) : 0;
    problems_.push_back({std::move(path), std::move(message), line});
    const bool full = max_problems_ > 0 && problems_.size() >= max_problems_;
    if (mode_ == Mode::FirstProblem || full) {
        if (raise_) raise_(*this, mode_ == Mode::Collect);
        throw ConfigError(name_.empty() ? joined() : name_ + ": " + joined());
    }
}

void JsonDocument::raise_if_any() const {
    if (problems_.empty()) return;
    if (raise_) raise_(*this, false);
    throw ConfigError(name_.empty() ? joined() : name_ + ": " + joined());
}

std::string JsonDocument::joined() const {
    std::string text;
    for (const auto& p : problems_) text += (text.empty() ? "" : "; ") + p.message;
    return text;
}

// --- JsonRange -----------------------------------------------------------------------------------

bool JsonRange::contains(double v) const {
    if (!std::isfinite(v)) return false;
    const bool above_lo = lo_open ? v > lo : v >= lo;
    const bool below_hi = hi_open ? v < hi : v <= hi;
    return above_lo && below_hi;
}

std::string JsonRange::text() const {
    const bool no_lo = std::isinf(lo) && lo < 0, no_hi = std::isinf(hi) && hi > 0;
    if (no_lo && no_hi) return "a number";
    if (no_hi) return std::string("a number ") + (lo_open ? "> " : ">= ") + format_number(lo);
    if (no_lo) return std::string("a number ") + (hi_open ? "< " : "<= ") + format_number(hi);
    return std::string("a number in ") + (lo_open ? "(" : "[") + format_number(lo) + ", " +
           format_number(hi) + (hi_open ? ")" : "]");
}

// --- BasicJsonReader -----------------------------------------------------------------------------

template <class Json>
BasicJsonReader<Json>::BasicJsonReader(const Json& value, JsonDocument& doc, std::string path)
    : value_(&value), doc_(&doc), path_(std::move(path)) {}

template <class Json>
std::size_t BasicJsonReader<Json>::size() const {
    return is_array() || is_object() ? value_->size() : 0;
}

template <class Json>
bool BasicJsonReader<Json>::has(std::string_view key) const {
    return is_object() && value_->find(key) != value_->end();
}

template <class Json>
BasicJsonReader<Json> BasicJsonReader<Json>::at(std::string_view key) const {
    std::string path = path_.empty() ? std::string(key) : path_ + "." + std::string(key);
    const Json* child = nullptr;
    if (is_object()) {
        const auto it = value_->find(key);
        if (it != value_->end()) child = &*it;
    }
    return BasicJsonReader(child, doc_, std::move(path), note_);
}

template <class Json>
BasicJsonReader<Json> BasicJsonReader<Json>::operator[](std::size_t i) const {
    const Json* child = is_array() && i < value_->size() ? &(*value_)[i] : nullptr;
    return BasicJsonReader(child, doc_, path_ + "[" + std::to_string(i) + "]", note_);
}

template <class Json>
BasicJsonReader<Json> BasicJsonReader<Json>::required(std::string_view key) const {
    BasicJsonReader child = at(key);
    if (!child.present() && is_object())
        doc_->report(child.path_, child.subject() + " is required");
    return child;
}

template <class Json>
BasicJsonReader<Json> BasicJsonReader<Json>::noted(std::string note) const {
    return BasicJsonReader(value_, doc_, path_, std::move(note));
}

template <class Json>
std::string BasicJsonReader<Json>::subject() const {
    if (path_.empty()) return "the top level";
    return "'" + one_line(path_, kMaxPath) + "'" + (note_.empty() ? "" : " (" + note_ + ")");
}

template <class Json>
std::string BasicJsonReader<Json>::found() const {
    if (!present()) return "nothing";
    const Json& v = *value_;
    if (v.is_string()) {
        const auto& s = v.template get_ref<const typename Json::string_t&>();
        return "'" + one_line(s, kMaxQuoted) + "'";
    }
    if (v.is_array() || v.is_object()) {
        const char* what = v.is_array() ? (v.empty() ? "an empty array" : "an array")
                                        : (v.empty() ? "an empty object" : "an object");
        if (v.empty()) return what;
        // A short one as written ("an array [1.5,2]"); its size bounded before it is written.
        if (v.size() <= kMaxShown / 2) {
            const std::string text = v.dump(-1, ' ', false, Json::error_handler_t::replace);
            if (text.size() <= kMaxShown)
                return std::string(what) + " " + one_line(text, kMaxShown);
        }
        return what;
    }
    return v.dump(-1, ' ', false, Json::error_handler_t::replace);  // number, true, false, null
}

template <class Json>
void BasicJsonReader<Json>::fail(const std::string& problem) const {
    doc_->report(path_, path_.empty() ? problem : subject() + ": " + problem);
}

template <class Json>
void BasicJsonReader<Json>::fail_expected(std::string_view expected) const {
    doc_->report(path_, subject() + " must be " + std::string(expected) + ", not " + found());
}

template <class Json>
std::optional<std::string> BasicJsonReader<Json>::string() const {
    if (!present()) return std::nullopt;
    if (!value_->is_string()) {
        fail_expected("a string");
        return std::nullopt;
    }
    return value_->template get<std::string>();
}

template <class Json>
std::optional<bool> BasicJsonReader<Json>::boolean() const {
    if (!present()) return std::nullopt;
    if (!value_->is_boolean()) {
        fail_expected("true or false");
        return std::nullopt;
    }
    return value_->template get<bool>();
}

template <class Json>
std::optional<std::int64_t> BasicJsonReader<Json>::integer(std::int64_t lo, std::int64_t hi) const {
    if (!present()) return std::nullopt;
    constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
    constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
    const Json& v = *value_;
    if (v.is_number_integer()) {
        if (v.is_number_unsigned()) {
            const auto u = v.template get<std::uint64_t>();
            if (hi >= 0 && u <= static_cast<std::uint64_t>(hi) &&
                static_cast<std::int64_t>(u) >= lo) {
                return static_cast<std::int64_t>(u);
            }
        } else {
            const auto s = v.template get<std::int64_t>();
            if (s >= lo && s <= hi) return s;
        }
    }
    fail_expected(integer_text(lo, hi, lo == kMin, hi == kMax));
    return std::nullopt;
}

template <class Json>
std::optional<std::uint64_t> BasicJsonReader<Json>::uint64(std::uint64_t lo, std::uint64_t hi,
                                                           DecimalText text) const {
    if (!present()) return std::nullopt;
    const Json& v = *value_;
    std::optional<std::uint64_t> u;
    if (v.is_number_unsigned()) {
        u = v.template get<std::uint64_t>();
    } else if (v.is_number_integer()) {
        const auto s = v.template get<std::int64_t>();
        if (s >= 0) u = static_cast<std::uint64_t>(s);
    } else if (v.is_string() && text == DecimalText::Accepted) {
        const auto& t = v.template get_ref<const typename Json::string_t&>();
        std::uint64_t parsed = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), parsed);
        if (!t.empty() && ec == std::errc() && end == t.data() + t.size()) u = parsed;
    }
    if (u && *u >= lo && *u <= hi) return u;
    std::string expected =
        hi == std::numeric_limits<std::uint64_t>::max()
            ? "an integer >= " + std::to_string(lo)
            : "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    fail_expected(expected);
    return std::nullopt;
}

template <class Json>
std::optional<double> BasicJsonReader<Json>::number(const JsonRange& range) const {
    if (!present()) return std::nullopt;
    if (value_->is_number()) {
        const double d = value_->template get<double>();
        if (range.contains(d)) return d;
    }
    fail_expected(range.text());
    return std::nullopt;
}

template <class Json>
std::optional<double> BasicJsonReader<Json>::number_or_null(const JsonRange& range) const {
    if (is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!present() || value_->is_number()) return number(range);
    fail_expected(range.text() + " or null");
    return std::nullopt;
}

template <class Json>
std::optional<std::size_t> BasicJsonReader<Json>::one_of(
    const std::vector<std::string>& names) const {
    if (!present()) return std::nullopt;
    std::string hint;
    if (value_->is_string()) {
        const auto& s = value_->template get_ref<const typename Json::string_t&>();
        for (std::size_t i = 0; i < names.size(); ++i) {
            if (names[i] == s) return i;
        }
        hint = did_you_mean(s, names);
    }
    doc_->report(path_, subject() + " must be " + alternatives(names) + ", not " + found() +
                            (hint.empty() ? "" : " (" + hint + ")"));
    return std::nullopt;
}

template <class Json>
std::optional<Cell> BasicJsonReader<Json>::cell() const {
    if (!present()) return std::nullopt;
    const Json& v = *value_;
    constexpr auto kLo = std::numeric_limits<std::int32_t>::min();
    constexpr auto kHi = std::numeric_limits<std::int32_t>::max();
    const auto coordinate = [&](const Json& c) -> std::optional<std::int32_t> {
        if (c.is_number_unsigned()) {
            const auto u = c.template get<std::uint64_t>();
            if (u <= static_cast<std::uint64_t>(kHi)) return static_cast<std::int32_t>(u);
        } else if (c.is_number_integer()) {
            const auto s = c.template get<std::int64_t>();
            if (s >= kLo && s <= kHi) return static_cast<std::int32_t>(s);
        }
        return std::nullopt;
    };
    if (v.is_array() && v.size() == 2) {
        const auto x = coordinate(v[0]), y = coordinate(v[1]);
        if (x && y) return Cell{*x, *y};
    }
    fail_expected("a cell [x, y] of two integers");
    return std::nullopt;
}

template <class Json>
std::optional<std::vector<double>> BasicJsonReader<Json>::numbers(std::size_t n,
                                                                  const JsonRange& range,
                                                                  std::string_view expected) const {
    if (!present()) return std::nullopt;
    if (!value_->is_array() || value_->size() != n) {
        fail_expected(expected.empty() ? "an array of " + std::to_string(n) + " numbers"
                                       : std::string(expected));
        return std::nullopt;
    }
    std::vector<double> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const auto v = (*this)[i].number(range);
        if (!v) return std::nullopt;  // one bad element is enough to report
        out.push_back(*v);
    }
    return out;
}

template <class Json>
std::optional<std::string> BasicJsonReader<Json>::scalar_text() const {
    if (!present()) return std::nullopt;
    const Json& v = *value_;
    if (v.is_boolean()) return std::string(v.template get<bool>() ? "true" : "false");
    if (v.is_number_integer()) return v.dump();
    if (v.is_number_float()) {
        char buf[64];
        format_c(buf, sizeof buf, "%.17g", v.template get<double>());
        return std::string(buf);
    }
    if (v.is_string()) return v.template get<std::string>();
    fail_expected("a number, a boolean or a string");
    return std::nullopt;
}

template <class Json>
bool BasicJsonReader<Json>::object(std::string_view expected) const {
    if (!present()) return false;
    if (value_->is_object()) return true;
    fail_expected(expected.empty() ? "an object" : expected);
    return false;
}

template <class Json>
bool BasicJsonReader<Json>::array(std::size_t min_size, std::string_view expected) const {
    if (!present()) return false;
    if (value_->is_array() && value_->size() >= min_size) return true;
    if (!expected.empty()) {
        fail_expected(expected);
    } else if (min_size == 0) {
        fail_expected("an array");
    } else if (min_size == 1) {
        fail_expected("a non-empty array");
    } else {
        fail_expected("an array of at least " + std::to_string(min_size) + " elements");
    }
    return false;
}

template <class Json>
std::vector<BasicJsonReader<Json>> BasicJsonReader<Json>::elements(
    std::size_t min_size, std::string_view expected) const {
    std::vector<BasicJsonReader> out;
    if (!array(min_size, expected)) return out;
    out.reserve(value_->size());
    for (std::size_t i = 0; i < value_->size(); ++i) out.push_back((*this)[i]);
    return out;
}

template <class Json>
std::vector<std::pair<std::string, BasicJsonReader<Json>>> BasicJsonReader<Json>::members(
    std::string_view expected) const {
    std::vector<std::pair<std::string, BasicJsonReader>> out;
    if (!object(expected)) return out;
    out.reserve(value_->size());
    for (auto it = value_->begin(); it != value_->end(); ++it) {
        std::string path = path_.empty() ? it.key() : path_ + "." + it.key();
        out.emplace_back(it.key(), BasicJsonReader(&it.value(), doc_, std::move(path), note_));
    }
    return out;
}

template <class Json>
bool BasicJsonReader<Json>::check_keys(const std::vector<std::string>& valid) const {
    if (!object()) return false;
    bool ok = true;
    for (auto it = value_->begin(); it != value_->end(); ++it) {
        const std::string& key = it.key();
        if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
        ok = false;
        const std::string path = path_.empty() ? key : path_ + "." + key;
        const std::string hint = did_you_mean(key, valid);
        std::string list;
        for (const auto& k : valid) list += (list.empty() ? "" : ", ") + k;
        doc_->report(path, "unknown key '" + one_line(path, kMaxPath) + "'" +
                               (note_.empty() ? "" : " (" + note_ + ")") + " (" +
                               (hint.empty() ? "" : hint + " ") + "valid: " + list + ")");
    }
    return ok;
}

template class BasicJsonReader<nlohmann::json>;
template class BasicJsonReader<nlohmann::ordered_json>;

}  // namespace saco
