// `saco generate random|dam`: the files it writes are the library's (and read back as maps saco
// plans on), its errors are one line with exit code 1, and a failed run leaves no file.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "saco/generate/fair_maps.hpp"
#include "support/cli_support.hpp"

namespace saco {
namespace {

class Generate : public test::CliTest {};

void expect_one_error_line(const test::CliRun& r, const std::string& fragment) {
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
}

TEST_F(Generate, RandomWritesTheLibrarysMapInEitherFormatAndSaysWhatItWrote) {
    const auto r = saco("generate random --width 30 --height 30 --density 0.25 --seed 7 --out " +
                        path("m.txt"));
    ASSERT_EQ(r.code, 0) << r.err;
    const GeneratedGrid g = generate_random_grid({30, 30, 0.25, 7});
    EXPECT_EQ(test::slurp(path("m.txt")), g.text);
    EXPECT_NE(r.out.find("225 cells blocked, attempt " + std::to_string(g.attempt)),
              std::string::npos)
        << r.out;
    ASSERT_EQ(saco("generate random --width 30 --height 30 --density 0.25 --seed 7 --out " +
                   path("m.map"))
                  .code,
              0);
    EXPECT_EQ(test::slurp(path("m.map")), g.movingai);
    const auto to_stdout =
        saco("generate random --width 30 --height 30 --density 0.25 --seed 7 --out -");
    EXPECT_EQ(to_stdout.out, g.text);
    // The file is a map saco plans on, corner to corner.
    const auto plan = saco("plan " + path("m.map") + " --planner astar");
    EXPECT_EQ(plan.code, 0) << plan.err;
}

TEST_F(Generate, DamWritesASceneWhoseStartAndGoalSacoPlansBetween) {
    const auto r =
        saco("generate dam --scale 60x40 --cell-size 1 --seed 3 --out " + path("d.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    DamSpec spec;
    spec.width_m = 60;
    spec.height_m = 40;
    spec.seed = 3;
    const GeneratedScene g = generate_dam_scene(spec);
    EXPECT_EQ(test::slurp(path("d.json")), g.json);
    const std::string start = std::to_string(g.start.x) + "," + std::to_string(g.start.y);
    const std::string goal = std::to_string(g.goal.x) + "," + std::to_string(g.goal.y);
    EXPECT_NE(r.out.find("start (" + start + "), goal (" + goal + ")"), std::string::npos) << r.out;
    const auto plan =
        saco("plan " + path("d.json") + " --planner astar --start " + start + " --goal " + goal);
    EXPECT_EQ(plan.code, 0) << plan.err;
}

TEST_F(Generate, ErrorsAreOneLineAndLeaveNoFile) {
    expect_one_error_line(saco("generate random --density 1 --out " + path("x.txt")),
                          "--density must be in [0, 1)");
    expect_one_error_line(
        saco("generate random --width 20 --height 20 --density 0.8 --out " + path("x.txt")),
        "the density is too high");
    expect_one_error_line(saco("generate dam --scale 60by40 --out " + path("x.json")),
                          "--scale must be WIDTHxHEIGHT");
    expect_one_error_line(saco("generate dam --scale 5x40 --out " + path("x.json")),
                          "10 to 1000 m a side");
    expect_one_error_line(saco("generate dam --gates 2 --piers 9 --out " + path("x.json")),
                          "--piers must be in 0..3");
    expect_one_error_line(saco("generate random --out " + path("no/such/dir/x.txt")), "x.txt");
    expect_one_error_line(saco("generate random"), "--out");
    EXPECT_TRUE(leftovers().empty());
}

}  // namespace
}  // namespace saco
