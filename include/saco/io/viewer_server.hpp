#pragma once
// The viewer's HTTP server (`saco serve`, docs/viewer.md "The server and its API"): the page,
// the maps of a few folders, and plan requests answered with `saco plan --json`'s document.
// The server itself lives in a module (libsaco_serve.so, src/serve/) loaded on the first call,
// so that no other command loads the HTTP library and its TLS and compression libraries.

#include <atomic>
#include <string>
#include <string_view>
#include <vector>

#include "saco/planners/planner.hpp"

namespace saco {

struct ViewerServerOptions {
    std::string host = "127.0.0.1";
    int port = 8080;  ///< 0: the system picks a free port (on_listening gets the real one)
    /// Folders of maps, named by their path relative to the folder; empty: the bundled maps.
    std::vector<std::string> maps;
    int workers = 0;            ///< plans running at once; 0: the hardware threads, at least 2
    int queue = 16;             ///< plans waiting for a worker; the rest are refused with 503
    double time_budget = 10.0;  ///< seconds per plan; caps a request's own time_budget
    double max_memory_mib = static_cast<double>(kDefaultMaxPlannerMemory >> 20);
    double max_body_mib = 16.0;  ///< request bodies (uploads, plan requests) over it: 413
    int cache = 8;               ///< maps kept loaded (least recently used dropped)
    /// Host names besides localhost, 127.0.0.1, [::1] and `host` that requests may name in
    /// their Host and Origin fields (--allow-host).
    std::vector<std::string> allow_hosts;
    /// Called once the socket listens, with the URL ("http://127.0.0.1:8080/").
    void (*on_listening)(const char* url, void* user) = nullptr;
    void* user = nullptr;
    /// Polled: the server ends (answering what it is answering) once it is true. Null: never.
    const std::atomic<bool>* stop = nullptr;
};

/// The bundled maps folder (data/maps of the source tree, baked in at build time).
std::string default_maps_dir();

/// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback_host(std::string_view host);

/// Checks the options (ConfigError: a port outside 0..65535, a maps folder that is not one, ...),
/// then serves until *options.stop. Throws IoError when the address cannot be bound or the
/// server module is missing.
void run_viewer_server(const ViewerServerOptions& options);

}  // namespace saco
