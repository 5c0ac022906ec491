#pragma once
// Writing JSON text straight from numbers, in exactly the format of nlohmann's dump (and so of
// dump_json): a document's large arrays are written without building their values first.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace saco {

/// Appends values to `out` as nlohmann's dump(indent, ' ', false, replace) writes them: `indent`
/// < 0 on one line ("," and ":" without spaces), else one value a line, `indent` spaces a level,
/// "[]" and "{}" when empty, floats by nlohmann's own to_chars and non-finite ones as null.
/// `depth` is the level the first value starts at (a member of a document's top-level object:
/// 1). The calls must form one well-nested value; nothing checks that they do.
class JsonTextWriter {
  public:
    JsonTextWriter(std::string& out, int indent, int depth = 0);

    void begin_array() { open('['); }
    void end_array() { close(']'); }
    void begin_object() { open('{'); }
    void end_object() { close('}'); }
    /// An object's key; the next call writes its value.
    void key(std::string_view k);

    void value(double v);
    void value(std::int64_t v);
    void value(std::uint64_t v);
    void value(int v) { value(static_cast<std::int64_t>(v)); }
    void value(std::uint32_t v) { value(static_cast<std::uint64_t>(v)); }
    void null();
    /// Any value, written by nlohmann's serializer at the current level.
    void value(const nlohmann::json& v);

    /// An array of `n` numbers (at most kMaxRow), as begin_array, value(v[i])..., end_array
    /// write it, in one append: a path's point or cell.
    void row(const double* v, std::size_t n);
    void row(const std::int32_t* v, std::size_t n);
    static constexpr std::size_t kMaxRow = 4;

  private:
    void open(char bracket);
    void close(char bracket);
    void separate();  ///< what comes before a value or key: a comma, a new line, the indent
    void newline_indent() { out_.append(newline_.data(), newline_size(depth_)); }
    /// The size of "\n" and the indent of `depth`, which newline_ then holds.
    std::size_t newline_size(int depth) {
        const std::size_t n =
            1 + static_cast<std::size_t>(indent_) * static_cast<std::size_t>(depth);
        if (newline_.size() < n) grow_newline(n);
        return n;
    }
    void grow_newline(std::size_t n);
    template <class T>
    void write_row(const T* v, std::size_t n);
    /// Writes the text of `v` at `p` (64 bytes of room) and returns its end. A row's number
    /// seen recently is copied, not formatted again: a path's points share most coordinates.
    char* number(char* p, double v, bool remember);
    static char* number(char* p, std::int32_t v, bool remember);

    std::string& out_;
    int indent_;
    int depth_;
    bool after_key_ = false;
    std::vector<std::int64_t> counts_;  ///< values so far in each open array or object
    std::string newline_;               ///< "\n" and spaces, at least as deep as written
    struct Formatted {
        std::uint64_t bits = 0;
        std::uint8_t size = 0;  ///< 0: nothing kept
        char text[31] = {};     // nlohmann's longest is 24 ("-1.2345678901234567e-308")
    };
    static constexpr int kSeenBits = 10;
    static constexpr std::size_t kSeen = std::size_t{1} << kSeenBits;
    std::vector<Formatted> seen_;  ///< by a hash of the bits; made on the first row
};

}  // namespace saco
