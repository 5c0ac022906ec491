// The bad-input catalogue: every row of tests/data/cli_bad/catalogue.tsv runs the saco binary and
// checks its exit code, its one `error: ...` line (or its stdout for exit 0 and 2) and that no
// output file is left behind. One test per row, named after the row's id.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

struct Row {
    std::string id;
    int exit_code = 0;
    std::string fragment;
    std::string requires_;  // "-", "nonroot", "known-bug"
    std::string args;
    int line = 0;
};

void PrintTo(const Row& r, std::ostream* os) { *os << r.id; }

std::string table_path() { return test::data_path("cli_bad/catalogue.tsv"); }

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::string cur;
    std::istringstream in(s);
    while (std::getline(in, cur, sep)) out.push_back(cur);
    if (!s.empty() && s.back() == sep) out.emplace_back();
    return out;
}

std::string unescape(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '\\' && i + 1 < s.size() && s[i + 1] == 'n') {
            out += '\n';
            ++i;
        } else {
            out += s[i];
        }
    }
    return out;
}

std::vector<Row> load_table() {
    std::vector<Row> rows;
    std::ifstream in(table_path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        const auto f = split(line, '\t');
        Row r;
        r.line = n;
        if (f.size() != 5) {
            r.id = "malformed_line_" + std::to_string(n);
            r.exit_code = -100;  // reported by the test
            rows.push_back(r);
            continue;
        }
        r.id = f[0];
        r.exit_code = std::atoi(f[1].c_str());
        r.fragment = unescape(f[2]);
        r.requires_ = f[3];
        r.args = f[4];
        rows.push_back(r);
    }
    return rows;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t pos = 0; (pos = s.find(from, pos)) != std::string::npos; pos += to.size()) {
        s.replace(pos, from.size(), to);
    }
    return s;
}

using test::slurp;

struct SacoRun {
    int code = -1;  // exit status, or -1 when killed by a signal or timed out
    int signal = 0;
    bool timed_out = false;
    double seconds = 0.0;
    long peak_rss_kib = 0;  // the child's ru_maxrss
    std::string out, err;
};

// Sanitizer runtimes take shadow memory and run several times slower: the peak-memory and
// 10-second checks below apply to uninstrumented builds only.
using test::kInstrumented;

/// The working-memory limit a row runs under: its --max-memory (MiB), else saco's default.
double row_memory_limit_mib(const std::vector<std::string>& argv) {
    for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
        if (argv[i] == "--max-memory") return std::strtod(argv[i + 1].c_str(), nullptr);
    }
    return 4096.0;
}

/// Runs SACO_EXE with `args` (no shell), stdout/stderr captured in `capture_dir`.
SacoRun run_saco(const std::vector<std::string>& args, const fs::path& capture_dir) {
    const fs::path out = capture_dir / "stdout.txt", err = capture_dir / "stderr.txt";
    SacoRun r;
    const pid_t pid = test::spawn_saco(args, out, err);
    if (pid < 0) {
        r.err = "posix_spawn failed: " + std::string(std::strerror(-pid));
        return r;
    }
    // A generous limit (sanitizer builds are slow); a hang is a failure, not a stuck suite.
    const auto started = std::chrono::steady_clock::now();
    const auto deadline = started + std::chrono::seconds(120);
    int status = 0;
    struct rusage usage {};
    while (::wait4(pid, &status, WNOHANG, &usage) == 0) {
        if (std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            ::wait4(pid, &status, 0, &usage);
            r.timed_out = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    r.peak_rss_kib = usage.ru_maxrss;
    if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

class Catalogue : public ::testing::TestWithParam<Row> {
  protected:
    void SetUp() override {
        base_ = fs::temp_directory_path() /
                ("saco_catalogue_" + std::to_string(::getpid()) + "_" + GetParam().id);
        fs::remove_all(base_);
        fs::create_directories(base_ / "tmp");
        fs::create_directories(base_ / "capture");
    }
    void TearDown() override {
        std::error_code ec;
        fs::permissions(base_ / "unreadable.txt", fs::perms::owner_all, ec);
        fs::remove_all(base_, ec);
    }
    fs::path base_;
};

TEST_P(Catalogue, ExitCodeAndMessage) {
    const Row& row = GetParam();
    ASSERT_NE(row.exit_code, -100)
        << table_path() << ":" << row.line << ": expected 5 tab-separated columns";
    ASSERT_TRUE(row.exit_code == 0 || row.exit_code == 1 || row.exit_code == 2) << row.id;
    if (row.requires_ == "known-bug") {
        GTEST_SKIP() << "known bug, see docs/hardening.md (catalogue: " << row.id << ")";
    }
    const fs::path tmp = base_ / "tmp";
    std::string args = row.args;
    if (args.find("{unreadable}") != std::string::npos) {
        const fs::path f = base_ / "unreadable.txt";
        std::ofstream(f) << "0 0\n0 0\n";
        fs::permissions(f, fs::perms::none);
        args = replace_all(args, "{unreadable}", f.string());
    }
    // {fifo:NAME}: a FIFO without a writer, made next to {tmp} (not in it, which must stay
    // empty); {ros_fifo}: a ROS yaml whose image is such a FIFO. Reading either would block.
    for (std::size_t at; (at = args.find("{fifo:")) != std::string::npos;) {
        const std::size_t end = args.find('}', at);
        const fs::path f = base_ / args.substr(at + 6, end - at - 6);
        EXPECT_EQ(::mkfifo(f.c_str(), 0600), 0) << f;
        args.replace(at, end - at + 1, f.string());
    }
    if (args.find("{ros_fifo}") != std::string::npos) {
        EXPECT_EQ(::mkfifo((base_ / "fifo_image.pgm").c_str(), 0600), 0);
        std::ofstream(base_ / "ros_fifo.yaml")
            << "image: fifo_image.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n";
        args = replace_all(args, "{ros_fifo}", (base_ / "ros_fifo.yaml").string());
    }
    if (row.requires_ == "nonroot" && ::geteuid() == 0) {
        GTEST_SKIP() << "running as root: file permissions do not stop reads";
    }
    args = replace_all(args, "{data}", SACO_TEST_DATA_DIR);
    args = replace_all(args, "{cat}", std::string(SACO_TEST_DATA_DIR) + "/cli_bad");
    args = replace_all(args, "{maps}", SACO_MAPS_DIR);
    args = replace_all(args, "{tmp}", tmp.string());
    std::vector<std::string> argv;
    for (const auto& a : split(args, ' ')) {
        if (a == "{empty}") {
            argv.emplace_back();  // an empty argument, as `--json ''`
        } else if (!a.empty()) {
            argv.push_back(a);
        }
    }

    const SacoRun r = run_saco(argv, base_ / "capture");
    ASSERT_FALSE(r.timed_out) << row.id << ": saco did not finish within 120 s";
    ASSERT_EQ(r.signal, 0) << row.id << ": saco died of signal " << r.signal << "\n" << r.err;
    if (!kInstrumented) {
        // Every case ends within 10 s and peaks within its memory limit plus 64 MiB.
        EXPECT_LE(r.seconds, 10.0) << row.id;
        EXPECT_LE(static_cast<double>(r.peak_rss_kib) / 1024.0, row_memory_limit_mib(argv) + 64.0)
            << row.id << ": peak resident memory over the limit";
    }
    EXPECT_EQ(r.code, row.exit_code) << row.id << "\nstdout: " << r.out << "\nstderr: " << r.err;

    std::vector<std::string> left;
    for (const auto& e : fs::recursive_directory_iterator(tmp)) {
        left.push_back(e.path().filename().string());
    }
    if (row.exit_code == 1) {
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << row.id << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
            << row.id << ": stderr is not exactly one line: " << r.err;
        EXPECT_NE(r.err.find(row.fragment), std::string::npos)
            << row.id << ": expected '" << row.fragment << "' in: " << r.err;
        EXPECT_EQ(left, std::vector<std::string>{}) << row.id << ": output left behind";
    } else {
        EXPECT_EQ(r.err.find("error:"), std::string::npos) << row.id << ": " << r.err;
        EXPECT_NE(r.out.find(row.fragment), std::string::npos)
            << row.id << ": expected '" << row.fragment << "' in stdout: " << r.out;
        for (const auto& name : left) {
            EXPECT_EQ(name.find(".tmp-"), std::string::npos) << row.id << ": temp file " << name;
        }
    }
}

TEST(CatalogueTable, HasAtLeastThirtyUniqueRows) {
    const auto rows = load_table();
    EXPECT_GE(rows.size(), 30u);
    std::vector<std::string> ids;
    for (const auto& r : rows) ids.push_back(r.id);
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end()) << "duplicate id";
}

std::string row_name(const ::testing::TestParamInfo<Row>& info) {
    std::string n = info.param.id;
    for (char& c : n) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    }
    return n;
}

INSTANTIATE_TEST_SUITE_P(Rows, Catalogue, ::testing::ValuesIn(load_table()), row_name);

}  // namespace
}  // namespace saco
