#pragma once
// Internal: the entry point the server module (libsaco_serve.so) hands to saco::io. The module
// is built with the same compiler and headers, so the options pass by reference (read only);
// no exception crosses the boundary (the module may carry its own C++ runtime): errors come
// back as a kind and a message.

#include "saco/io/viewer_server.hpp"

namespace saco::serve_detail {

inline constexpr int kServeApiVersion = 2;  // 2: ViewerServerOptions::allow_hosts

enum class ServeStatus : int { Ok = 0, ConfigError = 1, IoError = 2, Other = 3 };

struct ServeError {
    char message[1024];
};

struct ServeApi {
    int version = kServeApiVersion;
    ServeStatus (*run)(const ViewerServerOptions&, ServeError*);
};

}  // namespace saco::serve_detail

/// The module's one exported symbol.
#define SACO_SERVE_API_SYMBOL "saco_serve_api_v1"
