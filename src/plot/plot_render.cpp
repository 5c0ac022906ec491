// The drawing machinery of the picture module: rendering to PNG/SVG with cairo, text,
// legends, tick labels.

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "plot_draw.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/io/atomic_file.hpp"

namespace saco::plot_detail {

// --- rendering ----------------------------------------------------------------------------------

namespace {

void check_cairo(cairo_status_t status, const std::string& path) {
    if (status != CAIRO_STATUS_SUCCESS) {
        throw IoError("cannot write '" + path + "': " + cairo_status_to_string(status));
    }
}

std::string xml_escape(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                // Control characters are not allowed in XML 1.0.
                if (static_cast<unsigned char>(c) >= 0x20 || c == '\t' || c == '\n') out += c;
        }
    }
    return out;
}

/// Inserts <title> and <desc> right after the opening <svg ...> tag of `svg`.
void add_svg_metadata(std::string& svg, const std::string& target, const Metadata& meta) {
    const auto open = svg.find("<svg");
    const auto close = open == std::string::npos ? open : svg.find('>', open);
    if (close == std::string::npos) {
        throw IoError("cannot write '" + target + "': cairo produced no <svg> element");
    }
    std::string insert = "\n<title>" + xml_escape(meta.title) + "</title>\n<desc>";
    for (std::size_t i = 0; i < meta.labels.size(); ++i) {
        if (i > 0) insert += "; ";
        insert += xml_escape(meta.labels[i]);
    }
    insert += "</desc>";
    svg.insert(close + 1, insert);
}

/// cairo's write callback: appends to the std::string `closure`.
cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
    try {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
    } catch (...) {
        return CAIRO_STATUS_NO_MEMORY;
    }
}

}  // namespace

void check_canvas(int width, int height, const char* what) {
    if (width < 64 || height < 64 || width > 16384 || height > 16384) {
        throw ConfigError(std::string(what) + ": picture size " + std::to_string(width) + "x" +
                          std::to_string(height) + " is outside 64..16384 pixels");
    }
}

void render(const std::string& path, Format format, ImageSize size,
            const std::function<void(cairo_t*)>& draw, const Metadata& metadata) {
    // The picture is drawn into memory and written in one go by the rules of every output
    // (saco/io/atomic_file.hpp): a file is replaced atomically, a FIFO or "-" written through.
    check_output(path);
    std::string bytes;
    if (format == Format::Png) {
        SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, size.width, size.height));
        check_cairo(cairo_surface_status(surface.get()), path);
        {
            CairoPtr cr(cairo_create(surface.get()));
            set_colour(cr.get(), kWhite);
            cairo_paint(cr.get());
            draw(cr.get());
            check_cairo(cairo_status(cr.get()), path);
        }
        cairo_surface_flush(surface.get());
        check_cairo(cairo_surface_write_to_png_stream(surface.get(), append_bytes, &bytes), path);
    } else {
        SurfacePtr surface(
            cairo_svg_surface_create_for_stream(append_bytes, &bytes, size.width, size.height));
        check_cairo(cairo_surface_status(surface.get()), path);
        cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
        {
            CairoPtr cr(cairo_create(surface.get()));
            set_colour(cr.get(), kWhite);
            cairo_paint(cr.get());
            draw(cr.get());
            check_cairo(cairo_status(cr.get()), path);
        }
        cairo_surface_finish(surface.get());
        check_cairo(cairo_surface_status(surface.get()), path);
        surface.reset();
        add_svg_metadata(bytes, path, metadata);
    }
    write_file(path, bytes);
}

Measurer::Measurer()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_RGB24, 1, 1)),
      cr_(cairo_create(surface_.get())) {}

// --- text ---------------------------------------------------------------------------------------

void set_colour(cairo_t* cr, Rgb c, double alpha) {
    if (alpha >= 1.0) {
        cairo_set_source_rgb(cr, c.r, c.g, c.b);
    } else {
        cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
    }
}

void set_font(cairo_t* cr, double size, bool bold) {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

double text_width(cairo_t* cr, const std::string& text) {
    if (text.empty()) return 0.0;
    cairo_text_extents_t e;
    cairo_text_extents(cr, text.c_str(), &e);
    return e.x_advance;
}

namespace {

double current_font_size(cairo_t* cr) {
    cairo_matrix_t m;
    cairo_get_font_matrix(cr, &m);
    return std::hypot(m.yx, m.yy);
}

}  // namespace

void draw_text(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay) {
    draw_text_rotated(cr, text, x, y, ax, ay, 0.0);
}

void draw_text_rotated(cairo_t* cr, const std::string& text, double x, double y, double ax,
                       double ay, double angle) {
    if (text.empty()) return;
    const double size = current_font_size(cr);
    const double w = text_width(cr, text);
    // Box: cap height (0.74 em) above the baseline, descent (0.24 em) below it.
    const double top = 0.74 * size;
    const double h = 0.98 * size;
    cairo_save(cr);
    cairo_translate(cr, x, y);
    if (angle != 0.0) cairo_rotate(cr, angle);
    cairo_move_to(cr, -ax * w, -ay * h + top);
    cairo_show_text(cr, text.c_str());
    cairo_new_path(cr);
    cairo_restore(cr);
}

std::string format_tick(double v, double step) {
    if (!std::isfinite(v)) return "";
    if (std::abs(v) < std::abs(step) * 1e-9) v = 0.0;
    char buf[64];
    const double mag = std::max(std::abs(v), std::abs(step));
    if (mag >= 1e6 || (step > 0.0 && step < 1e-4)) {
        saco::format_c(buf, sizeof buf, "%.3g", v);
    } else {
        int decimals = 0;
        if (step > 0.0)
            decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
        // Steps like 0.25 or 2.5 (from log ticks) need one more digit.
        const double scaled = step * std::pow(10.0, decimals);
        if (std::abs(scaled - std::round(scaled)) > 1e-6) ++decimals;
        saco::format_c(buf, sizeof buf, "%.*f", std::min(decimals, 10), v);
    }
    return buf;
}

std::vector<double> log_ticks(double lo, double hi) {
    std::vector<double> ticks;
    if (!(lo > 0.0) || !(hi >= lo) || !std::isfinite(hi)) return ticks;
    const int k_lo = static_cast<int>(std::floor(std::log10(lo) - 1e-9));
    const int k_hi = static_cast<int>(std::ceil(std::log10(hi) + 1e-9));
    const int decades = k_hi - k_lo;
    const std::vector<double> mult = decades > 6   ? std::vector<double>{1.0}
                                     : decades > 2 ? std::vector<double>{1.0, 3.0}
                                                   : std::vector<double>{1.0, 2.0, 5.0};
    const int stride = decades > 12 ? (decades + 5) / 6 : 1;
    for (int k = k_lo; k <= k_hi; ++k) {
        if (stride > 1 && (k % stride) != 0) continue;
        for (double m : mult) {
            const double t = m * std::pow(10.0, k);
            if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
        }
    }
    if (ticks.size() < 3) {
        ticks.clear();
        const NiceScale s = nice_scale(lo, hi, 5);
        for (double t : s.ticks) {
            if (t > 0.0 && t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) ticks.push_back(t);
        }
    }
    return ticks;
}

// --- colours ------------------------------------------------------------------------------------

Rgb viridis(double t) {
    // matplotlib's viridis sampled at 11 points, linearly interpolated.
    static constexpr std::array<std::array<double, 3>, 11> kStops = {{
        {68, 1, 84},
        {72, 36, 117},
        {65, 68, 135},
        {53, 95, 141},
        {42, 120, 142},
        {33, 145, 140},
        {34, 168, 132},
        {68, 191, 112},
        {122, 209, 81},
        {189, 223, 38},
        {253, 231, 37},
    }};
    if (!std::isfinite(t)) t = 0.0;
    t = std::clamp(t, 0.0, 1.0) * 10.0;
    const auto i = std::min(static_cast<std::size_t>(t), std::size_t{9});
    const double f = t - static_cast<double>(i);
    const auto& a = kStops[i];
    const auto& b = kStops[i + 1];
    return {(a[0] + f * (b[0] - a[0])) / 255.0, (a[1] + f * (b[1] - a[1])) / 255.0,
            (a[2] + f * (b[2] - a[2])) / 255.0};
}

Rgb shade(Rgb c, double f) { return {c.r * f, c.g * f, c.b * f}; }

// --- legend -------------------------------------------------------------------------------------

namespace {

constexpr double kLegendPad = 8.0;
constexpr double kLegendRow = 20.0;
constexpr double kLegendSample = 30.0;
constexpr double kLegendGap = 8.0;

}  // namespace

ImageSize legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries) {
    if (entries.empty()) return {0, 0};
    set_font(cr, kLegendSize);
    double w = 0.0;
    for (const auto& e : entries) w = std::max(w, text_width(cr, e.label));
    return {static_cast<int>(std::ceil(2 * kLegendPad + kLegendSample + kLegendGap + w)),
            static_cast<int>(std::ceil(2 * kLegendPad - 4.0 +
                                       kLegendRow * static_cast<double>(entries.size())))};
}

void draw_disc(cairo_t* cr, double x, double y, double radius, Rgb colour,
               const std::string& letter) {
    cairo_new_path(cr);
    cairo_arc(cr, x, y, radius, 0.0, 2.0 * 3.14159265358979323846);
    set_colour(cr, colour);
    cairo_fill_preserve(cr);
    set_colour(cr, kWhite);
    cairo_set_line_width(cr, std::max(1.2, radius * 0.18));
    cairo_stroke(cr);
    if (!letter.empty() && radius >= 5.0) {
        set_colour(cr, kWhite);
        set_font(cr, radius * 1.25, true);
        draw_text(cr, letter, x, y, 0.5, 0.5);
    }
}

void set_dash_style(cairo_t* cr, int style, double line_width, double offset) {
    static constexpr double kPatterns[4][4] = {
        {2.0, 1.5, 2.0, 1.5}, {0.6, 1.6, 0.6, 1.6}, {4.0, 1.5, 0.6, 1.5}, {5.0, 2.5, 5.0, 2.5}};
    const double w = std::max(line_width, 1.0);
    const auto& p = kPatterns[static_cast<unsigned>(style) % 4];
    const double dash[4] = {p[0] * w, p[1] * w, p[2] * w, p[3] * w};
    cairo_set_dash(cr, dash, 4, offset);
}

std::vector<std::vector<int>> later_overlaps(const std::vector<std::vector<Point>>& lines) {
    using Key = std::array<double, 4>;
    const auto key_of = [](Point a, Point b) {
        if (std::make_pair(b.x, b.y) < std::make_pair(a.x, a.y)) std::swap(a, b);
        return Key{a.x, a.y, b.x, b.y};
    };
    const auto finite = [](Point a) { return std::isfinite(a.x) && std::isfinite(a.y); };
    // Each segment's lines, in order (a line that runs a segment twice counts once).
    std::map<Key, std::vector<std::size_t>> users;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        for (std::size_t k = 0; k + 1 < lines[i].size(); ++k) {
            if (!finite(lines[i][k]) || !finite(lines[i][k + 1])) continue;
            auto& u = users[key_of(lines[i][k], lines[i][k + 1])];
            if (u.empty() || u.back() != i) u.push_back(i);
        }
    }
    std::vector<std::vector<int>> out(lines.size());
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::size_t n = lines[i].size();
        out[i].assign(n > 0 ? n - 1 : 0, 0);
        for (std::size_t k = 0; k + 1 < n; ++k) {
            if (!finite(lines[i][k]) || !finite(lines[i][k + 1])) continue;
            const auto& u = users[key_of(lines[i][k], lines[i][k + 1])];
            out[i][k] = static_cast<int>(u.end() - std::upper_bound(u.begin(), u.end(), i));
        }
    }
    return out;
}

void draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double x, double y) {
    if (entries.empty()) return;
    const ImageSize size = legend_size(cr, entries);
    cairo_save(cr);
    cairo_rectangle(cr, x + 0.5, y + 0.5, size.width - 1.0, size.height - 1.0);
    set_colour(cr, kWhite, 0.92);
    cairo_fill_preserve(cr);
    set_colour(cr, {0.75, 0.75, 0.75});
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    double cy = y + kLegendPad + kLegendRow / 2.0 - 2.0;
    const double sx = x + kLegendPad;
    for (const auto& e : entries) {
        switch (e.kind) {
            case LegendEntry::Kind::Line: {
                cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
                cairo_set_line_width(cr, 3.0);
                set_colour(cr, e.colour);
                if (e.dashed) set_dash_style(cr, e.dash_style, 3.0);
                cairo_move_to(cr, sx, cy);
                cairo_line_to(cr, sx + kLegendSample, cy);
                cairo_stroke(cr);
                cairo_set_dash(cr, nullptr, 0, 0.0);
                if (e.markers) {
                    for (double mx : {sx + 4.0, sx + kLegendSample - 4.0}) {
                        cairo_arc(cr, mx, cy, 3.2, 0.0, 6.2831853);
                        set_colour(cr, e.colour);
                        cairo_fill_preserve(cr);
                        set_colour(cr, kWhite);
                        cairo_set_line_width(cr, 1.0);
                        cairo_stroke(cr);
                    }
                }
                break;
            }
            case LegendEntry::Kind::Swatch:
            case LegendEntry::Kind::Box: {
                const double h = 12.0;
                const double w = e.kind == LegendEntry::Kind::Swatch ? h : kLegendSample;
                cairo_rectangle(cr, sx + (kLegendSample - w) / 2.0 + 0.5, cy - h / 2.0 + 0.5, w - 1,
                                h - 1);
                set_colour(cr, e.colour, e.kind == LegendEntry::Kind::Box ? 0.35 : 1.0);
                cairo_fill_preserve(cr);
                set_colour(cr, e.kind == LegendEntry::Kind::Box ? e.colour : kMuted);
                cairo_set_line_width(cr, 1.0);
                cairo_stroke(cr);
                break;
            }
            case LegendEntry::Kind::Disc:
                draw_disc(cr, sx + kLegendSample / 2.0, cy, 7.0, e.colour, e.letter);
                break;
        }
        set_colour(cr, kInk);
        set_font(cr, kLegendSize);
        draw_text(cr, e.label, sx + kLegendSample + kLegendGap, cy, 0.0, 0.5);
        cy += kLegendRow;
    }
    cairo_restore(cr);
}

}  // namespace saco::plot_detail
