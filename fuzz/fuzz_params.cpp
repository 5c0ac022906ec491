// `--param KEY=VALUE` values: resolve_params against every planner's table in the registry.
// Input: byte 0 picks the planner, the rest is one `KEY=VALUE` per line (split_param, as the CLI
// does). Accepted values are finite, inside the table's range, integral for Int/Bool, a valid
// index for Choice; make_planner then builds the planner from them.

#include <cmath>
#include <string>

#include "fuzz_common.hpp"
#include "saco/core/params.hpp"
#include "saco/planners/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    if (size < 1) return 0;
    const auto& registry = planner_registry();
    const PlannerInfo& info = registry[data[0] % registry.size()];
    const std::string_view text = fuzz::as_text(data + 1, size - 1);
    fuzz::expect_only_saco_errors([&] {
        ParamOverrides overrides;
        std::size_t pos = 0;
        while (pos < text.size()) {
            std::size_t end = text.find('\n', pos);
            if (end == std::string_view::npos) end = text.size();
            overrides.push_back(split_param(text.substr(pos, end - pos)));
            pos = end + 1;
        }
        const ParamValues values = resolve_params(info.name, info.params, overrides);
        FUZZ_CHECK(values.specs().size() == info.params.size(), "a key is missing");
        for (const ParamSpec& spec : info.params) {
            const double v = values.real(spec.key);
            FUZZ_CHECK(std::isfinite(v), "non-finite value accepted");
            if (spec.type == ParamType::Choice) {
                FUZZ_CHECK(
                    v >= 0 && v < static_cast<double>(spec.choices.size()) && v == std::floor(v),
                    "bad choice index");
                (void)values.choice(spec.key);
            } else {
                FUZZ_CHECK(v >= spec.min && v <= spec.max, "out-of-range value accepted");
                if (spec.type != ParamType::Real) FUZZ_CHECK(v == std::floor(v), "not integral");
            }
            (void)spec.range_text();
            (void)spec.default_text();
        }
        // Building is cheap (no planning); ConfigError for inconsistent combinations is fine.
        (void)info.make(values);
    });
    return 0;
}
