// MovingAI `.map` (parse_movingai_map): only saco errors, the size limit holds, and a parsed grid
// survives a write/parse round trip unchanged.

#include <sstream>

#include "fuzz_common.hpp"
#include "saco/io/movingai.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    fuzz::expect_only_saco_errors([&] {
        const Grid g =
            parse_movingai_map(fuzz::as_text(data, size), "fuzz.map", fuzz::kFuzzMaxCells);
        FUZZ_CHECK(g.width() > 0 && g.height() > 0, "empty grid accepted");
        FUZZ_CHECK(g.size() <= fuzz::kFuzzMaxCells, "max_cells not enforced");
        std::ostringstream out;
        write_movingai_map(g, out);
        FUZZ_CHECK(parse_movingai_map(out.str(), "roundtrip.map", fuzz::kFuzzMaxCells) == g,
                   "movingai round trip changed the grid");
    });
    return 0;
}
