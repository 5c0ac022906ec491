#pragma once
// Running the saco executable from CLI tests: a fresh scratch folder per test, the command's exit
// code, stdout and stderr. Header-only: SACO_EXE is defined per CLI test target.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace saco::test {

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
