// `saco bench` request files (parse_request): only saco errors, and an accepted request is
// whole: planners, maps, problems and seeds non-empty, labels, problem ids and seeds unique,
// every endpoint free on its (inflated) map, and expand_runs gives planners x problems x seeds
// runs in canonical order.
//
// The request's map and scenario files are not opened: the loaders are replaced by stubs that
// serve the bundled maps, scenes and scenarios by file name (read once, at start-up, from the
// source tree; nothing is ever written), so a fuzzed path such as /dev/stdin, a FIFO or a huge
// file is only an unknown name.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>

#include "fuzz_common.hpp"
#include "saco/experiment/request.hpp"
#include "saco/io/scene_io.hpp"

namespace {

using namespace saco;
namespace fs = std::filesystem;

/// Bundled files by file name: maps and scenes whole, scenarios cut to 60 lines (enough for
/// bucket filters and limits; the full files would make every input slow).
const std::map<std::string, std::string>& bundled() {
    static const std::map<std::string, std::string> files = [] {
        std::map<std::string, std::string> out;
        const fs::path root(SACO_SOURCE_DIR);
        for (const char* dir : {"data/maps/classic", "data/maps/paper", "data/maps/movingai",
                                "data/maps/peers", "data/scenes", "tests/data/scenes"}) {
            std::error_code ec;
            for (const auto& e : fs::directory_iterator(root / dir, ec)) {
                if (!e.is_regular_file() || e.file_size() > (1 << 20)) continue;
                std::ifstream in(e.path(), std::ios::binary);
                std::string text;
                if (e.path().extension() == ".scen") {
                    std::string line;
                    for (int n = 0; n < 60 && std::getline(in, line); ++n) text += line + "\n";
                } else {
                    std::ostringstream s;
                    s << in.rdbuf();
                    text = s.str();
                }
                out.emplace(e.path().filename().string(), std::move(text));
            }
        }
        return out;
    }();
    return files;
}

const std::string& bundled_file(const std::string& path) {
    const auto it = bundled().find(fs::path(path).filename().string());
    if (it == bundled().end()) {
        throw IoError("cannot open '" + path + "': not a bundled file (fuzz stub)");
    }
    return it->second;
}

bool has_extension(const std::string& path, const char* ext) {
    return fs::path(path).extension() == ext;
}

/// load_planning_map on the bundled text: matrix, MovingAI and scene files.
PlanningMap stub_load_map(const std::string& path, const PlanningMapOptions& options) {
    const std::string& text = bundled_file(path);
    const std::int64_t max_cells = std::min(options.read.max_cells, fuzz::kFuzzMaxCells);
    PlanningMap map;
    map.file = path;
    map.inflate = options.inflate.value_or(0.0);
    InflationRule rule = options.rule.value_or(InflationRule::Overlap);
    const MapFormat format = options.read.format;
    if (has_extension(path, ".json")) {
        const Scene scene = parse_scene(text, path, max_cells);
        map.original = rasterize(scene, max_cells);
        map.format = "scene";
        if (!options.inflate) map.inflate = scene.margin ? scene_margin_cells(scene) : 0.0;
        if (!options.rule) rule = scene_inflation_rule(scene);
    } else if (format == MapFormat::MovingAI ||
               (format == MapFormat::Auto && has_extension(path, ".map"))) {
        map.original = parse_movingai_map(text, path, max_cells);
        map.format = "movingai";
    } else if (format == MapFormat::Matrix || format == MapFormat::Auto) {
        map.original = parse_matrix(text, path, max_cells);
        map.format = "matrix";
    } else {
        throw ConfigError("the fuzz stub reads matrix, movingai and scene files only");
    }
    map.grid = map.inflate > 0.0 ? inflate(map.original, map.inflate, rule) : map.original;
    return map;
}

std::vector<ScenProblem> stub_read_scen(const std::string& path) {
    return parse_scen(bundled_file(path), path);
}

/// Runs expanded only up to this many (the request limit is 10 million).
constexpr double kMaxExpandedRuns = 200'000;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    experiment::RequestFiles files;
    files.load_map = stub_load_map;
    files.read_scen = stub_read_scen;
    fuzz::expect_only_saco_errors([&] {
        const std::string_view text = fuzz::as_text(data, size);
        const experiment::Request req =
            experiment::parse_request(text, "bench/experiments/fuzz.json", files);
        FUZZ_CHECK(req.text == text, "the request text is not kept as written");
        FUZZ_CHECK(req.echo.is_object(), "echo is not an object");
        FUZZ_CHECK(!req.planners.empty(), "no planners");
        FUZZ_CHECK(req.planners.size() <= experiment::kMaxPlannerConfigs, "too many planners");
        FUZZ_CHECK(!req.maps.empty(), "no maps");
        FUZZ_CHECK(!req.seeds.empty(), "no seeds");
        std::set<std::string> labels;
        for (const auto& p : req.planners) {
            FUZZ_CHECK(!p.label.empty() && labels.insert(p.label).second, "planner label");
        }
        if (req.reference) FUZZ_CHECK(labels.count(*req.reference), "reference is not a label");
        FUZZ_CHECK(
            std::set<std::uint64_t>(req.seeds.begin(), req.seeds.end()).size() == req.seeds.size(),
            "seed listed twice");
        std::set<std::string> map_labels;
        double problems = 0;
        for (const auto& m : req.maps) {
            FUZZ_CHECK(map_labels.insert(m.label).second, "map label");
            FUZZ_CHECK(m.map != nullptr, "map not loaded");
            FUZZ_CHECK(!m.problems.empty(), "map without problems");
            std::set<std::string> ids;
            for (const auto& p : m.problems) {
                FUZZ_CHECK(ids.insert(p.id).second, "problem id");
                FUZZ_CHECK(m.map->grid.is_free(p.start) && m.map->grid.is_free(p.goal),
                           "endpoint outside the map or blocked");
            }
            problems += double(m.problems.size());
        }
        const double product = double(req.planners.size()) * problems * double(req.seeds.size());
        FUZZ_CHECK(product <= 1e7, "run limit not enforced");
        if (product > kMaxExpandedRuns) return;
        const auto runs = experiment::expand_runs(req);
        FUZZ_CHECK(double(runs.size()) == product, "expand_runs size is not the product");
        for (std::size_t i = 0; i < runs.size(); ++i) {
            const auto& r = runs[i];
            FUZZ_CHECK(r.index == i, "run index");
            FUZZ_CHECK(r.planner < req.planners.size() && r.map < req.maps.size() &&
                           r.problem < req.maps[r.map].problems.size(),
                       "run out of range");
            if (i > 0) {
                const auto& q = runs[i - 1];
                FUZZ_CHECK(
                    std::tie(q.planner, q.map, q.problem) <= std::tie(r.planner, r.map, r.problem),
                    "runs not in canonical order");
            }
        }
    });
    return 0;
}
