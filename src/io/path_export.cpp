#include "saco/io/path_export.hpp"

#include <charconv>
#include <cmath>
#include <ostream>
#include <string>

#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/json.hpp"

namespace saco {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Appends the shortest text that reads back as the same double (std::to_chars: no locale, no
/// trial and error). Infinity and NaN are "inf" and "nan".
void append_num(std::string& out, double v) {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

std::string num(double v) {
    std::string t;
    append_num(t, v);
    return t;
}

// `ros2 topic echo` prints floats with a decimal point.
std::string ros_float(double v) {
    std::string t = num(v);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
}

void write_csv(std::ostream& out, const std::vector<MapPose>& poses) {
    // Rows are formatted into one buffer written in large pieces: a row per stream insertion
    // was ten times slower than the JSON writer.
    constexpr std::size_t kChunk = 1 << 16;
    std::string text = "x,y,yaw\n";
    text.reserve(kChunk + 128);
    for (const MapPose& p : poses) {
        append_num(text, p.x);
        text += ',';
        append_num(text, p.y);
        text += ',';
        append_num(text, p.yaw);
        text += '\n';
        if (text.size() >= kChunk) {
            out.write(text.data(), static_cast<std::streamsize>(text.size()));
            text.clear();
        }
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void write_geojson(std::ostream& out, const std::string& frame_id,
                   const std::vector<MapPose>& poses, const nlohmann::json& properties) {
    nlohmann::json coords = nlohmann::json::array();
    nlohmann::json yaws = nlohmann::json::array();
    for (const MapPose& p : poses) {
        coords.push_back({p.x, p.y});
        yaws.push_back(p.yaw);
    }
    // A LineString has two or more positions (RFC 7946, 3.1.4): a path of one point (start ==
    // goal) gives it twice; no path gives a null geometry (3.2: a feature without a location).
    if (poses.size() == 1) {
        coords.push_back(coords.front());
        yaws.push_back(yaws.front());
    }
    nlohmann::json props = properties.is_object() ? properties : nlohmann::json::object();
    props["frame_id"] = frame_id;
    props["yaw"] = std::move(yaws);
    nlohmann::json geometry = nullptr;
    if (!poses.empty()) geometry = {{"type", "LineString"}, {"coordinates", std::move(coords)}};
    const nlohmann::json feature = {
        {"type", "Feature"}, {"geometry", std::move(geometry)}, {"properties", std::move(props)}};
    out << dump_json(feature, 1) << '\n';
}

void write_ros_path(std::ostream& out, const std::string& frame_id,
                    const std::vector<MapPose>& poses) {
    const auto header = [&](const char* indent) {
        out << indent << "header:\n"
            << indent << "  stamp:\n"
            << indent << "    sec: 0\n"
            << indent << "    nanosec: 0\n"
            << indent << "  frame_id: " << frame_id << '\n';
    };
    header("");
    out << "poses:" << (poses.empty() ? " []\n" : "\n");
    for (const MapPose& p : poses) {
        out << "- header:\n"
            << "    stamp:\n"
            << "      sec: 0\n"
            << "      nanosec: 0\n"
            << "    frame_id: " << frame_id << '\n'
            << "  pose:\n"
            << "    position:\n"
            << "      x: " << ros_float(p.x) << '\n'
            << "      y: " << ros_float(p.y) << '\n'
            << "      z: 0.0\n"
            << "    orientation:\n"
            << "      x: 0.0\n"
            << "      y: 0.0\n"
            << "      z: " << ros_float(std::sin(p.yaw / 2)) << '\n'
            << "      w: " << ros_float(std::cos(p.yaw / 2)) << '\n';
    }
    // No `---` (ros2 topic echo's separator between messages): a file holds one document, as
    // yaml.safe_load and other single-document readers want.
}

}  // namespace

PathFileFormat path_file_format(const std::string& file) {
    if (ends_with(file, ".csv") || file == "-") return PathFileFormat::Csv;
    if (ends_with(file, ".geojson") || ends_with(file, ".json")) return PathFileFormat::GeoJson;
    if (ends_with(file, ".yaml") || ends_with(file, ".yml")) return PathFileFormat::RosPathYaml;
    throw ConfigError("--path-out '" + file +
                      "': the format follows the extension: .csv (x,y,yaw), .geojson (a "
                      "LineString Feature) or .yaml (nav_msgs/Path)");
}

void write_path_file(const std::string& file, PathFileFormat format, const std::string& frame_id,
                     const std::vector<MapPose>& poses, const nlohmann::json& properties) {
    write_text_file(file, [&](std::ostream& out) {
        switch (format) {
            case PathFileFormat::Csv:
                write_csv(out, poses);
                break;
            case PathFileFormat::GeoJson:
                write_geojson(out, frame_id, poses, properties);
                break;
            case PathFileFormat::RosPathYaml:
                write_ros_path(out, frame_id, poses);
                break;
        }
    });
}

}  // namespace saco
