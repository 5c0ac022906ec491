#include "saco/experiment/bench_lock.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>
#include <utility>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

namespace saco::experiment {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
    throw IoError("cannot " + what + " '" + path + "': " + std::strerror(err));
}

/// The pid a lock file names (its first line), 0 when it names none.
pid_t pid_in(int fd) {
    char buf[32];
    ssize_t n;
    do {
        n = ::pread(fd, buf, sizeof buf - 1, 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return 0;
    const char* end = buf + n;
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(buf, end, v);
    if (ec != std::errc() || ptr == buf || v <= 0 || (ptr != end && *ptr != '\n')) return 0;
    return static_cast<pid_t>(v);
}

/// Whether a process with this pid exists (EPERM: it does, owned by another user).
bool running(pid_t pid) { return pid > 0 && (::kill(pid, 0) == 0 || errno == EPERM); }

/// Replaces the lock file's contents with "PID\n".
void write_pid(int fd, const std::string& path) {
    const std::string text = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd, 0) != 0) fail("write", path, errno);
    ssize_t n;
    do {
        n = ::pwrite(fd, text.data(), text.size(), 0);
    } while (n < 0 && errno == EINTR);
    if (n != static_cast<ssize_t>(text.size())) fail("write", path, n < 0 ? errno : EIO);
}

}  // namespace

BenchFolderLock::BenchFolderLock(const std::string& dir, Mode mode)
    : path_((fs::path(dir) / kBenchLockFile).string()) {
    std::error_code ec;
    if (mode == Mode::Create) {
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir)) {
            throw IoError("cannot create the output folder '" + dir +
                          "': " + (ec ? ec.message() : std::string("not a folder")));
        }
    } else {
        if (!fs::is_directory(dir, ec)) {
            throw ConfigError("cannot resume '" + dir + "': no such folder");
        }
        // Nothing is created in a folder that holds no bench (a mistyped name is refused with
        // the folder untouched). Every folder a saco bench writes gets its lock file first, so
        // one without a lock file and without bench files is not being written by one.
        bool bench = fs::exists(path_, ec);
        for (const char* f : {"header.json", "runs.jsonl.part", "runs.jsonl"}) {
            bench = bench || fs::exists(fs::path(dir) / f, ec);
        }
        if (!bench) {
            throw ConfigError("'" + dir +
                              "' holds no bench to resume (no header.json, runs.jsonl.part or "
                              "runs.jsonl)");
        }
    }
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) fail("create the lock file", path_, errno);
    // The holder writes its pid right after it locks: a reader that finds the lock taken but no
    // running pid in the file may have come in between, so it looks again a few times (and
    // takes the lock if the holder ended meanwhile).
    pid_t holder = 0;
    for (int attempt = 0;; ++attempt) {
        if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) {
            try {
                write_pid(fd_, path_);
            } catch (...) {
                ::close(fd_);  // releases the lock
                fd_ = -1;
                throw;
            }
            return;
        }
        const int err = errno;
        if (err == EINTR) continue;
        if (err != EWOULDBLOCK) {
            ::close(fd_);
            fd_ = -1;
            fail("lock", path_, err);
        }
        holder = pid_in(fd_);
        if (running(holder) || attempt >= 10) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ::close(fd_);
    fd_ = -1;
    if (running(holder)) {
        throw FolderInUseError("'" + dir + "' is in use by another saco bench (pid " +
                                   std::to_string(holder) +
                                   "): wait for it to end or use another folder (--out)",
                               holder);
    }
    throw FolderInUseError(
        "'" + dir + "' is in use by another process: " + path_ + " is locked, but " +
            (holder > 0 ? "the pid it names (" + std::to_string(holder) + ") is not running here"
                        : std::string("it names no pid")) +
            " (a saco bench on another machine or in another container?)",
        holder);
}

BenchFolderLock::~BenchFolderLock() {
    if (fd_ >= 0) ::close(fd_);  // the file stays: see the header
}

BenchFolderLock::BenchFolderLock(BenchFolderLock&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

BenchFolderLock& BenchFolderLock::operator=(BenchFolderLock&& other) noexcept {
    if (this != &other) {
        if (fd_ >= 0) ::close(fd_);
        path_ = std::move(other.path_);
        fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
}

}  // namespace saco::experiment
