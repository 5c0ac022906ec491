// The picture module's entry point: the table of its drawing functions (src/io/plot_api.hpp).
// Everything else in the module has hidden visibility, so its code never binds to a same-named
// function of the program that loads it.

#include "../io/plot_api.hpp"

namespace saco::plot_module {
ImageSize map_picture_size(const MapPicture& picture);
double map_cell_px(const MapPicture& picture);
void write_map_png(const MapPicture& picture, const std::string& path);
void write_map_svg(const MapPicture& picture, const std::string& path);
void write_line_chart_png(const LineChart& chart, const std::string& path, int width, int height);
void write_line_chart_svg(const LineChart& chart, const std::string& path, int width, int height);
void write_box_plot_png(const BoxPlot& plot, const std::string& path, int width, int height);
void write_box_plot_svg(const BoxPlot& plot, const std::string& path, int width, int height);
void write_heat_map_png(const HeatMap& map, const std::string& path);
void write_heat_map_svg(const HeatMap& map, const std::string& path);
}  // namespace saco::plot_module

extern "C" __attribute__((visibility("default"))) const saco::plot_detail::PlotApi*
saco_plot_api_v1() {
    using namespace saco::plot_module;
    static const saco::plot_detail::PlotApi api{
        saco::plot_detail::kPlotApiVersion,
        &map_picture_size,
        &map_cell_px,
        &write_map_png,
        &write_map_svg,
        &write_line_chart_png,
        &write_line_chart_svg,
        &write_box_plot_png,
        &write_box_plot_svg,
        &write_heat_map_png,
        &write_heat_map_svg,
    };
    return &api;
}
