#pragma once
// The viewer server's HTTP/1.1 layer (RFC 9112), written for the few things `saco serve` needs
// and nothing a hostile client can stretch: an incremental request parser with a limit on every
// size (header block, header count, target, body, chunk-size lines), and a server whose one
// event thread reads every connection, so a slow client holds a buffer, never a thread. Only
// complete requests reach the handler threads. Depends on the standard library and POSIX only
// (the parser on the standard library alone: it is fuzzed, fuzz/fuzz_http.cpp).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace saco::http {

/// Every size a request may have; the defaults are docs/hardening.md's ("The viewer server").
struct Limits {
    std::size_t max_header_bytes = 64 * 1024;  ///< request line + headers (+ chunked trailers): 431
    std::size_t max_headers = 100;             ///< header fields: 431
    std::size_t max_target_bytes = 8 * 1024;   ///< the request target: 414
    std::size_t max_body_bytes = 16u << 20;    ///< the body, Content-Length or chunked: 413
};

struct Request {
    std::string method;  ///< as sent (methods are case-sensitive)
    std::string target;  ///< as sent
    std::string path;    ///< percent-decoded, valid UTF-8, before '?'
    std::vector<std::pair<std::string, std::string>> query;    ///< decoded ('+' is a space)
    std::vector<std::pair<std::string, std::string>> headers;  ///< names in lower case
    std::string body;                                          ///< de-chunked
    int version_minor = 1;                                     ///< HTTP/1.0 or HTTP/1.1
    bool keep_alive = true;

    /// The first header of that (lower-case) name, or null.
    const std::string* header(std::string_view name) const;
    /// The first query parameter of that name, or null.
    const std::string* param(std::string_view name) const;
};

/// A request's error: the status to answer (then the connection is closed) and why.
struct ParseFailure {
    int status = 400;
    std::string message;
};

/// Reads requests from a connection's bytes as they arrive, any number per connection
/// (pipelining: bytes after a complete request wait for the next one). Every size is checked as
/// soon as it can be, so memory grows only to the limits.
class RequestParser {
  public:
    enum class State {
        NeedMore,  ///< the request is not complete yet
        Complete,  ///< take() gives it
        Failed,    ///< failure() says why; nothing more is read from the connection
    };

    explicit RequestParser(Limits limits = {});

    /// Appends `bytes` and parses as far as they go.
    State feed(std::string_view bytes);
    /// Parses what is buffered (after take(): the next pipelined request, if it is all there).
    State advance();
    State state() const { return state_; }

    /// True once the header block of the current request is parsed and it asked for
    /// `Expect: 100-continue` (and its declared size is within the limits); cleared by
    /// continue_sent().
    bool wants_continue() const { return wants_continue_; }
    void continue_sent() { wants_continue_ = false; }

    /// True while no byte of the current request has arrived (an idle connection).
    bool idle() const { return pos_ == buffer_.size() && phase_ == Phase::Head; }
    /// Bytes held: the buffer (with any pipelined requests) and the body so far.
    std::size_t buffered() const { return buffer_.size() + request_.body.size(); }

    /// The complete request; the parser then starts on the next one.
    Request take();
    const ParseFailure& failure() const { return failure_; }

  private:
    enum class Phase { Head, Body, ChunkSize, ChunkData, ChunkDataEnd, Trailers, Done };
    State fail(int status, std::string message);
    State parse_head(std::string_view head);
    bool next_line(std::string_view& line);

    Limits limits_;
    std::string buffer_;
    std::size_t pos_ = 0;   ///< first unconsumed byte of buffer_
    std::size_t scan_ = 0;  ///< where the search for the end of the header block resumes
    Phase phase_ = Phase::Head;
    State state_ = State::NeedMore;
    std::uint64_t remaining_ = 0;    ///< body bytes (Content-Length) or chunk bytes still due
    std::size_t trailer_bytes_ = 0;  ///< trailers count against max_header_bytes
    std::size_t head_bytes_ = 0;     ///< size of the header block
    bool wants_continue_ = false;
    Request request_;
    ParseFailure failure_;
};

/// `s` with ASCII letters in lower case (header names, tokens, host names).
std::string lower_ascii(std::string_view s);
/// `s` without leading and trailing spaces and tabs (HTTP's optional whitespace).
std::string_view trim_ows(std::string_view s);

/// Percent-decodes `text` ('+' as a space when `plus_is_space`); nullopt for a bad escape.
std::optional<std::string> percent_decode(std::string_view text, bool plus_is_space);
/// True when `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past
/// U+10FFFF).
bool valid_utf8(std::string_view text);
/// The reason phrase of a status ("OK", "Not Found").
const char* reason_phrase(int status);

struct Response {
    int status = 200;
    std::string content_type = "application/json";
    /// The body: its own bytes, or a shared buffer (a cached map document sent to many clients).
    std::string body;
    std::shared_ptr<const std::string> shared_body;
    std::vector<std::pair<std::string, std::string>> headers;  ///< extra ones
    bool close = false;                                        ///< close the connection after it

    std::string_view body_view() const { return shared_body ? *shared_body : body; }
};

/// The server's own bounds (docs/hardening.md).
struct ServerLimits {
    Limits request;
    double request_seconds = 5.0;      ///< a whole request, headers and body, from its first byte
    double idle_seconds = 2.0;         ///< an idle keep-alive connection
    double write_stall_seconds = 5.0;  ///< an answer that makes no progress for this long
    std::size_t max_connections = 512;
    std::size_t max_requests_per_connection = 100;
    /// Request bytes held over all connections; a connection that would go past it is answered
    /// 503 and closed.
    std::size_t max_buffered_bytes = std::size_t{64} << 20;
    std::size_t handler_threads = 8;
};

/// Answers one complete request (on a handler thread). Exceptions are the handler's to catch;
/// one that escapes is answered 500.
using Handler = std::function<Response(const Request&)>;

/// Listens on host:port (port 0: a free one). Throws std::runtime_error naming the address when
/// it cannot be bound (another server on the port included: no SO_REUSEPORT).
class Server {
  public:
    Server(const std::string& host, int port, ServerLimits limits, Handler handler);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    int port() const { return port_; }
    /// Serves until `stop` becomes true (polled every 20 ms), then answers nothing more, waits
    /// for the handlers under way and closes every connection.
    void run(const std::atomic<bool>& stop);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int port_ = 0;
};

}  // namespace saco::http
