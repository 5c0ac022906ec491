// Output files are never clobbered (docs/hardening.md, "Output files"): every output option of
// `saco plan` and `saco bench` replaces a regular file atomically, follows links, writes FIFOs,
// devices and "-" straight through, and turns a write error into an error exit.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include "saco/io/atomic_file.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

using test::CliRun;
using test::slurp;

const std::string kPngSignature = "\x89PNG\r\n\x1a\n";

class OutputFiles : public test::CliTest {
  protected:
    /// `saco plan` on a small bundled map, with `outputs` appended.
    CliRun plan(const std::string& outputs) const {
        return saco("plan " + test::map_path("classic/classic10.txt") + " --planner astar " +
                    outputs);
    }
    void link(const fs::path& target, const std::string& name) const {
        fs::create_symlink(target, dir_ / name);
    }
};

bool is_link(const fs::path& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
}

mode_t type_of(const fs::path& p) {
    struct stat st {};
    return ::lstat(p.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

void expect_solved_json(const std::string& text) {
    nlohmann::json doc;
    ASSERT_NO_THROW(doc = nlohmann::json::parse(text)) << text.substr(0, 200);
    EXPECT_EQ(doc.at("status"), "solved");
}

void expect_one_error_line(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
}

/// Reads a FIFO (opened here, before saco starts) on its own thread until the writer closes
/// it; gives up after two minutes, so a saco that never opens it fails the test, not hangs it.
class FifoReader {
  public:
    explicit FifoReader(const fs::path& fifo) {
        fd_ = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        EXPECT_GE(fd_, 0) << std::strerror(errno);
        thread_ = std::thread([this] {
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
            char buf[4096];
            while (fd_ >= 0 && std::chrono::steady_clock::now() < deadline) {
                pollfd p{fd_, POLLIN, 0};
                if (::poll(&p, 1, 100) <= 0) continue;  // no writer yet
                const ssize_t n = ::read(fd_, buf, sizeof buf);
                if (n > 0) {
                    text_.append(buf, static_cast<std::size_t>(n));
                } else if (n == 0) {
                    break;  // the writer closed its end
                } else if (errno != EAGAIN && errno != EINTR) {
                    break;
                }
            }
        });
    }
    ~FifoReader() { text(); }
    const std::string& text() {
        if (thread_.joinable()) thread_.join();
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
        return text_;
    }

  private:
    int fd_ = -1;
    std::thread thread_;
    std::string text_;
};

TEST_F(OutputFiles, RegularFilesAreReplacedAtomically) {
    for (const char* name : {"r.json", "r.png", "r.svg"}) {
        file(name, "an old file that is longer than nothing\n");
        ASSERT_EQ(::chmod(path(name).c_str(), 0640), 0);
    }
    const auto before = fs::status(path("r.json"));
    const CliRun r =
        plan("--json " + path("r.json") + " --png " + path("r.png") + " --svg " + path("r.svg"));
    ASSERT_EQ(r.code, 0) << r.err;
    expect_solved_json(slurp(path("r.json")));
    EXPECT_EQ(slurp(path("r.png")).substr(0, 8), kPngSignature);
    EXPECT_NE(slurp(path("r.svg")).find("<svg"), std::string::npos);
    for (const char* name : {"r.json", "r.png", "r.svg"}) {
        EXPECT_EQ(type_of(path(name)), S_IFREG) << name;
        // A replaced file keeps its permissions.
        EXPECT_EQ(fs::status(path(name)).permissions(), before.permissions()) << name;
    }
    auto left = leftovers();
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"r.json", "r.png", "r.svg"}));  // no temp files
}

TEST_F(OutputFiles, SymlinksAreFollowedAndStayLinks) {
    fs::create_directories(dir_ / "data");
    file("data/result.json", "old");
    link(dir_ / "data" / "result.json", "abs.json");  // an absolute link to a file
    link(fs::path("data") / "pic.svg", "rel.svg");    // a relative link, dangling: created
    fs::create_directories(dir_ / "pics");
    link(fs::path("..") / "data" / "pic.png", "pics/up.png");  // relative to the link's folder
    const CliRun r = plan("--json " + path("abs.json") + " --svg " + path("rel.svg") + " --png " +
                          path("pics/up.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* name : {"abs.json", "rel.svg", "pics/up.png"}) {
        EXPECT_TRUE(is_link(path(name))) << name << " was replaced";
    }
    expect_solved_json(slurp(dir_ / "data" / "result.json"));
    EXPECT_NE(slurp(dir_ / "data" / "pic.svg").find("<svg"), std::string::npos);
    EXPECT_EQ(slurp(dir_ / "data" / "pic.png").substr(0, 8), kPngSignature);
    auto data = std::vector<std::string>{};
    for (const auto& e : fs::directory_iterator(dir_ / "data")) {
        data.push_back(e.path().filename().string());
    }
    std::sort(data.begin(), data.end());
    EXPECT_EQ(data, (std::vector<std::string>{"pic.png", "pic.svg", "result.json"}));
}

TEST_F(OutputFiles, FifoIsWrittenThroughAndStaysAFifo) {
    const fs::path fifo = dir_ / "json.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    FifoReader reader(fifo);
    const CliRun r = plan("--json " + fifo.string());
    EXPECT_EQ(r.code, 0) << r.err;
    expect_solved_json(reader.text());
    EXPECT_EQ(type_of(fifo), S_IFIFO) << "the FIFO was replaced";
    EXPECT_EQ(leftovers(), std::vector<std::string>{"json.fifo"});
}

TEST_F(OutputFiles, PictureIntoAFifoThroughALink) {
    const fs::path fifo = dir_ / "png.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
    link("png.fifo", "picture.png");
    FifoReader reader(fifo);
    const CliRun r = plan("--png " + path("picture.png"));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(reader.text().substr(0, 8), kPngSignature);
    EXPECT_TRUE(is_link(path("picture.png")));
    EXPECT_EQ(type_of(fifo), S_IFIFO);
}

TEST_F(OutputFiles, LinkToDevNullLeavesTheDeviceAlone) {
    struct stat null_before {};
    ASSERT_EQ(::stat("/dev/null", &null_before), 0);
    ASSERT_TRUE(S_ISCHR(null_before.st_mode));
    link("/dev/null", "null.json");
    link("/dev/null", "null.png");
    // Guard: the resolution saco uses writes through, never renames over the real device.
    ASSERT_EQ(resolve_output(path("null.json")).kind, OutputKind::Stream);
    const CliRun r = plan("--json " + path("null.json") + " --png " + path("null.png"));
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(is_link(path("null.json"))) << "the link was replaced";
    EXPECT_TRUE(is_link(path("null.png"))) << "the link was replaced";
    struct stat null_after {};
    ASSERT_EQ(::stat("/dev/null", &null_after), 0);
    EXPECT_TRUE(S_ISCHR(null_after.st_mode));
    EXPECT_EQ(null_after.st_rdev, null_before.st_rdev);
    EXPECT_EQ(null_after.st_ino, null_before.st_ino);
    auto left = leftovers();
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"null.json", "null.png"}));
}

TEST_F(OutputFiles, DashIsStdoutForEveryOutput) {
    const CliRun json = plan("--json -");
    ASSERT_EQ(json.code, 0) << json.err;
    expect_solved_json(json.out);  // the JSON alone: no summary mixed in
    const CliRun svg = plan("--svg -");
    ASSERT_EQ(svg.code, 0) << svg.err;
    EXPECT_EQ(svg.out.rfind("<?xml", 0), 0u) << svg.out.substr(0, 100);
    EXPECT_EQ(svg.out.find("status solved"), std::string::npos);
    const CliRun png = plan("--png - --json " + path("r.json"));
    ASSERT_EQ(png.code, 0) << png.err;
    EXPECT_EQ(png.out.substr(0, 8), kPngSignature);
    expect_solved_json(slurp(path("r.json")));
    // A link to /dev/stdout is stdout too (and is not replaced).
    link("/dev/stdout", "out.json");
    const CliRun dev = plan("--json " + path("out.json"));
    ASSERT_EQ(dev.code, 0) << dev.err;
    expect_solved_json(dev.out);
    EXPECT_TRUE(is_link(path("out.json")));
    // Two outputs cannot share stdout.
    expect_one_error_line(plan("--json - --svg -"), "only one output can be '-'");
}

TEST_F(OutputFiles, DescriptorIsAppendedTo) {
    // `--json /dev/fd/3 3>>log`: the shell's descriptor is written as it is (appending).
    file("log", "head\n");
    link("/dev/fd/3", "fd3");
    const CliRun r = plan("--json " + path("fd3") + " 3>>" + path("log"));
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string log = slurp(path("log"));
    ASSERT_EQ(log.rfind("head\n", 0), 0u) << log.substr(0, 100);
    expect_solved_json(log.substr(5));
    EXPECT_TRUE(is_link(path("fd3")));
}

TEST_F(OutputFiles, DevFullIsAnErrorExit) {
    struct stat st {};
    if (::stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) GTEST_SKIP() << "no /dev/full";
    // Guard: /dev/full is written through, never renamed over.
    ASSERT_EQ(resolve_output("/dev/full").kind, OutputKind::Stream);
    link("/dev/full", "full.json");
    for (const std::string& target : {std::string("/dev/full"), path("full.json")}) {
        const CliRun r = plan("--json " + target);
        expect_one_error_line(r, target);
        EXPECT_NE(r.err.find(std::strerror(ENOSPC)), std::string::npos) << r.err;
    }
    const CliRun png = plan("--png " + path("full.json"));
    expect_one_error_line(png, "full.json");
    EXPECT_TRUE(is_link(path("full.json")));
    EXPECT_EQ(leftovers(), std::vector<std::string>{"full.json"});
    // `--json -` with stdout on /dev/full: the lost output is an error too.
    const pid_t pid =
        test::spawn_saco({"plan", test::map_path("classic/classic10.txt"), "--json", "-"},
                         "/dev/full", dir_ / "err.txt");
    ASSERT_GT(pid, 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_NE(slurp(dir_ / "err.txt").find(std::strerror(ENOSPC)), std::string::npos)
        << slurp(dir_ / "err.txt");
}

/// Runs `saco ARGS` with stdout on /dev/full (opened without creating or truncating anything).
test::CliRun with_stdout_full(const std::vector<std::string>& args, const fs::path& err) {
    const pid_t pid = test::spawn_saco(args, "/dev/full", err);
    test::CliRun r;
    if (pid <= 0) return r;
    int status = 0;
    if (::waitpid(pid, &status, 0) != pid) return r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = slurp(err);
    return r;
}

// What a command prints on stdout is output too: lost to a full device, it is one error line
// naming stdout and exit 1, for a short text (flushed at the end) and a long one (flushed
// while printing).
TEST_F(OutputFiles, StdoutOnDevFullIsAnErrorExit) {
    struct stat st {};
    if (::stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) GTEST_SKIP() << "no /dev/full";
    const std::string req = file("req.json", R"({"name": "full", "planners": ["astar"],
        "maps": [{"file": ")" + test::map_path("classic/classic10.txt") +
                                                 R"(", "label": "c10"}], "seeds": [1]})");
    const std::string no_space = std::strerror(ENOSPC);
    const std::vector<std::vector<std::string>> commands = {
        {"planners"},
        {"planners", "--json"},
        {"planners", "astar"},
        {"plan", test::map_path("classic/classic10.txt"), "--planner", "astar"},
        {"scen", test::map_path("movingai/arena.map.scen"), "--limit", "3"},
        {"bench", req, "--out", path("b"), "--no-pictures"},
        {"--help"},
        {"plan", "--help"}};
    for (const auto& args : commands) {
        const CliRun r = with_stdout_full(args, dir_ / "err.txt");
        std::string what;
        for (const auto& a : args) what += a + " ";
        expect_one_error_line(r, "cannot write '-' (standard output)");
        EXPECT_EQ(r.err.find("a write failed") == std::string::npos, true) << what << r.err;
        EXPECT_NE(r.err.find(no_space), std::string::npos) << what << r.err;
    }
    // The bench's folder was written in full before its summary was lost.
    EXPECT_TRUE(fs::exists(path("b/runs.jsonl")));
    EXPECT_TRUE(fs::exists(path("b/summary.csv")));
}

// Two outputs on one destination would keep only the one written last: refused before the
// map is read (nothing printed, nothing written), naming both options, for every kind of
// second name; a character device may take several.
TEST_F(OutputFiles, TwoOutputsOnOneFileAreRefused) {
    const std::string x = path("x.json");
    link("x.json", "link.json");
    fs::create_directories(dir_ / "sub");
    const struct {
        std::string args, options;
    } cases[] = {
        {"--json " + x + " --png " + x, "--json and --png"},
        {"--json " + x + " --svg " + dir_.string() + "/./x.json", "--json and --svg"},
        {"--json " + x + " --png " + path("sub") + "/../x.json", "--json and --png"},
        {"--svg " + path("link.json") + " --json " + x, "--json and --svg"},
        {"--path-out " + path("p.csv") + " --json " + path("p.csv"), "--json and --path-out"},
    };
    for (const auto& c : cases) {
        const CliRun r = saco("plan " + test::map_path("classic/classic10.txt") + " " + c.args);
        expect_one_error_line(r, c.options + " lead to the same file");
        EXPECT_EQ(r.out, "") << c.args;
        auto left = leftovers();
        std::sort(left.begin(), left.end());
        EXPECT_EQ(left, (std::vector<std::string>{"link.json", "sub"})) << c.args;
    }
    // An existing file under a second name (a hard link) is the same file too.
    std::ofstream(x) << "old\n";
    fs::create_hard_link(x, path("hard.json"));
    expect_one_error_line(plan("--json " + x + " --svg " + path("hard.json")),
                          "--json and --svg lead to the same file");
    EXPECT_EQ(slurp(x), "old\n");
    // Distinct files are fine, and so is a character device twice.
    const CliRun ok = plan("--json " + path("a.json") + " --svg " + path("a.svg"));
    EXPECT_EQ(ok.code, 0) << ok.err;
    link("/dev/null", "null");
    ASSERT_EQ(resolve_output(path("null")).kind, OutputKind::Stream);
    const CliRun devices = plan("--json " + path("null") + " --png " + path("null"));
    EXPECT_EQ(devices.code, 0) << devices.err;
    EXPECT_TRUE(is_link(path("null")));
}

TEST_F(OutputFiles, EmptyNamesAreRefused) {
    for (const std::string option : {"--json", "--png", "--svg", "--path-out"}) {
        const CliRun r = plan(option + " ''");
        expect_one_error_line(r, option + ": the file name is empty");
        EXPECT_EQ(r.out, "");
    }
    expect_one_error_line(saco("bench --out '' x.json"), "--out: the folder name is empty");
    expect_one_error_line(saco("bench --resume ''"), "--resume: the folder name is empty");
    EXPECT_EQ(leftovers(), std::vector<std::string>{});
}

TEST_F(OutputFiles, FolderIsAnErrorNamingIt) {
    fs::create_directories(dir_ / "folder");
    link("folder", "to_folder");
    const std::string is_dir = std::strerror(EISDIR);
    expect_one_error_line(plan("--json " + path("folder")), path("folder") + "': " + is_dir);
    expect_one_error_line(plan("--png " + path("folder")), is_dir);
    // Through a link: an error naming the link, and the link is left alone.
    expect_one_error_line(plan("--json " + path("to_folder")), path("to_folder") + "' (-> ");
    expect_one_error_line(plan("--svg " + path("to_folder")), is_dir);
    EXPECT_TRUE(is_link(path("to_folder")));
    auto left = leftovers();
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"folder", "to_folder"}));
    EXPECT_TRUE(fs::is_empty(dir_ / "folder"));
}

TEST_F(OutputFiles, BenchRefusesLinksInItsFolderAndDash) {
    // A bench folder's files are never written through links: a link there (planted, or left
    // by anyone) is refused naming it, before any run, and what it points to is untouched.
    const std::string req = file("req.json", R"({"name": "links", "planners": ["astar"],
        "maps": [{"file": ")" + test::map_path("classic/classic10.txt") +
                                                 R"(", "label": "c10"}], "seeds": [1]})");
    fs::create_directories(dir_ / "kept");
    file("kept/summary.csv", "precious\n");
    file("kept/runs.jsonl", "precious\n");
    for (const char* name : {"summary.csv", "runs.jsonl"}) {
        fs::remove_all(dir_ / "out");
        fs::create_directories(dir_ / "out");
        link(fs::path("..") / "kept" / name, std::string("out/") + name);
        const CliRun r = saco("bench " + req + " --out " + path("out") + " --quiet --no-pictures");
        expect_one_error_line(r,
                              "'" + path(std::string("out/") + name) + "': it is a symbolic link");
        EXPECT_TRUE(is_link(path(std::string("out/") + name)));
        EXPECT_EQ(slurp(dir_ / "kept" / name), "precious\n");
        EXPECT_FALSE(fs::exists(dir_ / "out" / "runs.jsonl.part")) << "a run started";
    }
    expect_one_error_line(saco("bench " + req + " --out -"), "cannot be '-'");
}

/// Names in `dir` that are a temporary output file (NAME.tmp-XXXXXX).
std::vector<std::string> temporary_files(const fs::path& dir) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.find(".tmp-") != std::string::npos) found.push_back(name);
    }
    return found;
}

TEST_F(OutputFiles, SignalDuringAWriteLeavesNoTemporaryFile) {
    // A --json of a few hundred thousand waypoints takes a while to write: each signal is sent
    // once its temporary file exists, so it lands mid-write. saco removes the file, then ends
    // by the signal as its default action would.
    const std::string map = test::map_path("classic/classic10.txt");
    for (const int sig : {SIGTERM, SIGINT, SIGHUP}) {
        SCOPED_TRACE(strsignal(sig));
        bool landed = false;
        for (int attempt = 0; attempt < 5 && !landed; ++attempt) {
            const pid_t pid =
                test::spawn_saco({"plan", map, "--planner", "astar", "--waypoint-spacing", "2e-5",
                                  "--json", path("big.json")},
                                 dir_ / ".stdout", dir_ / ".stderr", {}, true);
            ASSERT_GT(pid, 0);
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
            int status = 0;
            bool ended = false;
            while (!(ended = ::waitpid(pid, &status, WNOHANG) == pid) &&
                   std::chrono::steady_clock::now() < deadline) {
                if (!temporary_files(dir_).empty()) {
                    ::kill(pid, sig);
                    landed = true;
                    break;
                }
                std::this_thread::sleep_for(std::chrono::microseconds(200));
            }
            if (!ended) {
                ASSERT_EQ(::waitpid(pid, &status, 0), pid);
            }
            if (!landed) {
                fs::remove(path("big.json"));  // written before it was seen: try again
                continue;
            }
            EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig)
                << "status " << status << ": " << slurp(dir_ / ".stderr");
            EXPECT_EQ(temporary_files(dir_), std::vector<std::string>{});
        }
        EXPECT_TRUE(landed) << "the write was never seen in progress";
        for (const auto& name : temporary_files(dir_)) fs::remove(dir_ / name);
    }
}

}  // namespace
}  // namespace saco
