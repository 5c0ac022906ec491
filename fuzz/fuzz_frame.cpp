// The map frame: the origin option's text (parse_origin) and a ROS yaml's origin and resolution
// (parse_ros_map_info) each make a MapFrame; an accepted frame is valid, its yaw is normalised in
// constant time (a huge yaw once looped for ever), and cells go to the world and back. Input:
// the origin text up to the first newline, the yaml after it.

#include <algorithm>
#include <cmath>
#include <string>

#include "fuzz_common.hpp"
#include "saco/core/frame.hpp"
#include "saco/io/map_io.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_frame(const saco::MapFrame& f) {
    using namespace saco;
    validate(f);  // an accepted frame is a valid one: no throw here
    FUZZ_CHECK(yaw_problem(f.origin_yaw).empty(), "accepted yaw has a problem");
    constexpr std::int32_t w = 7, h = 5;
    for (int dir = 0; dir < 9; ++dir) {
        const double dx = dir == 8 ? 0.0 : std::cos(dir * kPi / 4);
        const double dy = dir == 8 ? 0.0 : std::sin(dir * kPi / 4);
        const double yaw = world_yaw(f, dx, dy);
        FUZZ_CHECK(std::isfinite(yaw) && yaw > -kPi && yaw <= kPi, "world yaw out of (-pi, pi]");
    }
    // World positions are finite while the map's extent is (origin + cells x resolution).
    const double reach =
        std::max(std::fabs(f.origin_x), std::fabs(f.origin_y)) + f.resolution * (w + h);
    if (!(reach < 1e300)) return;
    // Cell centres come back to their cell while a cell is large against the origin's ulp.
    const bool exact = f.resolution >= 1e-6 * std::max(1.0, reach) && f.resolution <= 1e6;
    for (std::int32_t y = 0; y < h; ++y) {
        for (std::int32_t x = 0; x < w; ++x) {
            const Point p = cell_to_world(f, h, Cell{x, y});
            FUZZ_CHECK(std::isfinite(p.x) && std::isfinite(p.y), "cell centre not finite");
            const auto back = world_to_cell(f, w, h, p.x, p.y);
            if (exact) {
                FUZZ_CHECK(back.has_value() && back->x == x && back->y == y,
                           "cell centre does not map back to its cell");
            }
        }
    }
    (void)world_extent_text(f, w, h);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    const std::string_view text = fuzz::as_text(data, size);
    const std::size_t nl = std::min(text.find('\n'), text.size());
    const std::string_view origin = text.substr(0, nl);
    const std::string_view yaml = nl < text.size() ? text.substr(nl + 1) : std::string_view{};
    fuzz::expect_only_saco_errors([&] {
        MapFrame f;
        parse_origin(origin, f, "--origin");
        FUZZ_CHECK(std::isfinite(f.origin_x) && std::isfinite(f.origin_y), "non-finite origin");
        check_frame(f);
    });
    fuzz::expect_only_saco_errors([&] {
        const RosMapInfo info = parse_ros_map_info(yaml, "fuzz.yaml");
        MapFrame f;
        f.resolution = info.resolution;
        f.origin_x = info.origin_x;
        f.origin_y = info.origin_y;
        f.origin_yaw = info.origin_yaw;
        check_frame(f);
    });
    return 0;
}
