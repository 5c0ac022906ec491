#include "saco/io/atomic_file.hpp"

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <ostream>
#include <streambuf>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "saco/core/error.hpp"

namespace saco {

namespace {

namespace fs = std::filesystem;

/// Links followed before giving up, as the kernel's own limit (ELOOP).
constexpr int kMaxLinks = 40;
constexpr std::size_t kBufferBytes = 64 * 1024;

std::string folder_of(const std::string& path) {
    const std::string parent = fs::path(path).parent_path().string();
    return parent.empty() ? "." : parent;
}

/// "'out.json'", "'link' (-> '/data/out.json')", "'-' (standard output)".
std::string describe(const OutputTarget& t) {
    std::string s = "'" + t.path + "'";
    if (t.path == "-") return s + " (standard output)";
    if (!t.resolved.empty() && t.resolved != t.path) s += " (-> '" + t.resolved + "')";
    return s;
}

[[noreturn]] void fail(const OutputTarget& t, const std::string& why) {
    throw IoError("cannot write " + describe(t) + ": " + why);
}

[[noreturn]] void fail_errno(const OutputTarget& t, int err, const std::string& extra = {}) {
    fail(t, std::strerror(err) + extra);
}

/// The umask, read without changing it where /proc allows (umask(2) alone cannot read it
/// without setting it, which races with threads creating files).
mode_t process_umask() {
    static const mode_t mask = [] {
        std::ifstream status("/proc/self/status");
        std::string line;
        while (std::getline(status, line)) {
            if (line.rfind("Umask:", 0) == 0) {
                return static_cast<mode_t>(std::stoul(line.substr(6), nullptr, 8));
            }
        }
        const mode_t m = ::umask(0);
        ::umask(m);
        return m;
    }();
    return mask;
}

/// The pid /proc knows this process by (the link /proc/self -> "1234"; differs from getpid()
/// when /proc belongs to another pid namespace).
const std::string& proc_self() {
    static const std::string self = [] {
        std::error_code ec;
        const fs::path p = fs::read_symlink("/proc/self", ec);
        return ec ? std::to_string(::getpid()) : p.string();
    }();
    return self;
}

bool all_digits(const std::string& s) {
    return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

/// A link /proc/PID/fd/N or /proc/PID/task/TID/fd/N (also reached as /dev/fd/N, /dev/stdout):
/// true with the pid and the descriptor.
bool proc_fd_link(const std::string& link, std::string* pid, int* fd) {
    const fs::path p(link);
    const std::string name = p.filename().string();
    if (!all_digits(name) || name.size() > 9) return false;
    std::error_code ec;
    // The folder with its links resolved: /proc/PID/fd or /proc/PID/task/TID/fd.
    const std::string folder = fs::canonical(folder_of(link), ec).string();
    if (ec) return false;
    if (folder.rfind("/proc/", 0) != 0) return false;
    std::vector<std::string> parts;
    for (const auto& part : fs::path(folder.substr(6))) parts.push_back(part.string());
    const bool direct = parts.size() == 2 && parts[1] == "fd";
    const bool task =
        parts.size() == 4 && parts[1] == "task" && all_digits(parts[2]) && parts[3] == "fd";
    if (!all_digits(parts.empty() ? std::string() : parts[0]) || !(direct || task)) return false;
    *pid = parts[0];
    *fd = std::stoi(name);
    return true;
}

void check_descriptor(const OutputTarget& t) {
    const int flags = ::fcntl(t.fd, F_GETFL);
    if (flags < 0) fail_errno(t, errno);
    if ((flags & O_ACCMODE) == O_RDONLY) {
        fail(t, "descriptor " + std::to_string(t.fd) + " is open for reading only");
    }
}

/// Sets t's kind from the file's type, or refuses it.
void classify(OutputTarget& t, const struct stat& st) {
    if (S_ISREG(st.st_mode)) {
        t.kind = OutputKind::File;
        t.exists = true;
    } else if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)) {
        t.kind = OutputKind::Stream;
    } else if (S_ISDIR(st.st_mode)) {
        fail_errno(t, EISDIR);
    } else if (S_ISBLK(st.st_mode)) {
        fail(t, "is a block device (saco does not write to block devices)");
    } else {
        fail(t, "is not a file, device, FIFO or socket");
    }
}

/// Writes all of `data` to `fd`; 0 or the errno of the failure.
int write_all(int fd, const char* data, std::size_t size) {
    while (size > 0) {
        const ssize_t n = ::write(fd, data, size);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            // A descriptor inherited in non-blocking mode: wait until it takes more.
            pollfd p{fd, POLLOUT, 0};
            if (::poll(&p, 1, -1) < 0 && errno != EINTR) return errno;
            continue;
        }
        if (n < 0) return errno;
        if (n == 0) return EIO;
        data += n;
        size -= static_cast<std::size_t>(n);
    }
    return 0;
}

/// Connects to a Unix socket: stream first, then sequenced packets. -1 with errno on failure.
int connect_socket(const std::string& path) {
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    if (path.size() >= sizeof addr.sun_path) {
        errno = ENAMETOOLONG;
        return -1;
    }
    std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
    for (const int type : {SOCK_STREAM, SOCK_SEQPACKET}) {
        const int fd = ::socket(AF_UNIX, type | SOCK_CLOEXEC, 0);
        if (fd < 0) return -1;
        if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) return fd;
        const int err = errno;
        ::close(fd);
        if (err != EPROTOTYPE) {
            errno = err;
            return -1;
        }
    }
    errno = EPROTOTYPE;
    return -1;
}

/// An output buffer over a descriptor that keeps the first write error instead of losing it.
class FdBuffer : public std::streambuf {
  public:
    FdBuffer() : buffer_(kBufferBytes) { reset(); }
    void attach(int fd) { fd_ = fd; }
    int error() const { return error_; }
    /// Writes out what is buffered; false once any write failed.
    bool drain() {
        const auto n = static_cast<std::size_t>(pptr() - pbase());
        if (n > 0 && error_ == 0) error_ = write_all(fd_, pbase(), n);
        reset();
        return error_ == 0;
    }
    bool put(const char* data, std::size_t size) {
        return sputn(data, static_cast<std::streamsize>(size)) ==
                   static_cast<std::streamsize>(size) &&
               error_ == 0;
    }

  protected:
    int_type overflow(int_type ch) override {
        if (!drain()) return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    int sync() override { return drain() ? 0 : -1; }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        if (error_ != 0) return 0;
        if (n >= epptr() - pptr()) {
            if (!drain()) return 0;
            if (n >= static_cast<std::streamsize>(buffer_.size())) {
                error_ = write_all(fd_, s, static_cast<std::size_t>(n));
                return error_ == 0 ? n : 0;
            }
        }
        std::memcpy(pptr(), s, static_cast<std::size_t>(n));
        pbump(static_cast<int>(n));
        return n;
    }

  private:
    void reset() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
    std::vector<char> buffer_;
    int fd_ = -1;
    int error_ = 0;
};

// The temporary files being written, for remove_temporary_files() in a signal handler: fixed
// slots, so neither registering nor removing allocates or locks. A slot is free, claimed (its
// name being written, skipped by the handler) or live.
enum : int { kSlotFree = 0, kSlotClaimed = 1, kSlotLive = 2 };
struct TempSlot {
    std::atomic<int> state{kSlotFree};
    char name[PATH_MAX]{};
};
static_assert(std::atomic<int>::is_always_lock_free);
// Constant-initialised (zero pages): a dynamic initialiser wrote each slot's state at start-up,
// one page fault a slot, 64 in all, for every run of the tool.
constinit TempSlot g_temp_slots[kMaxTrackedOutputs]{};

/// A claimed slot holding `name`, or -1 when none is free (or the name does not fit).
int claim_temp_slot(const std::string& name) {
    if (name.size() >= PATH_MAX) return -1;
    for (int i = 0; i < kMaxTrackedOutputs; ++i) {
        int expected = kSlotFree;
        if (g_temp_slots[i].state.compare_exchange_strong(expected, kSlotClaimed)) {
            std::memcpy(g_temp_slots[i].name, name.c_str(), name.size() + 1);
            return i;
        }
    }
    return -1;
}

void release_temp_slot(int slot) {
    if (slot >= 0) g_temp_slots[slot].state.store(kSlotFree, std::memory_order_release);
}

/// Blocks the catchable signals in this thread while a temporary file is created and
/// registered, so a handler never runs between the two.
class SignalsBlocked {
  public:
    SignalsBlocked() {
        sigset_t all;
        sigfillset(&all);
        ::pthread_sigmask(SIG_BLOCK, &all, &saved_);
    }
    ~SignalsBlocked() { ::pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }
    SignalsBlocked(const SignalsBlocked&) = delete;
    SignalsBlocked& operator=(const SignalsBlocked&) = delete;

  private:
    sigset_t saved_;
};

/// OutputLinks::Refuse: `path` itself, a regular file or nothing yet.
OutputTarget resolve_plain_file(const std::string& path) {
    OutputTarget t;
    t.path = path;
    t.resolved = path;
    if (path.back() == '/') fail_errno(t, EISDIR);
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return t;
        fail_errno(t, errno);
    }
    if (S_ISLNK(st.st_mode))
        fail(t, "it is a symbolic link, and this file is never written through one");
    if (S_ISDIR(st.st_mode)) fail_errno(t, EISDIR);
    if (!S_ISREG(st.st_mode))
        fail(t, "it is not a regular file (a device, FIFO or socket is never written here)");
    t.exists = true;
    return t;
}

}  // namespace

void remove_temporary_files() noexcept {
    for (TempSlot& slot : g_temp_slots) {
        if (slot.state.load(std::memory_order_acquire) == kSlotLive) ::unlink(slot.name);
    }
}

OutputTarget resolve_output(const std::string& path, OutputLinks links) {
    if (path.empty()) throw IoError("output file name is empty");
    if (links == OutputLinks::Refuse && path != "-") return resolve_plain_file(path);
    OutputTarget t;
    t.path = path;
    if (path == "-") {
        t.kind = OutputKind::Descriptor;
        t.fd = STDOUT_FILENO;
        check_descriptor(t);
        return t;
    }
    if (path.back() == '/') fail_errno(t, EISDIR);
    std::string p = path;
    for (int hops = 0;; ++hops) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0) {
            const int err = errno;
            t.resolved = p;
            if (err == ENOENT) return t;  // a new file (or a dangling link's target)
            fail_errno(t, err);
        }
        if (!S_ISLNK(st.st_mode)) {
            t.resolved = p;
            classify(t, st);
            return t;
        }
        if (hops >= kMaxLinks) {
            t.resolved = p;
            fail_errno(t, ELOOP);
        }
        std::string pid;
        int fd = -1;
        if (proc_fd_link(p, &pid, &fd)) {
            if (pid == proc_self()) {
                t.kind = OutputKind::Descriptor;
                t.fd = fd;
                check_descriptor(t);
                return t;
            }
            // Another process's descriptor: written through the link itself, unless it is a
            // regular file, which is replaced at its name like any other.
            struct stat target {};
            t.resolved = p;
            if (::stat(p.c_str(), &target) != 0) fail_errno(t, errno);
            if (!S_ISREG(target.st_mode)) {
                classify(t, target);
                return t;
            }
        }
        std::error_code ec;
        const fs::path link = fs::read_symlink(p, ec);
        if (ec) {
            t.resolved = p;
            fail(t, ec.message());
        }
        p = link.is_absolute() ? link.string() : (fs::path(p).parent_path() / link).string();
    }
}

void check_output(const std::string& path) {
    const OutputTarget t = resolve_output(path);
    switch (t.kind) {
        case OutputKind::File: {
            const std::string folder = folder_of(t.resolved);
            struct stat st {};
            if (::stat(folder.c_str(), &st) != 0) {
                fail_errno(t, errno, " (folder '" + folder + "')");
            }
            if (!S_ISDIR(st.st_mode)) fail_errno(t, ENOTDIR, " (folder '" + folder + "')");
            if (::faccessat(AT_FDCWD, folder.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
                fail_errno(t, errno, " (folder '" + folder + "')");
            }
            return;
        }
        case OutputKind::Stream:
            if (::faccessat(AT_FDCWD, t.resolved.c_str(), W_OK, AT_EACCESS) != 0) {
                fail_errno(t, errno);
            }
            return;
        case OutputKind::Descriptor:
            return;  // checked by resolve_output
    }
}

namespace {

/// What identifies an output's destination: device and inode of what exists, the canonical
/// path of a file still to be created; empty for a character device named by path.
std::string destination_key(const OutputTarget& t) {
    const auto inode = [](const struct stat& st) {
        return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    };
    struct stat st {};
    if (t.kind == OutputKind::Descriptor) {
        if (::fstat(t.fd, &st) != 0 || S_ISCHR(st.st_mode)) return "fd " + std::to_string(t.fd);
        return inode(st);
    }
    if (::stat(t.resolved.c_str(), &st) == 0) return S_ISCHR(st.st_mode) ? "" : inode(st);
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(fs::absolute(t.resolved, ec), ec);
    return "path " + (ec ? t.resolved : p.string());
}

}  // namespace

void check_distinct_outputs(const std::vector<NamedOutput>& outputs) {
    std::vector<std::pair<const NamedOutput*, std::string>> seen;
    for (const NamedOutput& o : outputs) {
        std::string key;
        try {
            key = destination_key(resolve_output(o.path));
        } catch (const IoError&) {
            continue;  // refused on its own by check_output
        }
        if (key.empty()) continue;
        for (const auto& [first, k] : seen) {
            if (k != key) continue;
            const std::string where = first->path == o.path
                                          ? "'" + o.path + "'"
                                          : "'" + first->path + "' and '" + o.path + "'";
            throw ConfigError(first->option + " and " + o.option + " lead to the same file (" +
                              where + "): only one would be kept; give each output its own file");
        }
        seen.emplace_back(&o, std::move(key));
    }
}

bool is_stdout(const std::string& path) {
    if (path == "-") return true;
    try {
        const OutputTarget t = resolve_output(path);
        return t.kind == OutputKind::Descriptor && t.fd == STDOUT_FILENO;
    } catch (const IoError&) {
        return false;
    }
}

// --- AtomicOutput -------------------------------------------------------------------------------

namespace {
std::atomic<bool> g_sync_outputs{false};
}  // namespace

void set_sync_outputs(bool on) { g_sync_outputs.store(on, std::memory_order_relaxed); }
bool sync_outputs() { return g_sync_outputs.load(std::memory_order_relaxed); }

struct AtomicOutput::Impl {
    OutputTarget dest;
    std::string temp;  ///< File: the temporary file, until renamed
    int slot = -1;     ///< its slot for remove_temporary_files, or -1
    int fd = -1;
    FdBuffer buffer;
    std::ostream out{&buffer};

    /// Closes the descriptor and removes the temporary file; no errors reported.
    void discard() {
        if (fd >= 0) ::close(fd);
        fd = -1;
        if (!temp.empty()) ::unlink(temp.c_str());
        temp.clear();
        release_temp_slot(slot);
        slot = -1;
    }
    void commit() {
        if (fd < 0) fail(dest, "already written");
        out.flush();
        if (!buffer.drain()) fail_errno(dest, buffer.error());
        const int f = fd;
        fd = -1;
        if (dest.kind == OutputKind::File && sync_outputs()) {
            if (::fsync(f) != 0) {
                const int err = errno;
                ::close(f);
                fail_errno(dest, err);
            }
        }
        if (::close(f) != 0 && errno != EINTR) fail_errno(dest, errno);
        if (dest.kind != OutputKind::File) return;
        // Never rename over what is not a regular file (a link or a device put there since).
        struct stat st {};
        if (::lstat(dest.resolved.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
            fail(dest, "it is no longer a regular file; not replaced");
        }
        if (::rename(temp.c_str(), dest.resolved.c_str()) != 0) fail_errno(dest, errno);
        temp.clear();
        release_temp_slot(slot);
        slot = -1;
    }
};

AtomicOutput::AtomicOutput(std::string target, OutputLinks links)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.dest = resolve_output(target, links);
    const OutputTarget& t = m.dest;
    switch (t.kind) {
        case OutputKind::File: {
            // mkstemp gives a unique name in the target's own folder, so the rename is atomic.
            // The name is made in its slot, so a signal's handler can remove the file from the
            // moment it exists.
            std::string pattern = t.resolved + ".tmp-XXXXXX";
            int fd = -1;
            {
                const SignalsBlocked blocked;
                m.slot = claim_temp_slot(pattern);
                char* name = m.slot >= 0 ? g_temp_slots[m.slot].name : pattern.data();
                fd = ::mkostemp(name, O_CLOEXEC);
                const int err = errno;
                if (fd >= 0 && m.slot >= 0) {
                    pattern = name;
                    g_temp_slots[m.slot].state.store(kSlotLive, std::memory_order_release);
                } else if (fd < 0) {
                    release_temp_slot(m.slot);
                    m.slot = -1;
                }
                errno = err;
            }
            if (fd < 0) fail_errno(t, errno, " (folder '" + folder_of(t.resolved) + "')");
            m.fd = fd;
            m.temp = pattern;
            // mkstemp creates the file 0600: a replaced file keeps its permissions, a new one
            // gets what a plain open would give it.
            struct stat st {};
            const bool replaces = ::stat(t.resolved.c_str(), &st) == 0 && S_ISREG(st.st_mode);
            ::fchmod(fd, replaces ? (st.st_mode & 0777) : (0666 & ~process_umask()));
            break;
        }
        case OutputKind::Stream: {
            struct stat st {};
            const bool socket = ::stat(t.resolved.c_str(), &st) == 0 && S_ISSOCK(st.st_mode);
            // No O_CREAT, no O_TRUNC: the destination is written as it is.
            const int fd = socket ? connect_socket(t.resolved)
                                  : ::open(t.resolved.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
            if (fd < 0) fail_errno(t, errno);
            m.fd = fd;
            if (::fstat(fd, &st) != 0 || S_ISREG(st.st_mode) || S_ISDIR(st.st_mode)) {
                m.discard();
                fail(t, "it changed while being opened");
            }
            break;
        }
        case OutputKind::Descriptor: {
            // The same descriptor as stdout's buffers: what they hold goes out first.
            std::cout.flush();
            std::fflush(stdout);
            const int fd = ::fcntl(t.fd, F_DUPFD_CLOEXEC, 3);
            if (fd < 0) fail_errno(t, errno);
            m.fd = fd;
            break;
        }
    }
    m.buffer.attach(m.fd);
}

AtomicOutput::~AtomicOutput() { impl_->discard(); }

const std::string& AtomicOutput::target() const { return impl_->dest.path; }

const OutputTarget& AtomicOutput::destination() const { return impl_->dest; }

std::ostream& AtomicOutput::stream() { return impl_->out; }

void AtomicOutput::write(std::string_view bytes) {
    if (!impl_->buffer.put(bytes.data(), bytes.size())) {
        fail_errno(impl_->dest, impl_->buffer.error());
    }
}

void AtomicOutput::commit() {
    try {
        impl_->commit();
    } catch (...) {
        impl_->discard();
        throw;
    }
}

// --- one-call writers ---------------------------------------------------------------------------

void write_text_file(const std::string& target, const std::function<void(std::ostream&)>& write,
                     OutputLinks links) {
    AtomicOutput out(target, links);
    write(out.stream());
    out.commit();
}

void write_file(const std::string& target, std::string_view bytes, OutputLinks links) {
    AtomicOutput out(target, links);
    out.write(bytes);
    out.commit();
}

void move_file_into_place(const std::string& source, const std::string& target, OutputLinks links) {
    const OutputTarget t = resolve_output(target, links);
    if (t.kind == OutputKind::File) {
        struct stat st {};
        if (::lstat(t.resolved.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
            fail(t, "it is no longer a regular file; not replaced");
        }
        if (::rename(source.c_str(), t.resolved.c_str()) == 0) return;
        if (errno != EXDEV) fail_errno(t, errno);
    }
    // A stream, or another file system: copied, then the source removed.
    {
        const int in = ::open(source.c_str(), O_RDONLY | O_CLOEXEC);
        if (in < 0) throw IoError("cannot read '" + source + "': " + std::strerror(errno));
        AtomicOutput out(target, links);
        std::vector<char> chunk(kBufferBytes);
        for (;;) {
            const ssize_t n = ::read(in, chunk.data(), chunk.size());
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) {
                const int err = errno;
                ::close(in);
                throw IoError("cannot read '" + source + "': " + std::strerror(err));
            }
            if (n == 0) break;
            try {
                out.write(std::string_view(chunk.data(), static_cast<std::size_t>(n)));
            } catch (...) {
                ::close(in);
                throw;
            }
        }
        ::close(in);
        out.commit();
    }
    ::unlink(source.c_str());
}

}  // namespace saco
