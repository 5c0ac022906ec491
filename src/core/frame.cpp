#include "saco/core/frame.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/real_text.hpp"

namespace saco {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::string yaw_problem(double yaw) {
    if (std::isfinite(yaw) && std::fabs(yaw) <= kMaxOriginYaw) return {};
    static_assert(kMaxOriginYaw == 1e6, "the message below names the limit");
    char text[32];  // shortest round trip, the same in every locale
    const auto end = std::to_chars(text, text + sizeof text, yaw).ptr;
    return "yaw " + std::string(text, end) + " is not within [-1e6, 1e6] radians";
}

double normalize_angle(double angle) {
    // remainder() is exact and bounded (not a loop of 2 pi steps, which a step below the
    // angle's ulp never ends); it gives [-pi, pi], and -pi is turned into pi.
    double r = std::remainder(angle, 2 * kPi);
    if (r <= -kPi) r += 2 * kPi;
    if (r > kPi) r = kPi;  // rounding of 2 pi's nearest double
    return r;
}

void parse_origin(std::string_view text, MapFrame& frame, std::string_view what) {
    const std::string head = std::string(what) + " '" + std::string(text) + "'";
    std::string t(text);
    for (char& c : t)
        if (c == '(' || c == ')' || c == '[' || c == ']') c = ' ';
    std::vector<double> v;
    std::size_t pos = 0;
    while (pos <= t.size() && v.size() <= 3) {  // one number per comma: at most 4 are read
        const std::size_t comma = std::min(t.find(',', pos), t.size());
        std::string_view part = std::string_view(t).substr(pos, comma - pos);
        while (!part.empty() && (part.front() == ' ' || part.front() == '\t'))
            part.remove_prefix(1);
        while (!part.empty() && (part.back() == ' ' || part.back() == '\t')) part.remove_suffix(1);
        double d = 0.0;
        const RealText status = parse_real(part, d);
        if (status == RealText::TooLarge || status == RealText::TooSmall)
            throw ConfigError(head + ": " + real_text_problem(part, status));
        if (status != RealText::Ok || !std::isfinite(d))
            throw ConfigError(head + " is not of the form X,Y[,YAW] (finite numbers)");
        v.push_back(d);
        pos = comma + 1;
    }
    if (v.size() != 2 && v.size() != 3) throw ConfigError(head + " is not of the form X,Y[,YAW]");
    const double yaw = v.size() == 3 ? v[2] : 0.0;
    if (const std::string p = yaw_problem(yaw); !p.empty()) throw ConfigError(head + ": " + p);
    frame.origin_x = v[0];
    frame.origin_y = v[1];
    frame.origin_yaw = yaw;
}

void validate(const MapFrame& frame) {
    if (!std::isfinite(frame.resolution) || !(frame.resolution > 0.0))
        throw ConfigError("the map frame's resolution must be a finite number > 0");
    if (!std::isfinite(frame.origin_x) || !std::isfinite(frame.origin_y) ||
        !std::isfinite(frame.origin_yaw))
        throw ConfigError("the map frame's origin must be finite");
    if (const std::string p = yaw_problem(frame.origin_yaw); !p.empty())
        throw ConfigError("the map frame's origin " + p);
}

std::optional<Cell> world_to_cell(const MapFrame& f, std::int32_t width, std::int32_t height,
                                  double wx, double wy) {
    const double dx = wx - f.origin_x;
    const double dy = wy - f.origin_y;
    // Into the map's own axes; with yaw 0 exactly Costmap2D's (wx - origin_x) / resolution.
    double u = dx, v = dy;
    if (f.origin_yaw != 0.0) {
        const double c = std::cos(f.origin_yaw), s = std::sin(f.origin_yaw);
        u = c * dx + s * dy;
        v = -s * dx + c * dy;
    }
    if (!(u >= 0.0) || !(v >= 0.0)) return std::nullopt;  // Costmap2D: below the origin
    const double mx = std::floor(u / f.resolution);
    const double my = std::floor(v / f.resolution);
    if (!(mx < width) || !(my < height)) return std::nullopt;
    return Cell{static_cast<std::int32_t>(mx), height - 1 - static_cast<std::int32_t>(my)};
}

Point grid_to_world(const MapFrame& f, std::int32_t height, Point p) {
    const double u = (p.x + 0.5) * f.resolution;
    const double v = (static_cast<double>(height) - 0.5 - p.y) * f.resolution;
    if (f.origin_yaw == 0.0) return {f.origin_x + u, f.origin_y + v};
    const double c = std::cos(f.origin_yaw), s = std::sin(f.origin_yaw);
    return {f.origin_x + c * u - s * v, f.origin_y + s * u + c * v};
}

double world_yaw(const MapFrame& f, double dx, double dy) {
    return normalize_angle(std::atan2(-dy, dx) + f.origin_yaw);
}

std::string world_extent_text(const MapFrame& f, std::int32_t width, std::int32_t height) {
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
    // The corners of the map's area (not the cell centres): where worldToMap succeeds.
    for (const Point corner : {Point{-0.5, height - 0.5}, Point{width - 0.5, height - 0.5},
                               Point{-0.5, -0.5}, Point{width - 0.5, -0.5}}) {
        const Point w = grid_to_world(f, height, corner);
        lo_x = std::min(lo_x, w.x);
        hi_x = std::max(hi_x, w.x);
        lo_y = std::min(lo_y, w.y);
        hi_y = std::max(hi_y, w.y);
    }
    char text[200];
    saco::format_c(text, sizeof text, "x in [%.6g, %.6g), y in [%.6g, %.6g)%s", lo_x, hi_x, lo_y,
                   hi_y, f.origin_yaw != 0.0 ? ", rotated by the origin's yaw" : "");
    return text;
}

}  // namespace saco
