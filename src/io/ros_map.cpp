// ROS map_server yaml: a flat key: value file naming an occupancy image.

#include <filesystem>
#include <map>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"

namespace saco {

namespace {

struct YamlValue {
    std::string text;
    std::int64_t line = 0;
};

/// The line without a trailing comment: `#` at the start or after a blank, outside quotes.
std::string_view strip_yaml_comment(std::string_view line) {
    char quote = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quote != 0) {
            if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
            quote = c;
        } else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t')) {
            return line.substr(0, i);
        }
    }
    return line;
}

/// Removes matching quotes ("..." with \" and \\ escapes, '...' with '' for a quote).
std::string unquote(std::string_view v, const std::string& name, std::int64_t line) {
    if (v.empty() || (v.front() != '"' && v.front() != '\'')) return std::string(v);
    const char q = v.front();
    std::string out;
    std::size_t i = 1;
    for (; i < v.size(); ++i) {
        const char c = v[i];
        if (q == '"' && c == '\\' && i + 1 < v.size()) {
            out += v[++i];
        } else if (q == '\'' && c == '\'' && i + 1 < v.size() && v[i + 1] == '\'') {
            out += '\'';
            ++i;
        } else if (c == q) {
            break;
        } else {
            out += c;
        }
    }
    if (i >= v.size())
        throw ParseError(name, line, "unterminated quoted value " + detail::quote(v));
    if (!detail::trim(v.substr(i + 1)).empty()) {
        throw ParseError(name, line, "unexpected text after the quoted value " + detail::quote(v));
    }
    return out;
}

double yaml_real(const YamlValue& v, const char* key, const std::string& name) {
    std::string_view s = v.text;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double d = 0.0;
    if (!detail::parse_finite_double(s, d)) {
        throw ParseError(
            name, v.line,
            std::string(key) + " " + detail::quote(v.text) + " is not a finite number");
    }
    return d;
}

std::string image_path_for(const std::string& yaml_path, const std::string& image) {
    const std::filesystem::path p(image);
    if (p.is_absolute()) return image;
    const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
    return dir.empty() ? image : (dir / p).string();
}

}  // namespace

RosMapInfo parse_ros_map_info(std::string_view text, const std::string& name) {
    std::map<std::string, YamlValue, std::less<>> keys;
    detail::LineReader reader(text);
    std::string_view raw;
    while (reader.next(raw)) {
        const std::int64_t ln = reader.line();
        const std::string_view line = strip_yaml_comment(raw);
        if (detail::trim(line).empty()) continue;
        if (detail::trim(line) == "---" || detail::trim(line) == "...") continue;
        if (line.front() == ' ' || line.front() == '\t' || line.front() == '-') {
            throw ParseError(name, ln,
                             "expected a flat 'key: value' line, found " + detail::quote(raw, 40) +
                                 " (nested values are not supported)");
        }
        std::size_t colon = std::string_view::npos;
        for (std::size_t i = 0; i < line.size(); ++i) {
            if (line[i] == ':' &&
                (i + 1 == line.size() || line[i + 1] == ' ' || line[i + 1] == '\t')) {
                colon = i;
                break;
            }
        }
        if (colon == std::string_view::npos || detail::trim(line.substr(0, colon)).empty()) {
            throw ParseError(name, ln, "expected 'key: value', found " + detail::quote(raw, 40));
        }
        const std::string key(detail::trim(line.substr(0, colon)));
        const std::string value = unquote(detail::trim(line.substr(colon + 1)), name, ln);
        const auto [it, inserted] = keys.emplace(key, YamlValue{value, ln});
        if (!inserted) {
            throw ParseError(name, ln,
                             "duplicate key " + detail::quote(key) + " (first on line " +
                                 std::to_string(it->second.line) + ")");
        }
    }

    const auto require = [&](const char* key, const char* what) -> const YamlValue& {
        const auto it = keys.find(key);
        if (it == keys.end()) {
            throw ParseError(name, 0,
                             std::string("missing required key '") + key + "' (" + what + ")");
        }
        if (it->second.text.empty()) {
            throw ParseError(name, it->second.line, std::string("empty value for '") + key + "'");
        }
        return it->second;
    };
    const auto optional = [&](const char* key) -> const YamlValue* {
        const auto it = keys.find(key);
        return it == keys.end() ? nullptr : &it->second;
    };

    RosMapInfo m;
    const YamlValue& image = require("image", "the occupancy image file");
    m.image = image.text;
    m.image_line = image.line;
    const YamlValue& resolution = require("resolution", "metres per cell");
    m.resolution = yaml_real(resolution, "resolution", name);
    if (m.resolution <= 0.0) {
        throw ParseError(name, resolution.line,
                         "resolution must be positive, found " + detail::quote(resolution.text));
    }

    const YamlValue& origin = require("origin", "[x, y, yaw] of the lower-left pixel");
    {
        std::string_view o = detail::trim(origin.text);
        if (o.size() < 2 || o.front() != '[' || o.back() != ']') {
            throw ParseError(
                name, origin.line,
                "origin must be a list [x, y, yaw], found " + detail::quote(origin.text));
        }
        o = o.substr(1, o.size() - 2);
        double v[3] = {0.0, 0.0, 0.0};
        int n = 0;
        while (true) {
            const std::size_t comma = o.find(',');
            const std::string_view item = detail::trim(o.substr(0, comma));
            if (n >= 3) {
                throw ParseError(name, origin.line,
                                 "origin must have 3 values [x, y, yaw], found more");
            }
            v[n++] = yaml_real(YamlValue{std::string(item), origin.line}, "origin value", name);
            if (comma == std::string_view::npos) break;
            o = o.substr(comma + 1);
        }
        if (n != 3) {
            throw ParseError(name, origin.line,
                             "origin must have 3 values [x, y, yaw], found " + std::to_string(n));
        }
        m.origin_x = v[0];
        m.origin_y = v[1];
        m.origin_yaw = v[2];
    }

    OccupancyThresholds& t = m.thresholds;
    if (const YamlValue* v = optional("negate")) {
        if (v->text == "0" || v->text == "false") {
            t.negate = false;
        } else if (v->text == "1" || v->text == "true") {
            t.negate = true;
        } else {
            throw ParseError(name, v->line,
                             "negate must be 0 or 1, found " + detail::quote(v->text));
        }
    }
    const auto threshold = [&](const char* key, double& out) {
        if (const YamlValue* v = optional(key)) {
            out = yaml_real(*v, key, name);
            if (out < 0.0 || out > 1.0) {
                throw ParseError(
                    name, v->line,
                    std::string(key) + " must be in [0, 1], found " + detail::quote(v->text));
            }
        }
    };
    threshold("occupied_thresh", t.occupied_thresh);
    threshold("free_thresh", t.free_thresh);
    if (t.free_thresh > t.occupied_thresh) {
        const YamlValue* v = optional("free_thresh");
        if (v == nullptr) v = optional("occupied_thresh");
        throw ParseError(name, v != nullptr ? v->line : 0,
                         "free_thresh " + detail::format_real(t.free_thresh) +
                             " is above occupied_thresh " + detail::format_real(t.occupied_thresh));
    }
    if (const YamlValue* v = optional("mode")) {
        try {
            t.mode = parse_occupancy_mode(v->text);
        } catch (const ConfigError& e) {
            throw ParseError(name, v->line, e.what());
        }
    }

    return m;
}

LoadedMap parse_ros_yaml(std::string_view text, const std::string& yaml_path,
                         const MapReadOptions& options) {
    const std::string& name = yaml_path;
    const RosMapInfo info = parse_ros_map_info(text, name);
    LoadedMap m;
    m.file = yaml_path;
    m.format = MapFormat::RosYaml;
    m.resolution = info.resolution;
    m.origin_x = info.origin_x;
    m.origin_y = info.origin_y;
    m.origin_yaw = info.origin_yaw;
    OccupancyThresholds t = info.thresholds;
    t.unknown_is_blocked = options.unknown_is_blocked;

    const std::string image_path = image_path_for(yaml_path, info.image);
    const std::string at = name + ":" + std::to_string(info.image_line) + ": ";
    std::string bytes;
    try {
        // An image of max_cells pixels: at most 8 bytes a pixel (P2 text, RGBA16 PNG) + headers.
        const std::int64_t cells = std::min(options.max_cells, kHardMaxCells);
        bytes = read_file_limited(image_path, 8 * std::max<std::int64_t>(cells, 0) + (1 << 20));
    } catch (const IoError& e) {
        throw IoError(at + "image: " + e.what());
    } catch (const LimitError& e) {
        throw LimitError(at + "image: " + e.what());
    }
    std::string ext = std::filesystem::path(image_path).extension().string();
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    const bool png = ext == ".png" || (ext != ".pgm" && bytes.size() >= 8 &&
                                       bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    const bool pgm = !png && (ext == ".pgm" || (bytes.size() >= 2 && bytes[0] == 'P' &&
                                                (bytes[1] == '2' || bytes[1] == '5')));
    if (png) {
        m.grid = decode_png(bytes, image_path, t, options.max_cells);
    } else if (pgm) {
        m.grid = parse_pgm(bytes, image_path, t, options.max_cells);
    } else {
        throw ParseError(name, info.image_line,
                         "unsupported image format " + detail::quote(info.image, 60) +
                             " (saco reads PGM and PNG)");
    }
    return m;
}

}  // namespace saco
