// ROS map_server yaml (parse_ros_map_info, the part of parse_ros_yaml that reads the text; the
// image it names is not opened, so the fuzzer cannot wander the file system). An accepted yaml
// has a positive resolution, finite origin and sane thresholds, and those thresholds then
// classify every pixel value of a small image without trouble.

#include <cmath>
#include <string>

#include "fuzz_common.hpp"
#include "saco/io/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace saco;
    fuzz::expect_only_saco_errors([&] {
        const RosMapInfo info = parse_ros_map_info(fuzz::as_text(data, size), "fuzz.yaml");
        FUZZ_CHECK(!info.image.empty(), "empty image accepted");
        FUZZ_CHECK(std::isfinite(info.resolution) && info.resolution > 0, "bad resolution");
        FUZZ_CHECK(std::isfinite(info.origin_x) && std::isfinite(info.origin_y) &&
                       std::isfinite(info.origin_yaw),
                   "non-finite origin");
        const OccupancyThresholds& t = info.thresholds;
        FUZZ_CHECK(std::isfinite(t.occupied_thresh) && std::isfinite(t.free_thresh),
                   "non-finite thresholds");
        // A 16x16 8-bit P5 image with every grey value once.
        std::string pgm = "P5\n16 16\n255\n";
        for (int v = 0; v < 256; ++v) pgm.push_back(static_cast<char>(v));
        const Grid g = parse_pgm(pgm, "fuzz.pgm", t, fuzz::kFuzzMaxCells);
        FUZZ_CHECK(g.width() == 16 && g.height() == 16, "wrong image size");
        for (std::uint32_t maxval : {1u, 255u, 65535u}) {
            (void)pixel_blocked(0.0, maxval, true, t);
            (void)pixel_blocked(maxval, maxval, false, t);
        }
    });
    return 0;
}
