#include "saco/io/json_text.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>

namespace saco {

namespace {

using Serializer = nlohmann::detail::serializer<nlohmann::json>;

/// nlohmann's dump of `v` starting at `depth`: its serializer itself, so strings are escaped
/// (and invalid UTF-8 replaced) exactly as dump_json does.
void serialize(std::string& out, const nlohmann::json& v, int indent, int depth) {
    Serializer s(nlohmann::detail::output_adapter<char, std::string>(out), ' ',
                 nlohmann::json::error_handler_t::replace);
    if (indent >= 0) {
        s.dump(v, true, false, static_cast<unsigned>(indent),
               static_cast<unsigned>(indent) * static_cast<unsigned>(depth));
    } else {
        s.dump(v, false, false, 0);
    }
}

/// A key nlohmann writes as it is: printable ASCII without '"' or '\' (it escapes only those two,
/// control characters, and with ensure_ascii off nothing else).
bool plain_key(std::string_view k) {
    for (const char c : k) {
        const auto u = static_cast<unsigned char>(c);
        if (u < 0x20 || u > 0x7E || c == '"' || c == '\\') return false;
    }
    return true;
}

}  // namespace

JsonTextWriter::JsonTextWriter(std::string& out, int indent, int depth)
    : out_(out), indent_(indent), depth_(depth) {
    counts_.reserve(8);
    grow_newline(64);  // a row copies 16 of its bytes whatever its indent
}

void JsonTextWriter::grow_newline(std::size_t n) {
    newline_.assign(std::max<std::size_t>(n, 64), ' ');
    newline_[0] = '\n';
}

void JsonTextWriter::separate() {
    if (after_key_) {
        after_key_ = false;
        return;
    }
    if (counts_.empty()) return;  // the outermost value
    if (counts_.back()++ > 0) out_.push_back(',');
    if (indent_ >= 0) newline_indent();
}

void JsonTextWriter::open(char bracket) {
    separate();
    out_.push_back(bracket);
    counts_.push_back(0);
    ++depth_;
}

void JsonTextWriter::close(char bracket) {
    const std::int64_t n = counts_.back();
    counts_.pop_back();
    --depth_;
    if (n > 0 && indent_ >= 0) newline_indent();
    out_.push_back(bracket);
}

void JsonTextWriter::key(std::string_view k) {
    separate();
    if (plain_key(k)) {
        out_.push_back('"');
        out_.append(k);
        out_.push_back('"');
    } else {
        serialize(out_, nlohmann::json(std::string(k)), -1, 0);
    }
    out_.append(indent_ >= 0 ? ": " : ":");
    after_key_ = true;
}

void JsonTextWriter::value(double v) {
    separate();
    char buf[64];
    out_.append(buf, static_cast<std::size_t>(number(buf, v, false) - buf));
}

char* JsonTextWriter::number(char* p, double v, bool remember) {
    if (!std::isfinite(v)) {
        std::memcpy(p, "null", 4);
        return p + 4;
    }
    // By the bits, not ==: 0.0 and -0.0 are written differently.
    const auto bits = std::bit_cast<std::uint64_t>(v);
    Formatted* slot = nullptr;
    if (remember) {
        if (seen_.empty()) seen_.resize(kSeen);
        slot = &seen_[(bits * 0x9E3779B97F4A7C15ULL) >> (64 - kSeenBits)];
        if (slot->size > 0 && slot->bits == bits) {
            std::memcpy(p, slot->text, sizeof slot->text);  // a fixed size: no call
            return p + slot->size;
        }
    }
    // nlohmann's own shortest round-trip form (its serializer's buffer is 64 bytes too).
    char* end = nlohmann::detail::to_chars(p, p + 64, v);
    const auto size = static_cast<std::size_t>(end - p);
    if (slot != nullptr && size <= sizeof slot->text) {
        slot->bits = bits;
        slot->size = static_cast<std::uint8_t>(size);
        std::memcpy(slot->text, p, size);
    }
    return end;
}

char* JsonTextWriter::number(char* p, std::int32_t v, bool /*remember*/) {
    return std::to_chars(p, p + 16, v).ptr;
}

template <class T>
void JsonTextWriter::write_row(const T* v, std::size_t n) {
    const bool pretty = indent_ >= 0;
    // The numbers' new line first: it is the longer, so newline_ does not change after it.
    const std::size_t inner = pretty ? newline_size(depth_ + 1) : 0;
    const std::size_t lead = pretty ? newline_size(depth_) : 0;  // the row's own, and its ']'
    // A comma, the row's new line and '[', each number after its comma and new line, the end.
    const std::size_t most = 2 + lead + n * (1 + inner + 64) + lead + 1 + 16;
    char buf[512];
    if (n == 0 || n > kMaxRow || most > sizeof buf) {
        begin_array();
        for (std::size_t i = 0; i < n; ++i) value(v[i]);
        end_array();
        return;
    }
    const char* newline = newline_.data();
    // New lines of up to 16 bytes copied as 16 (newline_ has 64): a fixed size, no call.
    const auto copy_newline = [newline](char* to, std::size_t size) {
        if (size <= 16) {
            std::memcpy(to, newline, 16);
        } else {
            std::memcpy(to, newline, size);
        }
        return to + size;
    };
    char* p = buf;
    if (after_key_) {
        after_key_ = false;
    } else if (!counts_.empty()) {
        if (counts_.back()++ > 0) *p++ = ',';
        p = copy_newline(p, lead);
    }
    *p++ = '[';
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0) *p++ = ',';
        p = copy_newline(p, inner);
        p = number(p, v[i], true);
    }
    p = copy_newline(p, lead);
    *p++ = ']';
    out_.append(buf, static_cast<std::size_t>(p - buf));
}

void JsonTextWriter::row(const double* v, std::size_t n) { write_row(v, n); }

void JsonTextWriter::row(const std::int32_t* v, std::size_t n) { write_row(v, n); }

void JsonTextWriter::value(std::int64_t v) {
    separate();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

void JsonTextWriter::value(std::uint64_t v) {
    separate();
    char buf[24];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out_.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

void JsonTextWriter::null() {
    separate();
    out_.append("null");
}

void JsonTextWriter::value(const nlohmann::json& v) {
    separate();
    serialize(out_, v, indent_, depth_);
}

}  // namespace saco
