#include "saco/io/path_export.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>

#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"

namespace saco {

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Shortest text that reads back as the same double.
std::string num(double v) {
    char buf[40];
    for (int precision = 6; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

// `ros2 topic echo` prints floats with a decimal point.
std::string ros_float(double v) {
    std::string t = num(v);
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
}

void write_csv(std::ostream& out, const std::vector<MapPose>& poses) {
    out << "x,y,yaw\n";
    for (const MapPose& p : poses) out << num(p.x) << ',' << num(p.y) << ',' << num(p.yaw) << '\n';
}

void write_geojson(std::ostream& out, const std::string& frame_id,
                   const std::vector<MapPose>& poses, const nlohmann::json& properties) {
    nlohmann::json coords = nlohmann::json::array();
    nlohmann::json yaws = nlohmann::json::array();
    for (const MapPose& p : poses) {
        coords.push_back({p.x, p.y});
        yaws.push_back(p.yaw);
    }
    nlohmann::json props = properties.is_object() ? properties : nlohmann::json::object();
    props["frame_id"] = frame_id;
    props["yaw"] = std::move(yaws);
    const nlohmann::json feature = {
        {"type", "Feature"},
        {"geometry", {{"type", "LineString"}, {"coordinates", std::move(coords)}}},
        {"properties", std::move(props)}};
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
    out << "---\n";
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
