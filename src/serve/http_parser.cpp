// The request parser of saco serve's HTTP layer (http.hpp): RFC 9112's message syntax, strict
// where leniency has been used to smuggle requests (Content-Length with Transfer-Encoding, bad
// chunk sizes, folded lines), every size limited before it is buffered.

#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>

#include "http.hpp"

namespace saco::http {
namespace {

bool is_tchar(unsigned char c) {
    if ((c >= '0' && c <= '9') || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')) return true;
    return std::string_view("!#$%&'*+-.^_`|~").find(static_cast<char>(c)) != std::string_view::npos;
}

bool is_token(std::string_view s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return is_tchar(static_cast<unsigned char>(c));
    });
}

int hex_value(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

constexpr std::size_t kMaxChunkLine = 1024;

}  // namespace

std::string lower_ascii(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return out;
}

std::string_view trim_ows(std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    return s;
}

const std::string* Request::header(std::string_view name) const {
    for (const auto& [k, v] : headers)
        if (k == name) return &v;
    return nullptr;
}

const std::string* Request::param(std::string_view name) const {
    for (const auto& [k, v] : query)
        if (k == name) return &v;
    return nullptr;
}

std::optional<std::string> percent_decode(std::string_view text, bool plus_is_space) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '%') {
            if (i + 2 >= text.size()) return std::nullopt;
            const int hi = hex_value(text[i + 1]), lo = hex_value(text[i + 2]);
            if (hi < 0 || lo < 0) return std::nullopt;
            out += static_cast<char>(hi * 16 + lo);
            i += 2;
        } else if (c == '+' && plus_is_space) {
            out += ' ';
        } else {
            out += c;
        }
    }
    return out;
}

bool valid_utf8(std::string_view s) {
    std::size_t i = 0;
    while (i < s.size()) {
        const auto c = static_cast<unsigned char>(s[i]);
        if (c < 0x80) {
            ++i;
            continue;
        }
        std::size_t n = 0;
        std::uint32_t cp = 0;
        if (c >= 0xC2 && c <= 0xDF) {
            n = 1;
            cp = c & 0x1Fu;
        } else if (c >= 0xE0 && c <= 0xEF) {
            n = 2;
            cp = c & 0x0Fu;
        } else if (c >= 0xF0 && c <= 0xF4) {
            n = 3;
            cp = c & 0x07u;
        } else {
            return false;  // a continuation byte, an overlong lead (C0, C1) or past U+10FFFF
        }
        if (i + n >= s.size()) return false;
        for (std::size_t k = 1; k <= n; ++k) {
            const auto d = static_cast<unsigned char>(s[i + k]);
            if ((d & 0xC0u) != 0x80u) return false;
            cp = (cp << 6) | (d & 0x3Fu);
        }
        if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
            (cp >= 0xD800 && cp <= 0xDFFF))
            return false;
        i += n + 1;
    }
    return true;
}

const char* reason_phrase(int status) {
    switch (status) {
        case 100:
            return "Continue";
        case 200:
            return "OK";
        case 201:
            return "Created";
        case 400:
            return "Bad Request";
        case 403:
            return "Forbidden";
        case 404:
            return "Not Found";
        case 405:
            return "Method Not Allowed";
        case 408:
            return "Request Timeout";
        case 411:
            return "Length Required";
        case 413:
            return "Content Too Large";
        case 414:
            return "URI Too Long";
        case 417:
            return "Expectation Failed";
        case 431:
            return "Request Header Fields Too Large";
        case 500:
            return "Internal Server Error";
        case 501:
            return "Not Implemented";
        case 503:
            return "Service Unavailable";
        case 505:
            return "HTTP Version Not Supported";
        default:
            return "Unknown";
    }
}

RequestParser::RequestParser(Limits limits) : limits_(limits) {}

RequestParser::State RequestParser::fail(int status, std::string message) {
    failure_ = {status, std::move(message)};
    state_ = State::Failed;
    return state_;
}

RequestParser::State RequestParser::feed(std::string_view bytes) {
    if (state_ == State::Failed) return state_;
    buffer_.append(bytes);
    return advance();
}

bool RequestParser::next_line(std::string_view& line) {
    const std::size_t nl = buffer_.find('\n', pos_);
    if (nl == std::string::npos) return false;
    line = std::string_view(buffer_).substr(pos_, nl - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = nl + 1;
    return true;
}

RequestParser::State RequestParser::advance() {
    if (state_ != State::NeedMore) return state_;
    for (;;) {
        const std::size_t avail = buffer_.size() - pos_;
        switch (phase_) {
            case Phase::Head: {
                // Empty lines before a request line are ignored (RFC 9112, 2.2).
                while (pos_ < buffer_.size()) {
                    if (buffer_[pos_] == '\n') {
                        ++pos_;
                    } else if (buffer_[pos_] == '\r' && pos_ + 1 < buffer_.size() &&
                               buffer_[pos_ + 1] == '\n') {
                        pos_ += 2;
                    } else {
                        break;
                    }
                }
                if (pos_ == buffer_.size()) {
                    buffer_.clear();
                    pos_ = scan_ = 0;
                    return state_;
                }
                // The header block ends at the first empty line.
                std::size_t end = std::string::npos;
                for (std::size_t i = std::max(scan_, pos_); i < buffer_.size(); ++i) {
                    if (buffer_[i] != '\n') continue;
                    if (i >= pos_ + 1 && buffer_[i - 1] == '\n') {
                        end = i;
                        break;
                    }
                    if (i >= pos_ + 2 && buffer_[i - 1] == '\r' && buffer_[i - 2] == '\n') {
                        end = i;
                        break;
                    }
                }
                if (end == std::string::npos) {
                    scan_ = buffer_.size();
                    if (buffer_.size() - pos_ > limits_.max_header_bytes)
                        return fail(431, "the request's header block is over " +
                                             std::to_string(limits_.max_header_bytes) + " bytes");
                    return state_;
                }
                head_bytes_ = end + 1 - pos_;
                if (head_bytes_ > limits_.max_header_bytes)
                    return fail(431, "the request's header block is over " +
                                         std::to_string(limits_.max_header_bytes) + " bytes");
                const std::string head = buffer_.substr(pos_, head_bytes_);
                pos_ = end + 1;
                scan_ = pos_;
                if (parse_head(head) == State::Failed) return state_;
                break;
            }
            case Phase::Body: {
                const std::size_t n =
                    static_cast<std::size_t>(std::min<std::uint64_t>(avail, remaining_));
                request_.body.append(buffer_, pos_, n);
                pos_ += n;
                remaining_ -= n;
                buffer_.erase(0, pos_);  // the body holds these bytes now
                pos_ = scan_ = 0;
                if (remaining_ > 0) return state_;
                phase_ = Phase::Done;
                break;
            }
            case Phase::ChunkSize: {
                std::string_view line;
                if (!next_line(line)) {
                    if (avail > kMaxChunkLine) return fail(400, "a chunk-size line is too long");
                    return state_;
                }
                if (line.size() > kMaxChunkLine) return fail(400, "a chunk-size line is too long");
                std::uint64_t size = 0;
                std::size_t i = 0;
                for (; i < line.size() && hex_value(line[i]) >= 0; ++i) {
                    if (i >= 15) return fail(413, "a chunk is over the server's --max-body");
                    size = size * 16 + static_cast<std::uint64_t>(hex_value(line[i]));
                }
                const std::string_view rest = trim_ows(line.substr(i));
                if (i == 0 || (!rest.empty() && rest.front() != ';'))
                    return fail(400, "malformed chunk size in a chunked body");
                if (size == 0) {
                    phase_ = Phase::Trailers;
                    break;
                }
                if (request_.body.size() + size > limits_.max_body_bytes)
                    return fail(413, "the request body is over the server's --max-body");
                remaining_ = size;
                phase_ = Phase::ChunkData;
                break;
            }
            case Phase::ChunkData: {
                const std::size_t n =
                    static_cast<std::size_t>(std::min<std::uint64_t>(avail, remaining_));
                request_.body.append(buffer_, pos_, n);
                pos_ += n;
                remaining_ -= n;
                buffer_.erase(0, pos_);
                pos_ = scan_ = 0;
                if (remaining_ > 0) return state_;
                phase_ = Phase::ChunkDataEnd;
                break;
            }
            case Phase::ChunkDataEnd: {
                if (avail == 0) return state_;
                if (buffer_[pos_] == '\n') {
                    ++pos_;
                } else if (buffer_[pos_] == '\r') {
                    if (avail < 2) return state_;
                    if (buffer_[pos_ + 1] != '\n')
                        return fail(400, "a chunk is not followed by its line end");
                    pos_ += 2;
                } else {
                    return fail(400, "a chunk is longer than its size");
                }
                phase_ = Phase::ChunkSize;
                break;
            }
            case Phase::Trailers: {
                std::string_view line;
                const std::size_t before = pos_;
                if (!next_line(line)) {
                    if (head_bytes_ + trailer_bytes_ + avail > limits_.max_header_bytes)
                        return fail(431, "the chunked body's trailers are too long");
                    return state_;
                }
                trailer_bytes_ += pos_ - before;
                if (head_bytes_ + trailer_bytes_ > limits_.max_header_bytes)
                    return fail(431, "the chunked body's trailers are too long");
                if (line.empty()) phase_ = Phase::Done;
                break;
            }
            case Phase::Done:
                state_ = State::Complete;
                return state_;
        }
    }
}

RequestParser::State RequestParser::parse_head(std::string_view head) {
    // Lines, each without its line end; a CR anywhere else is refused.
    std::vector<std::string_view> lines;
    std::size_t start = 0;
    while (start < head.size()) {
        std::size_t nl = head.find('\n', start);
        if (nl == std::string_view::npos) nl = head.size();
        std::string_view line = head.substr(start, nl - start);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (line.find('\r') != std::string_view::npos)
            return fail(400, "a bare CR in the request's header block");
        lines.push_back(line);
        start = nl + 1;
    }
    while (!lines.empty() && lines.back().empty()) lines.pop_back();
    if (lines.empty()) return fail(400, "malformed HTTP request");

    // The request line: method SP target SP version.
    const std::string_view rl = lines.front();
    const std::size_t s1 = rl.find(' ');
    const std::size_t s2 = s1 == std::string_view::npos ? s1 : rl.find(' ', s1 + 1);
    if (s2 == std::string_view::npos || rl.find(' ', s2 + 1) != std::string_view::npos)
        return fail(400, "malformed HTTP request line");
    const std::string_view method = rl.substr(0, s1);
    const std::string_view target = rl.substr(s1 + 1, s2 - s1 - 1);
    const std::string_view version = rl.substr(s2 + 1);
    if (!is_token(method) || method.size() > 32) return fail(400, "malformed HTTP method");
    if (target.size() > limits_.max_target_bytes)
        return fail(414, "the request target is over " + std::to_string(limits_.max_target_bytes) +
                             " bytes");
    if (version == "HTTP/1.1") {
        request_.version_minor = 1;
    } else if (version == "HTTP/1.0") {
        request_.version_minor = 0;
    } else if (version.substr(0, 5) == "HTTP/") {
        return fail(505, "only HTTP/1.0 and HTTP/1.1 are served");
    } else {
        return fail(400, "malformed HTTP version");
    }
    if (target.empty() || (target.front() != '/' && target != "*"))
        return fail(400, "the request target must be a path (origin-form)");
    for (char c : target)
        if (static_cast<unsigned char>(c) <= 0x20 || static_cast<unsigned char>(c) >= 0x7F)
            return fail(400, "the request target has a byte that is not visible ASCII");
    request_.method = std::string(method);
    request_.target = std::string(target);
    const std::size_t q = target.find('?');
    const auto path = percent_decode(target.substr(0, q), false);
    if (!path) return fail(400, "a malformed percent escape in the request path");
    if (!valid_utf8(*path)) return fail(400, "the request path is not valid UTF-8");
    request_.path = *path;
    if (q != std::string_view::npos) {
        std::string_view rest = target.substr(q + 1);
        while (!rest.empty()) {
            const std::size_t amp = rest.find('&');
            const std::string_view part = rest.substr(0, amp);
            rest = amp == std::string_view::npos ? std::string_view() : rest.substr(amp + 1);
            if (part.empty()) continue;
            const std::size_t eq = part.find('=');
            const auto key = percent_decode(part.substr(0, eq), true);
            const auto value = percent_decode(
                eq == std::string_view::npos ? std::string_view() : part.substr(eq + 1), true);
            if (!key || !value) return fail(400, "a malformed percent escape in the query");
            if (!valid_utf8(*key) || !valid_utf8(*value))
                return fail(400, "the request's query is not valid UTF-8");
            request_.query.emplace_back(*key, *value);
        }
    }

    // Header fields.
    for (std::size_t i = 1; i < lines.size(); ++i) {
        const std::string_view line = lines[i];
        if (line.empty()) continue;
        if (line.front() == ' ' || line.front() == '\t')
            return fail(400, "folded header lines are not accepted");
        const std::size_t colon = line.find(':');
        if (colon == std::string_view::npos || !is_token(line.substr(0, colon)))
            return fail(400, "a malformed header field");
        const std::string_view value = trim_ows(line.substr(colon + 1));
        for (char c : value) {
            const auto u = static_cast<unsigned char>(c);
            if ((u < 0x20 && u != '\t') || u == 0x7F)
                return fail(400, "a header field value has a control character");
        }
        if (request_.headers.size() >= limits_.max_headers)
            return fail(431, "the request has more than " + std::to_string(limits_.max_headers) +
                                 " header fields");
        request_.headers.emplace_back(lower_ascii(line.substr(0, colon)), std::string(value));
    }

    // What the fields mean for the message.
    std::size_t hosts = 0, lengths = 0, encodings = 0;
    std::string length_text;
    bool chunked = false;
    request_.keep_alive = request_.version_minor == 1;
    for (const auto& [name, value] : request_.headers) {
        if (name == "host") {
            ++hosts;
        } else if (name == "content-length") {
            if (lengths++ > 0 && value != length_text)
                return fail(400, "conflicting Content-Length fields");
            length_text = value;
        } else if (name == "transfer-encoding") {
            ++encodings;
            if (lower_ascii(value) != "chunked")
                return fail(501, "only the chunked transfer coding is accepted");
            chunked = true;
        } else if (name == "connection") {
            std::string_view rest = value;
            while (!rest.empty()) {
                const std::size_t comma = rest.find(',');
                const std::string token = lower_ascii(trim_ows(rest.substr(0, comma)));
                rest =
                    comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
                if (token == "close") request_.keep_alive = false;
                if (token == "keep-alive" && request_.version_minor == 0)
                    request_.keep_alive = true;
            }
        }
    }
    if (request_.version_minor == 1 && hosts != 1)
        return fail(400, hosts == 0 ? "an HTTP/1.1 request needs a Host field"
                                    : "more than one Host field");
    if (encodings > 1) return fail(501, "only one chunked transfer coding is accepted");
    if (chunked && lengths > 0)
        return fail(400, "a request with both Transfer-Encoding and Content-Length");
    if (chunked && request_.version_minor == 0)
        return fail(400, "chunked transfer coding in an HTTP/1.0 request");
    std::uint64_t length = 0;
    if (lengths > 0) {
        if (length_text.empty() || length_text.size() > 19 ||
            !std::all_of(length_text.begin(), length_text.end(),
                         [](char c) { return c >= '0' && c <= '9'; }))
            return fail(400, "a malformed Content-Length");
        for (char c : length_text) length = length * 10 + static_cast<std::uint64_t>(c - '0');
        if (length > limits_.max_body_bytes)
            return fail(413, "the request body is over the server's --max-body");
    }
    if (const std::string* expect = request_.header("expect")) {
        if (lower_ascii(*expect) != "100-continue")
            return fail(417, "the only expectation served is 100-continue");
        wants_continue_ = request_.version_minor == 1 && (chunked || length > 0);
    }
    if (chunked) {
        phase_ = Phase::ChunkSize;
    } else if (length > 0) {
        remaining_ = length;
        phase_ = Phase::Body;
    } else {
        phase_ = Phase::Done;
    }
    return state_;
}

Request RequestParser::take() {
    Request out = std::move(request_);
    request_ = Request{};
    phase_ = Phase::Head;
    state_ = State::NeedMore;
    wants_continue_ = false;
    remaining_ = 0;
    trailer_bytes_ = head_bytes_ = 0;
    buffer_.erase(0, pos_);
    pos_ = scan_ = 0;
    return out;
}

}  // namespace saco::http
