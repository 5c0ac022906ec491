// The server of saco serve's HTTP layer (http.hpp): one event thread (epoll) accepts, reads and
// writes every connection without blocking, and only hands complete requests to the handler
// threads. A client that trickles its request holds a buffer until its deadline, never a
// thread; every connection has at most one request in the handlers (pipelined ones wait in
// order); answers are written by the event thread, so a slow reader holds no thread either.

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "http.hpp"

namespace saco::http {
namespace {

double now_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

/// A JSON error answer (the server's own: the handler's are built by the handler).
Response error_response(int status, const std::string& message) {
    Response r;
    r.status = status;
    std::string escaped;
    for (char c : message) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            escaped += '\\';
            escaped += c;
        } else if (u < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", u);
            escaped += buf;
        } else {
            escaped += c;
        }
    }
    r.body = "{\"error\":\"" + escaped + "\"}";
    r.close = true;
    return r;
}

/// A connection closed after its answer is read from and dropped for this long, or this much.
constexpr double kDrainSeconds = 2.0;
constexpr std::size_t kMaxDrainBytes = std::size_t{64} << 20;

enum class ConnState { Reading, Handling, Writing, Draining };

struct Connection {
    int fd = -1;
    RequestParser parser;
    ConnState state = ConnState::Reading;
    double deadline = 0.0;       ///< Reading: the request's or the idle deadline
    double last_progress = 0.0;  ///< Writing: the last byte written
    bool request_started = false;
    bool keep_alive = true;
    bool head_only = false;
    std::size_t served = 0;
    std::size_t accounted = 0;  ///< parser bytes counted in the server's total
    // The answer being written: the head, then the body.
    std::string head;
    std::string body;
    std::shared_ptr<const std::string> shared_body;
    std::size_t written = 0;
    bool close_after = false;
    std::size_t drained = 0;  ///< Draining: bytes read and dropped
    explicit Connection(Limits limits) : parser(limits) {}
    std::string_view body_view() const { return shared_body ? *shared_body : body; }
};

struct Job {
    std::uint64_t id;
    Request request;
};

struct Done {
    std::uint64_t id;
    Response response;
};

}  // namespace

struct Server::Impl {
    ServerLimits limits;
    Handler handler;
    int listen_fd = -1;
    int epoll_fd = -1;
    int wake_fd = -1;
    std::map<std::uint64_t, std::unique_ptr<Connection>> connections;
    std::uint64_t next_id = 2;  // 0: the listening socket, 1: the wake-up eventfd
    std::size_t buffered = 0;

    std::mutex mutex;
    std::condition_variable jobs_ready;
    std::deque<Job> jobs;
    std::vector<Done> done;
    bool shutting_down = false;
    std::vector<std::thread> workers;

    ~Impl() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            shutting_down = true;
        }
        jobs_ready.notify_all();
        for (auto& t : workers)
            if (t.joinable()) t.join();
        for (auto& [id, c] : connections) ::close(c->fd);
        if (listen_fd >= 0) ::close(listen_fd);
        if (epoll_fd >= 0) ::close(epoll_fd);
        if (wake_fd >= 0) ::close(wake_fd);
    }

    void work() {
        for (;;) {
            Job job;
            {
                std::unique_lock<std::mutex> lock(mutex);
                jobs_ready.wait(lock, [&] { return !jobs.empty() || shutting_down; });
                if (jobs.empty()) return;
                job = std::move(jobs.front());
                jobs.pop_front();
            }
            Response response;
            try {
                response = handler(job.request);
            } catch (...) {
                response = error_response(500, "unexpected error");
            }
            {
                std::lock_guard<std::mutex> lock(mutex);
                done.push_back({job.id, std::move(response)});
            }
            const std::uint64_t one = 1;
            [[maybe_unused]] const ssize_t n = ::write(wake_fd, &one, sizeof one);
        }
    }

    void watch(std::uint64_t id, int fd, std::uint32_t events, int op) {
        epoll_event ev{};
        ev.events = events;
        ev.data.u64 = id;
        ::epoll_ctl(epoll_fd, op, fd, &ev);
    }

    void close_connection(std::uint64_t id) {
        const auto it = connections.find(id);
        if (it == connections.end()) return;
        buffered -= it->second->accounted;
        ::epoll_ctl(epoll_fd, EPOLL_CTL_DEL, it->second->fd, nullptr);
        ::close(it->second->fd);
        connections.erase(it);
    }

    void accept_all(double now) {
        for (;;) {
            const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
            if (fd < 0) return;  // EAGAIN, or out of descriptors: the next wake-up retries
            if (connections.size() >= limits.max_connections) {
                static const char kBusy[] =
                    "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\n"
                    "Retry-After: 1\r\nConnection: close\r\nContent-Length: 48\r\n\r\n"
                    "{\"error\":\"too many connections; retry shortly\"}";
                [[maybe_unused]] const ssize_t n =
                    ::send(fd, kBusy, sizeof kBusy - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
                ::close(fd);
                continue;
            }
            const std::uint64_t id = next_id++;
            auto c = std::make_unique<Connection>(limits.request);
            c->fd = fd;
            // The first request's deadline counts from the connection, not from its first byte.
            c->deadline = now + limits.request_seconds;
            c->request_started = true;
            watch(id, fd, EPOLLIN | EPOLLRDHUP, EPOLL_CTL_ADD);
            connections.emplace(id, std::move(c));
        }
    }

    void account(Connection& c) {
        const std::size_t now_held = c.parser.buffered();
        buffered = buffered - c.accounted + now_held;
        c.accounted = now_held;
    }

    /// After the parser moved: dispatch, answer its failure, or wait (arming the deadline).
    void after_parse(std::uint64_t id, Connection& c, double now) {
        switch (c.parser.state()) {
            case RequestParser::State::Complete: {
                Request request = c.parser.take();
                account(c);
                c.keep_alive = request.keep_alive;
                c.head_only = request.method == "HEAD";
                c.state = ConnState::Handling;
                c.request_started = false;
                watch(id, c.fd, 0, EPOLL_CTL_MOD);  // no reading while it is handled
                {
                    std::lock_guard<std::mutex> lock(mutex);
                    jobs.push_back({id, std::move(request)});
                }
                jobs_ready.notify_one();
                return;
            }
            case RequestParser::State::Failed:
                start_write(id, c,
                            error_response(c.parser.failure().status, c.parser.failure().message));
                return;
            case RequestParser::State::NeedMore:
                if (c.parser.wants_continue()) {
                    // The head is within the limits: ask for the body (RFC 9110, 10.1.1).
                    static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
                    const ssize_t n =
                        ::send(c.fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
                    if (n != static_cast<ssize_t>(sizeof kContinue - 1)) {
                        close_connection(id);
                        return;
                    }
                    c.parser.continue_sent();
                }
                if (!c.parser.idle() && !c.request_started) {
                    c.request_started = true;
                    c.deadline = now + limits.request_seconds;
                }
                return;
        }
    }

    void read_from(std::uint64_t id, Connection& c, double now) {
        char buf[65536];
        // At most 16 reads a wake-up, so one fast client does not starve the others.
        for (int i = 0; i < 16 && c.state == ConnState::Reading; ++i) {
            const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
            if (n == 0) {
                close_connection(id);
                return;
            }
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
                close_connection(id);
                return;
            }
            c.parser.feed(std::string_view(buf, static_cast<std::size_t>(n)));
            account(c);
            if (buffered > limits.max_buffered_bytes &&
                c.parser.state() == RequestParser::State::NeedMore) {
                Response busy = error_response(503,
                                               "the server holds too many request bytes; "
                                               "retry shortly");
                busy.headers.emplace_back("Retry-After", "1");
                start_write(id, c, std::move(busy));
                return;
            }
            after_parse(id, c, now);
            if (connections.find(id) == connections.end()) return;
        }
    }

    void start_write(std::uint64_t id, Connection& c, Response r) {
        c.close_after =
            r.close || !c.keep_alive || c.served + 1 >= limits.max_requests_per_connection;
        const std::string_view body = r.body_view();
        std::string head = "HTTP/1.1 " + std::to_string(r.status) + " " + reason_phrase(r.status) +
                           "\r\nContent-Type: " + r.content_type +
                           "\r\nContent-Length: " + std::to_string(body.size()) +
                           "\r\nConnection: " + (c.close_after ? "close" : "keep-alive") +
                           "\r\nX-Content-Type-Options: nosniff\r\nX-Frame-Options: DENY"
                           "\r\nReferrer-Policy: no-referrer\r\nCache-Control: no-store\r\n";
        for (const auto& [k, v] : r.headers) head += k + ": " + v + "\r\n";
        head += "\r\n";
        c.head = std::move(head);
        c.shared_body = std::move(r.shared_body);
        c.body = std::move(r.body);
        if (c.head_only) {
            c.body.clear();
            c.shared_body.reset();
        }
        c.written = 0;
        c.state = ConnState::Writing;
        c.last_progress = now_seconds();
        write_to(id, c, c.last_progress);
        if (connections.find(id) != connections.end() && c.state == ConnState::Writing)
            watch(id, c.fd, EPOLLOUT, EPOLL_CTL_MOD);
    }

    void write_to(std::uint64_t id, Connection& c, double now) {
        const std::string_view body = c.body_view();
        const std::size_t total = c.head.size() + body.size();
        while (c.written < total) {
            iovec iov[2];
            int n_iov = 0;
            if (c.written < c.head.size()) {
                iov[n_iov++] = {c.head.data() + c.written, c.head.size() - c.written};
                if (!body.empty()) iov[n_iov++] = {const_cast<char*>(body.data()), body.size()};
            } else {
                const std::size_t off = c.written - c.head.size();
                iov[n_iov++] = {const_cast<char*>(body.data()) + off, body.size() - off};
            }
            msghdr msg{};
            msg.msg_iov = iov;
            msg.msg_iovlen = static_cast<std::size_t>(n_iov);
            const ssize_t n = ::sendmsg(c.fd, &msg, MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n < 0) {
                if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
                close_connection(id);
                return;
            }
            c.written += static_cast<std::size_t>(n);
            c.last_progress = now;
        }
        // Written whole.
        ++c.served;
        if (c.close_after) {
            // A lingering close: what the client still sends (the rest of a refused body) is
            // read and dropped for a moment, so the close does not reset the connection before
            // the client has read the answer.
            ::shutdown(c.fd, SHUT_WR);
            c.state = ConnState::Draining;
            c.deadline = now + kDrainSeconds;
            c.head.clear();
            c.body.clear();
            c.shared_body.reset();
            watch(id, c.fd, EPOLLIN | EPOLLRDHUP, EPOLL_CTL_MOD);
            return;
        }
        c.head.clear();
        c.body.clear();
        c.body.shrink_to_fit();
        c.shared_body.reset();
        c.state = ConnState::Reading;
        c.request_started = false;
        c.deadline = now + limits.idle_seconds;
        watch(id, c.fd, EPOLLIN | EPOLLRDHUP, EPOLL_CTL_MOD);
        c.parser.advance();  // a pipelined request may be buffered whole already
        after_parse(id, c, now);
    }

    void drain(std::uint64_t id, Connection& c) {
        char buf[65536];
        for (int i = 0; i < 16; ++i) {
            const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
            if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
            if (n <= 0) break;  // the client closed too (or failed): done
            c.drained += static_cast<std::size_t>(n);
            if (c.drained > kMaxDrainBytes) break;
            if (i == 15) return;  // more next time: other connections first
        }
        close_connection(id);
    }

    void expire(double now) {
        std::vector<std::uint64_t> late;
        for (auto& [id, c] : connections) {
            if ((c->state == ConnState::Reading || c->state == ConnState::Draining) &&
                now >= c->deadline)
                late.push_back(id);
            if (c->state == ConnState::Writing &&
                now - c->last_progress >= limits.write_stall_seconds)
                late.push_back(id);
        }
        for (std::uint64_t id : late) {
            const auto it = connections.find(id);
            if (it == connections.end()) continue;
            Connection& c = *it->second;
            if (c.state == ConnState::Reading && !c.parser.idle()) {
                start_write(
                    id, c,
                    error_response(
                        408, "the request did not arrive whole within " +
                                 std::to_string(static_cast<int>(limits.request_seconds)) + " s"));
                // A client that does not read its 408 is closed by the write deadline.
            } else {
                close_connection(id);
            }
        }
    }

    void deliver() {
        std::uint64_t count = 0;
        [[maybe_unused]] const ssize_t n = ::read(wake_fd, &count, sizeof count);
        std::vector<Done> ready;
        {
            std::lock_guard<std::mutex> lock(mutex);
            ready.swap(done);
        }
        for (Done& d : ready) {
            const auto it = connections.find(d.id);
            if (it == connections.end()) continue;  // the client went away meanwhile
            start_write(d.id, *it->second, std::move(d.response));
        }
    }
};

Server::Server(const std::string& host_in, int port, ServerLimits limits, Handler handler)
    : impl_(std::make_unique<Impl>()) {
    impl_->limits = limits;
    impl_->handler = std::move(handler);
    // Stay below the process's descriptor limit (the maps and the module need some too).
    rlimit nofile{};
    if (::getrlimit(RLIMIT_NOFILE, &nofile) == 0 && nofile.rlim_cur != RLIM_INFINITY &&
        nofile.rlim_cur > 64)
        impl_->limits.max_connections = std::min<std::size_t>(
            impl_->limits.max_connections, static_cast<std::size_t>(nofile.rlim_cur - 64));

    std::string host = host_in;
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
        host = host.substr(1, host.size() - 2);
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string port_text = std::to_string(port);
    const std::string where = host_in + ":" + port_text;
    if (const int rc = ::getaddrinfo(host.c_str(), port_text.c_str(), &hints, &found); rc != 0)
        throw std::runtime_error("cannot listen on " + where + ": " + ::gai_strerror(rc));
    std::string why = "no address";
    for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
        const int fd =
            ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) {
            why = std::strerror(errno);
            continue;
        }
        // SO_REUSEADDR only (a port in TIME_WAIT can be taken again), never SO_REUSEPORT: a
        // second server on a port in use must fail, not share its connections.
        const int one = 1;
        ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
        if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 512) == 0) {
            impl_->listen_fd = fd;
            break;
        }
        why = std::strerror(errno);
        if (errno == EADDRINUSE) why += " (another server is on that port)";
        ::close(fd);
    }
    ::freeaddrinfo(found);
    if (impl_->listen_fd < 0) throw std::runtime_error("cannot listen on " + where + ": " + why);
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    ::getsockname(impl_->listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                       : ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);

    impl_->epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
    impl_->wake_fd = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    if (impl_->epoll_fd < 0 || impl_->wake_fd < 0)
        throw std::runtime_error(std::string("cannot start the server: ") + std::strerror(errno));
    impl_->watch(0, impl_->listen_fd, EPOLLIN, EPOLL_CTL_ADD);
    impl_->watch(1, impl_->wake_fd, EPOLLIN, EPOLL_CTL_ADD);
}

Server::~Server() = default;

void Server::run(const std::atomic<bool>& stop) {
    Impl& s = *impl_;
    for (std::size_t i = 0; i < s.limits.handler_threads; ++i)
        s.workers.emplace_back([&s] { s.work(); });
    epoll_event events[64];
    double last_expiry = 0.0;
    while (!stop.load()) {
        const int n = ::epoll_wait(s.epoll_fd, events, 64, 20);
        const double now = now_seconds();
        for (int i = 0; i < n; ++i) {
            const std::uint64_t id = events[i].data.u64;
            if (id == 0) {
                s.accept_all(now);
                continue;
            }
            if (id == 1) {
                s.deliver();
                continue;
            }
            const auto it = s.connections.find(id);
            if (it == s.connections.end()) continue;
            Connection& c = *it->second;
            const std::uint32_t ev = events[i].events;
            if (c.state == ConnState::Reading && (ev & (EPOLLIN | EPOLLRDHUP | EPOLLHUP))) {
                s.read_from(id, c, now);
            } else if (c.state == ConnState::Writing && (ev & EPOLLOUT)) {
                s.write_to(id, c, now);
            } else if (c.state == ConnState::Draining) {
                s.drain(id, c);
            } else if (ev & (EPOLLERR | EPOLLHUP)) {
                s.close_connection(id);  // a request under way is answered to no one
            }
        }
        if (now - last_expiry >= 0.05) {
            s.expire(now);
            last_expiry = now;
        }
    }
    // Stopping: no new connection; the handlers under way finish (the caller cancels them).
    ::close(s.listen_fd);
    s.listen_fd = -1;
    {
        std::lock_guard<std::mutex> lock(s.mutex);
        s.shutting_down = true;
        s.jobs.clear();
    }
    s.jobs_ready.notify_all();
    for (auto& t : s.workers) t.join();
    s.workers.clear();
}

}  // namespace saco::http
