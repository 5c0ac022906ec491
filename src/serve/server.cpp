// The viewer server (libsaco_serve.so, loaded by saco::io's run_viewer_server): cpp-httplib
// routes over the map readers, a bounded map cache and run_plan_query. Every bound is enforced
// here: the body size before it is read, read and write timeouts, the connection threads and
// their queue, the plans running and waiting, each plan's time and memory.

#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <httplib.h>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/plan_query.hpp"
#include "saco/io/planner_json.hpp"
#include "saco/io/planning_map.hpp"
#include "saco/planners/registry.hpp"
#include "serve_api.hpp"
#include "viewer_assets.hpp"  // generated: kViewerAssets (cmake/SacoEmbed.cmake)

namespace saco::serve_detail {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// An unknown map or path (404).
class NotFound : public Error {
  public:
    explicit NotFound(const std::string& what) : Error(what) {}
};

/// Read and write timeouts per connection, and how long an idle keep-alive connection holds its
/// thread: a slow or idle client holds one thread for at most this long.
constexpr int kSocketTimeoutSeconds = 5;
constexpr int kKeepAliveSeconds = 2;
/// Connection threads besides the plans' (workers + queue): static files, maps, the 503s.
constexpr int kSpareThreads = 4;
/// Accepted connections waiting for a thread; beyond it the accept loop waits (the system's
/// listen queue holds the rest).
constexpr std::size_t kPendingConnections = 256;
/// The system's listen queue: cpp-httplib listens with 5, which a burst of clients overflows
/// (their connections then fail), so the socket listens again with this.
constexpr int kListenBacklog = 512;
/// Entries looked at when listing a folder (a huge tree is listed in part, not for minutes).
constexpr std::size_t kMaxListedEntries = 20000;

// --- the connection threads: httplib's ThreadPool queues without bound; this one does not.
class BoundedPool : public httplib::TaskQueue {
  public:
    BoundedPool(std::size_t threads, std::size_t pending) : pending_(pending) {
        for (std::size_t i = 0; i < threads; ++i) threads_.emplace_back([this] { work(); });
    }
    void enqueue(std::function<void()> fn) override {
        std::unique_lock<std::mutex> lock(mutex_);
        room_.wait(lock, [&] { return jobs_.size() < pending_ || shutdown_; });
        jobs_.push_back(std::move(fn));
        lock.unlock();
        ready_.notify_one();
    }
    void shutdown() override {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            shutdown_ = true;
        }
        ready_.notify_all();
        room_.notify_all();
        for (auto& t : threads_) t.join();
    }

  private:
    void work() {
        for (;;) {
            std::function<void()> fn;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                ready_.wait(lock, [&] { return !jobs_.empty() || shutdown_; });
                if (jobs_.empty()) return;  // shut down, nothing left
                fn = std::move(jobs_.front());
                jobs_.pop_front();
            }
            room_.notify_one();
            fn();
        }
    }
    std::size_t pending_;
    std::vector<std::thread> threads_;
    std::deque<std::function<void()>> jobs_;
    std::mutex mutex_;
    std::condition_variable ready_, room_;
    bool shutdown_ = false;
};

// --- admission: at most `workers` heavy requests (plans, map loads) at once, `queue` waiting.
class Gate {
  public:
    Gate(int workers, int queue) : workers_(workers), queue_(queue) {}
    /// False when every worker is busy and the queue is full (503).
    bool enter() {
        std::unique_lock<std::mutex> lock(mutex_);
        if (running_ < workers_) {
            ++running_;
            return true;
        }
        if (waiting_ >= queue_) return false;
        ++waiting_;
        free_.wait(lock, [&] { return running_ < workers_; });
        --waiting_;
        ++running_;
        return true;
    }
    void leave() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            --running_;
        }
        free_.notify_one();
    }

  private:
    std::mutex mutex_;
    std::condition_variable free_;
    int workers_, queue_;
    int running_ = 0, waiting_ = 0;
};

class Busy : public Error {
  public:
    Busy() : Error("all workers are busy and the queue is full; retry shortly") {}
};

struct Admitted {
    explicit Admitted(Gate& g) : gate(g) {
        if (!gate.enter()) throw Busy();
    }
    ~Admitted() { gate.leave(); }
    Admitted(const Admitted&) = delete;
    Admitted& operator=(const Admitted&) = delete;
    Gate& gate;
};

// --- map names -------------------------------------------------------------------------------

std::string extension_of(const std::string& name) {
    const std::string ext = fs::path(name).extension().string();
    std::string lower;
    for (char c : ext) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return lower;
}

/// The format a listed file is read as, or empty when it is not listed.
std::string listed_format(const std::string& ext) {
    if (ext == ".txt") return "matrix";
    if (ext == ".map") return "movingai";
    if (ext == ".yaml" || ext == ".yml") return "ros";
    if (ext == ".pgm") return "pgm";
    if (ext == ".png") return "png";
    if (ext == ".json") return "scene";
    return {};
}

/// True when `p` (canonical) lies inside `root` (canonical).
bool inside(const fs::path& p, const fs::path& root) {
    auto r = root.begin(), q = p.begin();
    for (; r != root.end(); ++r, ++q)
        if (q == p.end() || *q != *r) return false;
    return true;
}

/// The image a ROS yaml names (its `image:` value), or empty.
std::string yaml_image(const fs::path& yaml) {
    std::ifstream in(yaml);
    std::string line;
    for (int n = 0; n < 200 && std::getline(in, line); ++n) {
        const auto pos = line.find("image:");
        if (pos == std::string::npos || line.find_first_not_of(" \t") != pos) continue;
        std::string v = line.substr(pos + 6);
        const auto hash = v.find(" #");
        if (hash != std::string::npos) v.resize(hash);
        const auto b = v.find_first_not_of(" \t\"'");
        const auto e = v.find_last_not_of(" \t\r\"'");
        return b == std::string::npos ? std::string() : v.substr(b, e - b + 1);
    }
    return {};
}

struct MapEntry {
    std::string name;
    std::string format;
    fs::path path;  // canonical
};

struct Config {
    std::vector<fs::path> folders;  // canonical
    int workers = 2;
    int queue = 16;
    double time_budget = 10.0;
    std::int64_t max_memory_bytes = kDefaultMaxPlannerMemory;
    std::size_t max_body = 16u << 20;
    std::size_t cache = 8;
};

/// The readable maps of the folders, sorted by name (the first folder wins a name).
std::vector<MapEntry> list_maps(const Config& cfg) {
    std::map<std::string, MapEntry> found;
    for (const fs::path& root : cfg.folders) {
        std::error_code ec;
        std::vector<fs::path> files;
        std::vector<std::string> images;  // named by a yaml of the folder: listed via the yaml
        std::size_t seen = 0;
        for (fs::recursive_directory_iterator
                 it(root, fs::directory_options::skip_permission_denied, ec),
             end;
             !ec && it != end && seen < kMaxListedEntries; it.increment(ec), ++seen) {
            if (it.depth() > 8) it.disable_recursion_pending();
            std::error_code e2;
            if (!it->is_regular_file(e2)) continue;
            const fs::path canon = fs::weakly_canonical(it->path(), e2);
            if (e2 || !inside(canon, root)) continue;  // a link out of the folder
            const std::string ext = extension_of(it->path().filename().string());
            if (listed_format(ext).empty()) continue;
            if (ext == ".yaml" || ext == ".yml") {
                const std::string image = yaml_image(it->path());
                if (!image.empty())
                    images.push_back(
                        fs::weakly_canonical(it->path().parent_path() / image, e2).string());
            }
            files.push_back(it->path());
        }
        for (const fs::path& f : files) {
            std::error_code e2;
            const fs::path canon = fs::weakly_canonical(f, e2);
            const std::string ext = extension_of(f.filename().string());
            if ((ext == ".pgm" || ext == ".png") &&
                std::find(images.begin(), images.end(), canon.string()) != images.end())
                continue;
            if (ext == ".json") {
                // A scene has "obstacles"; other JSON files (results, tables) are not maps.
                const std::string head = read_file_head(f.string(), 1 << 16);
                if (head.find("\"obstacles\"") == std::string::npos) continue;
            }
            const std::string name = f.lexically_relative(root).generic_string();
            found.emplace(name, MapEntry{name, listed_format(ext), canon});
        }
    }
    std::vector<MapEntry> out;
    for (auto& [name, e] : found) out.push_back(std::move(e));
    return out;
}

/// The file a request's map name names inside one of the folders; NotFound otherwise
/// (traversal, absolute names, links out of the folders, NUL, not a regular file).
fs::path resolve_name(const Config& cfg, const std::string& name) {
    const NotFound unknown("unknown map " + quote_path(name) + " (see GET /api/maps)");
    if (name.empty() || name.size() > 4096 || name.find('\0') != std::string::npos ||
        name.front() == '/' || name.find('\\') != std::string::npos)
        throw unknown;
    const fs::path rel(name);
    if (rel.is_absolute() || rel.has_root_name()) throw unknown;
    for (const auto& part : rel)
        if (part == ".." || part == ".") throw unknown;
    for (const fs::path& root : cfg.folders) {
        std::error_code ec;
        const fs::path canon = fs::weakly_canonical(root / rel, ec);
        if (ec || !inside(canon, root)) continue;
        if (fs::is_regular_file(canon, ec)) return canon;
    }
    // A bare file name unique across the folders.
    if (name.find('/') == std::string::npos) {
        std::optional<fs::path> hit;
        for (const MapEntry& e : list_maps(cfg)) {
            if (fs::path(e.name).filename() != name) continue;
            if (hit)
                throw NotFound("map name " + quote_path(name) +
                               " is not unique; give its folder (see GET /api/maps)");
            hit = e.path;
        }
        if (hit) return *hit;
    }
    throw unknown;
}

// --- the map cache ---------------------------------------------------------------------------

struct LoadedEntry {
    std::string name;
    std::shared_ptr<const PlanningMap> map;
};

class MapCache {
  public:
    explicit MapCache(std::size_t capacity) : capacity_(capacity) {}
    std::shared_ptr<const PlanningMap> find(const std::string& key) {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto it = index_.find(key);
        if (it == index_.end()) return nullptr;
        lru_.splice(lru_.begin(), lru_, it->second);  // most recent first
        return it->second->second;
    }
    void put(const std::string& key, std::shared_ptr<const PlanningMap> map) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (const auto it = index_.find(key); it != index_.end()) {
            lru_.erase(it->second);
            index_.erase(it);
        }
        lru_.emplace_front(key, std::move(map));
        index_[key] = lru_.begin();
        while (lru_.size() > capacity_) {
            index_.erase(lru_.back().first);
            lru_.pop_back();
        }
    }

  private:
    using Item = std::pair<std::string, std::shared_ptr<const PlanningMap>>;
    std::mutex mutex_;
    std::size_t capacity_;
    std::list<Item> lru_;
    std::map<std::string, std::list<Item>::iterator> index_;
};

/// Uploaded files, in a private folder removed at the end; at most `capacity` kept (the oldest
/// file removed first).
class Uploads {
  public:
    explicit Uploads(std::size_t capacity) : capacity_(capacity) {
        std::string tmpl = (fs::temp_directory_path() / "saco-serve-XXXXXX").string();
        if (::mkdtemp(tmpl.data()) == nullptr)
            throw IoError("cannot create a private folder for uploads: " +
                          std::string(std::strerror(errno)));
        dir_ = tmpl;
    }
    ~Uploads() {
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    /// Stores the bytes; their name "upload/<16 hex>.ext" and the file.
    std::pair<std::string, fs::path> add(const std::string& bytes, const std::string& ext) {
        std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
        for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
        char hex[17];
        std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
        const std::string file = std::string(hex) + ext;
        const fs::path path = dir_ / file;
        std::lock_guard<std::mutex> lock(mutex_);
        if (std::find(order_.begin(), order_.end(), file) == order_.end()) {
            {
                std::ofstream out(path, std::ios::binary | std::ios::trunc);
                out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
                if (!out.flush())
                    throw IoError("cannot store the upload in " + quote_path(dir_.string()));
            }
            order_.push_back(file);
            while (order_.size() > capacity_) {
                std::error_code ec;
                fs::remove(dir_ / order_.front(), ec);
                order_.pop_front();
            }
        }
        return {"upload/" + file, path};
    }
    std::optional<fs::path> find(const std::string& name) {
        if (name.rfind("upload/", 0) != 0) return std::nullopt;
        const std::string file = name.substr(7);
        std::lock_guard<std::mutex> lock(mutex_);
        if (std::find(order_.begin(), order_.end(), file) == order_.end()) return std::nullopt;
        return dir_ / file;
    }

  private:
    std::size_t capacity_;
    fs::path dir_;
    std::mutex mutex_;
    std::deque<std::string> order_;
};

/// `text` with every `from` replaced by `to` (server paths out of messages).
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
    if (from.empty()) return text;
    for (std::size_t pos = 0; (pos = text.find(from, pos)) != std::string::npos; pos += to.size())
        text.replace(pos, from.size(), to);
    return text;
}

class Server {
  public:
    Server(const Config& cfg, std::atomic<bool>& stopping)
        : cfg_(cfg),
          gate_(cfg.workers, cfg.queue),
          cache_(cfg.cache),
          uploads_(std::max<std::size_t>(cfg.cache, 8)),
          stopping_(stopping) {}

    /// The map `name` (a listed one or an upload) inflated as asked, from the cache or read.
    std::shared_ptr<const PlanningMap> map(const std::string& name, std::optional<double> inflate,
                                           std::optional<InflationRule> rule) {
        fs::path path;
        if (const auto up = uploads_.find(name)) {
            path = *up;
        } else if (name.rfind("upload/", 0) == 0) {
            throw NotFound("unknown map " + quote_path(name) +
                           " (uploads are kept while they are among the latest)");
        } else {
            path = resolve_name(cfg_, name);
        }
        char key_tail[64];
        std::snprintf(key_tail, sizeof key_tail, "\n%.17g\n%d", inflate ? *inflate : -1.0,
                      rule ? static_cast<int>(*rule) : -1);
        const std::string key = path.string() + key_tail;
        if (auto hit = cache_.find(key)) return hit;
        Admitted admitted(gate_);
        PlanningMapOptions o;
        o.inflate = inflate;
        o.rule = rule;
        RunMemoryPlan memory;  // the map alone; each plan checks its own memory
        o.read.memory = run_memory_budget(cfg_.max_memory_bytes, memory);
        PlanningMap loaded;
        try {
            loaded = load_planning_map(path.string(), o);
        } catch (const ParseError& e) {
            throw ConfigError(replace_all(e.what(), path.string(), name));
        } catch (const IoError& e) {
            throw ConfigError(replace_all(e.what(), path.string(), name));
        }
        loaded.file = name;  // the JSON names the map as the client did, not the server's path
        for (std::string& w : loaded.warnings) w = replace_all(w, path.string(), name);
        auto shared = std::make_shared<const PlanningMap>(std::move(loaded));
        cache_.put(key, shared);
        return shared;
    }

    static json map_json(const PlanningMap& m) {
        const std::int32_t w = m.grid.width(), h = m.grid.height();
        std::string cells(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), '0');
        for (std::int32_t y = 0; y < h; ++y) {
            for (std::int32_t x = 0; x < w; ++x) {
                const Cell c{x, y};
                char& v = cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
                                static_cast<std::size_t>(x)];
                if (m.is_unknown(c)) {
                    v = '3';
                } else if (m.original.is_blocked(c)) {
                    v = '1';
                } else if (m.grid.is_blocked(c)) {
                    v = '2';
                }
            }
        }
        return {{"name", m.file},
                {"format", m.format},
                {"width", w},
                {"height", h},
                {"inflate", json_number(m.inflate)},
                {"frame",
                 {{"resolution", json_number(m.frame.resolution)},
                  {"origin",
                   {json_number(m.frame.origin_x), json_number(m.frame.origin_y),
                    json_number(m.frame.origin_yaw)}},
                  {"name", m.frame.name}}},
                {"default_start", {0, 0}},
                {"default_goal", {w - 1, h - 1}},
                {"cells", std::move(cells)}};
    }

    static std::optional<double> inflate_param(const httplib::Request& req) {
        if (!req.has_param("inflate")) return std::nullopt;
        const std::string t = req.get_param_value("inflate");
        std::size_t used = 0;
        double v = 0.0;
        try {
            v = std::stod(t, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used == 0 || used != t.size() || !std::isfinite(v) || v < 0.0 || v > 1e9)
            throw ConfigError("inflate '" + t + "' must be a finite margin >= 0 cells");
        return v;
    }
    static std::optional<InflationRule> rule_param(const httplib::Request& req) {
        if (!req.has_param("inflation_rule")) return std::nullopt;
        return parse_inflation_rule(req.get_param_value("inflation_rule"));
    }

    json plan(const std::string& body) {
        const json request = parse_json(body, "plan request");
        PlanQuery q = plan_query_from_json(request);
        const std::shared_ptr<const PlanningMap> m = map(q.map, q.inflate, q.inflation_rule);
        Admitted admitted(gate_);
        StopCondition stop;
        stop.set_time_budget(q.time_budget > 0.0 ? std::min(q.time_budget, cfg_.time_budget)
                                                 : cfg_.time_budget);
        stop.set_cancel_flag(&stopping_);
        q.limits.max_memory_bytes = cfg_.max_memory_bytes;
        return run_plan_query(*m, q, &stop);
    }

    json upload(const httplib::Request& req) {
        const std::string file = req.get_param_value("name");
        if (file.empty() || file.size() > 255 || file.find('/') != std::string::npos ||
            file.find('\0') != std::string::npos)
            throw ConfigError("POST /api/maps needs ?name=FILE.EXT (a file name, no folder)");
        const std::string ext = extension_of(file);
        if (listed_format(ext).empty())
            throw ConfigError("upload " + quote_path(file) +
                              ": the extension must be one of .txt, .map, .yaml, .pgm, .png, "
                              ".json");
        const auto [name, path] = uploads_.add(req.body, ext);
        return map_json(*map(name, inflate_param(req), rule_param(req)));
    }

    const Config& cfg_;
    Gate gate_;
    MapCache cache_;
    Uploads uploads_;
    std::atomic<bool>& stopping_;
};

void send_json(httplib::Response& res, const json& doc, int status = 200) {
    res.status = status;
    res.set_content(doc.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
    res.status = status;
    res.set_content(json{{"error", message}}.dump(), "application/json");
    if (status == 503) res.set_header("Retry-After", "1");
}

/// Runs a handler, turning every exception into its status and {"error": ...}.
template <class F>
void guarded(httplib::Response& res, F&& f) {
    try {
        f();
    } catch (const NotFound& e) {
        send_error(res, 404, e.what());
    } catch (const Busy& e) {
        send_error(res, 503, e.what());
    } catch (const Error& e) {  // ConfigError, ParseError, LimitError, IoError
        send_error(res, 400, e.what());
    } catch (const std::bad_alloc&) {
        send_error(res, 500, "out of memory");
    } catch (const std::exception& e) {
        send_error(res, 500, e.what());
    } catch (...) {
        send_error(res, 500, "unexpected error");
    }
}

const char* content_type(const std::string& file) {
    const std::string ext = extension_of(file);
    if (ext == ".html") return "text/html; charset=utf-8";
    if (ext == ".js") return "text/javascript; charset=utf-8";
    if (ext == ".css") return "text/css; charset=utf-8";
    return "application/octet-stream";
}

void serve(const ViewerServerOptions& options) {
    Config cfg;
    for (const std::string& dir : options.maps) cfg.folders.push_back(fs::weakly_canonical(dir));
    cfg.workers = options.workers > 0
                      ? options.workers
                      : std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
    cfg.queue = options.queue;
    cfg.time_budget = options.time_budget;
    cfg.max_memory_bytes = memory_limit_bytes(options.max_memory_mib);
    cfg.max_body = static_cast<std::size_t>(options.max_body_mib * 1048576.0);
    cfg.cache = static_cast<std::size_t>(options.cache);

    std::atomic<bool> stopping{false};
    Server server(cfg, stopping);
    httplib::Server http;
    const std::size_t threads = static_cast<std::size_t>(cfg.workers + cfg.queue + kSpareThreads);
    http.new_task_queue = [threads] { return new BoundedPool(threads, kPendingConnections); };
    http.set_payload_max_length(cfg.max_body);
    http.set_read_timeout(kSocketTimeoutSeconds, 0);
    http.set_write_timeout(kSocketTimeoutSeconds, 0);
    http.set_keep_alive_timeout(kKeepAliveSeconds);
    http.set_keep_alive_max_count(100);

    for (const ViewerAsset& asset : kViewerAssets) {
        const std::string route = std::string(asset.name) == "index.html"
                                      ? std::string("/")
                                      : "/" + std::string(asset.name);
        const char* type = content_type(asset.name);
        http.Get(route, [asset, type](const httplib::Request&, httplib::Response& res) {
            res.set_content(reinterpret_cast<const char*>(asset.data), asset.size, type);
        });
        if (route == "/")
            http.Get("/index.html", [asset, type](const httplib::Request&, httplib::Response& res) {
                res.set_content(reinterpret_cast<const char*>(asset.data), asset.size, type);
            });
    }
    http.Get("/api/planners", [](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] {
            std::vector<const PlannerInfo*> planners;
            for (const auto& info : planner_registry()) planners.push_back(&info);
            res.set_content(planners_json(planners).dump(2) + "\n", "application/json");
        });
    });
    http.Get("/api/maps", [&](const httplib::Request&, httplib::Response& res) {
        guarded(res, [&] {
            json maps = json::array();
            for (const MapEntry& e : list_maps(cfg))
                maps.push_back({{"name", e.name}, {"format", e.format}});
            send_json(res, {{"maps", std::move(maps)}});
        });
    });
    http.Get(R"(/api/maps/(.+))", [&](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] {
            const std::string name = req.matches[1];
            send_json(res, Server::map_json(*server.map(name, Server::inflate_param(req),
                                                        Server::rule_param(req))));
        });
    });
    http.Post("/api/maps", [&](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] { send_json(res, server.upload(req), 201); });
    });
    http.Post("/api/plan", [&](const httplib::Request& req, httplib::Response& res) {
        guarded(res, [&] { send_json(res, server.plan(req.body)); });
    });
    // Statuses without a body of ours (413 from the body limit, 404 for unknown paths, 400 for a
    // request httplib could not parse) get the JSON error too.
    http.set_error_handler(
        httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
            if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
            std::string message = "HTTP status " + std::to_string(res.status);
            if (res.status == 400) message = "malformed HTTP request";
            if (res.status == 413) message = "the request body is over the server's --max-body";
            if (res.status == 404) message = "no such page or API path";
            res.set_content(json{{"error", message}}.dump(), "application/json");
            return httplib::Server::HandlerResponse::Handled;
        }));
    http.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
            guarded(res, [&] { std::rethrow_exception(ep); });
        });

    std::atomic<int> listen_fd{-1};
    http.set_socket_options([&listen_fd](socket_t sock) {
        httplib::default_socket_options(sock);
        listen_fd.store(sock);
    });
    int port = options.port;
    if (port == 0) {
        port = http.bind_to_any_port(options.host);
        if (port <= 0)
            throw IoError("cannot listen on " + options.host + ": " + std::strerror(errno));
    } else if (!http.bind_to_port(options.host, port)) {
        throw IoError("cannot listen on " + options.host + ":" + std::to_string(port) + ": " +
                      std::strerror(errno));
    }
    if (listen_fd.load() >= 0) ::listen(listen_fd.load(), kListenBacklog);
    const bool v6 = options.host.find(':') != std::string::npos && options.host.front() != '[';
    const std::string url = "http://" + (v6 ? "[" + options.host + "]" : options.host) + ":" +
                            std::to_string(port) + "/";

    // stop() is a no-op until listen_after_bind() runs: ask until the loop has ended.
    std::atomic<bool> done{false};
    std::thread watcher([&] {
        while (!done.load()) {
            if (options.stop != nullptr && options.stop->load()) {
                stopping.store(true);
                http.stop();
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
    });
    if (options.on_listening != nullptr) options.on_listening(url.c_str(), options.user);
    const bool ok = http.listen_after_bind();
    done.store(true);
    watcher.join();
    if (!ok && !stopping.load()) throw IoError("the server stopped listening on " + url);
}

ServeStatus run(const ViewerServerOptions& options, ServeError* error) {
    const auto fail = [&](ServeStatus s, const char* what) {
        std::snprintf(error->message, sizeof error->message, "%s", what);
        return s;
    };
    try {
        serve(options);
        return ServeStatus::Ok;
    } catch (const ConfigError& e) {
        return fail(ServeStatus::ConfigError, e.what());
    } catch (const IoError& e) {
        return fail(ServeStatus::IoError, e.what());
    } catch (const std::bad_alloc&) {
        return fail(ServeStatus::Other, "out of memory");
    } catch (const std::exception& e) {
        return fail(ServeStatus::Other, e.what());
    } catch (...) {
        return fail(ServeStatus::Other, "unexpected error");
    }
}

const ServeApi kApi{kServeApiVersion, &run};

}  // namespace
}  // namespace saco::serve_detail

extern "C" __attribute__((visibility("default"))) const saco::serve_detail::ServeApi*
saco_serve_api_v1() {
    return &saco::serve_detail::kApi;
}
