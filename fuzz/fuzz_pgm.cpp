// PGM images (parse_pgm, P2 and P5). The first byte picks the yaml-side settings (negate, mode,
// unknown cells) so every classification path sees fuzzed pixels.

#include "fuzz_common.hpp"
#include "saco/io/image.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    if (size < 1) return 0;
    const OccupancyThresholds t = fuzz::thresholds_from_byte(data[0]);
    fuzz::expect_only_saco_errors([&] {
        const Grid g =
            parse_pgm(fuzz::as_text(data + 1, size - 1), "fuzz.pgm", t, fuzz::kFuzzMaxCells);
        FUZZ_CHECK(g.width() > 0 && g.height() > 0, "empty image accepted");
        FUZZ_CHECK(g.size() <= fuzz::kFuzzMaxCells, "max_cells not enforced");
    });
    return 0;
}
