#include "saco/generate/fair_maps.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "saco/core/error.hpp"
#include "saco/core/motion.hpp"
#include "saco/core/rng.hpp"
#include "saco/io/matrix_map.hpp"
#include "saco/io/movingai.hpp"
#include "saco/io/scene_io.hpp"

namespace saco {

namespace {

/// The shortest text that reads back as `v` (std::to_chars): the command lines and headers.
std::string number_text(double v) {
    std::array<char, 64> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), r.ptr);
}

}  // namespace

bool cells_connected(const Grid& grid, Cell start, Cell goal) {
    if (!grid.is_free(start) || !grid.is_free(goal)) return false;
    const MotionModel motion;  // 8-connected, no corner cutting
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(grid.size()), 0);
    std::deque<Cell> open{start};
    seen[static_cast<std::size_t>(grid.index(start))] = 1;
    while (!open.empty()) {
        const Cell c = open.front();
        open.pop_front();
        if (c == goal) return true;
        for (int d = 0; d < kNumDirections; ++d) {
            if (!motion.can_step(grid, c, d)) continue;
            const Cell n = step(c, d);
            auto& s = seen[static_cast<std::size_t>(grid.index(n))];
            if (s == 0) {
                s = 1;
                open.push_back(n);
            }
        }
    }
    return false;
}

// --- random-obstacle grids -----------------------------------------------------------------------

GeneratedGrid generate_random_grid(const RandomGridSpec& spec) {
    constexpr std::int32_t kMaxSide = 4096;
    if (spec.width < 2 || spec.height < 2 || spec.width > kMaxSide || spec.height > kMaxSide) {
        throw ConfigError("a random map is 2 x 2 to 4096 x 4096 cells, not " +
                          std::to_string(spec.width) + " x " + std::to_string(spec.height));
    }
    if (!(spec.density >= 0.0 && spec.density < 1.0)) {
        throw ConfigError("--density must be in [0, 1) (the fraction of cells blocked), not " +
                          number_text(spec.density));
    }
    if (spec.max_attempts < 1) throw ConfigError("max_attempts must be at least 1");
    const std::int64_t cells = std::int64_t{spec.width} * spec.height;
    const std::int64_t blocked = std::llround(spec.density * static_cast<double>(cells));
    if (blocked > cells - 2) {
        throw ConfigError("--density " + number_text(spec.density) + " blocks " +
                          std::to_string(blocked) + " of " + std::to_string(cells) +
                          " cells: the start and the goal must stay free");
    }
    GeneratedGrid out;
    out.start = {0, 0};
    out.goal = {spec.width - 1, spec.height - 1};
    out.blocked = blocked;
    out.command = "saco generate random --width " + std::to_string(spec.width) + " --height " +
                  std::to_string(spec.height) + " --density " + number_text(spec.density) +
                  " --seed " + std::to_string(spec.seed);
    // The candidates: every cell but the start (index 0) and the goal (the last).
    std::vector<CellIndex> candidates(static_cast<std::size_t>(cells - 2));
    for (int attempt = 1; attempt <= spec.max_attempts; ++attempt) {
        Rng rng(derive_seed(spec.seed, static_cast<std::uint64_t>(attempt - 1), kRandomGridStream));
        std::iota(candidates.begin(), candidates.end(), CellIndex{1});
        std::vector<std::uint8_t> data(static_cast<std::size_t>(cells), 0);
        // Partial Fisher-Yates: the first `blocked` candidates are a uniform subset.
        const auto n = static_cast<std::uint64_t>(candidates.size());
        for (std::uint64_t i = 0; i < static_cast<std::uint64_t>(blocked); ++i) {
            const std::uint64_t j = i + rng.below(n - i);
            std::swap(candidates[i], candidates[j]);
            data[static_cast<std::size_t>(candidates[i])] = 1;
        }
        Grid grid(spec.width, spec.height, std::move(data));
        if (!cells_connected(grid, out.start, out.goal)) continue;
        out.grid = std::move(grid);
        out.attempt = attempt;
        std::ostringstream text;
        text << "# " << out.command << "\n"
             << "# " << blocked << " of " << cells
             << " cells blocked (round(density x cells), uniformly among all cells but the start "
                "and the goal); attempt "
             << attempt << " (the first connected draw)\n"
             << "# start (0,0) top-left, goal " << to_string(out.goal)
             << " bottom-right: connected, 8-connected moves without corner cutting\n";
        write_matrix(out.grid, text);
        out.text = text.str();
        std::ostringstream mai;
        write_movingai_map(out.grid, mai);
        out.movingai = mai.str();
        return out;
    }
    throw ConfigError("no random " + std::to_string(spec.width) + "x" +
                      std::to_string(spec.height) + " map at density " + number_text(spec.density) +
                      " connects the corners in " + std::to_string(spec.max_attempts) +
                      " draws from seed " + std::to_string(spec.seed) +
                      ": the density is too high for this size");
}

// --- dam-site scenes -----------------------------------------------------------------------------

namespace {

/// Unit vectors every 22.5 degrees counter-clockwise from east, as constants (no libm: the
/// geometry must not depend on a platform's sin and cos).
constexpr std::array<std::array<double, 2>, 16> kDirections = {{
    {1.0, 0.0},
    {0.9238795325112867, 0.3826834323650898},
    {0.7071067811865476, 0.7071067811865476},
    {0.3826834323650898, 0.9238795325112867},
    {0.0, 1.0},
    {-0.3826834323650898, 0.9238795325112867},
    {-0.7071067811865476, 0.7071067811865476},
    {-0.9238795325112867, 0.3826834323650898},
    {-1.0, 0.0},
    {-0.9238795325112867, -0.3826834323650898},
    {-0.7071067811865476, -0.7071067811865476},
    {-0.3826834323650898, -0.9238795325112867},
    {0.0, -1.0},
    {0.3826834323650898, -0.9238795325112867},
    {0.7071067811865476, -0.7071067811865476},
    {0.9238795325112867, -0.3826834323650898},
}};

/// Whole centimetres: the scene file's numbers, exact in its decimal text.
using Cm = std::int64_t;
Cm cm(double metres) { return std::llround(metres * 100.0); }
std::string cm_text(Cm v) {
    const Cm a = v < 0 ? -v : v;
    std::string frac = std::to_string(a % 100);
    if (frac.size() < 2) frac = "0" + frac;
    return (v < 0 ? "-" : "") + std::to_string(a / 100) + "." + frac;
}

struct CmPoint {
    Cm x = 0;
    Cm y = 0;
};

struct Shape {
    bool circle = false;
    std::vector<CmPoint> points;  ///< polygon vertices; a circle: its centre
    Cm radius = 0;
};

class Draw {
  public:
    explicit Draw(std::uint64_t seed) : rng_(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * rng_.uniform01(); }
    std::uint64_t below(std::uint64_t n) { return rng_.below(n); }

  private:
    Rng rng_;
};

Shape polygon(std::vector<CmPoint> points) { return Shape{false, std::move(points), 0}; }
Shape rectangle(double x0, double y0, double x1, double y1) {
    return polygon({{cm(x0), cm(y0)}, {cm(x1), cm(y0)}, {cm(x1), cm(y1)}, {cm(x0), cm(y1)}});
}
/// A bar of width `w` from (x, y) along direction `d` for `len` metres (a pipe, a log).
Shape bar(double x, double y, int d, double len, double w) {
    const double dx = kDirections[static_cast<std::size_t>(d)][0];
    const double dy = kDirections[static_cast<std::size_t>(d)][1];
    const double nx = -dy * w / 2, ny = dx * w / 2;
    const double ex = x + dx * len, ey = y + dy * len;
    return polygon({{cm(x + nx), cm(y + ny)},
                    {cm(ex + nx), cm(ey + ny)},
                    {cm(ex - nx), cm(ey - ny)},
                    {cm(x - nx), cm(y - ny)}});
}

std::string shape_json(const Shape& s) {
    if (s.circle) {
        return "{\"type\": \"circle\", \"center\": [" + cm_text(s.points[0].x) + ", " +
               cm_text(s.points[0].y) + "], \"radius\": " + cm_text(s.radius) + "}";
    }
    std::string text = "{\"type\": \"polygon\", \"points\": [";
    for (std::size_t i = 0; i < s.points.size(); ++i) {
        text +=
            (i > 0 ? ", [" : "[") + cm_text(s.points[i].x) + ", " + cm_text(s.points[i].y) + "]";
    }
    return text + "]}";
}

/// The free cell nearest (Euclidean, then lowest index) to the point (x, y) in metres.
Cell nearest_free(const Grid& grid, double cell_size, double top, double x, double y) {
    const double cx = x / cell_size - 0.5, cy = (top - y) / cell_size - 0.5;
    Cell best{-1, -1};
    double best_d = 0.0;
    for (std::int32_t r = 0; r < grid.height(); ++r) {
        for (std::int32_t c = 0; c < grid.width(); ++c) {
            if (!grid.is_free({c, r})) continue;
            const double d = (c - cx) * (c - cx) + (r - cy) * (r - cy);
            if (best.x < 0 || d < best_d) {
                best = {c, r};
                best_d = d;
            }
        }
    }
    return best;
}

int default_or(int given, int fallback) { return given >= 0 ? given : fallback; }

void check_count(const char* name, int value, int hi) {
    if (value < 0 || value > hi) {
        throw ConfigError(std::string("--") + name + " must be in 0.." + std::to_string(hi) +
                          ", not " + std::to_string(value));
    }
}

}  // namespace

GeneratedScene generate_dam_scene(const DamSpec& spec) {
    const double W = spec.width_m, H = spec.height_m, s = spec.cell_size;
    if (!(W >= 10.0 && W <= 1000.0 && H >= 10.0 && H <= 1000.0)) {
        throw ConfigError("a dam basin is 10 to 1000 m a side, not " + number_text(W) + " x " +
                          number_text(H) + " m");
    }
    if (!(s >= 0.05 && s <= 5.0)) {
        throw ConfigError("--cell-size must be in 0.05..5 m, not " + number_text(s));
    }
    const double cells = std::ceil(W / s) * std::ceil(H / s);
    if (cells > 4.0 * 1024 * 1024) {
        throw ConfigError("a " + number_text(W) + " x " + number_text(H) + " m basin at " +
                          number_text(s) + " m cells has " + number_text(cells) +
                          " cells; at most 4194304");
    }
    if (spec.max_attempts < 1) throw ConfigError("max_attempts must be at least 1");
    const int gates =
        default_or(spec.gates, std::clamp(static_cast<int>(std::lround(W / 15)), 1, 20));
    if (gates < 1 || gates > 20)
        throw ConfigError("--gates must be in 1..20, not " + std::to_string(gates));
    const int piers = default_or(spec.piers, gates + 1);
    check_count("piers", piers, gates + 1);
    const int intakes =
        default_or(spec.intakes, std::max(1, static_cast<int>(std::lround(gates / 2.0))));
    check_count("intakes", intakes, 20);
    const double area = W * H;
    const int rocks = default_or(spec.rocks, static_cast<int>(std::lround(area / 50)));
    check_count("rocks", rocks, 5000);
    const int logs = default_or(spec.logs, static_cast<int>(std::lround(area / 150)));
    check_count("logs", logs, 5000);

    GeneratedScene out;
    out.command = "saco generate dam --scale " + number_text(W) + "x" + number_text(H) +
                  " --cell-size " + number_text(s) + " --seed " + std::to_string(spec.seed);
    const auto add_count = [&](const char* name, int given, int value) {
        if (given >= 0) out.command += std::string(" --") + name + " " + std::to_string(value);
    };
    add_count("gates", spec.gates, gates);
    add_count("piers", spec.piers, piers);
    add_count("intakes", spec.intakes, intakes);
    add_count("rocks", spec.rocks, rocks);
    add_count("logs", spec.logs, logs);

    const double seg = W / gates;
    const double keep_out = std::max(3.0, 4 * s);  // no debris this close to the start or goal
    for (int attempt = 1; attempt <= spec.max_attempts; ++attempt) {
        Draw draw(derive_seed(spec.seed, static_cast<std::uint64_t>(attempt - 1), kDamStream));
        std::vector<Shape> shapes;
        // The face: a wall along the north edge, its front at y = front, with a recess per gate.
        const double thickness = H * draw.uniform(0.07, 0.1);
        const double front = H - thickness;
        std::vector<double> gate_x(static_cast<std::size_t>(gates));
        std::vector<double> gate_w(static_cast<std::size_t>(gates));
        std::vector<CmPoint> wall{{cm(0), cm(H)}, {cm(0), cm(front)}};
        for (int g = 0; g < gates; ++g) {
            const auto gi = static_cast<std::size_t>(g);
            gate_x[gi] = (g + 0.5) * seg + seg * draw.uniform(-0.08, 0.08);
            gate_w[gi] = seg * draw.uniform(0.25, 0.4);
            const double depth = thickness * draw.uniform(0.4, 0.7);
            const double x0 = gate_x[gi] - gate_w[gi] / 2, x1 = gate_x[gi] + gate_w[gi] / 2;
            wall.push_back({cm(x0), cm(front)});
            wall.push_back({cm(x0), cm(front + depth)});
            wall.push_back({cm(x1), cm(front + depth)});
            wall.push_back({cm(x1), cm(front)});
        }
        wall.push_back({cm(W), cm(front)});
        wall.push_back({cm(W), cm(H)});
        shapes.push_back(polygon(std::move(wall)));
        // Piers: buttresses standing out from the face at the boundaries between gates (the two
        // ends included); fewer than gates + 1 take a random subset of the boundaries.
        std::vector<int> slots(static_cast<std::size_t>(gates + 1));
        std::iota(slots.begin(), slots.end(), 0);
        for (std::size_t i = 0; i < slots.size(); ++i)
            std::swap(slots[i], slots[i + draw.below(slots.size() - i)]);
        double pier_reach = 0.0;
        for (int p = 0; p < piers; ++p) {
            const int k = slots[static_cast<std::size_t>(p)];
            const double width = seg * draw.uniform(0.06, 0.1);
            const double length = H * draw.uniform(0.08, 0.15);
            pier_reach = std::max(pier_reach, length);
            const double x = std::clamp(k * seg, width / 2, W - width / 2);
            shapes.push_back(rectangle(x - width / 2, front - length, x + width / 2, front + 0.1));
        }
        // Intake structures: a tower in front of the face, clear of the gates' approach, with a
        // pipe from it down along the bed.
        std::vector<std::array<double, 3>> towers;  // x, y, radius
        for (int i = 0; i < intakes; ++i) {
            const double r = std::min(W, H) * draw.uniform(0.03, 0.05);
            double x = draw.uniform(0.1 * W, 0.9 * W);
            for (int tries = 0; tries < 50; ++tries) {
                bool clear = true;
                for (int g = 0; g < gates; ++g) {
                    const auto gi = static_cast<std::size_t>(g);
                    if (std::abs(x - gate_x[gi]) < gate_w[gi] / 2 + r + keep_out) clear = false;
                }
                if (clear) break;
                x = draw.uniform(0.1 * W, 0.9 * W);
            }
            const double y = front - pier_reach - r - H * draw.uniform(0.08, 0.2);
            shapes.push_back(Shape{true, {{cm(x), cm(y)}}, cm(r)});
            const int d = 9 + static_cast<int>(draw.below(7));  // 202.5..337.5 degrees: southward
            const double len = std::min(W, H) * draw.uniform(0.15, 0.35);
            shapes.push_back(bar(x, y, d, len, std::max(s, draw.uniform(0.4, 0.8))));
            towers.push_back({x, y, r});
        }
        // The goal at an inspection point in front of one gate; the start at the basin's entrance
        // (the south edge), across the basin from it (mirrored east-west), so that the way there
        // crosses the basin rather than running straight up to the face.
        const auto gate = static_cast<std::size_t>(draw.below(static_cast<std::uint64_t>(gates)));
        const double goal_x = gate_x[gate], goal_y = front - std::max(1.5, 3 * s);
        const double start_x =
            std::clamp(W - goal_x + W * draw.uniform(-0.1, 0.1), 0.1 * W, 0.9 * W);
        const double start_y = std::max(1.0, 2 * s);
        const auto near = [&](double x, double y) {
            const auto close = [&](double px, double py) {
                return (x - px) * (x - px) + (y - py) * (y - py) < keep_out * keep_out;
            };
            return close(start_x, start_y) || close(goal_x, goal_y);
        };
        // Debris on the bed, south of the face, away from the start and the goal.
        const auto debris_point = [&](double& x, double& y) {
            for (int tries = 0; tries < 100; ++tries) {
                x = draw.uniform(0.5, W - 0.5);
                y = draw.uniform(0.5, front - 1.0);
                if (!near(x, y)) return true;
            }
            return false;
        };
        for (int i = 0; i < rocks; ++i) {
            double x = 0, y = 0;
            const bool placed = debris_point(x, y);
            const double r = std::max(0.6 * s, draw.uniform(0.4, 1.4));
            const bool round = draw.below(3) == 0;
            std::vector<CmPoint> pts;
            for (std::size_t k = 0; k < 16; k += 2) {
                const double rk = r * draw.uniform(0.6, 1.0);
                pts.push_back({cm(x + kDirections[k][0] * rk), cm(y + kDirections[k][1] * rk)});
            }
            if (!placed) continue;
            shapes.push_back(round ? Shape{true, {{cm(x), cm(y)}}, cm(r)}
                                   : polygon(std::move(pts)));
        }
        for (int i = 0; i < logs; ++i) {
            double x = 0, y = 0;
            const bool placed = debris_point(x, y);
            const int d = static_cast<int>(draw.below(8));
            const double len = draw.uniform(2.0, 6.0),
                         w = std::max(0.5 * s, draw.uniform(0.3, 0.7));
            if (!placed) continue;
            const double dx = kDirections[static_cast<std::size_t>(d)][0] * len / 2;
            const double dy = kDirections[static_cast<std::size_t>(d)][1] * len / 2;
            shapes.push_back(bar(x - dx, y - dy, d, len, w));
        }

        // The file, then the grid it gives (read back, so what is checked is what is written).
        const std::string bounds = "[0.00, 0.00, " + cm_text(cm(W)) + ", " + cm_text(cm(H)) + "]";
        std::string obstacles;
        for (std::size_t i = 0; i < shapes.size(); ++i)
            obstacles += (i > 0 ? ",\n    " : "    ") + shape_json(shapes[i]);
        const auto body = [&](const std::string& description) {
            return "{\n  \"description\": \"" + description +
                   "\",\n  \"cell_size\": " + cm_text(cm(s)) + ",\n  \"bounds\": " + bounds +
                   ",\n  \"margin\": " + cm_text(cm(s / 2)) +
                   ",\n  \"inflation\": \"overlap\",\n  \"obstacles\": [\n" + obstacles +
                   "\n  ]\n}\n";
        };
        const Scene scene = parse_scene(body(""), "generated dam scene");
        const Environment env =
            model_environment(scene, scene_margin_cells(scene), scene_inflation_rule(scene));
        const Cell start = nearest_free(env.inflated, s, H, start_x, start_y);
        const Cell goal = nearest_free(env.inflated, s, H, goal_x, goal_y);
        if (start.x < 0 || goal.x < 0 || start == goal ||
            !cells_connected(env.inflated, start, goal))
            continue;
        out.start = start;
        out.goal = goal;
        out.attempt = attempt;
        const std::string description =
            "Generated dam site (" + out.command + "), attempt " + std::to_string(attempt) + ": " +
            number_text(W) + " m x " + number_text(H) + " m, " + number_text(s) +
            " m cells, x east, y north. The dam face runs along the north edge with " +
            std::to_string(gates) + " gates (recesses), " + std::to_string(piers) + " piers and " +
            std::to_string(intakes) + " intake towers with pipes; " + std::to_string(rocks) +
            " rocks and " + std::to_string(logs) + " logs on the bed. Start cell [" +
            std::to_string(start.x) + ", " + std::to_string(start.y) +
            "] (the basin entrance), goal cell [" + std::to_string(goal.x) + ", " +
            std::to_string(goal.y) + "] (in front of gate " + std::to_string(gate + 1) +
            "), connected after the margin's inflation.";
        out.json = body(description);
        out.scene = parse_scene(out.json, "generated dam scene");
        return out;
    }
    throw ConfigError("no dam scene from seed " + std::to_string(spec.seed) +
                      " connects its start and goal in " + std::to_string(spec.max_attempts) +
                      " draws: fewer debris or a finer cell size");
}

}  // namespace saco
