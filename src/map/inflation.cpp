#include "saco/map/inflation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "inflation_detail.hpp"
#include "lower_envelope.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/stop_condition.hpp"

namespace saco {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// Obstacle coordinates farther than this from the map (in cells) are refused: beyond it the
/// geometry below loses all precision and the int64 conversions could overflow.
constexpr double kMaxCoordinateCells = 1e12;
constexpr double kSnap = 1e-9;

double snap(double v) {
    const double r = std::nearbyint(v);
    return std::abs(v - r) <= kSnap ? r : v;
}

/// Map units -> cell units: u grows east from min_x, v grows south from max_y; cell (c, r) is
/// the open square (c, c+1) x (r, r+1).
struct Frame {
    double min_x, max_y, s;
    double u(double x) const { return snap((x - min_x) / s); }
    double v(double y) const { return snap((max_y - y) / s); }
};

/// Clamps a finite double into [lo, hi] before converting, so the conversion is defined.
std::int32_t clamp_index(double value, std::int32_t lo, std::int32_t hi) {
    if (!(value > lo)) return lo;
    if (!(value < hi)) return hi;
    return static_cast<std::int32_t>(value);
}

/// True when the closed segment (u0,v0)-(u1,v1) meets the open square (c,c+1) x (r,r+1)
/// (Liang-Barsky clipping with strict inequalities).
bool segment_meets_open_square(double u0, double v0, double u1, double v1, double c, double r) {
    double lo = -kInf, hi = kInf;
    const auto clip = [&](double p0, double d, double a, double b) {
        if (d == 0.0) {
            if (!(p0 > a && p0 < b)) hi = -kInf;  // parallel and outside (or on the border)
            return;
        }
        double t0 = (a - p0) / d, t1 = (b - p0) / d;
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
    };
    clip(u0, u1 - u0, c, c + 1.0);
    clip(v0, v1 - v0, r, r + 1.0);
    // The open t-interval (lo, hi) must meet the closed [0, 1].
    return lo < hi && lo < 1.0 && hi > 0.0;
}

struct Edge {
    double u0, v0, u1, v1;
    std::int32_t row_lo, row_hi;  // rows whose open strip (r, r+1) the edge's v-range meets
};

void rasterize_polygon(const Polygon& poly, const Frame& f, Grid& grid, WorkPoll& poll) {
    const std::int32_t w = grid.width(), h = grid.height();
    std::vector<Edge> edges;
    const std::size_t n = poly.vertices.size();
    edges.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Point a = poly.vertices[i], b = poly.vertices[(i + 1) % n];
        Edge e{f.u(a.x), f.v(a.y), f.u(b.x), f.v(b.y), 0, 0};
        const double vmin = std::min(e.v0, e.v1), vmax = std::max(e.v0, e.v1);
        const double lo = std::floor(vmin), hi = std::ceil(vmax) - 1.0;
        if (hi < 0.0 || lo > h - 1 || std::max(lo, 0.0) > std::min(hi, h - 1.0)) continue;
        e.row_lo = clamp_index(lo, 0, h - 1);
        e.row_hi = clamp_index(hi, 0, h - 1);
        edges.push_back(e);
    }
    if (edges.empty()) return;
    std::sort(edges.begin(), edges.end(),
              [](const Edge& a, const Edge& b) { return a.row_lo < b.row_lo; });
    std::int32_t last_row = 0;
    for (const Edge& e : edges) last_row = std::max(last_row, e.row_hi);

    std::vector<const Edge*> active;
    std::vector<double> crossings;
    std::size_t next = 0;
    for (std::int32_t r = edges.front().row_lo; r <= last_row; ++r) {
        std::int64_t work = 1;
        while (next < edges.size() && edges[next].row_lo <= r) active.push_back(&edges[next++]);
        std::erase_if(active, [r](const Edge* e) { return e->row_hi < r; });
        const double rd = r;
        // Cells that an edge passes through (boundary of the polygon inside the open square).
        for (const Edge* e : active) {
            double umin = std::min(e->u0, e->u1), umax = std::max(e->u0, e->u1);
            if (e->v0 != e->v1) {
                double ta = std::clamp((rd - e->v0) / (e->v1 - e->v0), 0.0, 1.0);
                double tb = std::clamp((rd + 1.0 - e->v0) / (e->v1 - e->v0), 0.0, 1.0);
                const double ua = e->u0 + ta * (e->u1 - e->u0);
                const double ub = e->u0 + tb * (e->u1 - e->u0);
                umin = std::min(ua, ub);
                umax = std::max(ua, ub);
            }
            const std::int32_t c_lo = clamp_index(std::floor(umin) - 1.0, 0, w - 1);
            const std::int32_t c_hi = clamp_index(std::floor(umax) + 1.0, 0, w - 1);
            if (std::floor(umax) + 1.0 < 0.0 || std::floor(umin) - 1.0 > w - 1) continue;
            work += c_hi - c_lo + 1;
            for (std::int32_t c = c_lo; c <= c_hi; ++c) {
                if (grid.is_blocked({c, r})) continue;
                if (segment_meets_open_square(e->u0, e->v0, e->u1, e->v1, c, rd)) {
                    grid.set_blocked({c, r});
                }
            }
        }
        // Cells whose centre is inside (even-odd rule on the row's centre line). A centre lying
        // exactly on an edge was caught above.
        const double vc = rd + 0.5;
        crossings.clear();
        for (const Edge* e : active) {
            if ((e->v0 > vc) != (e->v1 > vc)) {
                crossings.push_back(e->u0 + (vc - e->v0) * (e->u1 - e->u0) / (e->v1 - e->v0));
            }
        }
        std::sort(crossings.begin(), crossings.end());
        for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
            // Centres c + 0.5 strictly between the two crossings.
            const double first = std::floor(crossings[i] - 0.5) + 1.0;
            const double last = std::ceil(crossings[i + 1] - 0.5) - 1.0;
            if (last < 0.0 || first > w - 1 || first > last) continue;
            const std::int32_t c_hi = clamp_index(last, 0, w - 1);
            const std::int32_t c_lo = clamp_index(first, 0, w - 1);
            work += c_hi - c_lo + 1;
            for (std::int32_t c = c_lo; c <= c_hi; ++c) {
                grid.set_blocked({c, r});
            }
        }
        // The work of a row grows with its active edges and filled cells: a few kilobytes of
        // scene can describe polygons whose filling costs minutes.
        if (poll(work + static_cast<std::int64_t>(active.size() + crossings.size()))) return;
    }
}

void rasterize_circle(const Circle& circle, const Frame& f, Grid& grid, WorkPoll& poll) {
    const std::int32_t w = grid.width(), h = grid.height();
    const double cu = f.u(circle.centre.x), cv = f.v(circle.centre.y);
    const double rc = snap(circle.radius / f.s);
    const double r2 = rc * rc;
    const double row_lo = std::floor(cv - rc), row_hi = std::ceil(cv + rc) - 1.0;
    if (row_hi < 0.0 || row_lo > h - 1) return;
    const std::int32_t r_end = clamp_index(row_hi, 0, h - 1);
    for (std::int32_t r = clamp_index(row_lo, 0, h - 1); r <= r_end; ++r) {
        const double dy = std::max({0.0, r - cv, cv - (r + 1.0)});
        if (dy >= rc) continue;
        const double half = std::sqrt(r2 - dy * dy);
        // sqrt is inexact: widen by a cell and decide each candidate exactly.
        const double c_lo = std::floor(cu - half) - 1.0, c_hi = std::ceil(cu + half);
        if (c_hi < 0.0 || c_lo > w - 1) continue;
        const std::int32_t c_end = clamp_index(c_hi, 0, w - 1);
        const std::int32_t c_begin = clamp_index(c_lo, 0, w - 1);
        for (std::int32_t c = c_begin; c <= c_end; ++c) {
            const double dx = std::max({0.0, c - cu, cu - (c + 1.0)});
            if (dx * dx + dy * dy < r2) grid.set_blocked({c, r});
        }
        if (poll(c_end - c_begin + 2)) return;
    }
}

bool finite(Point p) { return std::isfinite(p.x) && std::isfinite(p.y); }

using Envelope = detail::LowerEnvelope;

}  // namespace

std::string_view to_string(InflationRule rule) {
    return enum_name(kInflationRuleNames, rule, "overlap");
}

InflationRule parse_inflation_rule(std::string_view text) {
    return parse_enum_name(kInflationRuleNames, text, "inflation rule");
}

void validate_scene(const Scene& scene) {
    std::vector<std::string> issues;
    const bool size_ok = std::isfinite(scene.cell_size) && scene.cell_size > 0.0;
    if (!size_ok) issues.push_back("cell_size must be finite and > 0");
    const bool bounds_finite = std::isfinite(scene.min_x) && std::isfinite(scene.min_y) &&
                               std::isfinite(scene.max_x) && std::isfinite(scene.max_y);
    if (!bounds_finite) {
        issues.push_back("bounds must be finite");
    } else {
        if (!(scene.max_x > scene.min_x)) issues.push_back("bounds: max_x must be > min_x");
        if (!(scene.max_y > scene.min_y)) issues.push_back("bounds: max_y must be > min_y");
    }
    const bool frame_ok = size_ok && bounds_finite;
    const Frame f{scene.min_x, scene.max_y, scene.cell_size};
    // Far coordinates are measured against the map's own extent (in cells).
    const auto near_map = [&](double x, double y) {
        const double u = (x - scene.min_x) / scene.cell_size;
        const double v = (f.max_y - y) / scene.cell_size;
        return std::abs(u) <= kMaxCoordinateCells && std::abs(v) <= kMaxCoordinateCells;
    };
    for (std::size_t i = 0; i < scene.polygons.size(); ++i) {
        const auto& poly = scene.polygons[i];
        const std::string where = "polygon " + std::to_string(i);
        if (poly.vertices.size() < 3) issues.push_back(where + " needs at least 3 vertices");
        for (Point p : poly.vertices) {
            if (!finite(p)) {
                issues.push_back(where + " has a non-finite vertex");
                break;
            }
            if (frame_ok && !near_map(p.x, p.y)) {
                issues.push_back(where + " has a vertex too far from the map");
                break;
            }
        }
    }
    for (std::size_t i = 0; i < scene.circles.size(); ++i) {
        const auto& c = scene.circles[i];
        const std::string where = "circle " + std::to_string(i);
        if (!finite(c.centre)) issues.push_back(where + " has a non-finite centre");
        if (!(std::isfinite(c.radius) && c.radius > 0.0)) {
            issues.push_back(where + " radius must be finite and > 0");
        } else if (frame_ok && finite(c.centre) &&
                   (!near_map(c.centre.x, c.centre.y) ||
                    c.radius / scene.cell_size > kMaxCoordinateCells)) {
            issues.push_back(where + " is too far from the map or too large");
        }
    }
    if (scene.margin && !(std::isfinite(*scene.margin) && *scene.margin >= 0.0)) {
        issues.push_back("margin must be finite and >= 0");
    }
    if (issues.empty()) return;
    std::string msg = "invalid scene: " + issues.front();
    for (std::size_t i = 1; i < issues.size(); ++i) msg += "; " + issues[i];
    throw ConfigError(msg);
}

GridSize scene_grid_size(const Scene& scene, std::int64_t max_cells) {
    validate_scene(scene);
    const double cap = static_cast<double>(std::min(max_cells, kHardMaxCells));
    const auto cells = [&](double extent, const char* axis) -> std::int64_t {
        const double q = extent / scene.cell_size;  // may be +inf for huge finite bounds
        if (!(q <= cap)) {
            char text[32];  // not std::to_string: "%f" follows the C locale, with 300 digits
            saco::format_c(text, sizeof text, "%.15g", q);
            throw LimitError(std::string("scene ") + axis + " of " + text +
                             " cells exceeds the limit of " + std::to_string(max_cells) +
                             " cells (raise it with --max-cells)");
        }
        const double r = std::nearbyint(q);
        const double n = std::abs(q - r) <= kSnap ? r : std::ceil(q);
        return std::max<std::int64_t>(1, static_cast<std::int64_t>(n));
    };
    const std::int64_t w = cells(scene.max_x - scene.min_x, "width");
    const std::int64_t h = cells(scene.max_y - scene.min_y, "height");
    check_grid_size(w, h, max_cells);
    return {static_cast<std::int32_t>(w), static_cast<std::int32_t>(h)};
}

double scene_margin_cells(const Scene& scene) {
    return scene.margin ? *scene.margin / scene.cell_size : kDefaultMarginCells;
}

InflationRule scene_inflation_rule(const Scene& scene) {
    return scene.inflation.value_or(InflationRule::Overlap);
}

Grid rasterize(const Scene& scene, std::int64_t max_cells, const StopCondition* stop) {
    const GridSize size = scene_grid_size(scene, max_cells);
    Grid grid(size.width, size.height);
    const Frame f{scene.min_x, scene.max_y, scene.cell_size};
    WorkPoll poll(stop);
    for (const auto& poly : scene.polygons) {
        if (poll()) return grid;
        rasterize_polygon(poly, f, grid, poll);
    }
    for (const auto& circle : scene.circles) {
        if (poll()) return grid;
        rasterize_circle(circle, f, grid, poll);
    }
    return grid;
}

// Second expansion. The distance between cells at offsets (dx, dy) is sqrt(g(dx)^2 + g(dy)^2)
// with g(d) = max(0, |d| - off): off = 1 gives the square-to-square distance (Overlap), off = 0.5
// the centre-to-square distance (Centre). Separable: a column pass finds the nearest obstacle
// row per column (g is monotone in |d|), a row pass takes min over x' of g(x-x')^2 + f(x').
// For x' < x, g(x-x')^2 = ((x - off) - x')^2, a parabola rooted at x', and for x' > x it is
// ((x + off) - x')^2; evaluating the lower envelope of all parabolas at x - off and x + off
// only overestimates the terms of the wrong side, so
//   D(x) = min(E(x - off), E(x + off), f(x))
// is exact. This costs O(cells) whatever the margin, where a window of ceil(margin) + 1 cells
// would cost O(cells * margin) and stall on huge margins.
Grid detail::inflate_by_transform(const Grid& grid, double margin_cells, InflationRule rule,
                                  const StopCondition* stop) {
    Grid out = grid;
    const std::int32_t w = grid.width(), h = grid.height();
    if (margin_cells == 0.0 || w == 0 || h == 0) return out;
    const double off = rule == InflationRule::Overlap ? 1.0 : 0.5;
    const auto g = [off](double d) { return std::max(0.0, d - off); };

    WorkPoll poll(stop);
    // Column pass: distance in rows to the nearest obstacle in the same column (-1 = none).
    // Column-major and written whole in order, so its pages are first touched a column at a
    // time between polls, not in one unpolled fill.
    const std::unique_ptr<std::int32_t[]> near(
        new std::int32_t[static_cast<std::size_t>(grid.size())]);
    const auto at = [h](std::int32_t x, std::int32_t y) {
        return static_cast<std::size_t>(x) * static_cast<std::size_t>(h) +
               static_cast<std::size_t>(y);
    };
    for (std::int32_t x = 0; x < w; ++x) {
        if (poll(h)) return out;
        std::int32_t last = -1;
        for (std::int32_t y = 0; y < h; ++y) {
            if (grid.is_blocked({x, y})) last = y;
            near[at(x, y)] = last >= 0 ? y - last : -1;
        }
        last = -1;
        for (std::int32_t y = h - 1; y >= 0; --y) {
            if (grid.is_blocked({x, y})) last = y;
            auto& d = near[at(x, y)];
            if (last >= 0 && (d < 0 || last - y < d)) d = last - y;
        }
    }

    // Overlap: blocked when D < m^2. Centre: blocked when D <= (m + 1e-9)^2.
    const double limit = rule == InflationRule::Overlap
                             ? margin_cells * margin_cells
                             : (margin_cells + 1e-9) * (margin_cells + 1e-9);
    const auto close = [&](double d) {
        return std::isfinite(d) && (rule == InflationRule::Overlap ? d < limit : d <= limit);
    };
    std::vector<double> f(static_cast<std::size_t>(w));
    Envelope env;
    for (std::int32_t y = 0; y < h; ++y) {
        if (poll(w)) return out;
        for (std::int32_t x = 0; x < w; ++x) {
            const std::int32_t d = near[at(x, y)];
            const double gd = d < 0 ? kInf : g(d);
            f[x] = d < 0 ? kInf : gd * gd;
        }
        env.build(f);
        if (env.empty()) continue;
        Envelope::Cursor left(env), right(env);
        for (std::int32_t x = 0; x < w; ++x) {
            const double dist = std::min({left.at(x - off), right.at(x + off), f[x]});
            if (close(dist)) out.set_blocked({x, y});
        }
    }
    return out;
}

namespace {

/// Blocked when the squared distance d (exact: a sum of squares of multiples of 0.5) is within
/// the margin: Overlap D < m^2, Centre D <= (m + 1e-9)^2, as inflate_by_transform compares.
struct MarginTest {
    MarginTest(double margin_cells, InflationRule rule)
        : overlap(rule == InflationRule::Overlap),
          off(overlap ? 1.0 : 0.5),
          limit(overlap ? margin_cells * margin_cells
                        : (margin_cells + 1e-9) * (margin_cells + 1e-9)) {}
    double g(std::int32_t d) const { return std::max(0.0, d - off); }
    bool close(std::int32_t dx, std::int32_t dy) const {
        const double gx = g(dx), gy = g(dy);
        const double d = gx * gx + gy * gy;
        return overlap ? d < limit : d <= limit;
    }
    bool overlap;
    double off;
    double limit;
};

constexpr std::size_t kWordBits = 64;

/// dst |= src shifted by s bits towards higher (left) or lower (right) cells, across words.
void or_shifted(std::uint64_t* dst, const std::uint64_t* src, std::size_t words, std::size_t s,
                bool left) {
    const std::size_t q = s / kWordBits, b = s % kWordBits;
    if (q >= words) return;
    if (left) {
        for (std::size_t k = words; k-- > q;) {
            std::uint64_t v = src[k - q] << b;
            if (b != 0 && k > q) v |= src[k - q - 1] >> (kWordBits - b);
            dst[k] |= v;
        }
    } else {
        for (std::size_t k = 0; k + q < words; ++k) {
            std::uint64_t v = src[k + q] >> b;
            if (b != 0 && k + q + 1 < words) v |= src[k + q + 1] << (kWordBits - b);
            dst[k] |= v;
        }
    }
}

/// Bytes 0/1 -> bits: the 8 cells at p as one byte, cell i at bit i.
std::uint64_t pack8(const std::uint8_t* p) {
    std::uint64_t v = 0;
    std::memcpy(&v, p, 8);
    return (v * 0x0102040810204080ULL) >> 56;
}

}  // namespace

// Row dilation. The blocked set is the obstacles dilated by the structuring element S of
// offsets (dx, dy) within the margin; |dx| allowed by a row offset shrinks as |dy| grows, so S
// is the union, over the row offsets dy where that reach a(dy) drops, of the rectangles
// [-a(dy), a(dy)] x [-dy, dy]. Each rectangle is the OR of the rows y - dy..y + dy (built up
// as dy grows), dilated sideways by a(dy) with log2(a) shift-ORs. Rows are bit-packed: 64 cells
// a word.
Grid detail::inflate_by_rows(const Grid& grid, double margin_cells, InflationRule rule,
                             const StopCondition* stop) {
    const std::int32_t w = grid.width(), h = grid.height();
    const MarginTest test(margin_cells, rule);
    // reach[dy]: the largest dx with (dx, dy) in S, for dy = 0..R.
    std::vector<std::int32_t> reach;
    for (std::int32_t dy = 0; test.close(0, dy) && dy <= h; ++dy) {
        std::int32_t dx = 0;
        while (dx < w && test.close(dx + 1, dy)) ++dx;
        reach.push_back(dx);
    }
    const auto rows_r = static_cast<std::int32_t>(reach.size()) - 1;  // R, >= 0: (0, 0) is in S

    const std::size_t words = (static_cast<std::size_t>(w) + kWordBits - 1) / kWordBits;
    const auto width = static_cast<std::size_t>(w);
    std::vector<std::uint64_t> bits(words * static_cast<std::size_t>(h), 0);
    const std::uint8_t* cells = grid.data().data();
    for (std::size_t y = 0; y < static_cast<std::size_t>(h); ++y) {
        const std::uint8_t* row = cells + y * width;
        std::uint64_t* out = bits.data() + y * words;
        std::size_t x = 0;
        for (; x + 8 <= width; x += 8) out[x / kWordBits] |= pack8(row + x) << (x % kWordBits);
        for (; x < width; ++x) out[x / kWordBits] |= std::uint64_t{row[x]} << (x % kWordBits);
    }
    static const std::array<std::uint64_t, 256> unpack = [] {
        std::array<std::uint64_t, 256> t{};
        for (std::size_t v = 0; v < 256; ++v)
            for (std::size_t i = 0; i < 8; ++i)
                if ((v >> i) & 1) t[v] |= std::uint64_t{1} << (8 * i);
        return t;
    }();

    std::vector<std::uint8_t> result(cells, cells + grid.size());
    std::vector<std::uint64_t> column(words), side(words), before(words), acc(words);
    WorkPoll poll(stop);
    for (std::int32_t y = 0; y < h; ++y) {
        if (poll(w)) break;  // the rows left keep the grid's cells
        const auto row = [&](std::int32_t r) {
            return bits.data() + static_cast<std::size_t>(r) * words;
        };
        std::copy(row(y), row(y) + words, column.begin());
        std::fill(acc.begin(), acc.end(), 0);
        for (std::int32_t dy = 0; dy <= rows_r; ++dy) {
            if (dy > 0) {
                for (const std::int32_t r : {y - dy, y + dy}) {
                    if (r < 0 || r >= h) continue;
                    const std::uint64_t* src = row(r);
                    for (std::size_t k = 0; k < words; ++k) column[k] |= src[k];
                }
            }
            if (dy < rows_r &&
                reach[static_cast<std::size_t>(dy + 1)] == reach[static_cast<std::size_t>(dy)])
                continue;  // the next rectangle holds this one
            std::copy(column.begin(), column.end(), side.begin());
            const auto a = static_cast<std::size_t>(reach[static_cast<std::size_t>(dy)]);
            for (std::size_t r = 0; r < a;) {
                // Dilating [-r, r] by {-s, 0, s} gives [-(r + s), r + s] for s <= 2r + 1.
                const std::size_t s = std::min(r + 1, a - r);
                std::copy(side.begin(), side.end(), before.begin());
                or_shifted(side.data(), before.data(), words, s, true);
                or_shifted(side.data(), before.data(), words, s, false);
                r += s;
            }
            for (std::size_t k = 0; k < words; ++k) acc[k] |= side[k];
        }
        std::uint8_t* out = result.data() + static_cast<std::size_t>(y) * width;
        std::size_t x = 0;
        for (; x + 8 <= width; x += 8) {
            const std::uint64_t v = unpack[(acc[x / kWordBits] >> (x % kWordBits)) & 0xFF];
            std::memcpy(out + x, &v, 8);
        }
        for (; x < width; ++x)
            out[x] = static_cast<std::uint8_t>((acc[x / kWordBits] >> (x % kWordBits)) & 1);
    }
    return Grid(w, h, std::move(result));
}

Grid inflate(const Grid& grid, double margin_cells, InflationRule rule, const StopCondition* stop) {
    if (!std::isfinite(margin_cells) || margin_cells < 0.0) {
        throw ConfigError("inflation margin must be finite and >= 0 (got " +
                          std::to_string(margin_cells) + ")");
    }
    if (margin_cells == 0.0 || grid.size() == 0) return grid;
    return margin_cells <= detail::kRowDilationMaxMargin
               ? detail::inflate_by_rows(grid, margin_cells, rule, stop)
               : detail::inflate_by_transform(grid, margin_cells, rule, stop);
}

Environment model_environment(const Scene& scene, double margin_cells, InflationRule rule,
                              std::int64_t max_cells) {
    Environment env;
    env.original = rasterize(scene, max_cells);
    env.inflated = inflate(env.original, margin_cells, rule);
    return env;
}

}  // namespace saco
