#pragma once
// Private helpers shared by the map format parsers (not installed).

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/grid.hpp"

namespace saco::detail {

/// Splits text into lines ('\n'; a trailing '\r' is dropped), counting line numbers from 1.
/// A leading UTF-8 byte order mark is skipped.
class LineReader {
  public:
    explicit LineReader(std::string_view text) : text_(text) {
        if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;  // a UTF-8 byte order mark
    }
    /// The next line, or false at the end. A final line without '\n' counts; an empty text has
    /// no lines.
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        const std::size_t end = text_.find('\n', pos_);
        const std::size_t stop = end == std::string_view::npos ? text_.size() : end;
        line = text_.substr(pos_, stop - pos_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos_ = end == std::string_view::npos ? text_.size() : end + 1;
        ++line_;
        return true;
    }
    std::int64_t line() const { return line_; }

  private:
    std::string_view text_;
    std::size_t pos_ = 0;
    std::int64_t line_ = 0;
};

inline bool is_blank(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

/// `'text'` for messages: at most `max` characters, control and non-ASCII bytes as \xNN.
inline std::string quote(std::string_view s, std::size_t max = 24) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out = "'";
    const bool cut = s.size() > max;
    if (cut) s = s.substr(0, max);
    for (const char ch : s) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c >= 0x7f || c == '\'' || c == '\\') {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        } else {
            out += ch;
        }
    }
    out += cut ? "...'" : "'";
    return out;
}

enum class NumberStatus { Ok, NotANumber, OutOfRange };

/// A decimal integer: optional '-', then digits only, nothing else.
inline NumberStatus parse_int64(std::string_view s, std::int64_t& value) {
    if (s.empty()) return NumberStatus::NotANumber;
    const char* first = s.data();
    const char* last = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range) {
        // Still all digits? Then it is a number, just too big.
        return NumberStatus::OutOfRange;
    }
    if (ec != std::errc() || ptr != last) return NumberStatus::NotANumber;
    return NumberStatus::Ok;
}

/// A finite decimal real (from_chars syntax: no leading '+', no hex); false otherwise.
inline bool parse_finite_double(std::string_view s, double& value) {
    if (s.empty()) return false;
    const char* last = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), last, value);
    return ec == std::errc() && ptr == last && std::isfinite(value);
}

/// A real for messages: "%.15g" ("0.65", "1e-06", "1e+301"): never hundreds of digits, and
/// digits enough to tell apart any two values a user writes.
inline std::string format_real(double v) {
    char buf[32];
    saco::format_c(buf, sizeof buf, "%.15g", v);
    return buf;
}

/// check_grid_size with "name:line: " (or "name: " for line 0) in front of the message.
inline void check_size_at(std::int64_t width, std::int64_t height, std::int64_t max_cells,
                          const std::string& name, std::int64_t line) {
    try {
        check_grid_size(width, height, max_cells);
    } catch (const LimitError& e) {
        throw LimitError(line > 0 ? name + ":" + std::to_string(line) + ": " + e.what()
                                  : name + ": " + e.what());
    }
}

}  // namespace saco::detail
