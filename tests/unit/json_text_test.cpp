// JsonTextWriter and PlanDocument::text write exactly what nlohmann's dump writes: random
// values and rows, odd doubles, odd keys, every indent, and the plan documents of every planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "saco/io/json.hpp"
#include "saco/io/json_text.hpp"
#include "saco/setup/plan_request.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

using nlohmann::json;

constexpr int kIndents[] = {-1, 0, 1, 2, 4};

/// Doubles whose text is easy to get wrong: shortest forms, exponents, signed zero, integers
/// held as doubles, subnormals, the extremes, and non-finite ones (null).
std::vector<double> odd_doubles() {
    const double inf = std::numeric_limits<double>::infinity();
    return {0.0,
            -0.0,
            0.1,
            -0.1,
            0.3,
            1.0 / 3.0,
            1e-7,
            -1e-7,
            1e-5,
            1e15,
            1e16,
            1e17,
            1e20,
            1e21,
            1e22,
            -1e21,
            123456789012345678.0,
            1.0,
            -1.0,
            2.0,
            42.0,
            -1130.0,
            0.05,
            0.025,
            12.35,
            -3.0e-300,
            5e-324,
            std::numeric_limits<double>::min(),
            std::numeric_limits<double>::max(),
            std::numeric_limits<double>::lowest(),
            std::numeric_limits<double>::epsilon(),
            std::nan(""),
            inf,
            -inf};
}

double random_double(std::mt19937_64& rng) {
    static const std::vector<double> odd = odd_doubles();
    switch (rng() % 5) {
        case 0:
            return odd[rng() % odd.size()];
        case 1:  // any bit pattern (NaNs included)
            return std::bit_cast<double>(rng());
        case 2:  // a coordinate in metres, negative too
            return (static_cast<double>(rng() % 200000) - 100000.0) * 0.05 - 12.5;
        case 3:  // a whole number
            return static_cast<double>(static_cast<std::int64_t>(rng() % 2001) - 1000);
        default:
            return std::uniform_real_distribution<double>(-1e6, 1e6)(rng);
    }
}

std::int32_t random_int(std::mt19937_64& rng) {
    switch (rng() % 4) {
        case 0:
            return std::numeric_limits<std::int32_t>::min();
        case 1:
            return std::numeric_limits<std::int32_t>::max();
        default:
            return static_cast<std::int32_t>(static_cast<std::int64_t>(rng() % 40001) - 20000);
    }
}

/// Keys a writer must escape as nlohmann does: quotes, backslashes, control characters,
/// UTF-8, invalid UTF-8 (replaced), DEL, empty.
std::vector<std::string> odd_keys() {
    return {"",
            "a",
            "path",
            "path_map",
            "quote\"d",
            "back\\slash",
            "tab\t",
            "nl\n",
            std::string("\x01\x1f", 2),
            "\x7f",
            "caf\xc3\xa9",
            "\xff\xfe",
            "\xe2\x82",
            "\xf0\x9f\x98\x80",
            "pat",
            "z"};
}

/// The same random value built as a tree and written by a JsonTextWriter.
void random_value(std::mt19937_64& rng, int depth, json& tree, JsonTextWriter& w) {
    static const std::vector<std::string> keys = odd_keys();
    const auto kind = rng() % (depth >= 4 ? 5 : 9);
    switch (kind) {
        case 0: {
            const double v = random_double(rng);
            tree = v;
            w.value(v);
            break;
        }
        case 1: {
            const std::int32_t v = random_int(rng);
            tree = v;
            w.value(v);
            break;
        }
        case 2: {
            const auto v = static_cast<std::uint64_t>(rng());
            tree = v;
            w.value(v);
            break;
        }
        case 3:
            tree = nullptr;
            w.null();
            break;
        case 4: {
            // A tree value written whole: a string, escaped by nlohmann's serializer.
            const json v = keys[rng() % keys.size()];
            tree = v;
            w.value(v);
            break;
        }
        case 5:
        case 6: {
            // Rows as a path's: doubles or cells.
            tree = json::array();
            w.begin_array();
            const auto rows = rng() % 6;
            const auto cols = 1 + rng() % JsonTextWriter::kMaxRow;
            const bool ints = rng() % 2 == 0;
            for (std::size_t r = 0; r < rows; ++r) {
                json row = json::array();
                if (ints) {
                    std::int32_t v[JsonTextWriter::kMaxRow];
                    for (std::size_t c = 0; c < cols; ++c) row.push_back(v[c] = random_int(rng));
                    w.row(v, cols);
                } else {
                    double v[JsonTextWriter::kMaxRow];
                    for (std::size_t c = 0; c < cols; ++c) {
                        // Repeats, as a path's coordinates repeat: the remembered texts.
                        v[c] = rng() % 3 == 0 ? 0.5 * static_cast<double>(rng() % 4)
                                              : random_double(rng);
                        row.push_back(v[c]);
                    }
                    w.row(v, cols);
                }
                tree.push_back(std::move(row));
            }
            w.end_array();
            break;
        }
        case 7: {
            tree = json::array();
            w.begin_array();
            const auto n = rng() % 4;
            for (std::size_t i = 0; i < n; ++i) {
                json item;
                random_value(rng, depth + 1, item, w);
                tree.push_back(std::move(item));
            }
            w.end_array();
            break;
        }
        default: {
            // Keys in order (as a json object holds them), each once.
            std::vector<std::string> chosen;
            for (const auto& k : keys)
                if (rng() % 4 == 0) chosen.push_back(k);
            std::sort(chosen.begin(), chosen.end());
            tree = json::object();
            w.begin_object();
            for (const auto& k : chosen) {
                w.key(k);
                random_value(rng, depth + 1, tree[k], w);
            }
            w.end_object();
            break;
        }
    }
}

TEST(JsonTextWriter, RandomValuesAsNlohmannDumpsThem) {
    std::mt19937_64 rng(26);
    for (int i = 0; i < 3000; ++i) {
        const int indent = kIndents[i % std::size(kIndents)];
        std::string text;
        JsonTextWriter w(text, indent);
        json tree;
        random_value(rng, 0, tree, w);
        ASSERT_EQ(text, dump_json(tree, indent)) << "case " << i << " indent " << indent;
    }
}

TEST(JsonTextWriter, EveryOddDoubleAlone) {
    for (const int indent : kIndents) {
        for (const double v : odd_doubles()) {
            std::string text;
            JsonTextWriter w(text, indent);
            w.value(v);
            EXPECT_EQ(text, dump_json(json(v), indent)) << v;
            // And in a row, twice (the second copied from what the first wrote).
            std::string rows;
            JsonTextWriter r(rows, indent);
            const double row[2] = {v, v};
            r.begin_array();
            r.row(row, 2);
            r.row(row, 2);
            r.end_array();
            EXPECT_EQ(rows, dump_json(json::array({{v, v}, {v, v}}), indent)) << v;
        }
    }
    // Formatting by nlohmann's rules, not the C library's.
    std::string text;
    JsonTextWriter w(text, -1);
    w.begin_array();
    for (const double v : {1.0, -0.0, 1e21, 1e-7, 0.1, std::nan("")}) w.value(v);
    w.end_array();
    EXPECT_EQ(text, "[1.0,-0.0,1e+21,1e-07,0.1,null]");
}

TEST(JsonTextWriter, EmptyArraysAndObjectsAtAnyDepth) {
    for (const int indent : kIndents) {
        std::string text;
        JsonTextWriter w(text, indent, 0);
        w.begin_object();
        w.key("a");
        w.begin_array();
        w.end_array();
        w.key("b");
        w.begin_object();
        w.end_object();
        w.key("c");
        w.begin_array();
        w.begin_array();
        w.end_array();
        w.end_array();
        w.end_object();
        const json tree = {{"a", json::array()}, {"b", json::object()}, {"c", {json::array()}}};
        EXPECT_EQ(text, dump_json(tree, indent));
    }
}

/// A plan document of random contents, its head with keys around the large ones'.
PlanDocument random_document(std::mt19937_64& rng) {
    PlanDocument d;
    d.head = {{"schema_version", 1},
              {"planner", "jps"},
              {"map", {{"file", "caf\xc3\xa9 \"x\"\\\xff.yaml"}, {"width", 10}}},
              {"warnings", {"w\n1", "\xe2\x82"}},
              {"stats", {{"runtime_ms", random_double(rng)}}}};
    for (const char* k : {"", "a", "pat", "path_", "path_maps", "status", "trace0", "waypoint",
                          "waypoints_", "waypoints_mapz", "z", "\xc3\xa9", "PATH"}) {
        if (rng() % 2 == 0) d.head[k] = random_double(rng);
    }
    const auto n = rng() % 40;
    for (std::size_t i = 0; i < n; ++i) {
        d.path.push_back({random_int(rng), random_int(rng)});
        d.path_map.push_back({random_double(rng), random_double(rng)});
    }
    d.has_waypoints = rng() % 2 == 0;
    if (d.has_waypoints) {
        const auto m = rng() % 10;
        for (std::size_t i = 0; i < m; ++i) d.waypoints.push_back({random_double(rng), -1.5});
    }
    d.has_waypoints_map = rng() % 2 == 0;
    if (d.has_waypoints_map) {
        const auto m = rng() % 10;
        for (std::size_t i = 0; i < m; ++i)
            d.waypoints_map.push_back({random_double(rng), random_double(rng), random_double(rng)});
    }
    const auto t = rng() % 5;
    for (std::size_t i = 0; i < t; ++i) {
        TracePoint p;
        p.iteration = rng();
        p.best_fitness = random_double(rng);
        p.mean_fitness = random_double(rng);
        p.best_so_far_fitness = random_double(rng);
        if (rng() % 2 == 0) p.best_length = random_double(rng);
        p.successful_ants = static_cast<std::uint32_t>(rng());
        d.trace.push_back(p);
    }
    return d;
}

TEST(PlanDocumentText, RandomDocumentsAsTheirTreeDumps) {
    std::mt19937_64 rng(2026);
    for (int i = 0; i < 1500; ++i) {
        const PlanDocument d = random_document(rng);
        const int indent = kIndents[i % std::size(kIndents)];
        ASSERT_EQ(d.text(indent), dump_json(d.tree(), indent)) << "case " << i;
    }
}

/// The document of a request run as `saco plan` runs it, checked against its tree's dump.
json expect_same_text(const PlanRequest& request, const std::string& what) {
    const PlanSetup setup = check_plan_request(request);
    auto planner = setup.make_planner();
    const PlanningMap map = prepare_plan_map(setup, *planner, nullptr);
    const PlanOutcome outcome = run_plan_request(setup, map, *planner, nullptr);
    const PlanDocument parts = plan_document_parts(outcome, map);
    const json tree = plan_document(outcome, map);
    EXPECT_EQ(parts.tree(), tree) << what;
    for (const int indent : kIndents)
        EXPECT_EQ(parts.text(indent), dump_json(tree, indent)) << what << " indent " << indent;
    return tree;
}

TEST(PlanDocumentText, EveryPlannerOnBundledMaps) {
    const std::string maps = SACO_MAPS_DIR;
    const std::vector<std::string> planners = {"dijkstra",
                                               "astar",
                                               "astar-manhattan",
                                               "astar-euclidean",
                                               "astar-chebyshev",
                                               "jps",
                                               "turn-astar",
                                               "aco",
                                               "iaco",
                                               "saco",
                                               "saco-paper"};
    for (const std::string& planner : planners) {
        for (const std::string smooth : {"none", "prune", "curve"}) {
            PlanRequest r;
            r.map = maps + "/paper/paper20_recon.txt";
            r.planner = planner;
            r.smooth = smooth;
            r.params = {};
            if (planner == "aco" || planner == "iaco" || planner == "saco" ||
                planner == "saco-paper")
                r.params = {{"ants", "8"}, {"iterations", "12"}};
            expect_same_text(r, planner + " smooth " + smooth);
            r.waypoint_spacing = 0.37;
            expect_same_text(r, planner + " spaced, smooth " + smooth);
        }
    }
}

TEST(PlanDocumentText, RosMapsCostsFailuresAndTraces) {
    const std::string maps = SACO_MAPS_DIR;
    {
        // A map frame with a negative origin, a cost layer, and the map's own file name.
        PlanRequest r;
        r.map = maps + "/ros/tb3_sandbox.yaml";
        r.planner = "astar";
        r.frame = "map";
        r.start = EndpointInput::cell(-2.0, -0.5);
        r.goal = EndpointInput::cell(1.5, 0.5);
        r.inflation_radius = 0.3;
        r.cost_scaling_factor = 3.0;
        r.cost_travel_multiplier = 1.0;
        const json doc = expect_same_text(r, "tb3 with costs");
        EXPECT_EQ(doc["costs"]["source"], "inflation");
        EXPECT_LT(doc["path_map"][0][0].get<double>(), 0.0);
    }
    {
        // A cost image, and the 1.4 M-cell office's long path.
        PlanRequest r;
        r.map = maps + "/synthetic/office.yaml";
        r.costmap = maps + "/synthetic/office_navfn_costs.png";
        r.cost_travel_multiplier = 0.5;
        r.planner = "astar";
        r.start = EndpointInput::cell(10, 10);
        r.goal = EndpointInput::cell(1120, 1200);
        EXPECT_EQ(expect_same_text(r, "office with a cost image")["costs"]["source"], "costmap");
        r.costmap.reset();
        r.cost_travel_multiplier = 0.0;
        r.planner = "jps";
        r.waypoint_spacing = 0.1;
        expect_same_text(r, "office spaced");
    }
    {
        PlanRequest r;
        r.map = maps + "/ros/depot.yaml";
        r.planner = "jps";
        r.frame = "map";
        r.start = EndpointInput::cell(2.0, 2.0);
        r.goal = EndpointInput::cell(27.0, 12.0);
        r.smooth = "curve";
        expect_same_text(r, "depot");
    }
    {
        // No path (a start walled in), from a file whose name needs escaping.
        const std::string file = ::testing::TempDir() + "caf\xc3\xa9 \"walled\"\\\x01.txt";
        {
            std::ofstream out(file);
            out << "0 1 0 0\n1 1 0 0\n0 0 0 0\n";
        }
        for (const std::string planner : {"astar", "jps", "saco"}) {
            PlanRequest r;
            r.map = file;
            r.planner = planner;
            const json doc = expect_same_text(r, "walled " + planner);
            EXPECT_EQ(doc["status"], "no_path") << planner;
            EXPECT_TRUE(doc["path"].empty()) << planner;
            EXPECT_NE(doc["map"]["file"].get<std::string>().find("walled"), std::string::npos);
        }
        std::remove(file.c_str());
    }
    {
        // A colony's trace, with its iterations.
        PlanRequest r;
        r.map = maps + "/paper/paper20_recon.txt";
        r.planner = "saco";
        r.params = {{"ants", "10"}, {"iterations", "30"}};
        r.trace = PlanTraceOptions{};
        const json doc = expect_same_text(r, "saco traced");
        EXPECT_EQ(doc["trace"].size(), 30U);
        EXPECT_FALSE(doc["iterations"].is_null());
    }
}

}  // namespace
}  // namespace saco
