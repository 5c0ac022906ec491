#pragma once
// Internal drawing helpers shared by plot.cpp, plot_map.cpp and plot_chart.cpp (not installed).

#include <cairo.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "saco/io/plot.hpp"

namespace saco::plot_detail {

struct CairoDeleter {
    void operator()(cairo_t* cr) const { cairo_destroy(cr); }
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
    void operator()(cairo_pattern_t* p) const { cairo_pattern_destroy(p); }
};
using CairoPtr = std::unique_ptr<cairo_t, CairoDeleter>;
using SurfacePtr = std::unique_ptr<cairo_surface_t, CairoDeleter>;
using PatternPtr = std::unique_ptr<cairo_pattern_t, CairoDeleter>;

enum class Format { Png, Svg };

/// Text that goes into an SVG's <title> and <desc> (cairo draws SVG text as outlines).
struct Metadata {
    std::string title;
    std::vector<std::string> labels;
};

/// Draws a width x height picture with `draw` and writes it atomically to `path`.
/// Throws IoError naming the file when cairo or the file system fails.
void render(const std::string& path, Format format, ImageSize size,
            const std::function<void(cairo_t*)>& draw, const Metadata& metadata);

/// Throws ConfigError unless 64 <= width, height <= 16384.
void check_canvas(int width, int height, const char* what);

/// A context on a 1x1 surface for measuring text before the picture size is known.
class Measurer {
  public:
    Measurer();
    cairo_t* get() const { return cr_.get(); }

  private:
    SurfacePtr surface_;
    CairoPtr cr_;
};

// Layout shared by the pictures: the padding around the plot area and the tick marks' length.
inline constexpr double kPad = 14.0;
inline constexpr double kTickLen = 4.0;
inline constexpr double kHalfPi = 1.57079632679489661923;

// Colours and styles.
inline constexpr Rgb kWhite{1.0, 1.0, 1.0};
inline constexpr Rgb kInk{0.13, 0.13, 0.13};       ///< text and frames
inline constexpr Rgb kMuted{0.40, 0.40, 0.40};     ///< captions, secondary text
inline constexpr Rgb kGridLine{0.86, 0.86, 0.86};  ///< chart grid lines
inline constexpr Rgb kObstacle{0.17, 0.17, 0.17};  ///< map obstacles
inline constexpr Rgb kMargin{0.74, 0.74, 0.74};    ///< inflation margin
inline constexpr Rgb kNoValue{0.80, 0.80, 0.80};   ///< heat map cells without a value
inline constexpr Rgb kUnknown{0.55, 0.60, 0.70};   ///< map cells marked unknown (slate)
inline constexpr Rgb kCostly{0.95, 0.55, 0.20};    ///< the costliest free cell (252), amber
inline constexpr Rgb kStart{0.10, 0.62, 0.22};     ///< start marker
inline constexpr Rgb kGoal{0.84, 0.15, 0.16};      ///< goal marker
inline constexpr double kTitleSize = 16.0;
inline constexpr double kLabelSize = 13.0;
inline constexpr double kTickSize = 11.5;
inline constexpr double kLegendSize = 12.5;

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0);
void set_font(cairo_t* cr, double size, bool bold = false);
double text_width(cairo_t* cr, const std::string& text);
/// Height used to place a line of text: size * (cap height + descent).
inline double text_height(double size) { return size; }
/// Draws `text` so that its box's point (ax, ay) lands on (x, y): ax 0 = left, 0.5 = centre,
/// 1 = right; ay 0 = top, 0.5 = middle, 1 = bottom. Uses the current font.
void draw_text(cairo_t* cr, const std::string& text, double x, double y, double ax, double ay);
/// The same, rotated by `angle` radians around (x, y).
void draw_text_rotated(cairo_t* cr, const std::string& text, double x, double y, double ax,
                       double ay, double angle);

/// Tick label for value v on an axis with the given step ("0.25", "1200", "1e-05").
std::string format_tick(double v, double step);
/// Ticks for a log axis over [lo, hi] (lo > 0): powers of ten, with 2 and 5 multiples when the
/// range spans few decades, or linear nice ticks within the range for very narrow ranges.
std::vector<double> log_ticks(double lo, double hi);

/// Viridis colour map, t in [0, 1].
Rgb viridis(double t);
/// A darker shade (f < 1) for outlines.
Rgb shade(Rgb c, double f);

/// The legend sample drawn before a label.
struct LegendEntry {
    enum class Kind { Line, Swatch, Disc, Box };
    Kind kind = Kind::Line;
    std::string label;
    Rgb colour{};
    bool dashed = false;
    bool markers = false;
    std::string letter;  ///< for Disc: "S" or "G"
    int dash_style = 0;  ///< for a dashed Line: set_dash_style's style
};
/// One of four dash patterns (style modulo 4: dashes, dots, dash-dot, long dashes), scaled by
/// the line width, so several dashed paths over each other stay apart.
/// `offset` (pixels into the pattern) continues a pattern over separately stroked pieces.
void set_dash_style(cairo_t* cr, int style, double line_width, double offset = 0.0);

/// For each segment (points k, k + 1) of each line, how many later lines draw the same segment
/// (either direction, exactly equal endpoints; 0 where an endpoint is not finite). A line drawn
/// that many steps wider there lies under every later line on it as a visible border, so where
/// lines coincide none hides another, and elsewhere each keeps its own width.
std::vector<std::vector<int>> later_overlaps(const std::vector<std::vector<Point>>& lines);
/// Size of a legend box with these entries.
ImageSize legend_size(cairo_t* cr, const std::vector<LegendEntry>& entries);
/// Draws the legend box with its top-left corner at (x, y).
void draw_legend(cairo_t* cr, const std::vector<LegendEntry>& entries, double x, double y);
/// A filled disc with a white letter (start / goal markers).
void draw_disc(cairo_t* cr, double x, double y, double radius, Rgb colour,
               const std::string& letter);

}  // namespace saco::plot_detail
