// Output files are never clobbered: a regular file is replaced atomically, a link is followed
// (its target replaced, the link kept), a FIFO, socket or device is written straight through,
// "-" and /dev/fd/N are the descriptor itself, and every write error is an IoError.

#include "saco/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "saco/core/error.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct stat lstat_of(const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::lstat(p.c_str(), &st), 0) << p << ": " << std::strerror(errno);
    return st;
}

struct stat stat_of(const fs::path& p) {
    struct stat st {};
    EXPECT_EQ(::stat(p.c_str(), &st), 0) << p << ": " << std::strerror(errno);
    return st;
}

void write_text(const std::string& target, const std::string& text) {
    write_text_file(target, [&](std::ostream& o) { o << text; });
}

/// Reads everything written into a FIFO (opened here, before any writer) on its own thread,
/// until the writer closes it. Gives up after a minute, so a writer that never comes (a rename
/// over the FIFO) fails the test instead of hanging it.
class FifoReader {
  public:
    explicit FifoReader(const fs::path& fifo) {
        fd_ = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        EXPECT_GE(fd_, 0) << std::strerror(errno);
        thread_ = std::thread([this] { run(); });
    }
    ~FifoReader() { join(); }
    /// What was read; waits for the writer to finish.
    std::string text() {
        join();
        return text_;
    }
    bool got_eof() {
        join();
        return eof_;
    }

  private:
    void run() {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        char buf[4096];
        while (fd_ >= 0 && std::chrono::steady_clock::now() < deadline) {
            pollfd p{fd_, POLLIN, 0};
            // Before a writer has opened the FIFO, poll reports nothing (no EOF yet).
            if (::poll(&p, 1, 100) <= 0) continue;
            const ssize_t n = ::read(fd_, buf, sizeof buf);
            if (n > 0) {
                text_.append(buf, static_cast<std::size_t>(n));
            } else if (n == 0) {
                eof_ = true;  // the writer closed its end
                break;
            } else if (errno != EAGAIN && errno != EINTR) {
                break;
            }
        }
    }
    void join() {
        if (thread_.joinable()) thread_.join();
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }
    int fd_ = -1;
    std::thread thread_;
    std::string text_;
    bool eof_ = false;
};

/// A fresh empty folder per test, removed afterwards.
class OutputFileTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("saco_output_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    std::vector<std::string> listing(const fs::path& folder = {}) const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(folder.empty() ? dir_ : folder)) {
            names.push_back(e.path().filename().string());
        }
        std::sort(names.begin(), names.end());
        return names;
    }

    fs::path dir_;
};

using Names = std::vector<std::string>;

TEST_F(OutputFileTest, RegularFileIsReplacedAtomicallyAndKeepsItsPermissions) {
    const std::string out = file("out.json");
    std::ofstream(out) << "the old contents, longer than the new ones\n";
    ASSERT_EQ(::chmod(out.c_str(), 0640), 0);
    const ino_t before = stat_of(out).st_ino;
    // Someone holding the old file open keeps reading the old contents: it was replaced, not
    // rewritten in place.
    std::ifstream reader(out);
    write_text(out, "new\n");
    EXPECT_EQ(read_all(out), "new\n");
    const struct stat after = stat_of(out);
    EXPECT_TRUE(S_ISREG(after.st_mode));
    EXPECT_NE(after.st_ino, before) << "not replaced by a rename";
    EXPECT_EQ(after.st_mode & 0777, 0640u);
    std::string old;
    std::getline(reader, old);
    EXPECT_EQ(old, "the old contents, longer than the new ones");
    EXPECT_EQ(listing(), Names{"out.json"});  // no temporary file left
}

TEST_F(OutputFileTest, SyncedOrNotTheReplaceIsAtomicAndSyncIsAskedFor) {
    EXPECT_FALSE(sync_outputs()) << "a one-shot query does not wait for the disk by default";
    const std::string out = file("out.json");
    for (const bool sync : {true, false}) {
        set_sync_outputs(sync);
        EXPECT_EQ(sync_outputs(), sync);
        std::ofstream(out) << "old\n";
        const ino_t before = stat_of(out).st_ino;
        write_text(out, sync ? "synced\n" : "not synced\n");
        EXPECT_EQ(read_all(out), sync ? "synced\n" : "not synced\n");
        EXPECT_NE(stat_of(out).st_ino, before) << "not replaced by a rename";
        EXPECT_EQ(listing(), Names{"out.json"});
    }
    set_sync_outputs(false);
}

TEST_F(OutputFileTest, NewFileGetsTheUmasksPermissions) {
    const mode_t mask = ::umask(022);
    write_text(file("new.txt"), "x");
    ::umask(mask);
    EXPECT_EQ(read_all(file("new.txt")), "x");
    EXPECT_EQ(stat_of(file("new.txt")).st_mode & 0777, 0644u);
    EXPECT_EQ(listing(), Names{"new.txt"});
}

TEST_F(OutputFileTest, SymlinkIsFollowedAndStaysALink) {
    fs::create_directories(dir_ / "data");
    const fs::path target = dir_ / "data" / "result.json";
    std::ofstream(target) << "old";
    const fs::path link = dir_ / "link.json";
    fs::create_symlink(target, link);  // absolute
    write_text(link.string(), "{\"ok\": true}\n");
    EXPECT_TRUE(S_ISLNK(lstat_of(link).st_mode)) << "the link was replaced";
    EXPECT_EQ(fs::read_symlink(link), target);
    EXPECT_EQ(read_all(target), "{\"ok\": true}\n");
    EXPECT_EQ(listing(), (Names{"data", "link.json"}));
    // The temporary file was made in the target's folder (so the rename stays atomic).
    EXPECT_EQ(listing(dir_ / "data"), Names{"result.json"});
}

TEST_F(OutputFileTest, RelativeLinksAndChainsAreFollowed) {
    fs::create_directories(dir_ / "a" / "b");
    std::ofstream(dir_ / "a" / "target.txt") << "old";
    // a/b/rel -> ../target.txt (relative to the link's folder, not to the working folder);
    // first -> a/b/rel: a chain of two relative links.
    fs::create_symlink("../target.txt", dir_ / "a" / "b" / "rel");
    fs::create_symlink(fs::path("a") / "b" / "rel", dir_ / "first");
    write_text(file("first"), "chained\n");
    EXPECT_TRUE(S_ISLNK(lstat_of(dir_ / "first").st_mode));
    EXPECT_TRUE(S_ISLNK(lstat_of(dir_ / "a" / "b" / "rel").st_mode));
    EXPECT_EQ(read_all(dir_ / "a" / "target.txt"), "chained\n");
    EXPECT_EQ(listing(dir_ / "a"), (Names{"b", "target.txt"}));
    EXPECT_EQ(listing(dir_ / "a" / "b"), Names{"rel"});
}

TEST_F(OutputFileTest, DanglingSymlinkCreatesItsTarget) {
    fs::create_directories(dir_ / "out");
    fs::create_symlink(fs::path("out") / "made.txt", dir_ / "dangling");
    ASSERT_FALSE(fs::exists(dir_ / "out" / "made.txt"));
    write_text(file("dangling"), "made\n");
    EXPECT_TRUE(S_ISLNK(lstat_of(dir_ / "dangling").st_mode));
    EXPECT_EQ(read_all(dir_ / "out" / "made.txt"), "made\n");
    EXPECT_EQ(listing(dir_ / "out"), Names{"made.txt"});
}

TEST_F(OutputFileTest, LinkLoopAndFoldersAreIoErrorsNamingThePath) {
    fs::create_symlink("loop_b", dir_ / "loop_a");
    fs::create_symlink("loop_a", dir_ / "loop_b");
    fs::create_directories(dir_ / "folder");
    fs::create_symlink("folder", dir_ / "to_folder");
    for (const char* name : {"loop_a", "folder", "to_folder", "folder/"}) {
        try {
            write_text(file(name), "x");
            ADD_FAILURE() << name << ": no error";
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find(file(name)), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(listing(), (Names{"folder", "loop_a", "loop_b", "to_folder"}));
    EXPECT_TRUE(listing(dir_ / "folder").empty());
    try {
        resolve_output(file("folder"));
        ADD_FAILURE() << "a folder resolved";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(std::strerror(EISDIR)), std::string::npos) << e.what();
    }
}

TEST_F(OutputFileTest, FifoIsWrittenThroughAndStaysAFifo) {
    const fs::path fifo = dir_ / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    // More than a pipe holds (64 KiB), so the writer must really stream into the reader.
    std::string text;
    for (int i = 0; i < 20000; ++i) text += "line " + std::to_string(i) + "\n";
    FifoReader reader(fifo);
    write_text(fifo.string(), text);
    const std::string got = reader.text();
    EXPECT_TRUE(got == text) << "read " << got.size() << " of " << text.size() << " bytes";
    EXPECT_TRUE(reader.got_eof());
    EXPECT_TRUE(S_ISFIFO(lstat_of(fifo).st_mode)) << "the FIFO was replaced";
    EXPECT_EQ(listing(), Names{"pipe"});
}

TEST_F(OutputFileTest, LinkToAFifoIsFollowed) {
    const fs::path fifo = dir_ / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    fs::create_symlink("pipe", dir_ / "to_pipe");
    FifoReader reader(fifo);
    write_text(file("to_pipe"), "through the link\n");
    EXPECT_EQ(reader.text(), "through the link\n");
    EXPECT_TRUE(S_ISLNK(lstat_of(dir_ / "to_pipe").st_mode));
    EXPECT_TRUE(S_ISFIFO(lstat_of(fifo).st_mode));
}

TEST_F(OutputFileTest, CheckOutputOpensNothing) {
    const fs::path fifo = dir_ / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    // No reader: opening the FIFO for writing would block, so this returning at all shows
    // that nothing was opened.
    check_output(fifo.string());
    check_output(file("new.json"));
    EXPECT_EQ(listing(), Names{"pipe"});
    try {
        check_output(file("no/such/folder/out.json"));
        ADD_FAILURE() << "a missing folder passed";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("no/such/folder"), std::string::npos) << e.what();
    }
}

TEST_F(OutputFileTest, SocketIsWrittenThrough) {
    const fs::path path = dir_ / "sock";
    const int server = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    ASSERT_GE(server, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    ASSERT_LT(path.string().size(), sizeof addr.sun_path);
    std::strcpy(addr.sun_path, path.c_str());
    ASSERT_EQ(::bind(server, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
    ASSERT_EQ(::listen(server, 1), 0);
    std::string got;
    std::thread reader([&] {
        pollfd p{server, POLLIN, 0};
        if (::poll(&p, 1, 60000) <= 0) return;  // no connection: the test fails below
        const int c = ::accept(server, nullptr, nullptr);
        if (c < 0) return;
        char buf[4096];
        ssize_t n;
        while ((n = ::read(c, buf, sizeof buf)) > 0) got.append(buf, static_cast<std::size_t>(n));
        ::close(c);
    });
    try {
        write_text(path.string(), "over a socket\n");
    } catch (const IoError& e) {
        ADD_FAILURE() << e.what();
        ::shutdown(server, SHUT_RDWR);
    }
    reader.join();
    ::close(server);
    EXPECT_EQ(got, "over a socket\n");
    EXPECT_TRUE(S_ISSOCK(lstat_of(path).st_mode)) << "the socket was replaced";
}

TEST_F(OutputFileTest, LinkToDevNullLeavesTheDeviceAlone) {
    const struct stat null_before = stat_of("/dev/null");
    ASSERT_TRUE(S_ISCHR(null_before.st_mode));
    const fs::path link = dir_ / "null";
    fs::create_symlink("/dev/null", link);
    // Guard: never let a broken resolution try to rename over the real device.
    ASSERT_EQ(resolve_output(link.string()).kind, OutputKind::Stream);
    write_text(link.string(), "discarded\n");
    EXPECT_TRUE(S_ISLNK(lstat_of(link).st_mode)) << "the link was replaced";
    const struct stat null_after = stat_of("/dev/null");
    EXPECT_TRUE(S_ISCHR(null_after.st_mode));
    EXPECT_EQ(null_after.st_rdev, null_before.st_rdev);
    EXPECT_EQ(null_after.st_ino, null_before.st_ino);
    EXPECT_EQ(listing(), Names{"null"});
}

TEST_F(OutputFileTest, DevFullIsAnIoErrorNamingThePath) {
    struct stat st {};
    if (::stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) GTEST_SKIP() << "no /dev/full";
    // Guard: /dev/full is written through, never renamed over.
    ASSERT_EQ(resolve_output("/dev/full").kind, OutputKind::Stream);
    const fs::path link = dir_ / "full";
    fs::create_symlink("/dev/full", link);
    for (const std::string& target : {std::string("/dev/full"), link.string()}) {
        try {
            write_text(target, "no room\n");
            ADD_FAILURE() << target << ": no error";
        } catch (const IoError& e) {
            EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(std::strerror(ENOSPC)), std::string::npos)
                << e.what();
        }
    }
    EXPECT_TRUE(S_ISLNK(lstat_of(link).st_mode));
    EXPECT_TRUE(S_ISCHR(stat_of("/dev/full").st_mode));
    EXPECT_EQ(listing(), Names{"full"});
}

TEST_F(OutputFileTest, WriteErrorOnAFileLeavesTheOldFileAndNoTemporary) {
    const std::string out = file("big.txt");
    std::ofstream(out) << "old";
    // A file size limit makes writes past it fail with EFBIG, as a full disk fails them.
    struct rlimit old_limit {};
    ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    struct rlimit small = old_limit;
    small.rlim_cur = 64 * 1024;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    std::string error;
    try {
        write_text(out, std::string(1 << 20, 'x'));
    } catch (const IoError& e) {
        error = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
    std::signal(SIGXFSZ, old_handler);
    EXPECT_NE(error.find(out), std::string::npos) << error;
    EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << error;
    EXPECT_EQ(read_all(out), "old");
    EXPECT_EQ(listing(), Names{"big.txt"});
}

TEST_F(OutputFileTest, DescriptorLinksWriteIntoTheOpenFile) {
    // A link to /dev/fd/N, as /dev/stdout is a link to /proc/self/fd/1: the descriptor is
    // written as it is (here opened for appending, as a shell's `>> log`), not replaced.
    const std::string log = file("log.txt");
    std::ofstream(log) << "head\n";
    const int fd = ::open(log.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    const ino_t before = stat_of(log).st_ino;
    const fs::path link = dir_ / "fd_link";
    fs::create_symlink("/dev/fd/" + std::to_string(fd), link);
    const OutputTarget t = resolve_output(link.string());
    EXPECT_EQ(t.kind, OutputKind::Descriptor);
    EXPECT_EQ(t.fd, fd);
    write_text(link.string(), "appended\n");
    ::close(fd);
    EXPECT_EQ(read_all(log), "head\nappended\n");
    EXPECT_EQ(stat_of(log).st_ino, before);
    EXPECT_TRUE(S_ISLNK(lstat_of(link).st_mode));
    EXPECT_EQ(listing(), (Names{"fd_link", "log.txt"}));
}

TEST_F(OutputFileTest, DashIsStdout) {
    // fd 1 pointed at a file for the duration of the write.
    const std::string captured = file("stdout.txt");
    const int file_fd = ::open(captured.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    ASSERT_GE(file_fd, 0);
    std::cout.flush();
    const int saved = ::dup(STDOUT_FILENO);
    ASSERT_GE(saved, 0);
    ASSERT_EQ(::dup2(file_fd, STDOUT_FILENO), STDOUT_FILENO);
    bool dash = false, dev_stdout = false;
    std::string error;
    try {
        dash = is_stdout("-");
        dev_stdout = is_stdout("/dev/stdout");
        write_text("-", "to stdout\n");
    } catch (const IoError& e) {
        error = e.what();
    }
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
    ::close(file_fd);
    EXPECT_EQ(error, "");
    EXPECT_TRUE(dash);
    EXPECT_TRUE(dev_stdout);
    EXPECT_EQ(read_all(captured), "to stdout\n");
    EXPECT_FALSE(is_stdout(file("other.json")));
}

TEST_F(OutputFileTest, ReadOnlyDescriptorIsRefused) {
    std::ofstream(file("in.txt")) << "in";
    const int fd = ::open(file("in.txt").c_str(), O_RDONLY | O_CLOEXEC);
    ASSERT_GE(fd, 0);
    const fs::path link = dir_ / "ro";
    fs::create_symlink("/proc/self/fd/" + std::to_string(fd), link);
    EXPECT_THROW(write_text(link.string(), "x"), IoError);
    ::close(fd);
    EXPECT_EQ(read_all(file("in.txt")), "in");
}

TEST_F(OutputFileTest, AtomicOutputUncommittedLeavesNothing) {
    const std::string out = file("kept.txt");
    std::ofstream(out) << "kept";
    {
        AtomicOutput o(out);
        o.stream() << "never committed";
        o.write("more");
    }
    EXPECT_EQ(read_all(out), "kept");
    EXPECT_EQ(listing(), Names{"kept.txt"});
}

TEST_F(OutputFileTest, MoveIntoPlaceFollowsLinks) {
    std::ofstream(file("part")) << "runs\n";
    std::ofstream(file("real.jsonl")) << "old";
    fs::create_symlink("real.jsonl", dir_ / "runs.jsonl");
    move_file_into_place(file("part"), file("runs.jsonl"));
    EXPECT_TRUE(S_ISLNK(lstat_of(dir_ / "runs.jsonl").st_mode));
    EXPECT_EQ(read_all(file("real.jsonl")), "runs\n");
    EXPECT_EQ(listing(), (Names{"real.jsonl", "runs.jsonl"}));
    // Into a FIFO: copied through, the source removed.
    const fs::path fifo = dir_ / "pipe";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    std::ofstream(file("part2")) << "streamed\n";
    FifoReader reader(fifo);
    move_file_into_place(file("part2"), fifo.string());
    EXPECT_EQ(reader.text(), "streamed\n");
    EXPECT_FALSE(fs::exists(file("part2")));
    EXPECT_TRUE(S_ISFIFO(lstat_of(fifo).st_mode));
}

TEST_F(OutputFileTest, RemoveTemporaryFilesRemovesWhatIsBeingWritten) {
    // What a signal handler calls before the process ends: every live temporary file goes,
    // the targets stay as they were.
    std::ofstream(file("a.json")) << "old a";
    {
        AtomicOutput a(file("a.json"));
        AtomicOutput b(file("b.json"));
        a.write("new a");
        b.write("new b");
        ASSERT_EQ(listing().size(), 3u);  // a.json and two temporary files
        remove_temporary_files();
        EXPECT_EQ(listing(), Names{"a.json"});
        EXPECT_THROW(a.commit(), IoError);  // its temporary file is gone
    }
    EXPECT_EQ(read_all(file("a.json")), "old a");
    // Committed and discarded outputs are no longer tracked; a new one is.
    write_text(file("c.json"), "c");
    {
        AtomicOutput d(file("d.json"));
        remove_temporary_files();
    }
    EXPECT_EQ(listing(), (Names{"a.json", "c.json"}));
}

TEST_F(OutputFileTest, RefusedLinksAreNeverWrittenThrough) {
    fs::create_directories(dir_ / "elsewhere");
    const fs::path target = dir_ / "elsewhere" / "kept.md";
    std::ofstream(target) << "kept";
    fs::create_symlink(target, dir_ / "summary.md");
    try {
        write_text_file(
            file("summary.md"), [](std::ostream& o) { o << "x"; }, OutputLinks::Refuse);
        ADD_FAILURE() << "written through the link";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("'" + file("summary.md") + "': it is a symbolic link"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(read_all(target), "kept");
    ASSERT_EQ(::mkfifo(file("fifo.md").c_str(), 0600), 0);
    EXPECT_THROW(write_file(file("fifo.md"), "x", OutputLinks::Refuse), IoError);
    // A regular file or a new name is written as usual.
    std::ofstream(file("plain.md")) << "old";
    write_file(file("plain.md"), "new", OutputLinks::Refuse);
    write_file(file("fresh.md"), "new", OutputLinks::Refuse);
    EXPECT_EQ(read_all(file("plain.md")), "new");
    EXPECT_EQ(read_all(file("fresh.md")), "new");
    // A link put there while the output is written: refused at the rename, its target never
    // written.
    {
        AtomicOutput out(file("late.md"), OutputLinks::Refuse);
        out.write("late");
        fs::create_symlink(target, dir_ / "late.md");
        EXPECT_THROW(out.commit(), IoError);
    }
    EXPECT_EQ(read_all(target), "kept");
    EXPECT_EQ(listing(),
              (Names{"elsewhere", "fifo.md", "fresh.md", "late.md", "plain.md", "summary.md"}));
}

}  // namespace
}  // namespace saco
