// saco serve's HTTP request parser (src/serve/http_parser.cpp): requests in any split, every
// limit before the bytes are held, the framing ambiguities that smuggle requests refused.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../../src/serve/http.hpp"

namespace saco::http {
namespace {

Limits small_limits() {
    Limits l;
    l.max_header_bytes = 256;
    l.max_headers = 8;
    l.max_target_bytes = 64;
    l.max_body_bytes = 100;
    return l;
}

/// Feeds `bytes` `piece` bytes at a time; the requests parsed, then the failure status (0: none).
std::pair<std::vector<Request>, int> parse(const std::string& bytes, std::size_t piece,
                                           Limits limits = small_limits()) {
    RequestParser p(limits);
    std::vector<Request> out;
    for (std::size_t i = 0; i < bytes.size(); i += piece) {
        p.feed(std::string_view(bytes).substr(i, piece));
        while (p.state() == RequestParser::State::Complete) {
            out.push_back(p.take());
            p.advance();
        }
        if (p.state() == RequestParser::State::Failed) return {out, p.failure().status};
    }
    return {out, 0};
}

int failure(const std::string& bytes, Limits limits = small_limits()) {
    return parse(bytes, bytes.size() + 1, limits).second;
}

TEST(HttpParser, RequestsAreTheSameInEverySplit) {
    const std::string bytes =
        "\r\nGET /api/maps/paper%2Fa%20b.txt?inflate=0.5&x=a+b&flag HTTP/1.1\r\nHost: h:1\r\n\r\n"
        "POST /api/plan HTTP/1.1\r\nHost: h:1\r\nContent-Length: 5\r\n\r\nhello"
        "POST /api/maps HTTP/1.1\nHost: h:1\nTransfer-Encoding: Chunked\n\n"
        "3;ext=1\r\nabc\r\n2\r\nde\r\n0\r\nTrailer: x\r\n\r\n"
        "GET / HTTP/1.0\r\n\r\n";
    for (std::size_t piece : {1u, 2u, 3u, 7u, 64u, 10000u}) {
        SCOPED_TRACE(piece);
        const auto [requests, status] = parse(bytes, piece, Limits{});
        ASSERT_EQ(status, 0);
        ASSERT_EQ(requests.size(), 4u);
        EXPECT_EQ(requests[0].method, "GET");
        EXPECT_EQ(requests[0].path, "/api/maps/paper/a b.txt");
        ASSERT_NE(requests[0].param("inflate"), nullptr);
        EXPECT_EQ(*requests[0].param("inflate"), "0.5");
        EXPECT_EQ(*requests[0].param("x"), "a b");
        EXPECT_EQ(*requests[0].param("flag"), "");
        EXPECT_EQ(*requests[0].header("host"), "h:1");
        EXPECT_TRUE(requests[0].keep_alive);
        EXPECT_EQ(requests[1].body, "hello");
        EXPECT_EQ(requests[2].body, "abcde");
        EXPECT_EQ(requests[3].version_minor, 0);
        EXPECT_FALSE(requests[3].keep_alive);
    }
}

TEST(HttpParser, EverySizeIsLimited) {
    // The header block: refused as soon as it is past the limit, not when it ends.
    RequestParser p(small_limits());
    p.feed("GET / HTTP/1.1\r\nHost: h\r\n");
    const std::string filler = "X-A: " + std::string(40, 'a') + "\r\n";
    int fed = 0;
    while (p.state() == RequestParser::State::NeedMore && fed < 1000) {
        p.feed(filler);
        ++fed;
    }
    EXPECT_EQ(p.state(), RequestParser::State::Failed);
    EXPECT_EQ(p.failure().status, 431);
    EXPECT_LT(fed, 10);
    EXPECT_LE(p.buffered(), 256u + filler.size());

    std::string many = "GET / HTTP/1.1\r\nHost: h\r\n";
    for (int i = 0; i < 9; ++i) many += "A" + std::to_string(i) + ": 1\r\n";
    EXPECT_EQ(failure(many + "\r\n"), 431);
    EXPECT_EQ(failure("GET /" + std::string(80, 'a') + " HTTP/1.1\r\nHost: h\r\n\r\n"), 414);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 101\r\n\r\n"), 413);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 99999999999999999999\r\n\r\n"),
              400);
    // A chunked body past the limit, in small chunks or in one declared chunk.
    std::string chunked = "POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n";
    for (int i = 0; i < 30; ++i) chunked += "5\r\naaaaa\r\n";
    EXPECT_EQ(failure(chunked), 413);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n"
                      "ffffffffffffffffff\r\n"),
              413);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n65\r\n"),
              413);
    // Trailers count against the header limit.
    std::string trailers = "POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n";
    for (int i = 0; i < 20; ++i) trailers += "T: " + std::string(20, 't') + "\r\n";
    EXPECT_EQ(failure(trailers), 431);
}

TEST(HttpParser, AmbiguousFramingIsRefused) {
    const std::string host = "Host: h\r\n";
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host +
                      "Content-Length: 3\r\nTransfer-Encoding: chunked\r\n\r\n"),
              400);
    EXPECT_EQ(
        failure("POST / HTTP/1.1\r\n" + host + "Content-Length: 3\r\nContent-Length: 4\r\n\r\n"),
        400);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host + "Content-Length: +3\r\n\r\n"), 400);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host + "Transfer-Encoding: gzip, chunked\r\n\r\n"),
              501);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host +
                      "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n"),
              501);
    EXPECT_EQ(failure("GET / HTTP/1.1\r\n" + host + " folded\r\n\r\n"), 400);
    EXPECT_EQ(failure("GET / HTTP/1.1\r\n" + host + "Bad Name: 1\r\n\r\n"), 400);
    EXPECT_EQ(failure("GET / HTTP/1.1\r\n" + host + "X: a\rb\r\n\r\n"), 400);
    EXPECT_EQ(failure("GET / HTTP/1.1\r\n\r\n"), 400);  // no Host
    EXPECT_EQ(failure("GET / HTTP/1.1\r\n" + host + host + "\r\n"), 400);
    EXPECT_EQ(failure("GET / HTTP/2.0\r\n" + host + "\r\n"), 505);
    EXPECT_EQ(failure("GET  / HTTP/1.1\r\n" + host + "\r\n"), 400);
    EXPECT_EQ(failure("GET http://h/ HTTP/1.1\r\n" + host + "\r\n"), 400);
    EXPECT_EQ(failure("GET /\x7f HTTP/1.1\r\n" + host + "\r\n"), 400);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host + "Expect: later\r\n\r\n"), 417);
    EXPECT_EQ(
        failure("POST / HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\n3\r\nabcd\r\n"),
        400);
    EXPECT_EQ(failure("POST / HTTP/1.1\r\n" + host + "Transfer-Encoding: chunked\r\n\r\nzz\r\n"),
              400);
}

TEST(HttpParser, PathsAndQueriesAreUtf8) {
    const std::string host = " HTTP/1.1\r\nHost: h\r\n\r\n";
    for (const char* bad : {"/%ff", "/%c0%af", "/%ed%a0%80", "/%f4%90%80%80", "/%e2%82", "/%2",
                            "/%zz", "/?a=%ff", "/?%c3=1"}) {
        SCOPED_TRACE(bad);
        EXPECT_EQ(failure(std::string("GET ") + bad + host), 400);
    }
    const auto [ok, status] = parse("GET /caf%C3%A9/%E2%82%AC/%F0%9F%97%BA" + host, 1000, Limits{});
    ASSERT_EQ(status, 0);
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(ok[0].path, "/caf\xc3\xa9/\xe2\x82\xac/\xf0\x9f\x97\xba");
    EXPECT_TRUE(valid_utf8("plain"));
    EXPECT_FALSE(valid_utf8("\x80"));
    EXPECT_FALSE(valid_utf8("\xc3"));
}

TEST(HttpParser, ContinueIsAskedOnlyWithinTheLimit) {
    RequestParser p(small_limits());
    p.feed("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 10\r\nExpect: 100-Continue\r\n\r\n");
    EXPECT_EQ(p.state(), RequestParser::State::NeedMore);
    EXPECT_TRUE(p.wants_continue());
    p.continue_sent();
    p.feed("0123456789");
    ASSERT_EQ(p.state(), RequestParser::State::Complete);
    EXPECT_EQ(p.take().body, "0123456789");
    RequestParser big(small_limits());
    big.feed("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 1000\r\nExpect: 100-continue\r\n\r\n");
    EXPECT_EQ(big.state(), RequestParser::State::Failed);
    EXPECT_EQ(big.failure().status, 413);
    EXPECT_FALSE(big.wants_continue());
}

TEST(HttpParser, IdleUntilTheFirstByteOfARequest) {
    RequestParser p;
    EXPECT_TRUE(p.idle());
    p.feed("\r\n\r\n");  // empty lines between requests are not a request
    EXPECT_TRUE(p.idle());
    p.feed("G");
    EXPECT_FALSE(p.idle());
    p.feed("ET / HTTP/1.1\r\nHost: h\r\n\r\n");
    ASSERT_EQ(p.state(), RequestParser::State::Complete);
    p.take();
    EXPECT_TRUE(p.idle());
}

}  // namespace
}  // namespace saco::http
