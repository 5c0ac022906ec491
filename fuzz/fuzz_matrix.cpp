// The paper's 0/1 matrix text (parse_matrix): only saco errors, and a parsed grid survives a
// write/parse round trip unchanged.

#include <sstream>

#include "fuzz_common.hpp"
#include "saco/io/matrix_map.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    fuzz::expect_only_saco_errors([&] {
        const Grid g = parse_matrix(fuzz::as_text(data, size), "fuzz.txt", fuzz::kFuzzMaxCells);
        FUZZ_CHECK(g.width() > 0 && g.height() > 0, "empty grid accepted");
        FUZZ_CHECK(g.size() <= fuzz::kFuzzMaxCells, "max_cells not enforced");
        std::ostringstream out;
        write_matrix(g, out);
        FUZZ_CHECK(parse_matrix(out.str(), "roundtrip.txt", fuzz::kFuzzMaxCells) == g,
                   "matrix round trip changed the grid");
    });
    return 0;
}
