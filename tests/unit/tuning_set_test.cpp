// The declared tuning set and the evaluation presets never meet: no map of an evaluation preset
// (bench/experiments/evaluation_set.json and every fair_*.json but a tuning one) has the bytes of
// a map tuning looked at (bench/tuning/tuning_set.json, and the fair family's tuning instances,
// data/maps/fair/manifest.json), whatever its name; and no run seed of an evaluation preset is
// one that tuning used. Everything is read from the files: no map name or seed is written here.

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/test_support.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kSource = SACO_SOURCE_DIR;

std::string read_bytes(const fs::path& path) { return saco::test::read_bytes(path.string()); }

nlohmann::json read_json(const fs::path& path) { return nlohmann::json::parse(read_bytes(path)); }

/// FNV-1a of a file's bytes: maps are compared by content, so a renamed copy is the same map.
std::uint64_t content_hash(const fs::path& path) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const char c : read_bytes(path)) {
        h ^= static_cast<unsigned char>(c);
        h *= 0x100000001b3ULL;
    }
    return h;
}

/// Every seed of the ranges ("1-20", "101-103", "7") in a text.
std::set<long> seeds_in_text(const std::string& text) {
    std::set<long> out;
    static const std::regex range(R"((\d+)(?:\s*-\s*(\d+))?)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), range);
         it != std::sregex_iterator(); ++it) {
        const long lo = std::stol((*it)[1]);
        const long hi = (*it)[2].matched ? std::stol((*it)[2]) : lo;
        for (long s = lo; s <= hi && s - lo < 100000; ++s) out.insert(s);
    }
    return out;
}

/// A bench request's run seeds, as the request parser reads "seeds" (saco/experiment/request.hpp).
std::set<long> preset_seeds(const nlohmann::json& request) {
    std::set<long> out;
    const auto& s = request.at("seeds");
    if (s.is_array()) {
        for (const auto& v : s) out.insert(v.get<long>());
    } else if (s.is_object()) {
        const long base = s.value("base", 1L), count = s.at("count").get<long>();
        for (long k = 0; k < count; ++k) out.insert(base + k);
    } else {
        for (long k = 1; k <= s.get<long>(); ++k) out.insert(k);
    }
    return out;
}

struct Tuned {
    std::map<std::uint64_t, std::string> maps;  // content hash -> the file tuning used
    std::set<long> seeds;
};

Tuned tuned() {
    Tuned t;
    const auto tuning = read_json(kSource / "bench/tuning/tuning_set.json");
    for (const auto& m : tuning.at("maps")) {
        std::string file = m.at("file").get<std::string>();
        file = file.substr(0, file.find(' '));  // "x.yaml (not bundled)"
        if (fs::is_regular_file(kSource / file)) t.maps.emplace(content_hash(kSource / file), file);
        const auto seeds = seeds_in_text(m.at("seeds").get<std::string>());
        t.seeds.insert(seeds.begin(), seeds.end());
    }
    // "seeds_used" names the seeds of earlier rounds too (with map counts in its words: only
    // the ranges it gives are seeds, so take the numbers before each '(').
    std::string used = tuning.at("seeds_used").get<std::string>();
    for (std::string::size_type open; (open = used.find('(')) != std::string::npos;) {
        const auto close = used.find(')', open);
        used.erase(open, close == std::string::npos ? std::string::npos : close - open + 1);
    }
    const auto earlier = seeds_in_text(used);
    t.seeds.insert(earlier.begin(), earlier.end());
    // The fair family's tuning instances: tuning may look at them, evaluation must not.
    const fs::path fair = kSource / "data/maps/fair";
    const nlohmann::json manifest = read_json(fair / "manifest.json");  // outlives the loop
    for (const auto& e : manifest.at("instances")) {
        if (e.at("set") != "tuning") continue;
        const std::string file = e.at("file").get<std::string>();
        t.maps.emplace(content_hash(fair / file), "data/maps/fair/" + file);
    }
    return t;
}

/// The evaluation presets: evaluation_set.json and every fair_*.json but a tuning one.
std::vector<fs::path> evaluation_presets() {
    std::vector<fs::path> out{kSource / "bench/experiments/evaluation_set.json"};
    for (const auto& entry : fs::directory_iterator(kSource / "bench/experiments")) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("fair_", 0) == 0 && entry.path().extension() == ".json" &&
            name.find("tuning") == std::string::npos)
            out.push_back(entry.path());
    }
    std::sort(out.begin() + 1, out.end());
    return out;
}

TEST(TuningSet, EvaluationMapsAndSeedsWereNeverTuned) {
    const Tuned t = tuned();
    ASSERT_GE(t.maps.size(), 10u);
    ASSERT_FALSE(t.seeds.empty());
    const auto presets = evaluation_presets();
    ASSERT_GE(presets.size(), 3u) << "the fair presets are missing";
    std::size_t maps = 0;
    for (const fs::path& preset : presets) {
        SCOPED_TRACE(preset.filename().string());
        const auto request = read_json(preset);
        for (const auto& m : request.at("maps")) {
            const fs::path file = preset.parent_path() / m.at("file").get<std::string>();
            ASSERT_TRUE(fs::exists(file)) << file;
            ++maps;
            const auto hit = t.maps.find(content_hash(file));
            EXPECT_TRUE(hit == t.maps.end())
                << m.at("file") << " has the bytes of " << hit->second << ", which tuning used";
        }
        for (const long s : preset_seeds(request))
            EXPECT_EQ(t.seeds.count(s), 0u) << "run seed " << s << " was used by tuning";
    }
    EXPECT_GE(maps, 6u + 45u * 2u);
}

}  // namespace
