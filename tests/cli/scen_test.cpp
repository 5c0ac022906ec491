// `saco scen`: --check-optimal within half a unit of the optimum's last printed digit, the maps
// of a scenario read one at a time (problems grouped by map), numeric options validated.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "saco/experiment/scenario.hpp"
#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using test::CliRun;

class Scen : public test::CliTest {
  protected:
    /// An open 3x3 map: (0,0) -> (2,2) is two diagonal steps, 2 sqrt(2) = 2.83.
    std::string open_map(const std::string& name = "m.map") const {
        return file(name, "type octile\nheight 3\nwidth 3\nmap\n...\n...\n...\n");
    }
    /// A scenario with one problem (0,0) -> (2,2) on m.map, its optimum written as `optimum`.
    std::string scen(const std::string& optimum) const {
        open_map();
        return file("s.scen", "version 1\n0\tm.map\t3\t3\t0\t0\t2\t2\t" + optimum + "\n");
    }
    /// The verdict `saco scen` prints for the one problem of scen(optimum).
    std::string verdict(const std::string& optimum) const {
        const CliRun r = saco("scen " + scen(optimum));
        EXPECT_EQ(r.code, 0) << r.err;
        const std::string line = r.out.substr(0, r.out.find('\n'));
        return line.substr(line.find_last_of('\t') + 1);
    }
};

void expect_one_error_line(const CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
}

ScenProblem stated(double optimum, int decimals) {
    ScenProblem p;
    p.optimal_length = optimum;
    p.optimal_decimals = decimals;
    return p;
}

// --- --check-optimal
// ------------------------------------------------------------------------------

TEST_F(Scen, AnIntegerOptimumAcceptsHalfAUnitNotAWholeOne) {
    // A stated 2 does not accept the 2.83 path (it used to: up to a whole unit above).
    const CliRun r = saco("scen " + scen("2") + " --check-optimal");
    expect_one_error_line(r, "astar: 1 of 1 problems not solved optimally");
    EXPECT_NE(r.out.find("optimal 2\tlength 3\tsolved"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("\tsuboptimal\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("optimal 0\tsuboptimal 1\tfailed 0"), std::string::npos) << r.out;
    // 2.83 is within half a unit of 3, not of 2 or 4.
    EXPECT_EQ(verdict("3"), "optimal");
    EXPECT_EQ(verdict("4"), "suboptimal");
    EXPECT_EQ(saco("scen " + scen("3") + " --check-optimal --quiet").code, 0);
    // One decimal: 2.8 (0.028 away) is it, 2.9 (0.072 away, under a whole unit) is not.
    EXPECT_EQ(verdict("2.8"), "optimal");
    EXPECT_EQ(verdict("2.9"), "suboptimal");
    EXPECT_EQ(verdict("2.7"), "suboptimal");
    // The decimals are counted as written: 3.0 is half a tenth wide, so 2.83 is not 3.0.
    EXPECT_EQ(verdict("3.0"), "suboptimal");
}

TEST_F(Scen, AnEightDecimalOptimum) {
    // 2 sqrt(2) = 2.8284271247...: the MAPF files' 2.82842712 is it.
    EXPECT_EQ(verdict("2.82842712"), "optimal");
    EXPECT_EQ(verdict("2.82842713"), "optimal");
    EXPECT_EQ(saco("scen " + scen("2.82842712") + " --check-optimal --quiet").code, 0);
    // Another length, or the same one a millionth off, is not.
    EXPECT_EQ(verdict("2.82842612"), "suboptimal");
    EXPECT_EQ(verdict("2.41421356"), "suboptimal");
    EXPECT_EQ(verdict("2.00000000"), "suboptimal");
    expect_one_error_line(saco("scen " + scen("2.00000000") + " --check-optimal --quiet"),
                          "1 of 1 problems not solved optimally");
}

TEST(ScenTolerance, HalfAUnitOfTheLastPrintedDigitPlusAFloatRounding) {
    using experiment::matches_stated_optimum;
    using experiment::stated_optimum_tolerance;
    EXPECT_DOUBLE_EQ(stated_optimum_tolerance(stated(2, 0)), 0.5 + std::ldexp(2.0, -24));
    EXPECT_DOUBLE_EQ(stated_optimum_tolerance(stated(0, 0)), 0.5 + std::ldexp(1.0, -24));
    EXPECT_NEAR(stated_optimum_tolerance(stated(2.82842712, 8)), 5e-9 + 1.686e-7, 1e-10);
    EXPECT_TRUE(matches_stated_optimum(2.5, stated(2, 0)));
    EXPECT_TRUE(matches_stated_optimum(1.5, stated(2, 0)));
    EXPECT_FALSE(matches_stated_optimum(2.5 + 1e-6, stated(2, 0)));
    EXPECT_FALSE(matches_stated_optimum(2.0 * std::sqrt(2.0), stated(2, 0)));
    EXPECT_TRUE(matches_stated_optimum(2.0 * std::sqrt(2.0), stated(2.82842712, 8)));
    EXPECT_FALSE(matches_stated_optimum(2.0 * std::sqrt(2.0), stated(2.8284266, 8)));
    // MovingAI's 2011 files summed in float: 286.764 for 286.76450199 (0.502 units above).
    const double exact = 151 + 96 * std::sqrt(2.0);  // 286.76450198781714
    ASSERT_NEAR(exact, 286.76450198781714, 1e-9);
    EXPECT_TRUE(matches_stated_optimum(exact, stated(286.764, 3)));
    EXPECT_FALSE(matches_stated_optimum(exact, stated(286.763, 3)));
}

// A* meets the bundled files' optima under the half-unit rule, 8 decimals (MAPF) and 0 to 5
// decimals (MovingAI 2011, summed in float: arena2 has 6 problems whose printed optimum sits
// just over half a unit under the exact length) alike.
TEST_F(Scen, BundledScenariosAreSolvedOptimally) {
    for (const char* f :
         {"movingai/maze-32-32-2-even-1.scen", "movingai/room-32-32-4-random-1.scen",
          "movingai/arena2.map.scen", "movingai/den312d.map.scen"}) {
        const CliRun r = saco("scen " + test::map_path(f) + " --check-optimal --quiet");
        EXPECT_EQ(r.code, 0) << f << ": " << r.err << r.out;
        EXPECT_NE(r.out.find("suboptimal 0\tfailed 0"), std::string::npos) << f << ": " << r.out;
    }
}

// --- maps one at a time
// ---------------------------------------------------------------------------

TEST_F(Scen, ProblemsRunMapByMap) {
    open_map("a.map");
    file("b.map", "type octile\nheight 2\nwidth 4\nmap\n....\n....\n");
    const std::string s = file("two.scen",
                               "version 1\n"
                               "0\ta.map\t3\t3\t0\t0\t2\t2\t2.82842712\n"
                               "0\tb.map\t4\t2\t0\t0\t3\t0\t3\n"
                               "1\ta.map\t3\t3\t0\t0\t2\t0\t2\n"
                               "1\tb.map\t4\t2\t0\t0\t3\t1\t3.41421356\n");
    const CliRun r = saco("scen " + s + " --check-optimal");
    ASSERT_EQ(r.code, 0) << r.err;
    std::vector<std::string> indices;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        indices.push_back(line.substr(0, line.find('\t')));
        if (line.rfind("summary", 0) != 0) {
            EXPECT_TRUE(line.ends_with("\toptimal")) << line;
        }
    }
    // a.map's problems (1 and 3), then b.map's (2 and 4); each keeps its place in the file.
    EXPECT_EQ(indices, (std::vector<std::string>{"1", "3", "2", "4", "summary"})) << r.out;
    EXPECT_NE(r.out.find("problems 4\toptimal 4\tsuboptimal 0"), std::string::npos) << r.out;
    // --bucket and --limit select before the grouping.
    const CliRun b = saco("scen " + s + " --bucket 1 --limit 1 --quiet");
    EXPECT_NE(b.out.find("problems 1\toptimal 1"), std::string::npos) << b.out;
    // A map of another size than the problem says is still refused, naming the line.
    file("b.map", "type octile\nheight 2\nwidth 5\nmap\n.....\n.....\n");
    expect_one_error_line(saco("scen " + s), "two.scen:3: problem names a 4x2 map");
}

// --- numeric options
// ------------------------------------------------------------------------------

TEST_F(Scen, NumericOptionsAreValidated) {
    const std::string s = scen("2.82842712");
    struct Case {
        const char* args;
        const char* fragment;
    };
    const Case cases[] = {
        {"--bucket -7", "--bucket: '-7' must be >= 0"},
        {"--bucket 1.5", "--bucket: '1.5' is not a whole number"},
        {"--bucket x", "--bucket: 'x' is not a whole number"},
        {"--bucket 99999999999999999999", "'99999999999999999999' is out of range"},
        {"--limit -1", "--limit: '-1' must be >= 0"},
        {"--limit 2.5", "--limit: '2.5' is not a whole number"},
        {"--max-cells 0", "--max-cells: '0' must be >= 1"},
        {"--max-cells 1e", "--max-cells: '1e' is not a whole number"},
        {"--threads 0", "--threads"},
        {"--time-budget -1", "--time-budget"},
        {"--time-budget nan", "--time-budget"},
        {"--max-memory 0", "--max-memory"},
        {"--max-work -5", "--max-work"},
        {"--seed -1", "--seed"},
        {"--connectivity 6", "--connectivity"},
        {"--max-turn 200", "--max-turn"},
        {"--max-length -1", "--max-length"},
        {"--param alpha=-1 --planner aco", "alpha"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.args);
        expect_one_error_line(saco("scen " + s + " " + c.args), c.fragment);
    }
    // Bucket 0 is a bucket; limit 0 is all.
    EXPECT_NE(saco("scen " + s + " --bucket 0 --limit 0 --quiet").out.find("problems 1\t"),
              std::string::npos);
    EXPECT_NE(saco("scen " + s + " --bucket 3 --quiet").out.find("problems 0\t"),
              std::string::npos);
}

}  // namespace
}  // namespace saco

// --- warm maps
// ---------------------------------------------------------------------------------------

namespace saco {
namespace {

TEST_F(Scen, JpsPrecomputesItsJumpTableOnceAndReportsItApart) {
    const std::string s = scen("3");
    const CliRun warm = saco("scen " + s + " --planner jps --quiet --check-optimal");
    ASSERT_EQ(warm.code, 0) << warm.err;
    // 5x5 padded cells x 8 directions x 2 bytes = 400 bytes: 0.00 MiB.
    EXPECT_NE(warm.out.find("\tprecompute "), std::string::npos) << warm.out;
    EXPECT_NE(warm.out.find(" ms 0.00 MiB\n"), std::string::npos) << warm.out;
    const CliRun cold = saco("scen " + s + " --planner jps --quiet --cold --check-optimal");
    ASSERT_EQ(cold.code, 0) << cold.err;
    EXPECT_EQ(cold.out.find("precompute"), std::string::npos) << cold.out;
    // A planner without per-map tables prints none.
    EXPECT_EQ(saco("scen " + s + " --quiet").out.find("precompute"), std::string::npos);
}

// A warm jps query takes microseconds: the times are printed to the nanosecond, or a mean of
// 2.1 us would read as anything from 2.05 to 2.15 and a ratio of two means be 5% off.
TEST_F(Scen, TimesArePrintedToTheNanosecond) {
    const CliRun r = saco("scen " + scen("2.83") + " --planner jps");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::regex problem(R"(\tsolved\t\d+\.\d{6} ms\toptimal\n)");
    const std::regex summary(R"(\tmean \d+\.\d{6} ms\tmedian \d+\.\d{6} ms)");
    EXPECT_TRUE(std::regex_search(r.out, problem)) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, summary)) << r.out;
}

}  // namespace
}  // namespace saco
