#pragma once
// Internal: the table of drawing functions the picture module (libsaco_plot.so, src/plot/)
// hands to saco::io. Pictures need cairo and its twenty libraries; keeping them in a module
// loaded on the first picture spares every other command their start-up (docs/performance.md).
// The module is built with the same compiler as saco::io, so the table passes C++ types.

#include <string>

#include "saco/io/plot.hpp"

namespace saco::plot_detail {

inline constexpr int kPlotApiVersion = 1;

struct PlotApi {
    int version = kPlotApiVersion;
    ImageSize (*map_picture_size)(const MapPicture&);
    double (*map_cell_px)(const MapPicture&);
    void (*write_map_png)(const MapPicture&, const std::string&);
    void (*write_map_svg)(const MapPicture&, const std::string&);
    void (*write_line_chart_png)(const LineChart&, const std::string&, int, int);
    void (*write_line_chart_svg)(const LineChart&, const std::string&, int, int);
    void (*write_box_plot_png)(const BoxPlot&, const std::string&, int, int);
    void (*write_box_plot_svg)(const BoxPlot&, const std::string&, int, int);
    void (*write_heat_map_png)(const HeatMap&, const std::string&);
    void (*write_heat_map_svg)(const HeatMap&, const std::string&);
};

}  // namespace saco::plot_detail

/// The module's one exported symbol.
#define SACO_PLOT_API_SYMBOL "saco_plot_api_v1"
