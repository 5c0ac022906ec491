// Line charts (convergence curves) and box plots.

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "plot_draw.hpp"
#include "saco/core/error.hpp"
#include "saco/io/plot.hpp"

namespace saco {

using namespace plot_detail;

namespace {

/// One axis: data range [lo, hi] mapped onto pixels [p0, p1], linear or log10.
struct Axis {
    double lo = 0.0, hi = 1.0;
    double p0 = 0.0, p1 = 1.0;
    bool log = false;
    std::vector<double> ticks;
    double step = 1.0;  ///< for tick label precision

    double map(double v) const {
        const double a = log ? std::log10(lo) : lo;
        const double b = log ? std::log10(hi) : hi;
        const double t = log ? std::log10(v) : v;
        return p0 + (t - a) / (b - a) * (p1 - p0);
    }
    /// Log ticks (1, 2, 5 or 3 times a power of ten) get the precision of their own value.
    std::string label(double v) const { return format_tick(v, log ? v : step); }
};

/// A linear axis over [lo, hi], `pad` of the range added at both ends so data does not sit on
/// the frame (used for y, where a flat line would hide in the axis).
Axis linear_axis(double lo, double hi, bool any, int target_ticks, double pad = 0.0) {
    Axis a;
    if (any && hi > lo) {
        const double d = (hi - lo) * pad;
        lo -= d;
        hi += d;
    }
    const NiceScale s = any ? nice_scale(lo, hi, target_ticks) : nice_scale(0.0, 1.0, 6);
    a.lo = s.lo;
    a.hi = s.hi;
    a.step = s.step;
    a.ticks = s.ticks;
    return a;
}

Axis log_axis(double lo, double hi, bool any) {
    Axis a;
    a.log = true;
    if (!any) lo = 1.0, hi = 10.0;
    double l = std::log10(lo);
    double h = std::log10(hi);
    const double span = std::max(h - l, 0.2);
    l -= 0.04 * span;
    h += 0.04 * span;
    if (h - l < 0.2) l -= 0.1, h += 0.1;
    a.lo = std::pow(10.0, l);
    a.hi = std::pow(10.0, h);
    a.ticks = log_ticks(a.lo, a.hi);
    a.step = a.ticks.empty() ? a.lo : a.ticks.front();
    // Precision: the smallest gap between neighbouring ticks.
    for (std::size_t i = 1; i < a.ticks.size(); ++i) {
        a.step = std::min(a.step, a.ticks[i] - a.ticks[i - 1]);
    }
    return a;
}

/// A log axis over whole decades with a tick at every power of ten (box plots of runtimes that
/// differ by orders of magnitude); 2 and 5 multiples too when it spans a single decade.
Axis decade_axis(double lo, double hi, bool any) {
    Axis a;
    a.log = true;
    if (!any || !(lo > 0.0) || !(hi >= lo)) lo = 1.0, hi = 10.0;
    double l = std::floor(std::log10(lo));
    double h = std::ceil(std::log10(hi));
    if (h <= l) h = l + 1.0;
    a.lo = std::pow(10.0, l);
    a.hi = std::pow(10.0, h);
    // Thin the decades to at most ~10 labels.
    const int every = std::max(1, static_cast<int>(std::ceil((h - l) / 10.0)));
    for (double e = l; e <= h + 1e-9; e += every) a.ticks.push_back(std::pow(10.0, e));
    if (h - l <= 1.0) a.ticks = log_ticks(a.lo, a.hi);
    a.step = a.lo;
    return a;
}

struct ChartFrame {
    double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;  ///< plot area (y0 top)
};

void draw_chart_title(cairo_t* cr, const std::string& title, int width) {
    if (title.empty()) return;
    set_colour(cr, kInk);
    set_font(cr, kTitleSize, true);
    draw_text(cr, title, width / 2.0, kPad, 0.5, 0.0);
}

void draw_y_axis(cairo_t* cr, const Axis& y, const ChartFrame& f, const std::string& caption,
                 bool grid) {
    cairo_save(cr);
    cairo_set_line_width(cr, 1.0);
    set_font(cr, kTickSize);
    for (double t : y.ticks) {
        const double py = std::round(y.map(t)) + 0.5;
        if (py < f.y0 - 1.0 || py > f.y1 + 1.0) continue;
        if (grid) {
            set_colour(cr, kGridLine);
            cairo_move_to(cr, f.x0, py);
            cairo_line_to(cr, f.x1, py);
            cairo_stroke(cr);
        }
        set_colour(cr, kInk);
        cairo_move_to(cr, f.x0 - kTickLen, py);
        cairo_line_to(cr, f.x0, py);
        cairo_stroke(cr);
        draw_text(cr, y.label(t), f.x0 - kTickLen - 4.0, py, 1.0, 0.5);
    }
    if (!caption.empty()) {
        set_colour(cr, kInk);
        set_font(cr, kLabelSize);
        draw_text_rotated(cr, caption, kPad, (f.y0 + f.y1) / 2.0, 0.5, 0.0, -kHalfPi);
    }
    cairo_restore(cr);
}

void draw_axis_lines(cairo_t* cr, const ChartFrame& f) {
    set_colour(cr, kInk);
    cairo_set_line_width(cr, 1.0);
    cairo_move_to(cr, f.x0 - 0.5, f.y0);
    cairo_line_to(cr, f.x0 - 0.5, f.y1 + 0.5);
    cairo_line_to(cr, f.x1, f.y1 + 0.5);
    cairo_stroke(cr);
}

double max_label_width(cairo_t* m, const Axis& a) {
    set_font(m, kTickSize);
    double w = 0.0;
    for (double t : a.ticks) w = std::max(w, text_width(m, a.label(t)));
    return w;
}

void draw_no_data(cairo_t* cr, const ChartFrame& f) {
    set_colour(cr, kMuted);
    set_font(cr, kLabelSize);
    draw_text(cr, "no data", (f.x0 + f.x1) / 2.0, (f.y0 + f.y1) / 2.0, 0.5, 0.5);
}

// --- line chart ---------------------------------------------------------------------------------

bool usable(double x, double y, bool log_y) {
    return std::isfinite(x) && std::isfinite(y) && (!log_y || y > 0.0);
}

struct LinePlan {
    Axis x, y;
    ChartFrame frame;  ///< the chart's plot area (the upper panel when there is a lower one)
    bool any = false;
    std::vector<LegendEntry> legend;
    double legend_x = 0.0, legend_y = 0.0;
    bool has_lower = false;
    Axis lower_y;
    ChartFrame lower_frame;
};

constexpr double kPanelGap = 16.0;

/// The data ranges of some series (x and y), over the points usable on the axis.
struct Extent {
    double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo;
    double ylo = xlo, yhi = -xlo;
    bool any = false;
    void add(const std::vector<Series>& series, bool log_y) {
        for (const Series& s : series) {
            const std::size_t n = std::min(s.x.size(), s.y.size());
            for (std::size_t i = 0; i < n; ++i) {
                if (!usable(s.x[i], s.y[i], log_y)) continue;
                any = true;
                xlo = std::min(xlo, s.x[i]);
                xhi = std::max(xhi, s.x[i]);
                ylo = std::min(ylo, s.y[i]);
                yhi = std::max(yhi, s.y[i]);
            }
        }
    }
};

LinePlan plan_line_chart(const LineChart& chart, int width, int height) {
    LinePlan plan;
    Extent upper, lower;
    upper.add(chart.series, chart.log_y);
    plan.has_lower = chart.lower.has_value();
    if (plan.has_lower) lower.add(chart.lower->series, false);
    plan.any = upper.any;
    const bool any_x = upper.any || lower.any;
    const double xlo = std::min(upper.xlo, lower.xlo);
    const double xhi = std::max(upper.xhi, lower.xhi);
    const int x_target = std::clamp(width / 110, 3, 12);
    const int y_target = std::clamp((plan.has_lower ? height * 2 / 3 : height) / 70, 3, 10);
    plan.x = linear_axis(xlo, xhi, any_x, x_target);
    plan.y = chart.log_y ? log_axis(upper.ylo, upper.yhi, upper.any)
                         : linear_axis(upper.ylo, upper.yhi, upper.any, y_target, 0.03);
    if (plan.has_lower) {
        const LinePanel& p = *chart.lower;
        const bool fixed = p.y_max > p.y_min;
        plan.lower_y = fixed ? linear_axis(p.y_min, p.y_max, true, 3)
                             : linear_axis(lower.ylo, lower.yhi, lower.any, 3, 0.03);
        // Room above the top tick, so lines at the maximum (every run solved) and their nested
        // borders are not cut by the frame.
        plan.lower_y.hi += 0.12 * (plan.lower_y.hi - plan.lower_y.lo);
    }

    Measurer m;
    const double title_h = chart.title.empty() ? 0.0 : kTitleSize + 14.0;
    double ylabel_w = max_label_width(m.get(), plan.y);
    if (plan.has_lower) ylabel_w = std::max(ylabel_w, max_label_width(m.get(), plan.lower_y));
    const bool any_caption =
        !chart.y_label.empty() || (plan.has_lower && !chart.lower->y_label.empty());
    set_font(m.get(), kTickSize);
    const double last_x_w =
        plan.x.ticks.empty() ? 0.0 : text_width(m.get(), plan.x.label(plan.x.ticks.back()));
    ChartFrame& f = plan.frame;
    f.x0 = std::round(kPad + (any_caption ? kLabelSize + 10.0 : 0.0) + ylabel_w + 4.0 + kTickLen);
    f.x1 = std::round(width - kPad - std::max(4.0, last_x_w / 2.0));
    f.y0 = std::round(kPad + title_h);
    f.y1 = std::round(height - kPad - (chart.x_label.empty() ? 0.0 : kLabelSize + 8.0) - kTickSize -
                      4.0 - kTickLen);
    if (f.x1 - f.x0 < 20.0) f.x1 = f.x0 + 20.0;
    if (f.y1 - f.y0 < 20.0) f.y1 = f.y0 + 20.0;
    if (plan.has_lower) {
        // The lower panel takes about a third of the plot height, below a gap.
        const double room = std::max(20.0, f.y1 - f.y0 - kPanelGap);
        const double lower_h = std::max(10.0, std::round(room * 0.36));
        ChartFrame& l = plan.lower_frame;
        l.x0 = f.x0;
        l.x1 = f.x1;
        l.y1 = f.y1;
        l.y0 = l.y1 - lower_h;
        f.y1 = std::max(f.y0 + 10.0, l.y0 - kPanelGap);
        plan.lower_y.p0 = l.y1;
        plan.lower_y.p1 = l.y0;
    }
    plan.x.p0 = f.x0;
    plan.x.p1 = f.x1;
    plan.y.p0 = f.y1;
    plan.y.p1 = f.y0;

    for (std::size_t i = 0; i < chart.series.size(); ++i) {
        const Series& s = chart.series[i];
        if (s.label.empty()) continue;
        LegendEntry e;
        e.kind = LegendEntry::Kind::Line;
        e.label = s.label;
        e.colour = s.colour.value_or(palette_colour(i));
        plan.legend.push_back(e);
    }
    // Legend in the corner of the plot area that hides the fewest data points.
    const ImageSize ls = legend_size(m.get(), plan.legend);
    const double inset = 8.0;
    const std::array<std::array<double, 2>, 4> corners = {{
        {f.x1 - inset - ls.width, f.y0 + inset},
        {f.x0 + inset, f.y0 + inset},
        {f.x1 - inset - ls.width, f.y1 - inset - ls.height},
        {f.x0 + inset, f.y1 - inset - ls.height},
    }};
    std::array<long long, 4> hidden{};
    for (const Series& s : chart.series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        double px = 0.0, py = 0.0;
        bool have_prev = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (!usable(s.x[i], s.y[i], chart.log_y)) {
                have_prev = false;
                continue;
            }
            const double qx = plan.x.map(s.x[i]);
            const double qy = plan.y.map(s.y[i]);
            // Sample each segment every ~6 px so sparse lines count too.
            const int steps =
                have_prev ? std::clamp(static_cast<int>(std::hypot(qx - px, qy - py) / 6.0), 1, 200)
                          : 1;
            for (int k = 1; k <= steps; ++k) {
                const double t = static_cast<double>(k) / steps;
                const double sx = have_prev ? px + t * (qx - px) : qx;
                const double sy = have_prev ? py + t * (qy - py) : qy;
                for (std::size_t c = 0; c < corners.size(); ++c) {
                    if (sx >= corners[c][0] - 3 && sx <= corners[c][0] + ls.width + 3 &&
                        sy >= corners[c][1] - 3 && sy <= corners[c][1] + ls.height + 3) {
                        ++hidden[c];
                    }
                }
            }
            px = qx;
            py = qy;
            have_prev = true;
        }
    }
    const auto best =
        static_cast<std::size_t>(std::min_element(hidden.begin(), hidden.end()) - hidden.begin());
    plan.legend_x = std::round(corners[best][0]);
    plan.legend_y = std::round(corners[best][1]);
    return plan;
}

/// Vertical grid lines at the x ticks; with `labels`, the ticks and their labels under the frame.
void draw_x_ticks(cairo_t* cr, const Axis& x, const ChartFrame& f, bool labels) {
    cairo_set_line_width(cr, 1.0);
    set_font(cr, kTickSize);
    for (double t : x.ticks) {
        const double px = std::round(x.map(t)) + 0.5;
        set_colour(cr, kGridLine);
        cairo_move_to(cr, px, f.y0);
        cairo_line_to(cr, px, f.y1);
        cairo_stroke(cr);
        if (!labels) continue;
        set_colour(cr, kInk);
        cairo_move_to(cr, px, f.y1);
        cairo_line_to(cr, px, f.y1 + kTickLen);
        cairo_stroke(cr);
        draw_text(cr, x.label(t), px, f.y1 + kTickLen + 4.0, 0.5, 0.0);
    }
}

/// The series' lines in the frame; where several run the same segment, each earlier one is
/// wider there, so it shows as a border around the later ones.
void draw_series(cairo_t* cr, const std::vector<Series>& series, const Axis& x, const Axis& y,
                 const ChartFrame& f, bool log_y) {
    constexpr double kWidth = 2.2;
    constexpr double kWidest = 16.0;
    std::vector<std::vector<Point>> lines;
    for (const Series& s : series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        std::vector<Point> line;
        for (std::size_t i = 0; i < n; ++i) {
            const double nan = std::numeric_limits<double>::quiet_NaN();
            line.push_back(usable(s.x[i], s.y[i], log_y) ? Point{s.x[i], s.y[i]} : Point{nan, nan});
        }
        lines.push_back(std::move(line));
    }
    const std::vector<std::vector<int>> later = later_overlaps(lines);
    // 1.2 px of each earlier line beside a later one, less where so many coincide that the band
    // would pass kWidest.
    int most = 0;
    for (const auto& l : later) {
        for (int r : l) most = std::max(most, r);
    }
    const double step = most > 0 ? std::min(2.4, (kWidest - kWidth) / most) : 0.0;
    cairo_save(cr);
    cairo_rectangle(cr, f.x0 - 5.0, f.y0 - 5.0, f.x1 - f.x0 + 10.0, f.y1 - f.y0 + 10.0);
    cairo_clip(cr);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    for (std::size_t si = 0; si < series.size(); ++si) {
        set_colour(cr, series[si].colour.value_or(palette_colour(si)));
        const std::vector<Point>& line = lines[si];
        const auto ok = [&](std::size_t i) {
            return i < line.size() && std::isfinite(line[i].x) && std::isfinite(line[i].y);
        };
        int open = -1;  // width rank of the piece being built; -1: none
        for (std::size_t i = 0; i < line.size(); ++i) {
            const double px = x.map(line[i].x), py = ok(i) ? y.map(line[i].y) : 0.0;
            if (!ok(i)) {
                open = -1;
                continue;
            }
            if (!ok(i + 1)) {
                // A point between gaps is a dot.
                if (open < 0) {
                    cairo_new_path(cr);
                    cairo_arc(cr, px, py, 3.5, 0.0, 6.2831853);
                    cairo_fill(cr);
                } else {
                    cairo_line_to(cr, px, py);
                    cairo_stroke(cr);
                }
                open = -1;
                continue;
            }
            const int rank = later[si][i];
            if (open >= 0 && rank != open) {
                cairo_line_to(cr, px, py);
                cairo_stroke(cr);
                open = -1;
            }
            if (open < 0) {
                cairo_new_path(cr);
                cairo_move_to(cr, px, py);
                cairo_set_line_width(cr, kWidth + step * rank);
                open = rank;
            } else {
                cairo_line_to(cr, px, py);
            }
        }
    }
    cairo_restore(cr);
}

void draw_line_chart(cairo_t* cr, const LineChart& chart, const LinePlan& plan, int width) {
    const ChartFrame& f = plan.frame;
    draw_chart_title(cr, chart.title, width);
    draw_y_axis(cr, plan.y, f, chart.y_label, true);
    draw_x_ticks(cr, plan.x, f, !plan.has_lower);
    // The x caption under the lowest panel.
    const ChartFrame& bottom = plan.has_lower ? plan.lower_frame : f;
    if (!chart.x_label.empty()) {
        set_colour(cr, kInk);
        set_font(cr, kLabelSize);
        draw_text(cr, chart.x_label, (bottom.x0 + bottom.x1) / 2.0,
                  bottom.y1 + kTickLen + 4.0 + kTickSize + 8.0, 0.5, 0.0);
    }
    draw_axis_lines(cr, f);
    if (!plan.any) draw_no_data(cr, f);
    draw_series(cr, chart.series, plan.x, plan.y, f, chart.log_y);
    if (plan.has_lower) {
        const ChartFrame& l = plan.lower_frame;
        draw_y_axis(cr, plan.lower_y, l, chart.lower->y_label, true);
        draw_x_ticks(cr, plan.x, l, true);
        draw_axis_lines(cr, l);
        draw_series(cr, chart.lower->series, plan.x, plan.lower_y, l, false);
    }
    draw_legend(cr, plan.legend, plan.legend_x, plan.legend_y);
}

template <typename Chart>
Metadata chart_metadata(const Chart& chart, const std::string& fallback) {
    Metadata meta;
    meta.title = chart.title.empty() ? fallback : chart.title;
    return meta;
}

void write_line_chart(const LineChart& chart, const std::string& path, int width, int height,
                      Format format) {
    check_canvas(width, height, "line chart");
    const LinePlan plan = plan_line_chart(chart, width, height);
    Metadata meta = chart_metadata(chart, "line chart");
    meta.labels.push_back(chart.x_label);
    meta.labels.push_back(chart.y_label);
    for (const Series& s : chart.series) meta.labels.push_back(s.label);
    if (chart.lower) {
        meta.labels.push_back(chart.lower->y_label);
        for (const Series& s : chart.lower->series) meta.labels.push_back(s.label);
    }
    render(
        path, format, {width, height},
        [&](cairo_t* cr) { draw_line_chart(cr, chart, plan, width); }, meta);
}

// --- box plot -----------------------------------------------------------------------------------

struct BoxPlan {
    Axis y;
    ChartFrame frame;
    std::vector<BoxStats> stats;
    bool any = false;
    bool rotate_labels = false;
    double slot = 1.0;
};

constexpr double kLabelAngle = 0.6108652381980153;  // 35 degrees

BoxPlan plan_box_plot(const BoxPlot& plot, int width, int height) {
    BoxPlan plan;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const BoxGroup& g : plot.groups) {
        if (plot.log_y) {
            std::vector<double> positive;
            for (double v : g.values) {
                if (v > 0.0) positive.push_back(v);
            }
            plan.stats.push_back(box_stats(positive));
        } else {
            plan.stats.push_back(box_stats(g.values));
        }
        const BoxStats& s = plan.stats.back();
        if (s.n == 0) continue;
        plan.any = true;
        lo = std::min(lo, s.min);
        hi = std::max(hi, s.max);
    }
    if (plot.log_y) {
        plan.y = decade_axis(lo, hi, plan.any);
    } else {
        plan.y = linear_axis(lo, hi, plan.any, std::clamp(height / 70, 3, 10), 0.03);
    }

    Measurer m;
    const double title_h = plot.title.empty() ? 0.0 : kTitleSize + 14.0;
    const double ylabel_w = max_label_width(m.get(), plan.y);
    ChartFrame& f = plan.frame;
    f.x0 = std::round(kPad + (plot.y_label.empty() ? 0.0 : kLabelSize + 10.0) + ylabel_w + 4.0 +
                      kTickLen);
    f.x1 = width - kPad;
    const std::size_t n = std::max<std::size_t>(plot.groups.size(), 1);
    plan.slot = (f.x1 - f.x0) / static_cast<double>(n);
    set_font(m.get(), kLabelSize);
    double label_w = 0.0;
    for (const BoxGroup& g : plot.groups) label_w = std::max(label_w, text_width(m.get(), g.label));
    plan.rotate_labels = label_w > plan.slot - 8.0;
    const double label_h =
        plan.rotate_labels ? label_w * std::sin(kLabelAngle) + kLabelSize * std::cos(kLabelAngle)
                           : kLabelSize;
    f.y0 = std::round(kPad + title_h);
    f.y1 = std::round(height - kPad - std::min(label_h, height * 0.4) - 6.0 - kTickSize - 4.0 -
                      kTickLen);
    if (f.y1 - f.y0 < 20.0) f.y1 = f.y0 + 20.0;
    plan.y.p0 = f.y1;
    plan.y.p1 = f.y0;
    return plan;
}

void draw_box_plot(cairo_t* cr, const BoxPlot& plot, const BoxPlan& plan, int width) {
    const ChartFrame& f = plan.frame;
    draw_chart_title(cr, plot.title, width);
    draw_y_axis(cr, plan.y, f, plot.y_label, true);
    draw_axis_lines(cr, f);
    if (!plan.any) draw_no_data(cr, f);
    const double box_w = std::clamp(plan.slot * 0.55, 4.0, 90.0);
    for (std::size_t i = 0; i < plot.groups.size(); ++i) {
        const BoxStats& s = plan.stats[i];
        const Rgb colour = palette_colour(i);
        const double cx = f.x0 + (static_cast<double>(i) + 0.5) * plan.slot;
        // Labels under the axis: "n = 30", then the group label.
        set_colour(cr, kMuted);
        set_font(cr, kTickSize);
        const double ny = f.y1 + kTickLen + 4.0;
        draw_text(cr, "n = " + std::to_string(s.n), cx, ny, 0.5, 0.0);
        set_colour(cr, kInk);
        set_font(cr, kLabelSize);
        const double ly = ny + kTickSize + 6.0;
        if (plan.rotate_labels) {
            draw_text_rotated(cr, plot.groups[i].label, cx, ly, 1.0, 0.0, -kLabelAngle);
        } else {
            draw_text(cr, plot.groups[i].label, cx, ly, 0.5, 0.0);
        }
        if (s.n == 0) continue;
        const double y_q1 = plan.y.map(s.q1);
        const double y_q3 = plan.y.map(s.q3);
        const double y_med = plan.y.map(s.median);
        const double y_lo = plan.y.map(s.whisker_lo);
        const double y_hi = plan.y.map(s.whisker_hi);
        const double cap = box_w * 0.45;
        cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
        // Whiskers.
        set_colour(cr, shade(colour, 0.75));
        cairo_set_line_width(cr, 1.4);
        cairo_move_to(cr, cx, y_q3);
        cairo_line_to(cr, cx, y_hi);
        cairo_move_to(cr, cx - cap / 2.0, y_hi);
        cairo_line_to(cr, cx + cap / 2.0, y_hi);
        cairo_move_to(cr, cx, y_q1);
        cairo_line_to(cr, cx, y_lo);
        cairo_move_to(cr, cx - cap / 2.0, y_lo);
        cairo_line_to(cr, cx + cap / 2.0, y_lo);
        cairo_stroke(cr);
        // Box (at least 2 px tall so a zero-IQR box is visible).
        const double top = std::min(y_q3, y_med - 1.0);
        const double bottom = std::max(y_q1, y_med + 1.0);
        cairo_rectangle(cr, cx - box_w / 2.0, top, box_w, bottom - top);
        set_colour(cr, colour, 0.30);
        cairo_fill_preserve(cr);
        set_colour(cr, shade(colour, 0.75));
        cairo_set_line_width(cr, 1.5);
        cairo_stroke(cr);
        // Median.
        set_colour(cr, shade(colour, 0.45));
        cairo_set_line_width(cr, 2.6);
        cairo_move_to(cr, cx - box_w / 2.0, y_med);
        cairo_line_to(cr, cx + box_w / 2.0, y_med);
        cairo_stroke(cr);
        // Outliers.
        cairo_set_line_width(cr, 1.3);
        set_colour(cr, shade(colour, 0.75));
        for (double v : s.outliers) {
            cairo_new_path(cr);
            cairo_arc(cr, cx, plan.y.map(v), 3.0, 0.0, 6.2831853);
            cairo_stroke(cr);
        }
    }
}

void write_box_plot(const BoxPlot& plot, const std::string& path, int width, int height,
                    Format format) {
    check_canvas(width, height, "box plot");
    const BoxPlan plan = plan_box_plot(plot, width, height);
    Metadata meta = chart_metadata(plot, "box plot");
    meta.labels.push_back(plot.y_label);
    std::string ticks = plot.log_y ? "y ticks (log10 scale):" : "y ticks:";
    for (double t : plan.y.ticks) ticks += " " + plan.y.label(t);
    meta.labels.push_back(ticks);
    for (const BoxGroup& g : plot.groups) meta.labels.push_back(g.label);
    render(
        path, format, {width, height}, [&](cairo_t* cr) { draw_box_plot(cr, plot, plan, width); },
        meta);
}

}  // namespace

namespace plot_module {

void write_line_chart_png(const LineChart& chart, const std::string& path, int width, int height) {
    write_line_chart(chart, path, width, height, Format::Png);
}

void write_line_chart_svg(const LineChart& chart, const std::string& path, int width, int height) {
    write_line_chart(chart, path, width, height, Format::Svg);
}

void write_box_plot_png(const BoxPlot& plot, const std::string& path, int width, int height) {
    write_box_plot(plot, path, width, height, Format::Png);
}

void write_box_plot_svg(const BoxPlot& plot, const std::string& path, int width, int height) {
    write_box_plot(plot, path, width, height, Format::Svg);
}

}  // namespace plot_module

}  // namespace saco
