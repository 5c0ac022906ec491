// The declared tuning set and the evaluation set never meet: no map of the evaluation preset was
// looked at by tuning, and no run seed either (bench/tuning/tuning_set.json).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

namespace {

nlohmann::json read_json(const std::string& relative) {
    std::ifstream in(std::string(SACO_SOURCE_DIR) + "/" + relative);
    EXPECT_TRUE(in.good()) << relative;
    return nlohmann::json::parse(in);
}

std::string stem(const std::string& file) {
    std::string name = std::filesystem::path(file.substr(0, file.find(' '))).filename().string();
    return name.substr(0, name.find('.'));
}

TEST(TuningSet, EvaluationMapsAndSeedsWereNeverTuned) {
    const auto tuning = read_json("bench/tuning/tuning_set.json");
    const auto eval = read_json("bench/experiments/evaluation_set.json");
    std::set<std::string> tuned;
    for (const auto& m : tuning.at("maps")) tuned.insert(stem(m.at("file").get<std::string>()));
    ASSERT_GE(tuned.size(), 10u);
    for (const auto& m : eval.at("maps")) {
        const std::string s = stem(m.at("file").get<std::string>());
        EXPECT_EQ(tuned.count(s), 0u) << s << " is in the tuning set";
    }
    // Seeds used by tuning and by earlier evaluations: 1-20, 101-103.
    const long base = eval.at("seeds").at("base").get<long>();
    const long count = eval.at("seeds").at("count").get<long>();
    for (long s = base; s < base + count; ++s) {
        EXPECT_FALSE(s <= 20 || (s >= 101 && s <= 103)) << "seed " << s << " was used by tuning";
    }
}

}  // namespace
