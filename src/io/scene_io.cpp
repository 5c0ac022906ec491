#include "saco/io/scene_io.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"

namespace saco {
namespace {

using nlohmann::json;

/// A scene file's size cap, checked before reading; and its values cap: a scene of about 2.5
/// million polygon vertices. Obstacles are read as they stream by and dropped from the DOM,
/// so memory stays near the Scene's own (16 bytes a vertex).
constexpr std::int64_t kMaxFileBytes = std::int64_t{32} << 20;
constexpr std::int64_t kMaxValues = 8'000'000;
/// Problems listed in one error; past this the read stops at once.
constexpr std::size_t kMaxIssues = 50;

/// Shortens user-supplied text quoted in messages.
std::string quote_text(std::string_view s) {
    constexpr std::size_t kMax = 40;
    std::string out(s.substr(0, kMax));
    for (char& c : out) {
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    }
    return "'" + out + (s.size() > kMax ? "...'" : "'");
}

class SceneParser {
  public:
    SceneParser(std::string_view text, const std::string& name) : text_(text), name_(name) {}

    Scene parse(std::int64_t max_cells) {
        const json doc = parse_json();
        Scene scene;
        if (!doc.is_object()) {
            fail(1, "a scene must be a JSON object");
        }
        check_keys(doc, "",
                   {"cell_size", "bounds", "obstacles", "margin", "inflation", "description"});
        if (auto v = required_number(doc, "cell_size")) {
            if (*v > 0.0) {
                scene.cell_size = *v;
            } else {
                issue("cell_size", "cell_size must be > 0");
            }
        }
        read_bounds(doc, scene);
        if (doc.contains("obstacles") && !doc.at("obstacles").is_array()) {
            issue("obstacles", "obstacles must be an array");
        }
        // The obstacles were read as they streamed by (parse_json).
        scene.polygons = std::move(streamed_.polygons);
        scene.circles = std::move(streamed_.circles);
        if (doc.contains("margin")) {
            if (auto m = number(doc.at("margin"), "margin")) {
                if (*m >= 0.0) {
                    scene.margin = *m;
                } else {
                    issue("margin", "margin must be >= 0");
                }
            }
        }
        if (doc.contains("inflation")) {
            const json& j = doc.at("inflation");
            if (!j.is_string()) {
                issue("inflation", "inflation must be a string (overlap or centre)");
            } else {
                try {
                    scene.inflation = parse_inflation_rule(j.get<std::string>());
                } catch (const ConfigError& e) {
                    issue("inflation", std::string("inflation: ") + e.what());
                }
            }
        }
        if (doc.contains("description")) {
            const json& j = doc.at("description");
            if (j.is_string()) {
                scene.description = j.get<std::string>();
            } else {
                issue("description", "description must be a string");
            }
        }
        throw_issues();

        // The size limit in cells, with the figure readable ("1e+301", where scene_grid_size's
        // message would print all 302 digits of a tiny cell_size's quotient).
        const double cap = static_cast<double>(std::min(max_cells, kHardMaxCells));
        for (const auto& [axis, extent] : {std::pair{"width", scene.max_x - scene.min_x},
                                           std::pair{"height", scene.max_y - scene.min_y}}) {
            const double q = extent / scene.cell_size;
            if (!(q <= cap)) {
                throw LimitError(name_ + ": scene " + axis + " of " + format_number(q) +
                                 " cells exceeds the limit of " + std::to_string(max_cells) +
                                 " cells (raise it with --max-cells)");
            }
        }
        // Geometry-level checks (far coordinates) and the size limit, before any allocation.
        try {
            scene_grid_size(scene, max_cells);
        } catch (const LimitError& e) {
            throw LimitError(name_ + ": " + e.what());
        } catch (const ConfigError& e) {
            throw ParseError(name_, 0, e.what());
        }
        return scene;
    }

  private:
    json parse_json() {
        std::vector<Frame> stack;
        const auto child_path = [&stack]() -> std::string {
            if (stack.empty()) return "";
            const Frame& top = stack.back();
            if (top.array) return top.path + "[" + std::to_string(top.index) + "]";
            return top.path.empty() ? top.key : top.path + "." + top.key;
        };
        // An element of the top-level "obstacles" array is complete: it is read into the scene
        // and dropped, with the lines recorded inside it, so the DOM never holds the obstacles.
        const auto in_obstacles = [&stack] {
            return stack.size() == 2 && !stack[0].array && stack[1].array &&
                   stack[1].path == "obstacles";
        };
        const auto take_obstacle = [&](const json& o, const std::string& path) {
            read_obstacle(o, path, streamed_);
            lines_.erase(lines_.lower_bound(path), lines_.lower_bound(path + "\xff"));
        };
        const auto filter = [&](int /*depth*/, JsonEvent event, json& parsed,
                                std::int64_t line) -> bool {
            switch (event) {
                case JsonEvent::object_start:
                case JsonEvent::array_start: {
                    std::string path = child_path();
                    lines_.emplace(path, line);
                    stack.push_back({event == JsonEvent::array_start, 0, "", std::move(path)});
                    break;
                }
                case JsonEvent::object_end:
                case JsonEvent::array_end: {
                    const std::string path = stack.empty() ? "" : stack.back().path;
                    if (!stack.empty()) stack.pop_back();
                    const bool obstacle = in_obstacles();
                    if (!stack.empty() && stack.back().array) ++stack.back().index;
                    if (obstacle) {
                        take_obstacle(parsed, path);
                        return false;
                    }
                    break;
                }
                case JsonEvent::key:
                    if (!stack.empty() && parsed.is_string()) {
                        stack.back().key = parsed.get<std::string>();
                        lines_.emplace(child_path(), line);
                    }
                    break;
                case JsonEvent::value: {
                    std::string path = child_path();
                    const bool obstacle = in_obstacles();
                    if (!stack.empty() && stack.back().array) ++stack.back().index;
                    lines_.emplace(path, line);
                    if (obstacle) {
                        take_obstacle(parsed, path);
                        return false;
                    }
                    break;
                }
            }
            return true;
        };
        return saco::parse_json(text_, name_, {kMaxJsonDepth, kMaxValues}, filter);
    }

    std::int64_t line_of(const std::string& path) const {
        // The location itself, else its nearest recorded ancestor.
        std::string p = path;
        while (true) {
            if (auto it = lines_.find(p); it != lines_.end()) return it->second;
            const auto cut = p.find_last_of(".[");
            if (cut == std::string::npos) return p.empty() ? 0 : line_of("");
            p.erase(cut);
        }
    }

    [[noreturn]] void fail(std::int64_t line, const std::string& problem) const {
        throw ParseError(name_, line, problem);
    }

    void issue(const std::string& path, std::string problem) {
        issues_.emplace_back(line_of(path), std::move(problem));
        // A scene wrong in every obstacle is reported without reading (or keeping) the rest.
        if (issues_.size() >= kMaxIssues) {
            throw_issues(" (stopped after " + std::to_string(kMaxIssues) + " problems)");
        }
    }

    void throw_issues(const std::string& note = "") {
        if (issues_.empty()) return;
        std::stable_sort(issues_.begin(), issues_.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::string msg = issues_.front().second;
        for (std::size_t i = 1; i < issues_.size(); ++i) {
            msg += "; line " + std::to_string(issues_[i].first) + ": " + issues_[i].second;
        }
        throw ParseError(name_, issues_.front().first, msg + note);
    }

    static std::string join(const std::string& parent, const std::string& key) {
        return parent.empty() ? key : parent + "." + key;
    }

    void check_keys(const json& obj, const std::string& path,
                    std::initializer_list<std::string_view> known) {
        for (const auto& [key, value] : obj.items()) {
            if (std::find(known.begin(), known.end(), key) != known.end()) continue;
            std::string valid;
            for (auto k : known) valid += (valid.empty() ? "" : ", ") + std::string(k);
            issue(join(path, key),
                  (path.empty() ? std::string("unknown key ") : path + ": unknown key ") +
                      quote_text(key) + " (valid: " + valid + ")");
        }
    }

    /// A finite number at `path`, or nullopt after recording an issue.
    std::optional<double> number(const json& j, const std::string& path) {
        if (!j.is_number()) {
            issue(path, path + " must be a number");
            return std::nullopt;
        }
        const double v = j.get<double>();
        if (!std::isfinite(v)) {
            issue(path, path + " must be finite");
            return std::nullopt;
        }
        return v;
    }

    std::optional<double> required_number(const json& obj, const std::string& key) {
        if (!obj.contains(key)) {
            issue("", "missing required key '" + key + "'");
            return std::nullopt;
        }
        return number(obj.at(key), key);
    }

    std::optional<Point> point(const json& j, const std::string& path) {
        if (!j.is_array() || j.size() != 2) {
            issue(path, path + " must be a point [x, y]");
            return std::nullopt;
        }
        const auto x = number(j[0], path + "[0]");
        const auto y = number(j[1], path + "[1]");
        if (!x || !y) return std::nullopt;
        return Point{*x, *y};
    }

    void read_bounds(const json& doc, Scene& scene) {
        if (!doc.contains("bounds")) {
            issue("", "missing required key 'bounds'");
            return;
        }
        const json& b = doc.at("bounds");
        if (!b.is_array() || b.size() != 4) {
            issue("bounds", "bounds must be [min_x, min_y, max_x, max_y]");
            return;
        }
        double v[4];
        for (std::size_t i = 0; i < 4; ++i) {
            const auto n = number(b[i], "bounds[" + std::to_string(i) + "]");
            if (!n) return;
            v[i] = *n;
        }
        scene.min_x = v[0];
        scene.min_y = v[1];
        scene.max_x = v[2];
        scene.max_y = v[3];
        if (!(v[2] > v[0])) issue("bounds", "bounds: max_x must be > min_x");
        if (!(v[3] > v[1])) issue("bounds", "bounds: max_y must be > min_y");
    }

    void read_obstacle(const json& o, const std::string& path, Scene& scene) {
        if (!o.is_object()) {
            issue(path, path + " must be an object");
            return;
        }
        if (!o.contains("type") || !o.at("type").is_string()) {
            issue(path, path + ".type must be \"polygon\" or \"circle\"");
            return;
        }
        const std::string type = o.at("type").get<std::string>();
        if (type == "polygon") {
            check_keys(o, path, {"type", "points"});
            read_polygon(o, path, scene);
        } else if (type == "circle") {
            check_keys(o, path, {"type", "center", "centre", "radius"});
            read_circle(o, path, scene);
        } else {
            issue(path + ".type",
                  path + ".type " + quote_text(type) + " is unknown (valid: polygon, circle)");
        }
    }

    void read_polygon(const json& o, const std::string& path, Scene& scene) {
        const std::string pp = path + ".points";
        if (!o.contains("points") || !o.at("points").is_array()) {
            issue(path, pp + " must be an array of points [[x, y], ...]");
            return;
        }
        const json& pts = o.at("points");
        if (pts.size() < 3) {
            issue(pp, pp + " needs at least 3 points (has " + std::to_string(pts.size()) + ")");
            return;
        }
        Polygon poly;
        poly.vertices.reserve(pts.size());
        bool ok = true;
        for (std::size_t k = 0; k < pts.size(); ++k) {
            const auto p = point(pts[k], pp + "[" + std::to_string(k) + "]");
            if (!p) {
                ok = false;
                break;  // one bad vertex is enough to report for this polygon
            }
            poly.vertices.push_back(*p);
        }
        if (ok) scene.polygons.push_back(std::move(poly));
    }

    void read_circle(const json& o, const std::string& path, Scene& scene) {
        const bool british = o.contains("centre");
        if (british && o.contains("center")) {
            issue(path, path + " has both center and centre");
            return;
        }
        const std::string ck = british ? "centre" : "center";
        if (!o.contains(ck)) {
            issue(path, path + ".center is missing");
            return;
        }
        const auto c = point(o.at(ck), path + "." + ck);
        if (!o.contains("radius")) {
            issue(path, path + ".radius is missing");
            return;
        }
        const auto r = number(o.at("radius"), path + ".radius");
        if (r && !(*r > 0.0)) issue(path + ".radius", path + ".radius must be > 0");
        if (c && r && *r > 0.0) scene.circles.push_back({*c, *r});
    }

    struct Frame {
        bool array = false;
        std::size_t index = 0;
        std::string key;
        std::string path;
    };

    std::string_view text_;
    const std::string& name_;
    std::map<std::string, std::int64_t> lines_;
    std::vector<std::pair<std::int64_t, std::string>> issues_;
    Scene streamed_;  // the obstacles read while parsing
};

}  // namespace

Scene parse_scene(std::string_view text, const std::string& name, std::int64_t max_cells) {
    return SceneParser(text, name).parse(max_cells);
}

Scene read_scene(const std::string& path, std::int64_t max_cells) {
    return parse_scene(read_file_limited(path, kMaxFileBytes), printable_path(path), max_cells);
}

}  // namespace saco
