// MovingAI `.scen` (parse_scen): only saco errors; every accepted problem is inside its map and
// has a finite, non-negative optimal length; the tolerance check never misbehaves.

#include <cmath>

#include "fuzz_common.hpp"
#include "saco/io/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    fuzz::expect_only_saco_errors([&] {
        const auto problems = parse_scen(fuzz::as_text(data, size), "fuzz.scen");
        for (const ScenProblem& p : problems) {
            FUZZ_CHECK(p.map_width > 0 && p.map_height > 0, "non-positive map size");
            FUZZ_CHECK(p.start.x >= 0 && p.start.y >= 0 && p.start.x < p.map_width &&
                           p.start.y < p.map_height,
                       "start outside the map accepted");
            FUZZ_CHECK(
                p.goal.x >= 0 && p.goal.y >= 0 && p.goal.x < p.map_width && p.goal.y < p.map_height,
                "goal outside the map accepted");
            FUZZ_CHECK(std::isfinite(p.optimal_length) && p.optimal_length >= 0.0,
                       "bad optimal length accepted");
            FUZZ_CHECK(p.line > 0, "no line number");
            FUZZ_CHECK(scen_length_matches(p.optimal_length, p), "length does not match itself");
            (void)resolve_scen_map("dir/fuzz.scen", p.map);
        }
    });
    return 0;
}
