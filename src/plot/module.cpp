// The picture module's entry point: the table of its drawing functions (src/io/plot_api.hpp).
// Everything else in the module has hidden visibility, so its code never binds to a same-named
// function of the program that loads it; no exception leaves the module.

#include <cstdio>
#include <exception>

#include "../io/plot_api.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"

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
void write_pareto_chart_png(const ParetoChart& chart, const std::string& path, int width,
                            int height);
void write_pareto_chart_svg(const ParetoChart& chart, const std::string& path, int width,
                            int height);

namespace {

using plot_detail::PlotError;
using plot_detail::PlotStatus;

template <class Fn>
PlotStatus guarded(PlotError* error, Fn&& fn) {
    const auto fail = [&](PlotStatus status, const char* what) {
        saco::format_c(error->message, sizeof error->message, "%s", what);
        return status;
    };
    try {
        fn();
        return PlotStatus::Ok;
    } catch (const ConfigError& e) {
        return fail(PlotStatus::ConfigError, e.what());
    } catch (const IoError& e) {
        return fail(PlotStatus::IoError, e.what());
    } catch (const std::exception& e) {
        return fail(PlotStatus::Other, e.what());
    } catch (...) {
        return fail(PlotStatus::Other, "unknown error in the picture module");
    }
}

PlotStatus size_of(const MapPicture& p, ImageSize* out, PlotError* e) {
    return guarded(e, [&] { *out = plot_module::map_picture_size(p); });
}
PlotStatus cell_px_of(const MapPicture& p, double* out, PlotError* e) {
    return guarded(e, [&] { *out = plot_module::map_cell_px(p); });
}
PlotStatus map(const MapPicture& p, const std::string& path, bool svg, PlotError* e) {
    return guarded(e, [&] {
        svg ? plot_module::write_map_svg(p, path) : plot_module::write_map_png(p, path);
    });
}
PlotStatus line_chart(const LineChart& c, const std::string& path, int w, int h, bool svg,
                      PlotError* e) {
    return guarded(e, [&] {
        svg ? plot_module::write_line_chart_svg(c, path, w, h)
            : plot_module::write_line_chart_png(c, path, w, h);
    });
}
PlotStatus box_plot(const BoxPlot& b, const std::string& path, int w, int h, bool svg,
                    PlotError* e) {
    return guarded(e, [&] {
        svg ? plot_module::write_box_plot_svg(b, path, w, h)
            : plot_module::write_box_plot_png(b, path, w, h);
    });
}
PlotStatus heat_map(const HeatMap& m, const std::string& path, bool svg, PlotError* e) {
    return guarded(e, [&] {
        svg ? plot_module::write_heat_map_svg(m, path) : plot_module::write_heat_map_png(m, path);
    });
}

PlotStatus pareto_chart(const ParetoChart& c, const std::string& path, int w, int h, bool svg,
                        PlotError* e) {
    return guarded(e, [&] {
        svg ? plot_module::write_pareto_chart_svg(c, path, w, h)
            : plot_module::write_pareto_chart_png(c, path, w, h);
    });
}

}  // namespace
}  // namespace saco::plot_module

extern "C" __attribute__((visibility("default"))) const saco::plot_detail::PlotApi*
saco_plot_api_v2() {
    using namespace saco::plot_module;
    static const saco::plot_detail::PlotApi api{
        saco::plot_detail::kPlotApiVersion,
        &size_of,
        &cell_px_of,
        &map,
        &line_chart,
        &box_plot,
        &heat_map,
        &pareto_chart,
    };
    return &api;
}
