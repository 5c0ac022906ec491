#pragma once
// Running the saco executable from CLI tests: a fresh scratch folder per test, the command's exit
// code, stdout and stderr. Header-only: SACO_EXE is defined per CLI test target.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace saco::test {

/// Starts `saco ARGS` without a shell: no standard input, stdout and stderr into the given
/// files, in folder `cwd` when it is not empty. Returns the child's pid, or -errno.
/// Starts `saco ARGS` (no shell): no standard input, stdout and stderr to files, in `cwd` when
/// given. `default_signals`: SIGINT, SIGTERM and SIGHUP at their default actions and unblocked
/// (a test runner may start its tests with some of them ignored). The pid, or -errno.
inline pid_t spawn_saco(const std::vector<std::string>& args, const std::filesystem::path& out,
                        const std::filesystem::path& err, const std::filesystem::path& cwd = {},
                        bool default_signals = false) {
    std::vector<std::string> argv_s{SACO_EXE};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&fa, cwd.c_str());
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    if (default_signals) {
        sigset_t defaults, none;
        sigemptyset(&defaults);
        for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&defaults, sig);
        sigemptyset(&none);
        posix_spawnattr_setsigdefault(&attr, &defaults);
        posix_spawnattr_setsigmask(&attr, &none);
        posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    }
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, SACO_EXE, &fa, &attr, argv.data(), environ);
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&fa);
    return rc == 0 ? pid : -rc;
}

struct CliRun {
    int code = -1;  ///< exit code, -1 when killed by a signal
    std::string out;
    std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Runs `saco ARGS` through the shell (ARGS may hold redirections), no standard input.
inline CliRun run_saco(const std::string& args, const std::filesystem::path& scratch) {
    const auto out = scratch / ".stdout", err = scratch / ".stderr";
    const std::string cmd = std::string(SACO_EXE) + " " + args + " >" + out.string() + " 2>" +
                            err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

/// A fixture with its own empty folder, removed afterwards.
class CliTest : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("saco_cli_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::remove_all(dir_);
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    CliRun saco(const std::string& args) const { return run_saco(args, dir_); }
    /// Writes `text` to a file in the folder and returns its path.
    std::string file(const std::string& name, const std::string& text) const {
        const auto p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    /// Names in the folder other than `inputs`: what a command left behind.
    std::vector<std::string> leftovers(const std::set<std::string>& inputs = {}) const {
        std::vector<std::string> left;
        for (const auto& e : std::filesystem::directory_iterator(dir_)) {
            const auto name = e.path().filename().string();
            if (!inputs.count(name)) left.push_back(name);
        }
        return left;
    }

    std::filesystem::path dir_;
};

}  // namespace saco::test
