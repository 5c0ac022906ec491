#pragma once
// Pictures: maps with planned paths, line charts (convergence curves), box plots, trade-off
// (Pareto) charts and heat maps (pheromone fields), as PNG or SVG. Drawing uses cairo privately;
// every picture is drawn in memory and written by the rules of every output
// (saco/io/atomic_file.hpp): a file is replaced atomically, so a failure leaves no partial file;
// links are followed; "-", a FIFO or a device is written straight through.
//
// Errors: ConfigError for bad options (null grid, size mismatch, absurd sizes); IoError naming
// the file when it cannot be written. Degenerate data (empty series, one point, all-equal values,
// NaN or Inf) is drawn as far as it goes and never throws.
//
// SVG text is drawn as glyph outlines (cairo), so every SVG also carries a <title> and a <desc>
// listing the title, axis labels and legend labels, for search and screen readers.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/cost_layer.hpp"
#include "saco/core/frame.hpp"
#include "saco/core/grid.hpp"

namespace saco {

/// A colour with components in [0, 1].
struct Rgb {
    double r = 0.0;
    double g = 0.0;
    double b = 0.0;
    friend constexpr bool operator==(Rgb, Rgb) = default;
};

/// The i-th colour of the default palette (Okabe-Ito, colour-blind friendly; cycles after 8).
Rgb palette_colour(std::size_t i);

/// Pixel size of a picture.
struct ImageSize {
    int width = 0;
    int height = 0;
    friend constexpr bool operator==(ImageSize, ImageSize) = default;
};

// --- Map pictures -------------------------------------------------------------------------------

/// One path drawn over the map.
struct PathLayer {
    std::string label;          ///< legend text; an empty label is drawn but not listed
    std::vector<Point> points;  ///< cell-centre coordinates: cell (x, y) has its centre at (x, y)
    std::optional<Rgb> colour;  ///< default: palette_colour(layer index)
    bool markers = false;       ///< draw a dot at every vertex
    bool dashed = false;
};

struct MapPicture {
    const Grid* grid = nullptr;      ///< what the planner saw (inflated); required
    const Grid* original = nullptr;  ///< optional: obstacles before inflation, same size as grid;
                                     ///< blocked in grid but free here = "inflation margin"
    std::vector<PathLayer> paths;
    std::optional<Cell> start;  ///< green "S"
    std::optional<Cell> goal;   ///< red "G"
    std::string title;          ///< e.g. "saco  seed 1  length 28.63"
    double cell_px = 0.0;       ///< pixels per cell; 0 = automatic (~800 px on the long side,
                                ///< 2..40 px per cell, less for maps over 2048 cells a side)
    /// With cell_px 0 and max_px > 0 (64..16384): the automatic cell size, made smaller where
    /// needed so the picture's longer side (axes and legend included) is at most max_px pixels;
    /// possibly below one pixel per cell: each pixel then shows its block of cells by the
    /// strongest class in it (obstacle > unknown > margin > free). Text keeps its pixel size.
    int max_px = 0;
    bool grid_lines = true;  ///< thin cell borders when cells are at least 6 px
    bool axes = true;        ///< column/row tick labels (0-based cell coordinates)
    /// Where the grid lies in the world: with yaw 0, tick labels are in map units (x east from
    /// origin_x, y up from origin_y at the bottom edge); with another yaw the axes stay in cells
    /// and their caption says so.
    std::optional<MapFrame> frame;
    /// Cells the map marks unknown, row-major (y * width + x, non-zero = unknown), drawn in
    /// their own colour with a legend entry "unknown"; null or empty: none. Another size is a
    /// ConfigError. An unknown cell is drawn as unknown whether the planner treats it as blocked
    /// or free; the inflation margin around it is drawn as margin.
    const std::vector<std::uint8_t>* unknown = nullptr;
    /// The map's cost layer, same size as grid; null: none. Free cells of cost 1-252 are
    /// shaded from white (cost 0) to the darkest shade (252), with a legend entry; the 253 and
    /// 254 cells are drawn as margin and obstacles by grid and original.
    const CostLayer* costs = nullptr;
};

/// The pixel size write_map_png will produce (SVG: the same size in pt). Throws ConfigError.
ImageSize map_picture_size(const MapPicture& picture);
/// Pixels per cell that `picture` is drawn with (resolves cell_px = 0).
double map_cell_px(const MapPicture& picture);

void write_map_png(const MapPicture& picture, const std::string& path);
void write_map_svg(const MapPicture& picture, const std::string& path);

// --- Charts -------------------------------------------------------------------------------------

/// One line. Points with a NaN or infinite coordinate (or y <= 0 on a log axis) are skipped and
/// break the line. x and y are paired up to the shorter of the two.
struct Series {
    std::string label;
    std::vector<double> x;
    std::vector<double> y;
    std::optional<Rgb> colour;  ///< default: palette_colour(series index)
};

/// A second panel under a line chart, on the chart's x axis (e.g. the runs that have solved by
/// each iteration, under a convergence curve). Its series take the palette by index as the
/// chart's do; their labels go into the SVG's <desc> but not into the legend, so give them the
/// colours of the chart's series they belong to.
struct LinePanel {
    std::string y_label;
    std::vector<Series> series;
    /// The y range when y_max > y_min (e.g. 0 to the number of runs); else the data's.
    double y_min = 0.0;
    double y_max = 0.0;
};

/// Where lines coincide (the same segment between the same two points), an earlier line is
/// drawn wider there, so each later line lies inside it and none hides another.
struct LineChart {
    std::string title;
    std::string x_label;
    std::string y_label;
    std::vector<Series> series;
    bool log_y = false;
    /// Drawn under the chart, about a third of the plot height, sharing the x axis and its range
    /// (the x range covers both panels' data).
    std::optional<LinePanel> lower;
};

/// Width and height in pixels (SVG: pt), each 64..16384, else ConfigError.
void write_line_chart_png(const LineChart& chart, const std::string& path, int width = 900,
                          int height = 560);
void write_line_chart_svg(const LineChart& chart, const std::string& path, int width = 900,
                          int height = 560);

struct BoxGroup {
    std::string label;
    std::vector<double> values;  ///< NaN and Inf are ignored
};

/// Box-and-whisker plot, one box per group: box from the first to the third quartile, a line at
/// the median, whiskers to the most extreme values within 1.5 IQR of the box, dots beyond.
struct BoxPlot {
    std::string title;
    std::string y_label;
    std::vector<BoxGroup> groups;
    bool log_y = false;  ///< log10 axis with decade ticks; values <= 0 are ignored
};

void write_box_plot_png(const BoxPlot& plot, const std::string& path, int width = 900,
                        int height = 560);
void write_box_plot_svg(const BoxPlot& plot, const std::string& path, int width = 900,
                        int height = 560);

/// One point of a trade-off curve (ParetoChart).
struct ParetoPoint {
    double x = 0.0;
    double y = 0.0;
    std::string label;  ///< drawn beside the point (e.g. "W=2"); empty: none
    int anchor = -1;    ///< index into ParetoChart::anchors: ringed with that anchor's marker
};

/// A curve: its points joined in their order (e.g. by rising W). A point with a non-finite
/// coordinate is left out and breaks the line.
struct ParetoFront {
    std::string label;  ///< legend text
    std::vector<ParetoPoint> points;
    std::optional<Rgb> colour;  ///< default: palette_colour(front index)
};

/// Trade-off curves of several planners on two objectives (e.g. path length against clearance),
/// with reference settings ("anchors") marked: anchor k is drawn as marker shape k (ring,
/// diamond, square, triangle) around the points that have it, and listed in the legend.
struct ParetoChart {
    std::string title;
    std::string subtitle;  ///< a second line under the title (e.g. the settings used)
    std::string x_label;
    std::string y_label;
    std::vector<ParetoFront> fronts;
    std::vector<std::string> anchors;  ///< legend text of each anchor marker
    std::string note;                  ///< a line under the chart; empty: none
};

void write_pareto_chart_png(const ParetoChart& chart, const std::string& path, int width = 900,
                            int height = 640);
void write_pareto_chart_svg(const ParetoChart& chart, const std::string& path, int width = 900,
                            int height = 640);

/// Values per cell, e.g. a pheromone field: free cells coloured by value (viridis), obstacles dark,
/// with a colour bar.
struct HeatMap {
    const Grid* grid = nullptr;  ///< required
    std::vector<double> values;  ///< one per cell, row-major (y * width + x); NaN = grey
    std::string title;
    std::string value_label;    ///< caption of the colour bar, e.g. "pheromone"
    bool log_scale = false;     ///< colour by log10(value); values <= 0 are drawn grey
    double cell_px = 0.0;       ///< as in MapPicture
    std::optional<Cell> start;  ///< drawn as MapPicture's "S"
    std::optional<Cell> goal;   ///< drawn as MapPicture's "G"
    /// Legend text of the NaN cells (e.g. "unreachable"); empty: "no value".
    std::string no_value_label;
};

void write_heat_map_png(const HeatMap& map, const std::string& path);
void write_heat_map_svg(const HeatMap& map, const std::string& path);

// --- Building blocks (exposed for tests and for other report writers) -------------------------

/// Axis ticks by Heckbert's "nice numbers": steps of 1, 2 or 5 times a power of ten, and a range
/// [lo, hi] widened to whole steps that covers the data. A degenerate range (lo == hi) is widened
/// around the value; non-finite input gives [0, 1].
struct NiceScale {
    double lo = 0.0;
    double hi = 1.0;
    double step = 0.2;
    std::vector<double> ticks;
};
NiceScale nice_scale(double data_lo, double data_hi, int target_ticks = 6);

/// Quantile of sorted, finite values by linear interpolation between order statistics
/// (Hyndman and Fan type 7, the default of R and NumPy): h = (n - 1) p. NaN when empty.
double quantile_type7(const std::vector<double>& sorted, double p);

/// Summary drawn by a box plot. Non-finite values are ignored; n = 0 leaves everything NaN.
struct BoxStats {
    std::size_t n = 0;
    double min = 0.0, q1 = 0.0, median = 0.0, q3 = 0.0, max = 0.0, mean = 0.0;
    double whisker_lo = 0.0;  ///< smallest value >= q1 - 1.5 IQR (never above q1)
    double whisker_hi = 0.0;  ///< largest value <= q3 + 1.5 IQR (never below q3)
    std::vector<double> outliers;
};
BoxStats box_stats(const std::vector<double>& values);

}  // namespace saco
