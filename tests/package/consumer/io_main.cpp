// A user's program of saco::io against the installed package: reads a ROS map (yaml + PNG),
// plans, writes the result as JSON and draws it (the picture module is loaded at run time).
// Usage: consumer_io MAP.yaml OUT_DIR [PLOT_DIR]; with PLOT_DIR, the picture module must have
// been loaded from that folder (an installed shared build: beside libsaco_io.so).
#include <saco/io/json.hpp>
#include <saco/io/map_io.hpp>
#include <saco/io/plot.hpp>
#include <saco/planners/registry.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace {

// The file the picture module was loaded from, as the process maps it.
std::string loaded_plot_module() {
    std::ifstream maps("/proc/self/maps");
    std::string line;
    while (std::getline(maps, line)) {
        const auto slash = line.find('/');
        if (slash != std::string::npos && line.find("libsaco_plot") != std::string::npos)
            return line.substr(slash);
    }
    return {};
}

}  // namespace

int main(int argc, char** argv) try {
    if (argc < 3) {
        std::fprintf(stderr, "usage: consumer_io MAP.yaml OUT_DIR [PLOT_DIR]\n");
        return 1;
    }
    namespace fs = std::filesystem;
    const saco::LoadedMap map = saco::read_map(argv[1]);
    const saco::Grid& grid = map.grid;
    std::optional<saco::Cell> first, last;
    for (int y = 0; y < grid.height(); ++y) {
        for (int x = 0; x < grid.width(); ++x) {
            if (!grid.is_free({x, y})) continue;
            if (!first) first = saco::Cell{x, y};
            last = saco::Cell{x, y};
        }
    }
    if (!first) {
        std::fprintf(stderr, "consumer_io: %s has no free cell\n", argv[1]);
        return 1;
    }
    const saco::Problem problem{grid, *first, *last};
    const auto result = saco::make_planner("astar")->plan(problem, {});

    nlohmann::json doc;
    doc["start"] = saco::to_json(*first);
    doc["goal"] = saco::to_json(*last);
    doc["solved"] = result.solved();
    doc["cells"] = result.path.size();
    const fs::path out = argv[2];
    std::ofstream(out / "consumer_io.json") << doc.dump() << "\n";

    saco::MapPicture picture;
    picture.grid = &grid;
    picture.start = *first;
    picture.goal = *last;
    picture.paths.push_back({"astar", {}, std::nullopt, false, false});
    for (const saco::Cell c : result.path)
        picture.paths.back().points.push_back({static_cast<double>(c.x), static_cast<double>(c.y)});
    saco::write_map_png(picture, (out / "consumer_io.png").string());
    if (!fs::exists(out / "consumer_io.png") || fs::file_size(out / "consumer_io.png") == 0) {
        std::fprintf(stderr, "consumer_io: no picture written\n");
        return 1;
    }
    const std::string module = loaded_plot_module();
    std::printf("consumer_io: %dx%d map, %s, picture module %s\n", grid.width(), grid.height(),
                doc.dump().c_str(), module.c_str());
    if (argc > 3 && fs::path(module).parent_path() != fs::canonical(argv[3])) {
        std::fprintf(stderr, "consumer_io: the picture module was loaded from %s, not from %s\n",
                     module.c_str(), argv[3]);
        return 1;
    }
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "consumer_io: %s\n", e.what());
    return 1;
}
