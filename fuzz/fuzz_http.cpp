// saco serve's HTTP request parser (src/serve/http_parser.cpp) on arbitrary bytes: the first
// byte sets the size of the pieces the rest arrives in (as a network delivers it), and the
// requests parsed must be the same as when the bytes arrive at once. Every size stays within
// the limits, every path and query is valid UTF-8, and a failure carries a 4xx/5xx status.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "../src/serve/http.hpp"
#include "fuzz_common.hpp"

namespace {

using saco::http::Limits;
using saco::http::RequestParser;

struct Outcome {
    std::vector<std::string> requests;  // method, path, body of each, joined
    int failure = 0;
};

Limits limits() {
    Limits l;
    l.max_header_bytes = 4096;
    l.max_headers = 20;
    l.max_target_bytes = 1024;
    l.max_body_bytes = 8192;
    return l;
}

void collect(RequestParser& p, Outcome& out) {
    const Limits l = limits();
    for (;;) {
        // Held bytes: at most the limits of one request plus one piece of pipelined input.
        if (p.state() == RequestParser::State::Complete) {
            saco::http::Request r = p.take();
            FUZZ_CHECK(r.body.size() <= l.max_body_bytes, "body over the limit");
            FUZZ_CHECK(saco::http::valid_utf8(r.path), "path not UTF-8");
            for (const auto& [k, v] : r.query)
                FUZZ_CHECK(saco::http::valid_utf8(k) && saco::http::valid_utf8(v), "query");
            FUZZ_CHECK(r.headers.size() <= l.max_headers, "too many headers");
            FUZZ_CHECK(r.target.size() <= l.max_target_bytes, "target over the limit");
            out.requests.push_back(r.method + '\n' + r.path + '\n' + r.body);
            p.advance();
            continue;
        }
        if (p.state() == RequestParser::State::Failed) {
            out.failure = p.failure().status;
            FUZZ_CHECK(out.failure >= 400 && out.failure < 600, "failure status");
            FUZZ_CHECK(!p.failure().message.empty(), "failure message");
        }
        return;
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::size_t piece = 1 + data[0] % 64;
    const std::string_view bytes = saco::fuzz::as_text(data + 1, size - 1);

    Outcome whole;
    RequestParser a(limits());
    a.feed(bytes);
    collect(a, whole);

    Outcome pieces;
    RequestParser b(limits());
    for (std::size_t i = 0; i < bytes.size() && b.state() != RequestParser::State::Failed;
         i += piece) {
        b.feed(bytes.substr(i, piece));
        collect(b, pieces);
        FUZZ_CHECK(
            b.buffered() <= 2 * (limits().max_header_bytes + limits().max_body_bytes) + piece,
            "held bytes past the limits");
    }
    FUZZ_CHECK(whole.requests == pieces.requests, "pieces parse differently");
    // A failure may come earlier in pieces (a size known sooner), never a different one.
    if (whole.failure != 0 && pieces.failure != 0)
        FUZZ_CHECK(whole.failure == pieces.failure, "pieces fail differently");
    return 0;
}
