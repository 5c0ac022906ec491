// Map pictures (grid, inflation margin, paths, start and goal) and heat maps over a grid.

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "plot_draw.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/io/plot.hpp"

namespace saco {

using namespace plot_detail;

namespace {

constexpr double kSideGap = 18.0;
constexpr double kMaxCellPx = 200.0;
constexpr int kMaxPicturePx = 16384;

double auto_cell_px(std::int32_t cols, std::int32_t rows) {
    const double longest = std::max(cols, rows);
    double cp = std::clamp(std::floor(800.0 / longest), 2.0, 40.0);
    if (longest * cp > 4096.0) cp = 4096.0 / longest;  // maps over 2048 cells a side
    return cp;
}

double resolve_cell_px(double requested, const Grid& grid, const char* what, int max_px = 0) {
    if (requested == 0.0 && max_px != 0) {
        if (max_px < 64 || max_px > kMaxPicturePx) {
            throw ConfigError(std::string(what) + ": max_px must be 0 (automatic) or in [64, " +
                              std::to_string(kMaxPicturePx) + "], got " + std::to_string(max_px));
        }
        // A first guess; plan_map narrows it so the whole picture fits.
        return std::min(auto_cell_px(grid.width(), grid.height()),
                        static_cast<double>(max_px) / std::max(grid.width(), grid.height()));
    }
    if (requested == 0.0) return auto_cell_px(grid.width(), grid.height());
    if (!std::isfinite(requested) || requested < 0.0 || requested > kMaxCellPx) {
        char got[32];  // not std::to_string: its "%f" follows the C locale
        saco::format_c(got, sizeof got, "%g", requested);
        throw ConfigError(std::string(what) + ": cell_px must be 0 (automatic) or in (0, " +
                          std::to_string(static_cast<int>(kMaxCellPx)) + "], got " + got);
    }
    return requested;
}

/// One tick: its pixel position along the axis and its label.
struct Tick {
    double pos = 0.0;
    std::string label;
};

/// Where the map, its axes and the side panel (legend or colour bar) go.
struct Frame {
    std::int32_t cols = 0;
    std::int32_t rows = 0;
    double cp = 1.0;
    double map_x = 0.0, map_y = 0.0, map_w = 0.0, map_h = 0.0;
    double side_x = 0.0, side_y = 0.0;
    bool axes = true;
    std::vector<Tick> x_ticks, y_ticks;  ///< x: pixel x; y: pixel y
    std::string x_caption = "x (column)";
    std::string y_caption = "y (row)";
    ImageSize size;
};

/// Tick every 1, 2, 5, 10, 20, 50 ... units of `unit_px` pixels, at least `min_spacing` apart.
double tick_step_for(double unit_px, double min_spacing) {
    for (int k = -9; k <= 12; ++k) {
        const double step = std::pow(10.0, k);
        for (double m : {1.0, 2.0, 5.0}) {
            if (m * step * unit_px >= min_spacing) return m * step;
        }
    }
    return 1e12;
}

/// Cell-coordinate ticks (0-based columns and rows) or, with a frame of yaw 0, map-unit ticks
/// (x east from the origin, y up from the bottom edge).
void layout_ticks(cairo_t* m, Frame& f, const std::optional<MapFrame>& world) {
    set_font(m, kTickSize);
    const bool map_units = world && world->origin_yaw == 0.0 && world->resolution > 0.0 &&
                           std::isfinite(world->resolution) && std::isfinite(world->origin_x) &&
                           std::isfinite(world->origin_y);
    if (!map_units) {
        const double label_w = text_width(m, std::to_string(std::max(f.cols, f.rows) - 1));
        const double min_spacing = std::max(label_w + 10.0, 24.0);
        const auto step = std::max<std::int64_t>(1, std::llround(tick_step_for(f.cp, min_spacing)));
        for (std::int64_t c = 0; c < f.cols; c += step) {
            f.x_ticks.push_back(
                {f.map_x + (static_cast<double>(c) + 0.5) * f.cp, std::to_string(c)});
        }
        for (std::int64_t r = 0; r < f.rows; r += step) {
            f.y_ticks.push_back(
                {f.map_y + (static_cast<double>(r) + 0.5) * f.cp, std::to_string(r)});
        }
        if (world && world->origin_yaw != 0.0) {
            char buf[96];
            saco::format_c(buf, sizeof buf, "x (column; map frame rotated %.4g deg, axes in cells)",
                           world->origin_yaw * 180.0 / 3.14159265358979323846);
            f.x_caption = buf;
        }
        return;
    }
    const double res = world->resolution;
    const double px_per_unit = f.cp / res;
    // Labels in map units: measure a typical label to space them.
    const double extent = std::max(f.cols, f.rows) * res;
    const double probe =
        std::max({std::abs(world->origin_x), std::abs(world->origin_y),
                  std::abs(world->origin_x + extent), std::abs(world->origin_y + extent)});
    const double label_w = text_width(m, format_tick(-probe, std::max(res, 1e-3)) + "0");
    const double step = tick_step_for(px_per_unit, std::max(label_w + 12.0, 28.0));
    auto add = [&](std::vector<Tick>& out, double lo, double hi, auto to_px) {
        const double first = std::ceil(lo / step - 1e-9) * step;
        for (int i = 0; i < 1000; ++i) {
            double t = first + i * step;
            if (t > hi + step * 1e-9) break;
            if (std::abs(t) < step * 1e-9) t = 0.0;
            out.push_back({to_px(t), format_tick(t, step)});
        }
    };
    const double x0 = world->origin_x, x1 = world->origin_x + f.cols * res;
    const double y0 = world->origin_y, y1 = world->origin_y + f.rows * res;
    add(f.x_ticks, x0, x1, [&](double t) { return f.map_x + (t - x0) * px_per_unit; });
    add(f.y_ticks, y0, y1, [&](double t) { return f.map_y + f.map_h - (t - y0) * px_per_unit; });
    f.x_caption = "x (" + world->name + " frame, map units)";
    f.y_caption = "y (map units)";
}

Frame layout_frame(cairo_t* m, std::int32_t cols, std::int32_t rows, double cp, bool axes,
                   const std::string& title, ImageSize side, const char* what,
                   const std::optional<MapFrame>& world = std::nullopt) {
    Frame f;
    f.cols = cols;
    f.rows = rows;
    f.cp = cp;
    f.axes = axes;
    f.map_w = std::ceil(cols * cp);
    f.map_h = std::ceil(rows * cp);
    const double title_h = title.empty() ? 0.0 : kTitleSize + 12.0;
    double label_w = 0.0;
    if (axes) {
        layout_ticks(m, f, world);  // positions relative to map_x = map_y = 0 for now
        set_font(m, kTickSize);
        for (const Tick& t : f.y_ticks) label_w = std::max(label_w, text_width(m, t.label));
    }
    const double left = kPad + (axes ? kLabelSize + 8.0 + label_w + 3.0 + kTickLen : 0.0);
    const double bottom = kPad + (axes ? kTickLen + 3.0 + kTickSize + 8.0 + kLabelSize : 0.0);
    f.map_x = std::round(left);
    f.map_y = std::round(kPad + title_h);
    for (Tick& t : f.x_ticks) t.pos += f.map_x;
    for (Tick& t : f.y_ticks) t.pos += f.map_y;
    f.side_x = std::round(f.map_x + f.map_w + kSideGap);
    f.side_y = f.map_y;
    double width = side.width > 0 ? f.side_x + side.width + kPad : f.map_x + f.map_w + kPad;
    double height = std::max(f.map_y + f.map_h + bottom, f.side_y + side.height + kPad);
    set_font(m, kTitleSize, true);
    width = std::max(width, f.map_x + text_width(m, title) + kPad);
    if (axes) {
        set_font(m, kLabelSize);
        width = std::max(width, f.map_x + text_width(m, f.x_caption) + kPad);
    }
    f.size = {std::max(64, static_cast<int>(std::ceil(width))),
              std::max(64, static_cast<int>(std::ceil(height)))};
    if (f.size.width > kMaxPicturePx || f.size.height > kMaxPicturePx) {
        throw ConfigError(std::string(what) + ": picture would be " + std::to_string(f.size.width) +
                          "x" + std::to_string(f.size.height) + " pixels (limit " +
                          std::to_string(kMaxPicturePx) + "); use a smaller cell_px");
    }
    return f;
}

double cell_x(const Frame& f, double x) { return f.map_x + (x + 0.5) * f.cp; }
double cell_y(const Frame& f, double y) { return f.map_y + (y + 0.5) * f.cp; }

void draw_title(cairo_t* cr, const Frame& f, const std::string& title) {
    if (title.empty()) return;
    set_colour(cr, kInk);
    set_font(cr, kTitleSize, true);
    draw_text(cr, title, f.map_x, kPad, 0.0, 0.0);
}

/// Frame around the map and, when enabled, column and row tick labels with captions.
void draw_frame(cairo_t* cr, const Frame& f) {
    cairo_save(cr);
    cairo_set_line_width(cr, 1.0);
    set_colour(cr, kInk);
    cairo_rectangle(cr, f.map_x - 0.5, f.map_y - 0.5, f.map_w + 1.0, f.map_h + 1.0);
    cairo_stroke(cr);
    if (f.axes) {
        set_font(cr, kTickSize);
        const double bottom = f.map_y + f.map_h + 0.5;
        for (const Tick& t : f.x_ticks) {
            cairo_move_to(cr, t.pos, bottom);
            cairo_line_to(cr, t.pos, bottom + kTickLen);
            cairo_stroke(cr);
            draw_text(cr, t.label, t.pos, bottom + kTickLen + 3.0, 0.5, 0.0);
        }
        const double left = f.map_x - 0.5;
        for (const Tick& t : f.y_ticks) {
            cairo_move_to(cr, left, t.pos);
            cairo_line_to(cr, left - kTickLen, t.pos);
            cairo_stroke(cr);
            draw_text(cr, t.label, left - kTickLen - 3.0, t.pos, 1.0, 0.5);
        }
        set_colour(cr, kMuted);
        set_font(cr, kLabelSize);
        draw_text(cr, f.x_caption, f.map_x + f.map_w / 2.0,
                  bottom + kTickLen + 3.0 + kTickSize + 6.0, 0.5, 0.0);
        draw_text_rotated(cr, f.y_caption, kPad, f.map_y + f.map_h / 2.0, 0.5, 0.0,
                          -3.14159265358979323846 / 2.0);
    }
    cairo_restore(cr);
}

/// Fills every maximal horizontal run of cells with pred(x, y) as one path (one fill call).
template <typename Pred>
void fill_runs(cairo_t* cr, const Frame& f, Rgb colour, Pred pred) {
    cairo_new_path(cr);
    bool any = false;
    for (std::int32_t y = 0; y < f.rows; ++y) {
        std::int32_t x = 0;
        while (x < f.cols) {
            if (!pred(x, y)) {
                ++x;
                continue;
            }
            const std::int32_t x0 = x;
            while (x < f.cols && pred(x, y)) ++x;
            cairo_rectangle(cr, f.map_x + x0 * f.cp, f.map_y + y * f.cp, (x - x0) * f.cp, f.cp);
            any = true;
        }
    }
    if (any) {
        set_colour(cr, colour);
        cairo_fill(cr);
    }
    cairo_new_path(cr);
}

void draw_grid_lines(cairo_t* cr, const Frame& f) {
    cairo_save(cr);
    cairo_new_path(cr);
    // Offset by half a pixel so 1-px lines are crisp on integer cell edges.
    for (std::int32_t c = 1; c < f.cols; ++c) {
        const double x = std::floor(f.map_x + c * f.cp) + 0.5;
        cairo_move_to(cr, x, f.map_y);
        cairo_line_to(cr, x, f.map_y + f.map_h);
    }
    for (std::int32_t r = 1; r < f.rows; ++r) {
        const double y = std::floor(f.map_y + r * f.cp) + 0.5;
        cairo_move_to(cr, f.map_x, y);
        cairo_line_to(cr, f.map_x + f.map_w, y);
    }
    cairo_set_line_width(cr, 1.0);
    set_colour(cr, {0.0, 0.0, 0.0}, 0.13);
    cairo_stroke(cr);
    cairo_restore(cr);
}

/// "(x, y)" (saco::to_string(Cell) trips a GCC 12 -Wrestrict false positive when inlined here).
std::string cell_text(Cell c) {
    std::string s = "(";
    s += std::to_string(c.x);
    s += ", ";
    s += std::to_string(c.y);
    s += ')';
    return s;
}

/// The dash style of each layer: dashed layers take styles 0, 1, 2 ... in order.
std::vector<int> dash_styles(const std::vector<PathLayer>& paths) {
    std::vector<int> styles;
    int next = 0;
    for (const PathLayer& layer : paths) styles.push_back(layer.dashed ? next++ : 0);
    return styles;
}

std::vector<LegendEntry> map_legend(const MapPicture& p, bool any_obstacle, bool any_margin,
                                    bool any_unknown, bool any_cost) {
    std::vector<LegendEntry> entries;
    const std::vector<int> styles = dash_styles(p.paths);
    for (std::size_t i = 0; i < p.paths.size(); ++i) {
        const PathLayer& layer = p.paths[i];
        if (layer.label.empty()) continue;
        LegendEntry e;
        e.kind = LegendEntry::Kind::Line;
        e.label = layer.label;
        e.colour = layer.colour.value_or(palette_colour(i));
        e.dashed = layer.dashed;
        e.markers = layer.markers;
        e.dash_style = styles[i];
        entries.push_back(e);
    }
    if (p.start) {
        entries.push_back(
            {LegendEntry::Kind::Disc, "start " + cell_text(*p.start), kStart, false, false, "S"});
    }
    if (p.goal) {
        entries.push_back(
            {LegendEntry::Kind::Disc, "goal " + cell_text(*p.goal), kGoal, false, false, "G"});
    }
    if (any_obstacle) {
        entries.push_back({LegendEntry::Kind::Swatch, "obstacle", kObstacle, false, false, ""});
    }
    if (any_margin) {
        entries.push_back(
            {LegendEntry::Kind::Swatch, "inflation margin", kMargin, false, false, ""});
    }
    if (any_unknown) {
        entries.push_back({LegendEntry::Kind::Swatch, "unknown", kUnknown, false, false, ""});
    }
    if (any_cost) {
        entries.push_back({LegendEntry::Kind::Swatch, "cost 1-252 (deeper: costlier)", kCostly,
                           false, false, ""});
    }
    return entries;
}

const Grid& checked_grid(const MapPicture& p) {
    if (p.grid == nullptr || p.grid->width() <= 0 || p.grid->height() <= 0) {
        throw ConfigError("map picture: no grid given");
    }
    if (p.original != nullptr &&
        (p.original->width() != p.grid->width() || p.original->height() != p.grid->height())) {
        throw ConfigError("map picture: original grid is " + std::to_string(p.original->width()) +
                          "x" + std::to_string(p.original->height()) + ", inflated grid is " +
                          std::to_string(p.grid->width()) + "x" + std::to_string(p.grid->height()));
    }
    if (p.costs != nullptr &&
        (p.costs->width() != p.grid->width() || p.costs->height() != p.grid->height())) {
        throw ConfigError("map picture: cost layer is " + std::to_string(p.costs->width()) + "x" +
                          std::to_string(p.costs->height()) + ", grid is " +
                          std::to_string(p.grid->width()) + "x" + std::to_string(p.grid->height()));
    }
    if (p.unknown != nullptr && !p.unknown->empty() &&
        static_cast<std::int64_t>(p.unknown->size()) != p.grid->size()) {
        throw ConfigError("map picture: " + std::to_string(p.unknown->size()) +
                          " unknown flags for a " + std::to_string(p.grid->width()) + "x" +
                          std::to_string(p.grid->height()) + " grid");
    }
    return *p.grid;
}

struct MapPlan {
    Frame frame;
    std::vector<LegendEntry> legend;
};

MapPlan plan_map(const MapPicture& p) {
    const Grid& grid = checked_grid(p);
    const double cp = resolve_cell_px(p.cell_px, grid, "map picture", p.max_px);
    const auto& g = grid.data();
    bool any_obstacle = false;
    bool any_margin = false;
    if (p.original == nullptr) {
        any_obstacle = std::find(g.begin(), g.end(), 1) != g.end();
    } else {
        const auto& o = p.original->data();
        for (std::size_t i = 0; i < g.size(); ++i) {
            any_obstacle = any_obstacle || o[i] != 0;
            any_margin = any_margin || (g[i] != 0 && o[i] == 0);
        }
    }
    bool any_unknown = false;
    if (p.unknown != nullptr && !p.unknown->empty()) {
        const auto& u = *p.unknown;
        any_unknown =
            std::find_if(u.begin(), u.end(), [](std::uint8_t v) { return v != 0; }) != u.end();
    }
    bool any_cost = false;
    if (p.costs != nullptr) {
        const auto& c = p.costs->data();
        for (std::size_t i = 0; i < g.size() && !any_cost; ++i)
            any_cost = g[i] == 0 && c[i] > kFreeCost && c[i] <= kMaxTraversableCost;
    }
    MapPlan plan;
    plan.legend = map_legend(p, any_obstacle, any_margin, any_unknown, any_cost);
    Measurer m;
    const ImageSize side = legend_size(m.get(), plan.legend);
    plan.frame = layout_frame(m.get(), grid.width(), grid.height(), cp, p.axes, p.title, side,
                              "map picture", p.frame);
    // max_px bounds the whole picture: take the axes, title and legend off and fit the cells.
    for (int round = 0; round < 3 && p.cell_px == 0.0 && p.max_px > 0; ++round) {
        const Frame& f = plan.frame;
        if (std::max(f.size.width, f.size.height) <= p.max_px) break;
        const double room_w = p.max_px - (f.size.width - f.map_w);
        const double room_h = p.max_px - (f.size.height - f.map_h);
        const double fit = std::min(room_w / grid.width(), room_h / grid.height());
        const double next = std::max(1e-3, std::min(fit, f.cp * 0.98));
        plan.frame = layout_frame(m.get(), grid.width(), grid.height(), next, p.axes, p.title, side,
                                  "map picture", p.frame);
    }
    return plan;
}

/// One layer's line in pixels, stroked in pieces of equal width: where later layers run the
/// same segment, this one is `step` wider per later layer, so it shows as a border around them.
struct PathStroke {
    std::vector<std::vector<Point>> pieces;  ///< pixel polylines
    std::vector<double> widths;              ///< one per piece
    std::vector<double> offsets;             ///< dash offset at each piece's start (pixels)
    std::vector<Point> dots;                 ///< single finite points between gaps
};

PathStroke path_stroke(const Frame& f, const std::vector<Point>& points,
                       const std::vector<int>& later, double base, double step) {
    PathStroke out;
    const auto finite = [](Point p) { return std::isfinite(p.x) && std::isfinite(p.y); };
    const auto px = [&](Point p) { return Point{cell_x(f, p.x), cell_y(f, p.y)}; };
    double along = 0.0;
    int current = -1;  // rank of the open piece; -1: none open
    for (std::size_t k = 0; k < points.size(); ++k) {
        const bool seg = k + 1 < points.size() && finite(points[k]) && finite(points[k + 1]);
        if (!seg) {
            const bool alone = finite(points[k]) && (k == 0 || !finite(points[k - 1])) &&
                               (k + 1 >= points.size() || !finite(points[k + 1]));
            if (alone) out.dots.push_back(px(points[k]));
            current = -1;
            continue;
        }
        const Point a = px(points[k]);
        const Point b = px(points[k + 1]);
        if (later[k] != current) {
            out.pieces.push_back({a});
            out.widths.push_back(base + step * later[k]);
            out.offsets.push_back(along);
            current = later[k];
        }
        out.pieces.back().push_back(b);
        along += std::hypot(b.x - a.x, b.y - a.y);
    }
    return out;
}

void draw_paths(cairo_t* cr, const Frame& f, const std::vector<PathLayer>& paths) {
    const std::size_t n = paths.size();
    const double base = std::clamp(f.cp * 0.2, 2.0, 6.0);
    std::vector<std::vector<Point>> lines;
    for (const PathLayer& layer : paths) lines.push_back(layer.points);
    const std::vector<std::vector<int>> later = later_overlaps(lines);
    // 1.5 px or more of each earlier line on both sides of a later one over it, less where so
    // many coincide that their band would pass about a cell (and 48 px).
    int most = 0;
    for (const auto& l : later) {
        for (int r : l) most = std::max(most, r);
    }
    const double widest = std::max(base + 2.0 * most, std::min(48.0, 1.2 * f.cp));
    const double step =
        most > 0 ? std::min(std::max(3.0, 0.8 * base), (widest - base) / most) : 0.0;
    std::vector<PathStroke> strokes;
    for (std::size_t i = 0; i < n; ++i) {
        strokes.push_back(path_stroke(f, paths[i].points, later[i], base, step));
    }
    const std::vector<int> styles = dash_styles(paths);
    const auto stroke_pieces = [&](std::size_t i, double extra, bool casing) {
        const PathStroke& s = strokes[i];
        for (std::size_t k = 0; k < s.pieces.size(); ++k) {
            cairo_new_path(cr);
            cairo_move_to(cr, s.pieces[k][0].x, s.pieces[k][0].y);
            for (std::size_t j = 1; j < s.pieces[k].size(); ++j) {
                cairo_line_to(cr, s.pieces[k][j].x, s.pieces[k][j].y);
            }
            const double w = s.widths[k];
            cairo_set_line_width(cr, casing ? w + extra * std::max(1.0, 0.35 * base) : w);
            if (paths[i].dashed) set_dash_style(cr, styles[i], base, s.offsets[k]);
            cairo_stroke(cr);
            cairo_set_dash(cr, nullptr, 0, 0.0);
        }
    };
    cairo_save(cr);
    cairo_rectangle(cr, f.map_x, f.map_y, f.map_w, f.map_h);
    cairo_clip(cr);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    // White casings first, under every line, to lift paths off dark obstacles.
    for (std::size_t i = 0; i < n; ++i) {
        set_colour(cr, kWhite, 0.85);
        stroke_pieces(i, 2.0, true);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const PathLayer& layer = paths[i];
        const Rgb colour = layer.colour.value_or(palette_colour(i));
        const double w = base;
        set_colour(cr, colour);
        stroke_pieces(i, 0.0, false);
        for (const Point& d : strokes[i].dots) {
            cairo_new_path(cr);
            cairo_arc(cr, d.x, d.y, w * 1.2, 0.0, 6.2831853);
            cairo_fill(cr);
        }
        if (layer.markers) {
            const double r = std::max(2.5, 0.9 * w);
            cairo_set_line_width(cr, 1.0);
            for (const Point& q : layer.points) {
                if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
                cairo_new_path(cr);
                cairo_arc(cr, cell_x(f, q.x), cell_y(f, q.y), r, 0.0, 6.2831853);
                set_colour(cr, colour);
                cairo_fill_preserve(cr);
                set_colour(cr, kWhite);
                cairo_stroke(cr);
            }
        }
    }
    cairo_restore(cr);
}

constexpr Rgb kClassColours[4] = {kWhite, kMargin, kUnknown, kObstacle};

std::uint32_t pixel_of(Rgb c) {
    auto byte = [](double v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    };
    return (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

/// An image surface to write pixels into, or null with `cr` put in the error state (cairo could
/// not make it: too large, out of memory), so the picture reports the failure when written.
SurfacePtr writable_image(cairo_t* cr, cairo_format_t format, int width, int height) {
    SurfacePtr image(cairo_image_surface_create(format, width, height));
    if (cairo_surface_status(image.get()) != CAIRO_STATUS_SUCCESS) {
        cairo_set_source_surface(cr, image.get(), 0.0, 0.0);
        return nullptr;
    }
    cairo_surface_flush(image.get());
    return image;
}

/// Cells smaller than a pixel: each pixel of the map area takes the strongest class of the
/// cells that fall in it (an obstacle anywhere in a block shows), painted 1:1 from an image.
template <typename ClassOf>
void paint_classes(cairo_t* cr, const Frame& f, ClassOf class_of, bool clear_free = false) {
    const int iw = std::max(1, static_cast<int>(f.map_w));
    const int ih = std::max(1, static_cast<int>(f.map_h));
    std::vector<std::uint8_t> best(static_cast<std::size_t>(iw) * ih, 0);
    for (std::int32_t y = 0; y < f.rows; ++y) {
        const int py = std::min(ih - 1, static_cast<int>(y * f.cp));
        std::uint8_t* row = best.data() + static_cast<std::size_t>(py) * iw;
        const std::size_t base = static_cast<std::size_t>(y) * f.cols;
        for (std::int32_t x = 0; x < f.cols; ++x) {
            const std::uint8_t k = class_of(base + x);
            const int px = std::min(iw - 1, static_cast<int>(x * f.cp));
            row[px] = std::max(row[px], k);
        }
    }
    // Over a cost shading, free pixels are left transparent so the shading shows.
    SurfacePtr image =
        writable_image(cr, clear_free ? CAIRO_FORMAT_ARGB32 : CAIRO_FORMAT_RGB24, iw, ih);
    if (!image) return;
    unsigned char* data = cairo_image_surface_get_data(image.get());
    const int stride = cairo_image_surface_get_stride(image.get());
    std::uint32_t colours[4];
    for (int k = 0; k < 4; ++k)
        colours[k] = pixel_of(kClassColours[k]) | (clear_free ? 0xff000000u : 0u);
    if (clear_free) colours[0] = 0;
    for (int y = 0; y < ih; ++y) {
        auto* row = reinterpret_cast<std::uint32_t*>(data + y * stride);
        const std::uint8_t* b = best.data() + static_cast<std::size_t>(y) * iw;
        for (int x = 0; x < iw; ++x) row[x] = colours[b[x]];
    }
    cairo_surface_mark_dirty(image.get());
    cairo_save(cr);
    cairo_set_source_surface(cr, image.get(), f.map_x, f.map_y);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_rectangle(cr, f.map_x, f.map_y, iw, ih);
    cairo_fill(cr);
    cairo_restore(cr);
}

/// Paints `image` (just written) over the map area, scaled by (sx, sy), each pixel a block.
void paint_scaled(cairo_t* cr, const Frame& f, cairo_surface_t* image, double sx, double sy) {
    cairo_surface_mark_dirty(image);
    cairo_save(cr);
    cairo_rectangle(cr, f.map_x, f.map_y, f.map_w, f.map_h);
    cairo_clip(cr);
    cairo_translate(cr, f.map_x, f.map_y);
    cairo_scale(cr, sx, sy);
    cairo_set_source_surface(cr, image, 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_restore(cr);
}

/// The shade of a free cell of cost c (1-252): white blended towards kCostly by c / 252.
Rgb cost_shade(std::uint8_t c) {
    const double t = static_cast<double>(c) / static_cast<double>(kMaxTraversableCost);
    return {1.0 + t * (kCostly.r - 1.0), 1.0 + t * (kCostly.g - 1.0), 1.0 + t * (kCostly.b - 1.0)};
}

/// The cost layer's free cells, one image pixel a cell, scaled onto the map area (nearest cell).
void paint_costs(cairo_t* cr, const Frame& f, const Grid& grid, const CostLayer& costs) {
    const int w = grid.width(), h = grid.height();
    SurfacePtr image = writable_image(cr, CAIRO_FORMAT_RGB24, w, h);
    if (!image) return;
    unsigned char* data = cairo_image_surface_get_data(image.get());
    const int stride = cairo_image_surface_get_stride(image.get());
    std::uint32_t shades[kMaxTraversableCost + 1];
    for (int c = 0; c <= kMaxTraversableCost; ++c)
        shades[c] = pixel_of(cost_shade(static_cast<std::uint8_t>(c)));
    const auto& g = grid.data();
    const auto& v = costs.data();
    for (int y = 0; y < h; ++y) {
        auto* row = reinterpret_cast<std::uint32_t*>(data + y * stride);
        const std::size_t base = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (int x = 0; x < w; ++x) {
            const std::uint8_t c = v[base + static_cast<std::size_t>(x)];
            row[x] = g[base + static_cast<std::size_t>(x)] == 0 && c <= kMaxTraversableCost
                         ? shades[c]
                         : shades[0];
        }
    }
    paint_scaled(cr, f, image.get(), f.map_w / w, f.map_h / h);
}

void draw_map(cairo_t* cr, const MapPicture& p, const MapPlan& plan) {
    const Frame& f = plan.frame;
    const Grid& grid = *p.grid;
    const auto& g = grid.data();
    const std::uint8_t* o = p.original != nullptr ? p.original->data().data() : nullptr;
    const auto w = static_cast<std::size_t>(grid.width());
    auto at = [w](std::int32_t x, std::int32_t y) {
        return static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
    };
    draw_title(cr, f, p.title);
    cairo_rectangle(cr, f.map_x, f.map_y, f.map_w, f.map_h);
    set_colour(cr, kWhite);
    cairo_fill(cr);
    const std::uint8_t* u =
        p.unknown != nullptr && !p.unknown->empty() ? p.unknown->data() : nullptr;
    // 0 free, 1 inflation margin, 2 unknown (blocked or not: a map blocks unknown cells by
    // default, and they are not obstacles), 3 obstacle: the strongest class wins a pixel.
    auto cell_class = [&](std::size_t i) -> std::uint8_t {
        if (u != nullptr && u[i] != 0) return 2;
        if (o != nullptr ? o[i] != 0 : g[i] != 0) return 3;
        if (g[i] != 0) return 1;
        return 0;
    };
    if (p.costs != nullptr) paint_costs(cr, f, grid, *p.costs);
    if (f.cp < 1.0) {
        paint_classes(cr, f, cell_class, p.costs != nullptr);
    } else {
        for (std::uint8_t k = 1; k <= 3; ++k) {
            fill_runs(cr, f, kClassColours[k],
                      [&](std::int32_t x, std::int32_t y) { return cell_class(at(x, y)) == k; });
        }
    }
    if (p.grid_lines && f.cp >= 6.0) draw_grid_lines(cr, f);
    draw_frame(cr, f);
    draw_paths(cr, f, p.paths);
    const double radius = std::clamp(f.cp * 0.42, 7.0, 14.0);
    if (p.start && grid.in_bounds(*p.start)) {
        draw_disc(cr, cell_x(f, p.start->x), cell_y(f, p.start->y), radius, kStart, "S");
    }
    if (p.goal && grid.in_bounds(*p.goal)) {
        draw_disc(cr, cell_x(f, p.goal->x), cell_y(f, p.goal->y), radius, kGoal, "G");
    }
    draw_legend(cr, plan.legend, f.side_x, f.side_y);
}

Metadata map_metadata(const MapPicture& p, const MapPlan& plan) {
    const std::vector<LegendEntry>& legend = plan.legend;
    Metadata meta;
    meta.title = p.title.empty() ? "map" : p.title;
    meta.labels.push_back(std::to_string(p.grid->width()) + "x" + std::to_string(p.grid->height()) +
                          " grid");
    for (const auto& e : legend) meta.labels.push_back(e.label);
    if (p.axes) {
        // Tick labels and captions (SVG text is drawn as outlines).
        const Frame& f = plan.frame;
        meta.labels.push_back(f.x_caption);
        meta.labels.push_back(f.y_caption);
        std::string xs = "x ticks:", ys = "y ticks:";
        for (const Tick& t : f.x_ticks) xs += " " + t.label;
        for (const Tick& t : f.y_ticks) ys += " " + t.label;
        meta.labels.push_back(xs);
        meta.labels.push_back(ys);
    }
    return meta;
}

void write_map(const MapPicture& p, const std::string& path, Format format) {
    const MapPlan plan = plan_map(p);
    render(
        path, format, plan.frame.size, [&](cairo_t* cr) { draw_map(cr, p, plan); },
        map_metadata(p, plan));
}

// --- heat map -----------------------------------------------------------------------------------

constexpr double kBarWidth = 18.0;

struct HeatPlan {
    Frame frame;
    double lo = 0.0, hi = 1.0;  ///< colour range (log10 values when log_scale)
    bool any_value = false;
    bool any_missing = false;
    bool any_obstacle = false;
    double bar_h = 0.0;
    std::vector<double> ticks;  ///< in value units
    double tick_step = 1.0;
    std::vector<LegendEntry> legend;
};

/// The colour coordinate of a value: the value or its log10; NaN when it has no colour.
double heat_coord(double v, bool log_scale) {
    if (!std::isfinite(v)) return std::nan("");
    if (log_scale) return v > 0.0 ? std::log10(v) : std::nan("");
    return v;
}

std::string heat_label(const HeatMap& h, const HeatPlan& plan, double t) {
    return format_tick(t, h.log_scale ? t : plan.tick_step);
}

ImageSize colour_bar_size(cairo_t* m, const HeatMap& h, const HeatPlan& plan) {
    set_font(m, kTickSize);
    double label_w = 0.0;
    for (double t : plan.ticks) label_w = std::max(label_w, text_width(m, heat_label(h, plan, t)));
    set_font(m, kLabelSize);
    const double caption_w = text_width(m, h.value_label);
    const ImageSize legend = legend_size(m, plan.legend);
    const double w = std::max(
        {caption_w, kBarWidth + kTickLen + 4.0 + label_w, static_cast<double>(legend.width)});
    const double caption_h = h.value_label.empty() ? 0.0 : kLabelSize + 10.0;
    return {static_cast<int>(std::ceil(w)),
            static_cast<int>(std::ceil(caption_h + plan.bar_h + 14.0 + legend.height))};
}

HeatPlan plan_heat(const HeatMap& h) {
    if (h.grid == nullptr || h.grid->width() <= 0 || h.grid->height() <= 0) {
        throw ConfigError("heat map: no grid given");
    }
    const Grid& grid = *h.grid;
    if (static_cast<std::int64_t>(h.values.size()) != grid.size()) {
        throw ConfigError("heat map: " + std::to_string(h.values.size()) + " values for a " +
                          std::to_string(grid.width()) + "x" + std::to_string(grid.height()) +
                          " grid (" + std::to_string(grid.size()) + " cells)");
    }
    const double cp = resolve_cell_px(h.cell_px, grid, "heat map");
    HeatPlan plan;
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    const auto& g = grid.data();
    for (std::size_t i = 0; i < g.size(); ++i) {
        if (g[i] != 0) {
            plan.any_obstacle = true;
            continue;
        }
        const double c = heat_coord(h.values[i], h.log_scale);
        if (std::isnan(c)) {
            plan.any_missing = true;
            continue;
        }
        plan.any_value = true;
        lo = std::min(lo, c);
        hi = std::max(hi, c);
    }
    if (plan.any_value) {
        plan.lo = lo;
        plan.hi = hi;
    }
    // Ticks inside the colour range, in value units.
    if (plan.any_value) {
        if (h.log_scale) {
            plan.ticks = log_ticks(std::pow(10.0, plan.lo), std::pow(10.0, plan.hi));
            if (plan.ticks.empty()) plan.ticks.push_back(std::pow(10.0, plan.lo));
        } else if (plan.hi > plan.lo) {
            const NiceScale s = nice_scale(plan.lo, plan.hi, 6);
            plan.tick_step = s.step;
            const double eps = s.step * 1e-9;
            for (double t : s.ticks) {
                if (t >= plan.lo - eps && t <= plan.hi + eps) plan.ticks.push_back(t);
            }
        } else {
            plan.ticks.push_back(plan.lo);
            plan.tick_step = plan.lo == 0.0 ? 1.0 : std::abs(plan.lo) / 10.0;
        }
    }
    if (plan.any_obstacle) {
        plan.legend.push_back({LegendEntry::Kind::Swatch, "obstacle", kObstacle, false, false, ""});
    }
    if (plan.any_missing || !plan.any_value) {
        plan.legend.push_back({LegendEntry::Kind::Swatch,
                               h.no_value_label.empty() ? "no value" : h.no_value_label, kNoValue,
                               false, false, ""});
    }
    if (h.start) {
        plan.legend.push_back(
            {LegendEntry::Kind::Disc, "start " + cell_text(*h.start), kStart, false, false, "S"});
    }
    if (h.goal) {
        plan.legend.push_back(
            {LegendEntry::Kind::Disc, "goal " + cell_text(*h.goal), kGoal, false, false, "G"});
    }
    const double map_h = grid.height() * cp;
    plan.bar_h = plan.any_value ? std::clamp(map_h * 0.8, 140.0, 360.0) : 0.0;
    Measurer m;
    plan.frame = layout_frame(m.get(), grid.width(), grid.height(), cp, true, h.title,
                              colour_bar_size(m.get(), h, plan), "heat map");
    return plan;
}

Rgb heat_colour(const HeatMap& h, const HeatPlan& plan, std::size_t i) {
    if (h.grid->data()[i] != 0) return kObstacle;
    const double c = heat_coord(h.values[i], h.log_scale);
    if (std::isnan(c)) return kNoValue;
    return viridis(plan.hi > plan.lo ? (c - plan.lo) / (plan.hi - plan.lo) : 0.5);
}

/// Paints the cells from an image surface: k x k pixels per cell, scaled to the frame.
/// Pre-scaling keeps SVG viewers (which smooth embedded images) sharp.
void paint_cells(cairo_t* cr, const HeatMap& h, const HeatPlan& plan) {
    const Frame& f = plan.frame;
    int k = std::max(1, static_cast<int>(std::ceil(f.cp)));
    while (k > 1 && static_cast<double>(f.cols) * k * f.rows * k > 4096.0 * 4096.0) --k;
    const int iw = f.cols * k;
    const int ih = f.rows * k;
    SurfacePtr image = writable_image(cr, CAIRO_FORMAT_RGB24, iw, ih);
    if (!image) return;
    unsigned char* data = cairo_image_surface_get_data(image.get());
    const int stride = cairo_image_surface_get_stride(image.get());
    auto byte = [](double v) {
        return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    };
    for (std::int32_t y = 0; y < f.rows; ++y) {
        for (std::int32_t x = 0; x < f.cols; ++x) {
            const Rgb c = heat_colour(h, plan, static_cast<std::size_t>(y) * f.cols + x);
            const std::uint32_t px = (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
            for (int dy = 0; dy < k; ++dy) {
                auto* row = reinterpret_cast<std::uint32_t*>(data + (y * k + dy) * stride);
                std::fill(row + x * k, row + (x + 1) * k, px);
            }
        }
    }
    paint_scaled(cr, f, image.get(), f.cp / k, f.cp / k);
}

void draw_colour_bar(cairo_t* cr, const HeatMap& h, const HeatPlan& plan) {
    const Frame& f = plan.frame;
    double y = f.side_y;
    const double x = f.side_x;
    if (!h.value_label.empty()) {
        set_colour(cr, kInk);
        set_font(cr, kLabelSize);
        draw_text(cr, h.value_label, x, y, 0.0, 0.0);
        y += kLabelSize + 10.0;
    }
    if (plan.any_value) {
        // Vertical gradient: high values on top.
        PatternPtr gradient(cairo_pattern_create_linear(0.0, y + plan.bar_h, 0.0, y));
        for (int i = 0; i <= 20; ++i) {
            const double t = i / 20.0;
            const Rgb c = viridis(plan.hi > plan.lo ? t : 0.5);
            cairo_pattern_add_color_stop_rgb(gradient.get(), t, c.r, c.g, c.b);
        }
        cairo_rectangle(cr, x, y, kBarWidth, plan.bar_h);
        cairo_set_source(cr, gradient.get());
        cairo_fill(cr);
        cairo_rectangle(cr, x - 0.5, y - 0.5, kBarWidth + 1.0, plan.bar_h + 1.0);
        set_colour(cr, kInk);
        cairo_set_line_width(cr, 1.0);
        cairo_stroke(cr);
        set_font(cr, kTickSize);
        for (double t : plan.ticks) {
            const double c = heat_coord(t, h.log_scale);
            const double frac = plan.hi > plan.lo ? (c - plan.lo) / (plan.hi - plan.lo) : 0.5;
            const double ty = y + plan.bar_h * (1.0 - frac);
            cairo_move_to(cr, x + kBarWidth, ty);
            cairo_line_to(cr, x + kBarWidth + kTickLen, ty);
            cairo_stroke(cr);
            draw_text(cr, heat_label(h, plan, t), x + kBarWidth + kTickLen + 3.0, ty, 0.0, 0.5);
        }
        y += plan.bar_h + 14.0;
    }
    draw_legend(cr, plan.legend, x, y);
}

void write_heat(const HeatMap& h, const std::string& path, Format format) {
    const HeatPlan plan = plan_heat(h);
    Metadata meta;
    meta.title = h.title.empty() ? "heat map" : h.title;
    meta.labels.push_back(h.value_label);
    for (const auto& e : plan.legend) meta.labels.push_back(e.label);
    render(
        path, format, plan.frame.size,
        [&](cairo_t* cr) {
            draw_title(cr, plan.frame, h.title);
            paint_cells(cr, h, plan);
            draw_frame(cr, plan.frame);
            const Frame& f = plan.frame;
            const double radius = std::clamp(f.cp * 0.42, 7.0, 14.0);
            if (h.start && h.grid->in_bounds(*h.start)) {
                draw_disc(cr, cell_x(f, h.start->x), cell_y(f, h.start->y), radius, kStart, "S");
            }
            if (h.goal && h.grid->in_bounds(*h.goal)) {
                draw_disc(cr, cell_x(f, h.goal->x), cell_y(f, h.goal->y), radius, kGoal, "G");
            }
            draw_colour_bar(cr, h, plan);
        },
        meta);
}

}  // namespace

namespace plot_module {

double map_cell_px(const MapPicture& picture) { return plan_map(picture).frame.cp; }

ImageSize map_picture_size(const MapPicture& picture) { return plan_map(picture).frame.size; }

void write_map_png(const MapPicture& picture, const std::string& path) {
    write_map(picture, path, Format::Png);
}

void write_map_svg(const MapPicture& picture, const std::string& path) {
    write_map(picture, path, Format::Svg);
}

void write_heat_map_png(const HeatMap& map, const std::string& path) {
    write_heat(map, path, Format::Png);
}

void write_heat_map_svg(const HeatMap& map, const std::string& path) {
    write_heat(map, path, Format::Svg);
}

}  // namespace plot_module

}  // namespace saco
