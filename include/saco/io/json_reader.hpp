#pragma once
// One reader for the JSON documents saco is given (bench requests, scene files, run records,
// plan requests): a cursor over a parsed nlohmann document that knows the path to where it
// stands and the document it reads, with typed getters that check and report in one style.
//
// Messages. Every problem names the path to its value, in single quotes, the way a JSON
// document addresses it (`runs[2].params.alpha`, `bounds[0]`), and says what was expected and
// what was found:
//
//   <document>: '<path>' must be <expected>, not <found>
//   <document>: '<path>' is required
//   <document>: unknown key '<path>' (did you mean '<key>'? valid: <key>, <key>, ...)
//   <document>: '<path>': <problem>                      (a check of the caller's own)
//
// <found> is the value as written: a number as JSON writes it (`-3`, `1.5`), a string in
// single quotes (shortened to 40 characters, control characters as '?'), `true`, `false`,
// `null`, `an array` or `an object`. A cursor may carry a note, shown after its path and its
// descendants' (`'planners[1].params.rho' (saco) must be ...`), to name what an index is.
// At the top level (the empty path) a problem reads `the top level must be ...`.
//
// <document> is the document's name: "bench request FILE", "plan request", "run record". A
// document read from a file with lines, whose problems are reported as ParseErrors
// "FILE:LINE: ...", is named by its file and line instead (scene files; the runs log names the
// line of a run record).
//
// A JsonDocument either throws at the first problem (a request answered at once) or collects
// them all and throws them together (a file a user fixes in one go): "<document>: p1; p2".
// By default it throws ConfigError; a reader whose documents have lines passes its own raise.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/core/cell.hpp"
#include "saco/core/error.hpp"

namespace saco {

/// One problem of a document: the path of its value and the whole message for it (without the
/// document's name).
struct JsonProblem {
    std::string path;
    std::string message;
    std::int64_t line = 0;  ///< where the document's locate function puts it (0: unknown)
};

/// The document a reader reads: its name in messages and what becomes of its problems.
class JsonDocument {
  public:
    enum class Mode {
        FirstProblem,  ///< report() throws at once
        Collect,       ///< report() records; raise_if_any() throws them together
    };
    /// Throws the problems (never returns). `stopped_early`: max_problems was reached.
    using Raise = std::function<void(const JsonDocument&, bool stopped_early)>;

    /// `raise` defaults to ConfigError("<name>: p1; p2; ..."). With max_problems > 0 a
    /// collecting document throws when it has that many problems, so a file wrong everywhere
    /// is not read to its end.
    explicit JsonDocument(std::string name, Mode mode = Mode::FirstProblem, Raise raise = {},
                          std::size_t max_problems = 0);

    /// The line of the value at a path, asked when a problem is reported (a reader that keeps
    /// the lines of the values as they are parsed).
    using Locate = std::function<std::int64_t(const std::string& path)>;
    void locate_with(Locate locate) { locate_ = std::move(locate); }

    const std::string& name() const { return name_; }
    const std::vector<JsonProblem>& problems() const { return problems_; }
    bool has_problems() const { return !problems_.empty(); }

    /// Records a problem at `path` (message as the header describes); in FirstProblem mode, or
    /// at max_problems, throws.
    void report(std::string path, std::string message);
    /// Throws the collected problems, if any.
    void raise_if_any() const;
    /// The problems' messages joined by "; ".
    std::string joined() const;

  private:
    std::string name_;
    Mode mode_;
    Raise raise_;
    Locate locate_;
    std::size_t max_problems_;
    std::vector<JsonProblem> problems_;
};

/// The interval a number must lie in, and its words in messages.
struct JsonRange {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    bool lo_open = false;
    bool hi_open = false;

    /// Any finite number.
    static JsonRange any() { return {}; }
    /// [lo, +inf): "a number >= lo".
    static JsonRange at_least(double lo) { return {lo}; }
    /// (lo, +inf): "a number > lo".
    static JsonRange above(double lo) {
        return {lo, std::numeric_limits<double>::infinity(), true};
    }
    /// [lo, hi]: "a number in [lo, hi]".
    static JsonRange between(double lo, double hi) { return {lo, hi}; }

    bool contains(double v) const;
    /// "a number in [0, 180]", "a number > 0", "a number in (0, 1]", "a number".
    std::string text() const;
};

/// How a reader takes a string where it reads an integer.
enum class DecimalText {
    Refused,   ///< only a JSON number
    Accepted,  ///< also a string of decimal digits ("18446744073709551615"), for seeds
};

/// A cursor over a value of a parsed document (nlohmann::json or nlohmann::ordered_json; see
/// JsonReader and OrderedJsonReader). A cursor may stand where nothing is (a key that is absent):
/// its getters then return nullopt without a report, unless required() was asked.
///
/// Getters return the value when it is there and right; nullopt when it is absent, or when it
/// is wrong, after reporting the problem to the document (which throws in FirstProblem mode).
/// No getter throws anything but the document's error.
template <class Json>
class BasicJsonReader {
  public:
    /// The cursor at the top of `value` (path "" or `path`); `doc` must outlive it.
    BasicJsonReader(const Json& value, JsonDocument& doc, std::string path = {});

    // --- where it stands -----------------------------------------------------------------------
    bool present() const { return value_ != nullptr; }
    /// The value; present() must hold.
    const Json& json() const { return *value_; }
    const std::string& path() const { return path_; }
    JsonDocument& document() const { return *doc_; }
    bool is_null() const { return present() && value_->is_null(); }
    bool is_string() const { return present() && value_->is_string(); }
    bool is_number() const { return present() && value_->is_number(); }
    bool is_boolean() const { return present() && value_->is_boolean(); }
    bool is_array() const { return present() && value_->is_array(); }
    bool is_object() const { return present() && value_->is_object(); }
    /// Elements of an array, keys of an object, else 0.
    std::size_t size() const;
    bool has(std::string_view key) const;

    /// The member `key` (absent when this is not an object or has no such key).
    BasicJsonReader at(std::string_view key) const;
    /// The element `i` (absent when this is not an array or is shorter).
    BasicJsonReader operator[](std::size_t i) const;
    /// at(key), reported "'<path>' is required" when it is absent (and this is an object).
    BasicJsonReader required(std::string_view key) const;
    /// This cursor with `note` shown after its path and its descendants' in messages.
    BasicJsonReader noted(std::string note) const;

    // --- typed getters -------------------------------------------------------------------------
    std::optional<std::string> string() const;
    std::optional<bool> boolean() const;
    /// An integer in [lo, hi] ("an integer in [lo, hi]", "an integer >= lo", "an integer").
    std::optional<std::int64_t> integer(
        std::int64_t lo = std::numeric_limits<std::int64_t>::min(),
        std::int64_t hi = std::numeric_limits<std::int64_t>::max()) const;
    /// An unsigned integer in [lo, hi], up to 2^64-1 (seeds).
    std::optional<std::uint64_t> uint64(
        std::uint64_t lo = 0, std::uint64_t hi = std::numeric_limits<std::uint64_t>::max(),
        DecimalText text = DecimalText::Refused) const;
    /// A finite number in `range`.
    std::optional<double> number(const JsonRange& range = JsonRange::any()) const;
    /// As number(), but null (how saco writes a non-finite value) is NaN.
    std::optional<double> number_or_null(const JsonRange& range = JsonRange::any()) const;
    /// One of `names` (a string), as its index; a near miss gets "did you mean".
    std::optional<std::size_t> one_of(const std::vector<std::string>& names) const;
    /// A string given to `parse` (a function of saco's that names values, as parse_corner_rule):
    /// its result, or nullopt after reporting the saco::Error it threw as "'<path>': <what>".
    template <class F>
    auto parsed(F&& parse) const -> std::optional<std::decay_t<decltype(parse(std::string()))>>;
    /// A cell [x, y] of two integers (32-bit).
    std::optional<Cell> cell() const;
    /// An array of exactly `n` finite numbers in `range` (`expected` names it in messages,
    /// "[min_x, min_y, max_x, max_y]"; by default "an array of N numbers").
    std::optional<std::vector<double>> numbers(std::size_t n,
                                               const JsonRange& range = JsonRange::any(),
                                               std::string_view expected = {}) const;
    /// A number, a boolean or a string as the text `--param KEY=VALUE` would give (a boolean
    /// "true" or "false", a number as JSON writes it, to 17 digits).
    std::optional<std::string> scalar_text() const;

    // --- containers ----------------------------------------------------------------------------
    /// Reports unless the value is an object (`expected` names it; default "an object").
    bool object(std::string_view expected = {}) const;
    /// Reports unless the value is an array of at least `min_size` elements.
    bool array(std::size_t min_size = 0, std::string_view expected = {}) const;
    /// The elements of an array (none, after a report, when it is not one or is too short).
    std::vector<BasicJsonReader> elements(std::size_t min_size = 0,
                                          std::string_view expected = {}) const;
    /// The members of an object in the document's order (keys as written), for objects of
    /// KEY: VALUE; none, after a report, when it is not an object.
    std::vector<std::pair<std::string, BasicJsonReader>> members(
        std::string_view expected = {}) const;
    /// Reports each key of this object that is not in `valid`, with the valid keys and a
    /// "did you mean"; reports when the value is not an object. True when all are known.
    bool check_keys(const std::vector<std::string>& valid) const;

    // --- the caller's own checks ---------------------------------------------------------------
    /// Reports "'<path>': <problem>" (just <problem> at the top level).
    void fail(const std::string& problem) const;
    /// Reports "'<path>' must be <expected>, not <found>".
    void fail_expected(std::string_view expected) const;
    /// The value as messages quote it: `-3`, `'abc'`, `null`, `an array`, ...
    std::string found() const;

  private:
    BasicJsonReader(const Json* value, JsonDocument* doc, std::string path, std::string note)
        : value_(value), doc_(doc), path_(std::move(path)), note_(std::move(note)) {}
    std::string subject() const;  // "'<path>' (<note>)" or "the top level"

    const Json* value_;
    JsonDocument* doc_;
    std::string path_;
    std::string note_;
};

template <class Json>
template <class F>
auto BasicJsonReader<Json>::parsed(F&& parse) const
    -> std::optional<std::decay_t<decltype(parse(std::string()))>> {
    const std::optional<std::string> text = string();
    if (!text) return std::nullopt;
    try {
        return parse(*text);
    } catch (const Error& e) {
        fail(e.what());
        return std::nullopt;
    }
}

using JsonReader = BasicJsonReader<nlohmann::json>;
using OrderedJsonReader = BasicJsonReader<nlohmann::ordered_json>;

extern template class BasicJsonReader<nlohmann::json>;
extern template class BasicJsonReader<nlohmann::ordered_json>;

}  // namespace saco
