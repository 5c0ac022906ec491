// saco::io's side of the viewer server: checks the options, then loads the server module
// (libsaco_serve.so) and runs it. Where the module is looked for, in order: $SACO_SERVE_LIBRARY;
// beside the running program and in its ../lib (the build tree and an installed tree); the build
// tree's and the install prefix's copies; the dynamic loader's own search.

#include "saco/io/viewer_server.hpp"

#include <dlfcn.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <string>
#include <system_error>
#include <vector>

#include "module_loader.hpp"
#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"
#include "serve_api.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

const serve_detail::ServeApi& api() {
    static const serve_detail::ServeApi* loaded = nullptr;
    static std::string error;
    static std::once_flag once;
    std::call_once(once, [] {
        std::string tried;
        loaded = detail::load_module<serve_detail::ServeApi>(
            detail::module_candidates("SACO_SERVE_LIBRARY", SACO_SERVE_FILE_NAME,
                                      SACO_SERVE_BUILD_PATH, SACO_SERVE_INSTALL_PATH),
            SACO_SERVE_API_SYMBOL, serve_detail::kServeApiVersion, "server module", tried);
        if (loaded != nullptr) return;
        error = std::string("saco serve needs saco's server module ") + SACO_SERVE_FILE_NAME +
                ", which was not found" +
                (tried.empty() ? std::string(" beside the program or in ") + SACO_SERVE_INSTALL_PATH
                               : tried) +
                "; set SACO_SERVE_LIBRARY to its path";
    });
    if (loaded == nullptr) throw IoError(error);
    return *loaded;
}

void check_number(double v, bool positive, const char* option) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : v < 0.0))
        throw ConfigError(std::string(option) + " must be a finite number " +
                          (positive ? "> 0" : ">= 0"));
}

}  // namespace

std::string default_maps_dir() {
    // An installed saco (PREFIX/bin/saco) has them in PREFIX/share/saco/maps, wherever the
    // prefix was moved; a build tree has the source tree's.
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const fs::path installed = exe.parent_path().parent_path() / SACO_MAPS_INSTALL_DIR;
        if (fs::is_directory(installed, ec)) return installed.string();
    }
    return SACO_DATA_DIR;
}

bool is_loopback_host(std::string_view host) {
    if (host == "localhost" || host == "::1" || host == "[::1]") return true;
    if (host.substr(0, 4) != "127.") return false;
    int dots = 0;
    for (char c : host) {
        if (c == '.') {
            ++dots;
        } else if (c < '0' || c > '9') {
            return false;
        }
    }
    return dots == 3;
}

void run_viewer_server(const ViewerServerOptions& options) {
    if (options.host.empty()) throw ConfigError("--host is empty");
    if (options.port < 0 || options.port > 65535)
        throw ConfigError("--port " + std::to_string(options.port) + " is not in 0..65535");
    if (options.workers < 0 || options.workers > 256)
        throw ConfigError("--workers must be in 0..256 (0 = the hardware threads)");
    if (options.queue < 0 || options.queue > 4096) throw ConfigError("--queue must be in 0..4096");
    if (options.cache < 1 || options.cache > 1024) throw ConfigError("--cache must be in 1..1024");
    check_number(options.time_budget, true, "--time-budget");
    check_number(options.max_memory_mib, true, "--max-memory");
    check_number(options.max_body_mib, true, "--max-body");
    if (options.max_body_mib > 4096) throw ConfigError("--max-body must be at most 4096 MiB");
    ViewerServerOptions o = options;
    if (o.maps.empty()) o.maps.push_back(default_maps_dir());
    for (const std::string& dir : o.maps) {
        std::error_code ec;
        if (!fs::is_directory(dir, ec))
            throw ConfigError("--maps " + quote_path(dir) + " is not a folder" +
                              (fs::exists(dir, ec) ? "" : " (it does not exist)"));
    }
    serve_detail::ServeError error{};
    switch (api().run(o, &error)) {
        case serve_detail::ServeStatus::Ok:
            return;
        case serve_detail::ServeStatus::ConfigError:
            throw ConfigError(error.message);
        case serve_detail::ServeStatus::IoError:
            throw IoError(error.message);
        case serve_detail::ServeStatus::Other:
            break;
    }
    throw IoError(std::string("server: ") + error.message);
}

}  // namespace saco
