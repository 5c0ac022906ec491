#include "saco/io/scene_io.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/json_reader.hpp"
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

class SceneParser {
  public:
    SceneParser(std::string_view text, const std::string& name)
        : text_(text),
          name_(name),
          doc_(
              name, JsonDocument::Mode::Collect,
              [this](const JsonDocument& d, bool stopped) { raise(d, stopped); }, kMaxIssues) {
        // Located when reported: an obstacle's lines are dropped once it has been read.
        doc_.locate_with([this](const std::string& path) { return line_of(path); });
    }

    Scene parse(std::int64_t max_cells) {
        const json parsed = parse_json();
        Scene scene;
        const JsonReader doc(parsed, doc_);
        if (!doc.object("a JSON object")) doc_.raise_if_any();
        doc.check_keys({"cell_size", "bounds", "obstacles", "margin", "inflation", "description"});
        if (auto v = doc.required("cell_size").number(JsonRange::above(0.0))) scene.cell_size = *v;
        read_bounds(doc, scene);
        doc.at("obstacles").array();
        // The obstacles were read as they streamed by (parse_json).
        scene.polygons = std::move(streamed_.polygons);
        scene.circles = std::move(streamed_.circles);
        if (auto m = doc.at("margin").number(JsonRange::at_least(0.0))) scene.margin = *m;
        if (auto r = doc.at("inflation").parsed(parse_inflation_rule)) scene.inflation = *r;
        if (auto d = doc.at("description").string()) scene.description = *d;
        doc_.raise_if_any();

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
            read_obstacle(JsonReader(o, doc_, path), streamed_);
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

    /// Every problem with its line, in the order of the file: "FILE:LINE: p1; line N: p2".
    [[noreturn]] void raise(const JsonDocument& d, bool stopped) const {
        std::vector<std::pair<std::int64_t, std::string>> issues;
        for (const JsonProblem& p : d.problems()) issues.emplace_back(p.line, p.message);
        std::stable_sort(issues.begin(), issues.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::string msg = issues.front().second;
        for (std::size_t i = 1; i < issues.size(); ++i) {
            msg += "; line " + std::to_string(issues[i].first) + ": " + issues[i].second;
        }
        // A scene wrong in every obstacle is reported without reading (or keeping) the rest.
        if (stopped) msg += " (stopped after " + std::to_string(kMaxIssues) + " problems)";
        throw ParseError(name_, issues.front().first, msg);
    }

    static std::optional<Point> point(const JsonReader& j) {
        const auto xy = j.numbers(2, JsonRange::any(), "a point [x, y]");
        if (!xy) return std::nullopt;
        return Point{(*xy)[0], (*xy)[1]};
    }

    static void read_bounds(const JsonReader& doc, Scene& scene) {
        const JsonReader b = doc.required("bounds");
        const auto v = b.numbers(4, JsonRange::any(), "[min_x, min_y, max_x, max_y]");
        if (!v) return;
        scene.min_x = (*v)[0];
        scene.min_y = (*v)[1];
        scene.max_x = (*v)[2];
        scene.max_y = (*v)[3];
        if (!(scene.max_x > scene.min_x)) b.fail("max_x must be > min_x");
        if (!(scene.max_y > scene.min_y)) b.fail("max_y must be > min_y");
    }

    static void read_obstacle(const JsonReader& o, Scene& scene) {
        if (!o.object()) return;
        const auto type = o.required("type").one_of({"polygon", "circle"});
        if (!type) return;
        if (*type == 0) {
            o.check_keys({"type", "points"});
            read_polygon(o, scene);
        } else {
            o.check_keys({"type", "center", "centre", "radius"});
            read_circle(o, scene);
        }
    }

    static void read_polygon(const JsonReader& o, Scene& scene) {
        const auto points =
            o.required("points").elements(3, "an array of at least 3 points [[x, y], ...]");
        if (points.empty()) return;
        Polygon poly;
        poly.vertices.reserve(points.size());
        for (const JsonReader& pt : points) {
            const auto p = point(pt);
            if (!p) return;  // one bad vertex is enough to report for this polygon
            poly.vertices.push_back(*p);
        }
        scene.polygons.push_back(std::move(poly));
    }

    static void read_circle(const JsonReader& o, Scene& scene) {
        const bool british = o.has("centre");
        if (british && o.has("center")) {
            o.fail("has both center and centre");
            return;
        }
        const JsonReader centre = o.required(british ? "centre" : "center");
        if (!centre.present()) return;
        const auto c = point(centre);
        const auto r = o.required("radius").number(JsonRange::above(0.0));
        if (c && r) scene.circles.push_back({*c, *r});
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
    JsonDocument doc_;  // collects every problem, each with its path
    Scene streamed_;    // the obstacles read while parsing
};

}  // namespace

Scene parse_scene(std::string_view text, const std::string& name, std::int64_t max_cells) {
    return SceneParser(text, name).parse(max_cells);
}

Scene read_scene(const std::string& path, std::int64_t max_cells) {
    return parse_scene(read_file_limited(path, kMaxFileBytes), printable_path(path), max_cells);
}

}  // namespace saco
