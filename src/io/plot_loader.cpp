// saco::io's picture functions: forwarders to the picture module (libsaco_plot.so), loaded on
// the first call. Where the module is looked for, in order: $SACO_PLOT_LIBRARY; beside the
// shared saco::io library (libsaco_io.so, wherever its tree was installed); beside the running
// program and in its ../lib (the build tree and an installed tree); the build tree's and the
// install prefix's copies; the dynamic loader's own search.

#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "module_loader.hpp"
#include "plot_api.hpp"
#include "saco/core/error.hpp"
#include "saco/io/plot.hpp"

namespace saco {

namespace {

namespace fs = std::filesystem;

const char kAnchor = 0;  // an address inside this file's library

// The shared library this code was loaded from (libsaco_io.so), or empty when it is linked into
// the program (a static saco::io: for the main program dladdr names argv[0]).
fs::path shared_library(const fs::path& exe) {
    Dl_info info{};
    if (dladdr(&kAnchor, &info) == 0 || info.dli_fname == nullptr) return {};
    const std::string name = info.dli_fname;
    if (name.find('/') == std::string::npos) return {};
    std::error_code ec;
    fs::path p = fs::canonical(name, ec);
    if (ec || (!exe.empty() && fs::equivalent(p, exe, ec))) return {};
    return p;
}

struct Loaded {
    const plot_detail::PlotApi* api = nullptr;
    std::string error;
};

const Loaded& load() {
    static Loaded loaded;
    static std::once_flag once;
    std::call_once(once, [] {
        std::error_code ec;
        const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
        const fs::path lib = shared_library(ec ? fs::path() : exe);
        std::string tried;
        loaded.api = detail::load_module<plot_detail::PlotApi>(
            detail::module_candidates("SACO_PLOT_LIBRARY", SACO_PLOT_FILE_NAME,
                                      SACO_PLOT_BUILD_PATH, SACO_PLOT_INSTALL_PATH,
                                      lib.empty() ? fs::path() : lib.parent_path()),
            SACO_PLOT_API_SYMBOL, plot_detail::kPlotApiVersion, "picture module", tried);
        if (loaded.api != nullptr) return;
        std::string& e = loaded.error;
        e = "pictures need saco's picture module ";
        e += SACO_PLOT_FILE_NAME;
        e += " (with cairo), which was not found";
        e += tried.empty() ? std::string(" beside the program or in ") + SACO_PLOT_INSTALL_PATH
                           : tried;
        e += "; set SACO_PLOT_LIBRARY to its path";
    });
    return loaded;
}

const plot_detail::PlotApi& api() {
    const Loaded& l = load();
    if (l.api == nullptr) throw IoError(l.error);
    return *l.api;
}

// Rethrows what the module reported, as the exception it caught.
void check(plot_detail::PlotStatus status, const plot_detail::PlotError& error) {
    switch (status) {
        case plot_detail::PlotStatus::Ok:
            return;
        case plot_detail::PlotStatus::ConfigError:
            throw ConfigError(error.message);
        case plot_detail::PlotStatus::IoError:
            throw IoError(error.message);
        case plot_detail::PlotStatus::Other:
            break;
    }
    throw IoError(std::string("picture module: ") + error.message);
}

}  // namespace

ImageSize map_picture_size(const MapPicture& picture) {
    ImageSize out;
    plot_detail::PlotError e{};
    check(api().map_picture_size(picture, &out, &e), e);
    return out;
}
double map_cell_px(const MapPicture& picture) {
    double out = 0.0;
    plot_detail::PlotError e{};
    check(api().map_cell_px(picture, &out, &e), e);
    return out;
}
void write_map_png(const MapPicture& picture, const std::string& path) {
    plot_detail::PlotError e{};
    check(api().write_map(picture, path, false, &e), e);
}
void write_map_svg(const MapPicture& picture, const std::string& path) {
    plot_detail::PlotError e{};
    check(api().write_map(picture, path, true, &e), e);
}
void write_line_chart_png(const LineChart& chart, const std::string& path, int width, int height) {
    plot_detail::PlotError e{};
    check(api().write_line_chart(chart, path, width, height, false, &e), e);
}
void write_line_chart_svg(const LineChart& chart, const std::string& path, int width, int height) {
    plot_detail::PlotError e{};
    check(api().write_line_chart(chart, path, width, height, true, &e), e);
}
void write_box_plot_png(const BoxPlot& plot, const std::string& path, int width, int height) {
    plot_detail::PlotError e{};
    check(api().write_box_plot(plot, path, width, height, false, &e), e);
}
void write_box_plot_svg(const BoxPlot& plot, const std::string& path, int width, int height) {
    plot_detail::PlotError e{};
    check(api().write_box_plot(plot, path, width, height, true, &e), e);
}
void write_pareto_chart_png(const ParetoChart& chart, const std::string& path, int width,
                            int height) {
    plot_detail::PlotError e{};
    check(api().write_pareto_chart(chart, path, width, height, false, &e), e);
}
void write_pareto_chart_svg(const ParetoChart& chart, const std::string& path, int width,
                            int height) {
    plot_detail::PlotError e{};
    check(api().write_pareto_chart(chart, path, width, height, true, &e), e);
}
void write_heat_map_png(const HeatMap& map, const std::string& path) {
    plot_detail::PlotError e{};
    check(api().write_heat_map(map, path, false, &e), e);
}
void write_heat_map_svg(const HeatMap& map, const std::string& path) {
    plot_detail::PlotError e{};
    check(api().write_heat_map(map, path, true, &e), e);
}

}  // namespace saco
