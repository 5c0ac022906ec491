// Obstacle scene JSON (parse_scene): only saco errors (nlohmann's own exceptions must come out as
// ParseErrors), and an accepted scene rasterises and inflates (by its own margin and rule, as
// the environment model does) within the cell limit.

#include <algorithm>

#include "fuzz_common.hpp"
#include "saco/io/scene_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    fuzz::expect_only_saco_errors([&] {
        const Scene s = parse_scene(fuzz::as_text(data, size), "fuzz.json", fuzz::kFuzzMaxCells);
        const GridSize gs = scene_grid_size(s, fuzz::kFuzzMaxCells);
        const Grid g = rasterize(s, fuzz::kFuzzMaxCells);
        FUZZ_CHECK(g.width() == gs.width && g.height() == gs.height, "size disagrees");
        FUZZ_CHECK(g.size() <= fuzz::kFuzzMaxCells, "max_cells not enforced");
        // O(cells * margin): cap the margin at the map's size, beyond it everything is blocked.
        const double margin =
            std::min(scene_margin_cells(s), static_cast<double>(std::max(g.width(), g.height())));
        const Grid inflated = inflate(g, margin, scene_inflation_rule(s));
        FUZZ_CHECK(inflated.blocked_count() >= g.blocked_count(), "inflation unblocked cells");
    });
    return 0;
}
