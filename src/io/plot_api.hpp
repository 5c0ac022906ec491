#pragma once
// Internal: the table of drawing functions the picture module (libsaco_plot.so, src/plot/)
// hands to saco::io. Pictures need cairo and its twenty libraries; keeping them in a module
// loaded on the first picture spares every other command their start-up (docs/performance.md).
// The module is built with the same compiler and headers as saco::io, so the table passes C++
// types by reference (read only); results and errors come back in plain buffers.

#include <string>

#include "saco/io/plot.hpp"

namespace saco::plot_detail {

inline constexpr int kPlotApiVersion = 5;

/// What a call of the table reports: no exception crosses the module boundary (the module and
/// the program may each carry their own C++ runtime: saco links it statically), so the module
/// catches, and the program rethrows from the kind and the message.
enum class PlotStatus : int { Ok = 0, ConfigError = 1, IoError = 2, Other = 3 };

struct PlotError {
    char message[1024];
};

struct PlotApi {
    int version = kPlotApiVersion;
    PlotStatus (*map_picture_size)(const MapPicture&, ImageSize*, PlotError*);
    PlotStatus (*map_cell_px)(const MapPicture&, double*, PlotError*);
    PlotStatus (*write_map)(const MapPicture&, const std::string&, bool svg, PlotError*);
    PlotStatus (*write_line_chart)(const LineChart&, const std::string&, int, int, bool svg,
                                   PlotError*);
    PlotStatus (*write_box_plot)(const BoxPlot&, const std::string&, int, int, bool svg,
                                 PlotError*);
    PlotStatus (*write_heat_map)(const HeatMap&, const std::string&, bool svg, PlotError*);
    PlotStatus (*write_pareto_chart)(const ParetoChart&, const std::string&, int, int, bool svg,
                                     PlotError*);
};

}  // namespace saco::plot_detail

/// The module's one exported symbol.
#define SACO_PLOT_API_SYMBOL "saco_plot_api_v2"
