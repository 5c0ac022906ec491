#pragma once
// Loading saco's optional modules (the picture module, the server module): shared libraries
// opened on first use, so that what they link (cairo and its libraries; the HTTP server) is loaded
// only by the commands that need it. Private to saco::io.

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace saco::detail {

/// Where a module is looked for, in order: $env_var; beside `library_dir` when given (the shared
/// library holding the caller); beside the running program and in its ../lib (the build tree and
/// an installed tree); the build tree's and the install prefix's copies; the dynamic loader's own
/// search (the bare file name).
inline std::vector<std::string> module_candidates(const char* env_var, const char* file_name,
                                                  const char* build_path, const char* install_path,
                                                  const std::filesystem::path& library_dir = {}) {
    namespace fs = std::filesystem;
    std::vector<std::string> out;
    if (const char* env = std::getenv(env_var); env != nullptr && *env != '\0')
        out.emplace_back(env);
    if (!library_dir.empty()) out.push_back((library_dir / file_name).string());
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        out.push_back((exe.parent_path() / file_name).string());
        out.push_back((exe.parent_path() / ".." / "lib" / file_name).string());
    }
    out.emplace_back(build_path);
    out.emplace_back(install_path);
    out.emplace_back(file_name);  // LD_LIBRARY_PATH, the loader's cache
    return out;
}

/// The API table of the first candidate that loads and whose entry point `symbol` returns a
/// table of `version` (kept loaded for the life of the process), else null with what was tried
/// appended to `tried` ("; path: why" each). `what` names the module in those reasons.
template <class Api>
const Api* load_module(const std::vector<std::string>& candidates, const char* symbol, int version,
                       const char* what, std::string& tried) {
    for (const std::string& path : candidates) {
        const bool bare = path.find('/') == std::string::npos;
        std::error_code ec;
        if (!bare && !std::filesystem::exists(path, ec)) continue;
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle == nullptr) {
            const char* why = dlerror();
            tried += "; " + path + ": " + (why != nullptr ? why : "cannot load");
            continue;
        }
        using Entry = const Api* (*)();
        const auto entry = reinterpret_cast<Entry>(dlsym(handle, symbol));
        const Api* api = entry != nullptr ? entry() : nullptr;
        if (api == nullptr || api->version != version) {
            tried += "; " + path + ": not saco's " + what + " of this version";
            dlclose(handle);
            continue;
        }
        return api;
    }
    return nullptr;
}

}  // namespace saco::detail
