// Trade-off (Pareto) charts: each planner's points on two objectives joined as a curve, with
// reference settings ringed by their own marker shapes.

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "plot_draw.hpp"
#include "saco/core/error.hpp"
#include "saco/io/plot.hpp"

namespace saco {

using namespace plot_detail;

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kDot = 4.0;      ///< radius of a point
constexpr double kAnchor = 9.0;   ///< half size of an anchor marker
constexpr double kSample = 26.0;  ///< legend sample width

bool finite(const ParetoPoint& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

struct Scale {
    NiceScale s;
    double p0 = 0.0, p1 = 1.0;
    double map(double v) const { return p0 + (v - s.lo) / (s.hi - s.lo) * (p1 - p0); }
};

/// Marker `shape` (0 ring, 1 diamond, 2 square, 3 triangle; cycles) of half size r at (x, y).
void anchor_path(cairo_t* cr, int shape, double x, double y, double r) {
    cairo_new_path(cr);
    switch (shape % 4) {
        case 0:
            cairo_arc(cr, x, y, r, 0.0, kTwoPi);
            break;
        case 1:
            cairo_move_to(cr, x, y - r * 1.25);
            cairo_line_to(cr, x + r * 1.25, y);
            cairo_line_to(cr, x, y + r * 1.25);
            cairo_line_to(cr, x - r * 1.25, y);
            cairo_close_path(cr);
            break;
        case 2:
            cairo_rectangle(cr, x - r, y - r, 2 * r, 2 * r);
            break;
        default:
            cairo_move_to(cr, x, y - r * 1.3);
            cairo_line_to(cr, x + r * 1.2, y + r * 0.8);
            cairo_line_to(cr, x - r * 1.2, y + r * 0.8);
            cairo_close_path(cr);
            break;
    }
}

struct Plan {
    Scale x, y;
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  ///< plot area
    bool any = false;
    double legend_w = 0.0, legend_h = 0.0;
    double legend_x = 0.0, legend_y = 0.0;
};

constexpr double kLegendLine = 19.0;

Plan plan_chart(const ParetoChart& chart, int width, int height) {
    Plan plan;
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
    for (const ParetoFront& f : chart.fronts) {
        for (const ParetoPoint& p : f.points) {
            if (!finite(p)) continue;
            plan.any = true;
            xlo = std::min(xlo, p.x);
            xhi = std::max(xhi, p.x);
            ylo = std::min(ylo, p.y);
            yhi = std::max(yhi, p.y);
        }
    }
    if (!plan.any) xlo = ylo = 0.0, xhi = yhi = 1.0;
    // Room around the data so markers and their labels are not cut by the frame.
    const double dx = std::max(xhi - xlo, 1e-9 * std::max(1.0, std::fabs(xhi))) * 0.08;
    const double dy = std::max(yhi - ylo, 1e-9 * std::max(1.0, std::fabs(yhi))) * 0.08;
    plan.x.s = nice_scale(xlo - dx, xhi + 2.0 * dx, std::clamp(width / 110, 3, 10));
    plan.y.s = nice_scale(ylo - dy, yhi + dy, std::clamp(height / 70, 3, 10));

    Measurer m;
    set_font(m.get(), kTickSize);
    double ytick_w = 0.0;
    for (double t : plan.y.s.ticks)
        ytick_w = std::max(ytick_w, text_width(m.get(), format_tick(t, plan.y.s.step)));
    set_font(m.get(), kLegendSize);
    const auto legend_text = [&](const std::string& s) {
        plan.legend_w = std::max(plan.legend_w, text_width(m.get(), s));
        plan.legend_h += kLegendLine;
    };
    for (const ParetoFront& f : chart.fronts) legend_text(f.label);
    for (const std::string& a : chart.anchors) legend_text(a);
    if (plan.legend_h > 0) {
        plan.legend_w += kSample + 8.0 + 16.0;
        plan.legend_h += 10.0;
    }
    const double title_h = (chart.title.empty() ? 0.0 : kTitleSize + 10.0) +
                           (chart.subtitle.empty() ? 0.0 : kLabelSize + 8.0);
    const double note_h = chart.note.empty() ? 0.0 : kTickSize + 10.0;
    plan.x0 = std::round(kPad + (chart.y_label.empty() ? 0.0 : kLabelSize + 10.0) + ytick_w + 4.0 +
                         kTickLen);
    plan.x1 = std::round(width - kPad - 12.0);
    plan.y0 = std::round(kPad + title_h + 4.0);
    plan.y1 = std::round(height - kPad - note_h - (chart.x_label.empty() ? 0.0 : kLabelSize + 8.0) -
                         kTickSize - 4.0 - kTickLen);
    if (plan.x1 - plan.x0 < 20.0) plan.x1 = plan.x0 + 20.0;
    if (plan.y1 - plan.y0 < 20.0) plan.y1 = plan.y0 + 20.0;
    plan.x.p0 = plan.x0;
    plan.x.p1 = plan.x1;
    plan.y.p0 = plan.y1;
    plan.y.p1 = plan.y0;
    // The legend in the corner of the plot area with the fewest points under it.
    const double inset = 8.0;
    const double corners[4][2] = {
        {plan.x1 - inset - plan.legend_w, plan.y0 + inset},
        {plan.x0 + inset, plan.y0 + inset},
        {plan.x1 - inset - plan.legend_w, plan.y1 - inset - plan.legend_h},
        {plan.x0 + inset, plan.y1 - inset - plan.legend_h}};
    int hidden[4] = {0, 0, 0, 0};
    for (const ParetoFront& f : chart.fronts) {
        for (const ParetoPoint& p : f.points) {
            if (!finite(p)) continue;
            const double px = plan.x.map(p.x), py = plan.y.map(p.y);
            for (int c = 0; c < 4; ++c) {
                if (px >= corners[c][0] - 30 && px <= corners[c][0] + plan.legend_w + 10 &&
                    py >= corners[c][1] - 12 && py <= corners[c][1] + plan.legend_h + 12)
                    ++hidden[c];
            }
        }
    }
    const int best = static_cast<int>(std::min_element(hidden, hidden + 4) - hidden);
    plan.legend_x = std::round(corners[best][0]);
    plan.legend_y = std::round(corners[best][1]);
    return plan;
}

struct Box {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
    bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

/// Where each point's label goes (in the order of the fronts and their points, finite labelled
/// points only): beside the point at the first of eight places that covers no other label and
/// no marker, else the one that covers the fewest.
std::vector<Box> place_labels(cairo_t* cr, const ParetoChart& chart, const Plan& plan) {
    std::vector<Box> markers, placed;
    for (const ParetoFront& f : chart.fronts) {
        for (const ParetoPoint& p : f.points) {
            if (!finite(p)) continue;
            const double px = plan.x.map(p.x), py = plan.y.map(p.y);
            const double r = p.anchor >= 0 ? kAnchor * 1.3 : kDot + 1.0;
            markers.push_back({px - r, py - r, px + r, py + r});
        }
    }
    set_font(cr, kTickSize);
    for (const ParetoFront& f : chart.fronts) {
        for (const ParetoPoint& p : f.points) {
            if (!finite(p) || p.label.empty()) continue;
            const double px = plan.x.map(p.x), py = plan.y.map(p.y);
            const double w = text_width(cr, p.label), h = text_height(kTickSize);
            const double gap = kAnchor + 3.0;
            // Above right, below right, above left, below left, then further out.
            const double places[8][2] = {
                {px + gap, py - gap - h + 4.0},     {px + gap, py + gap - 4.0},
                {px - gap - w, py - gap - h + 4.0}, {px - gap - w, py + gap - 4.0},
                {px - w / 2.0, py - gap - h - 2.0}, {px - w / 2.0, py + gap + 2.0},
                {px + gap + 4.0, py - h / 2.0},     {px - gap - 4.0 - w, py - h / 2.0}};
            Box best;
            int fewest = -1;
            for (const auto& at : places) {
                const Box b{at[0], at[1], at[0] + w, at[1] + h};
                int covered = 0;
                for (const Box& o : placed) covered += b.overlaps(o);
                for (const Box& o : markers) covered += b.overlaps(o);
                if (b.x0 < plan.x0 || b.x1 > plan.x1 || b.y0 < plan.y0 || b.y1 > plan.y1)
                    covered += 1;
                if (fewest < 0 || covered < fewest) {
                    fewest = covered;
                    best = b;
                }
                if (covered == 0) break;
            }
            placed.push_back(best);
        }
    }
    return placed;
}

void draw_chart(cairo_t* cr, const ParetoChart& chart, const Plan& plan, int width, int height) {
    // Titles.
    double ty = kPad;
    set_colour(cr, kInk);
    if (!chart.title.empty()) {
        set_font(cr, kTitleSize, true);
        draw_text(cr, chart.title, width / 2.0, ty, 0.5, 0.0);
        ty += kTitleSize + 10.0;
    }
    if (!chart.subtitle.empty()) {
        set_colour(cr, kMuted);
        set_font(cr, kLabelSize);
        draw_text(cr, chart.subtitle, width / 2.0, ty, 0.5, 0.0);
    }
    // Grid, ticks and axes.
    cairo_set_line_width(cr, 1.0);
    set_font(cr, kTickSize);
    for (double t : plan.x.s.ticks) {
        const double px = std::round(plan.x.map(t)) + 0.5;
        if (px < plan.x0 - 1.0 || px > plan.x1 + 1.0) continue;
        set_colour(cr, kGridLine);
        cairo_move_to(cr, px, plan.y0);
        cairo_line_to(cr, px, plan.y1);
        cairo_stroke(cr);
        set_colour(cr, kInk);
        cairo_move_to(cr, px, plan.y1);
        cairo_line_to(cr, px, plan.y1 + kTickLen);
        cairo_stroke(cr);
        draw_text(cr, format_tick(t, plan.x.s.step), px, plan.y1 + kTickLen + 4.0, 0.5, 0.0);
    }
    for (double t : plan.y.s.ticks) {
        const double py = std::round(plan.y.map(t)) + 0.5;
        if (py < plan.y0 - 1.0 || py > plan.y1 + 1.0) continue;
        set_colour(cr, kGridLine);
        cairo_move_to(cr, plan.x0, py);
        cairo_line_to(cr, plan.x1, py);
        cairo_stroke(cr);
        set_colour(cr, kInk);
        cairo_move_to(cr, plan.x0 - kTickLen, py);
        cairo_line_to(cr, plan.x0, py);
        cairo_stroke(cr);
        draw_text(cr, format_tick(t, plan.y.s.step), plan.x0 - kTickLen - 4.0, py, 1.0, 0.5);
    }
    set_colour(cr, kInk);
    cairo_move_to(cr, plan.x0 - 0.5, plan.y0);
    cairo_line_to(cr, plan.x0 - 0.5, plan.y1 + 0.5);
    cairo_line_to(cr, plan.x1, plan.y1 + 0.5);
    cairo_stroke(cr);
    set_font(cr, kLabelSize);
    if (!chart.x_label.empty()) {
        draw_text(cr, chart.x_label, (plan.x0 + plan.x1) / 2.0,
                  plan.y1 + kTickLen + 4.0 + kTickSize + 8.0, 0.5, 0.0);
    }
    if (!chart.y_label.empty()) {
        draw_text_rotated(cr, chart.y_label, kPad, (plan.y0 + plan.y1) / 2.0, 0.5, 0.0, -kHalfPi);
    }
    if (!chart.note.empty()) {
        set_colour(cr, kMuted);
        set_font(cr, kTickSize);
        draw_text(cr, chart.note, width / 2.0, height - kPad, 0.5, 1.0);
    }
    if (!plan.any) {
        set_colour(cr, kMuted);
        set_font(cr, kLabelSize);
        draw_text(cr, "no data", (plan.x0 + plan.x1) / 2.0, (plan.y0 + plan.y1) / 2.0, 0.5, 0.5);
    }
    // The curves, their points, the anchors and the point labels.
    const std::vector<Box> label_boxes = place_labels(cr, chart, plan);
    cairo_save(cr);
    cairo_rectangle(cr, plan.x0 - 12.0, plan.y0 - 12.0, plan.x1 - plan.x0 + 24.0,
                    plan.y1 - plan.y0 + 24.0);
    cairo_clip(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    std::size_t next_label = 0;
    for (std::size_t i = 0; i < chart.fronts.size(); ++i) {
        const ParetoFront& f = chart.fronts[i];
        const Rgb colour = f.colour.value_or(palette_colour(i));
        set_colour(cr, colour);
        cairo_set_line_width(cr, 2.2);
        bool open = false;
        for (const ParetoPoint& p : f.points) {
            if (!finite(p)) {
                if (open) cairo_stroke(cr);
                open = false;
                continue;
            }
            const double px = plan.x.map(p.x), py = plan.y.map(p.y);
            if (open) {
                cairo_line_to(cr, px, py);
            } else {
                cairo_new_path(cr);
                cairo_move_to(cr, px, py);
                open = true;
            }
        }
        if (open) cairo_stroke(cr);
        for (const ParetoPoint& p : f.points) {
            if (!finite(p)) continue;
            const double px = plan.x.map(p.x), py = plan.y.map(p.y);
            set_colour(cr, colour);
            cairo_new_path(cr);
            cairo_arc(cr, px, py, kDot, 0.0, kTwoPi);
            cairo_fill(cr);
            if (p.anchor >= 0) {
                set_colour(cr, kInk);
                cairo_set_line_width(cr, 1.6);
                anchor_path(cr, p.anchor, px, py, kAnchor);
                cairo_stroke(cr);
            }
            if (!p.label.empty()) {
                const Box& b = label_boxes[next_label++];
                set_colour(cr, shade(colour, 0.7));
                set_font(cr, kTickSize);
                draw_text(cr, p.label, b.x0, b.y0, 0.0, 0.0);
            }
        }
    }
    cairo_restore(cr);
    // Legend: a line with a dot per curve, then each anchor's marker.
    if (plan.legend_h <= 0) return;
    const double lx = plan.legend_x, ly = plan.legend_y;
    cairo_rectangle(cr, lx + 0.5, ly + 0.5, plan.legend_w - 1.0, plan.legend_h - 1.0);
    set_colour(cr, kWhite, 0.92);
    cairo_fill_preserve(cr);
    set_colour(cr, kGridLine);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    set_font(cr, kLegendSize);
    double row = ly + 5.0 + kLegendLine / 2.0;
    const double sx = lx + 8.0;
    for (std::size_t i = 0; i < chart.fronts.size(); ++i) {
        const Rgb colour = chart.fronts[i].colour.value_or(palette_colour(i));
        set_colour(cr, colour);
        cairo_set_line_width(cr, 2.2);
        cairo_move_to(cr, sx, row);
        cairo_line_to(cr, sx + kSample, row);
        cairo_stroke(cr);
        cairo_arc(cr, sx + kSample / 2.0, row, kDot, 0.0, kTwoPi);
        cairo_fill(cr);
        set_colour(cr, kInk);
        draw_text(cr, chart.fronts[i].label, sx + kSample + 8.0, row, 0.0, 0.5);
        row += kLegendLine;
    }
    for (std::size_t a = 0; a < chart.anchors.size(); ++a) {
        set_colour(cr, kInk);
        cairo_set_line_width(cr, 1.6);
        anchor_path(cr, static_cast<int>(a), sx + kSample / 2.0, row, kAnchor * 0.75);
        cairo_stroke(cr);
        draw_text(cr, chart.anchors[a], sx + kSample + 8.0, row, 0.0, 0.5);
        row += kLegendLine;
    }
}

void write_pareto_chart(const ParetoChart& chart, const std::string& path, int width, int height,
                        Format format) {
    check_canvas(width, height, "trade-off chart");
    const Plan plan = plan_chart(chart, width, height);
    Metadata meta;
    meta.title = chart.title.empty() ? "trade-off chart" : chart.title;
    for (const std::string* s : {&chart.subtitle, &chart.x_label, &chart.y_label, &chart.note}) {
        if (!s->empty()) meta.labels.push_back(*s);
    }
    for (const ParetoFront& f : chart.fronts) {
        std::string points = f.label + ":";
        for (const ParetoPoint& p : f.points) {
            if (!p.label.empty()) points += " " + p.label;
        }
        meta.labels.push_back(points);
    }
    for (const std::string& a : chart.anchors) meta.labels.push_back(a);
    render(
        path, format, {width, height},
        [&](cairo_t* cr) { draw_chart(cr, chart, plan, width, height); }, meta);
}

}  // namespace

namespace plot_module {

void write_pareto_chart_png(const ParetoChart& chart, const std::string& path, int width,
                            int height) {
    write_pareto_chart(chart, path, width, height, Format::Png);
}

void write_pareto_chart_svg(const ParetoChart& chart, const std::string& path, int width,
                            int height) {
    write_pareto_chart(chart, path, width, height, Format::Svg);
}

}  // namespace plot_module

}  // namespace saco
