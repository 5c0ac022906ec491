// Messages and documents about files whose names are any bytes: a legal file name that is not
// UTF-8 is read, planned and written about like any other (JSON documents carry U+FFFD for each
// byte that is not UTF-8, messages \xNN), never an error of the JSON library.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli_support.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;
using test::slurp;

const std::string kBadName = "bad\xff\xfe.txt";                   // bytes 0xff 0xfe: not UTF-8
const std::string kReplaced = "bad\xEF\xBF\xBD\xEF\xBF\xBD.txt";  // each as U+FFFD

class Messages : public test::CliTest {
  protected:
    std::string map_named(const std::string& name) const {
        fs::copy_file(test::data_path("cli_bad/ok3x3.txt"), dir_ / name);
        return (dir_ / name).string();
    }
    static bool valid_utf8(const std::string& s) {
        try {
            (void)nlohmann::json(s).dump();
            return true;
        } catch (const nlohmann::json::exception&) {
            return false;
        }
    }
};

TEST_F(Messages, PlanWritesJsonAboutANonUtf8FileName) {
    const std::string map = map_named(kBadName);
    const auto r = saco("plan '" + map + "' --planner astar --json '" + path("r.json") +
                        "' --path-out '" + path("p.geojson") + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto doc = nlohmann::json::parse(slurp(path("r.json")));
    const std::string file = doc.at("map").at("file").get<std::string>();
    EXPECT_NE(file.find(kReplaced), std::string::npos) << file;
    EXPECT_FALSE(nlohmann::json::parse(slurp(path("p.geojson")), nullptr, false).is_discarded());
    // On standard output too.
    const auto s = saco("plan '" + map + "' --planner astar --json -");
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out).at("map").at("file"), file);
}

TEST_F(Messages, ErrorsNameANonUtf8FileEscaped) {
    const auto r = saco("plan '" + path("nofile\xff.txt") + "' --planner astar");
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(r.err.rfind("error: cannot open '", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("nofile\\xff.txt'"), std::string::npos) << r.err;
    EXPECT_TRUE(valid_utf8(r.err)) << r.err;
    // A problem in the file names the file, escaped (a scen whose map does not match).
    const auto s = saco("scen '" + test::map_path("movingai/arena.map.scen") + "' --map '" +
                        map_named(kBadName) + "'");
    EXPECT_EQ(s.code, 1);
    EXPECT_NE(s.err.find("bad\\xff\\xfe.txt' is 3x3"), std::string::npos) << s.err;
    EXPECT_TRUE(valid_utf8(s.err)) << s.err;
}

TEST_F(Messages, BenchInAndIntoNonUtf8Folders) {
    const fs::path in = dir_ / "rq\xff";
    fs::create_directories(in);
    fs::copy_file(test::data_path("cli_bad/ok3x3.txt"), in / "m.txt");
    file("rq\xff/req.json", R"({"planners": ["astar"], "maps": [{"file": "m.txt"}]})");
    const auto r =
        saco("bench '" + (in / "req.json").string() + "' --out '" + path("out\xfe") + "' --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* name : {"header.json", "summary.json"}) {
        const auto doc = nlohmann::json::parse(slurp(dir_ / "out\xfe" / name));
        EXPECT_TRUE(doc.is_object()) << name;
    }
    EXPECT_NE(slurp(dir_ / "out\xfe" / "header.json").find("rq\xEF\xBF\xBD"), std::string::npos);
}

}  // namespace
}  // namespace saco
