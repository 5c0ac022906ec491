// Numbers saco reads and writes are the same under a host's decimal-comma C locale (a program
// that calls setlocale(LC_ALL, "de_DE.UTF-8"), or Python after locale.setlocale): the bench
// summaries, the path files, parameter texts, map yaml decimals and messages. Each test runs
// its path under "C" and under the comma locale and compares.

#include <gtest/gtest.h>
#include <unistd.h>

#include <clocale>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "saco/core/format.hpp"
#include "saco/core/frame.hpp"
#include "saco/experiment/summary.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/path_export.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

/// The first installed locale whose decimal point is a comma; empty when there is none.
std::string comma_locale() {
    for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "fr_FR.utf8",
                             "nl_NL.UTF-8", "it_IT.UTF-8", "es_ES.UTF-8", "ru_RU.UTF-8"}) {
        if (std::setlocale(LC_ALL, name) == nullptr) continue;
        const bool comma = std::string(std::localeconv()->decimal_point) == ",";
        std::setlocale(LC_ALL, "C");
        if (comma) return name;
    }
    return {};
}

class CommaLocale : public ::testing::Test {
  protected:
    void SetUp() override {
        name_ = comma_locale();
        if (name_.empty())
            GTEST_SKIP() << "no decimal-comma locale is installed (scripts/deps.sh generates "
                            "de_DE.UTF-8 with localedef)";
    }
    void TearDown() override { std::setlocale(LC_ALL, "C"); }

    /// f() under "C", then under the comma locale.
    template <class F>
    std::pair<std::string, std::string> both(F&& f) {
        std::setlocale(LC_ALL, "C");
        std::string c = f();
        std::setlocale(LC_ALL, name_.c_str());
        EXPECT_EQ(std::string(std::localeconv()->decimal_point), ",");  // the locale is in force
        std::string comma = f();
        std::setlocale(LC_ALL, "C");
        return {c, comma};
    }

    std::string name_;
};

std::string formatted(const char* fmt, double a, double b) {
    char buf[200];
    format_c(buf, sizeof buf, fmt, a, b);
    return buf;
}

TEST_F(CommaLocale, FormatWritesADecimalPoint) {
    const auto [c, comma] = both([] {
        char buf[200];
        format_c(buf, sizeof buf, "%.2f|%g|%+8.3e|%-7.1f|%*.*f|%s|%d|%zu|%lld|%5.1f%%|%Lg", 28.63,
                 0.3, -1234.5, 2.25, 9, 3, 3.14159, "a,b", -7, std::size_t{42}, 1LL << 40, 99.5,
                 1.5L);
        return std::string(buf);
    });
    EXPECT_EQ(c, "28.63|0.3|-1.234e+03|2.2    |    3.142|a,b|-7|42|1099511627776| 99.5%|1.5");
    EXPECT_EQ(comma, c);
    // Truncation and the returned length are snprintf's.
    std::setlocale(LC_ALL, name_.c_str());
    char small[5];
    EXPECT_EQ(format_c(small, sizeof small, "%.3f", 12.5), 6);
    EXPECT_EQ(std::string(small), "12.5");
    EXPECT_EQ(formatted("%.1f,%.1f", 1.5, 2.5), "1.5,2.5");  // the separating comma stays
}

TEST_F(CommaLocale, BenchSummariesAreTheSame) {
    const std::string text = R"({"name": "t", "planners": [
            {"planner": "aco", "label": "ACO", "params": {"ants": 4, "iterations": 5,
             "rho": 0.3}},
            {"planner": "astar", "label": "A*"}],
        "maps": [{"file": ")" +
                             test::map_path("classic/classic10.txt") +
                             R"(", "label": "c10", "problems": ["corners"]}],
        "seeds": {"base": 1, "count": 3}, "threads": 1})";
    // One run (its times would differ between two), read and written under each locale.
    const experiment::Request req = experiment::parse_request(text, "");
    const auto records = experiment::run_experiment(req, experiment::expand_runs(req));
    const auto [md_c, md_comma] = both([&] {
        const experiment::Request again = experiment::parse_request(text, "");
        EXPECT_EQ(again.planners[0].params.real("rho"), 0.3);
        const experiment::Summary sum = experiment::summarise(again, records);
        std::ostringstream md, csv;
        experiment::write_summary_markdown(again, sum, md);
        experiment::write_summary_csv(again, sum, csv);
        return md.str() + "\n=====\n" + csv.str();
    });
    EXPECT_EQ(md_comma, md_c);
    // Every CSV row has as many fields as the header.
    const std::string csv = md_comma.substr(md_comma.find("=====\n") + 6);
    std::istringstream lines(csv);
    std::string line;
    std::size_t fields = 0;
    while (std::getline(lines, line)) {
        if (line.empty()) continue;
        std::size_t n = 1;
        bool quoted = false;
        for (char ch : line) {
            if (ch == '"') quoted = !quoted;
            if (ch == ',' && !quoted) ++n;
        }
        if (fields == 0) fields = n;
        EXPECT_EQ(n, fields) << line;
    }
}

TEST_F(CommaLocale, PathFilesAndFrameTextAreTheSame) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("saco_locale_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const MapFrame frame{"map", 0.05, -1.5, 2.25, 0.3};
    const std::vector<MapPose> poses = {{-1.475, 2.275, 0.3}, {0.125, 3.5, -1.25}};
    for (const char* ext : {".csv", ".geojson", ".yaml"}) {
        const std::string file = (dir / (std::string("p") + ext)).string();
        const auto [c, comma] = both([&] {
            write_path_file(file, path_file_format(file), "map", poses, {{"length", 1.5}});
            std::ifstream in(file);
            std::stringstream s;
            s << in.rdbuf();
            return s.str() + world_extent_text(frame, 10, 4);
        });
        EXPECT_EQ(comma, c) << ext;
        EXPECT_NE(c.find("-1.475"), std::string::npos) << c;
    }
    std::filesystem::remove_all(dir);
}

TEST_F(CommaLocale, MapDecimalsAndMessagesReadTheSame) {
    const auto [c, comma] = both([] {
        const LoadedMap m = read_map(test::data_path("ros/trinary.yaml"));
        std::string text =
            std::string(m.resolution == 0.05 && m.origin_x == -1.5 ? "read" : "misread");
        try {
            parse_ros_map_info(
                "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n"
                "free_thresh: 0.7\noccupied_thresh: 0.65\n",
                "t.yaml");
        } catch (const ParseError& e) {
            text += e.what();
        }
        MapFrame f;
        parse_origin("1.5, -2.25, 0.5", f, "--origin");
        return text + (f.origin_y == -2.25 ? "|read" : "|misread");
    });
    EXPECT_EQ(comma, c);
    EXPECT_NE(c.find("free_thresh 0.7 is above occupied_thresh 0.65"), std::string::npos) << c;
}

}  // namespace
}  // namespace saco
