#pragma once
// Shared helpers of the libFuzzer targets. A target feeds its bytes to one parser: a saco::Error
// is the expected answer to bad input; any other exception, a crash, a sanitizer report, a hang
// or a broken post-condition (FUZZ_CHECK) is a finding.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "saco/core/error.hpp"
#include "saco/io/image.hpp"

/// Post-condition check that stays on in every build (libFuzzer reports the abort).
#define FUZZ_CHECK(cond, msg)                                                                   \
    do {                                                                                        \
        if (!(cond)) {                                                                          \
            std::fprintf(stderr, "FUZZ_CHECK failed: %s (%s) at %s:%d\n", #cond, msg, __FILE__, \
                         __LINE__);                                                             \
            std::abort();                                                                       \
        }                                                                                       \
    } while (0)

namespace saco::fuzz {

/// Map-size limit for the parsers under fuzzing: small enough that every input runs fast,
/// large enough for the bundled seeds' dimensions to be exercised (256 x 256).
inline constexpr std::int64_t kFuzzMaxCells = std::int64_t{1} << 16;

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Runs `f`; saco::Error (bad input) is fine. Its message must not be empty.
template <class F>
void expect_only_saco_errors(F&& f) {
    try {
        f();
    } catch (const saco::Error& e) {
        FUZZ_CHECK(e.what() != nullptr && e.what()[0] != '\0', "empty error message");
    }
}

/// The image targets' settings byte: bit 0 negate, bits 1-2 the mode, bit 3 unknown = blocked.
inline OccupancyThresholds thresholds_from_byte(std::uint8_t b) {
    OccupancyThresholds t;
    t.negate = (b & 1) != 0;
    t.mode = static_cast<OccupancyMode>((b >> 1) % 3);
    t.unknown_is_blocked = (b & 8) != 0;
    return t;
}

}  // namespace saco::fuzz
