// The viewer server (libsaco_serve.so, loaded by saco::io's run_viewer_server): saco's own
// HTTP layer (http.hpp) with routes over the map readers, a bounded map cache and
// run_plan_request. Every bound is enforced here or in the HTTP layer: who may ask (the Host and
// Origin of a request, the content types a web page cannot send across origins), each
// request's sizes and deadline, the connections, the plans running and waiting, each plan's
// and each map load's time and memory. docs/viewer.md has the threat model.

#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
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
#include <set>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include "../io/serve_api.hpp"
#include "http.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/planner_json.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"
#include "saco/setup/planning_map.hpp"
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

/// Connection threads besides the plans' (workers + queue): static files, maps, the 503s. Only
/// complete requests reach these threads (the HTTP layer reads every connection on its own
/// event thread), so a slow client never holds one.
constexpr int kSpareThreads = 4;
/// Entries looked at when listing a folder (a huge tree is listed in part, not for minutes).
constexpr std::size_t kMaxListedEntries = 20000;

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
    return http::lower_ascii(fs::path(name).extension().string());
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

/// A request the server refuses to serve to its sender (403): a foreign Host or Origin, a
/// content type a web page may send across origins without asking.
class Forbidden : public Error {
  public:
    explicit Forbidden(const std::string& what) : Error(what) {}
};

/// The server's time budget ended while a map was read, rasterised or inflated (503).
class TimeUp : public Error {
  public:
    explicit TimeUp(const std::string& what) : Error(what) {}
};

struct MapEntry {
    std::string name;
    std::string format;
    fs::path path;  // canonical
};

struct Config {
    std::vector<fs::path> folders;  // canonical
    int workers = 2;
    int queue = 16;
    int max_threads = 2;  ///< a plan request's `threads`: the hardware threads
    double time_budget = 10.0;
    std::int64_t max_memory_bytes = kDefaultMaxPlannerMemory;
    std::size_t max_body = 16u << 20;
    std::size_t cache = 8;
};

/// `text` with every `from` replaced by `to` (server paths out of messages).
std::string replace_all(std::string text, const std::string& from, const std::string& to) {
    if (from.empty()) return text;
    for (std::size_t pos = 0; (pos = text.find(from, pos)) != std::string::npos; pos += to.size())
        text.replace(pos, from.size(), to);
    return text;
}

/// Prints each warning about the served folders once (the listing is made again per request).
void warn_once(const std::string& text) {
    static std::mutex mutex;
    static std::set<std::string> said;
    std::lock_guard<std::mutex> lock(mutex);
    if (said.size() < 10000 && said.insert(text).second)
        std::fprintf(stderr, "warning: %s\n", text.c_str());
}

/// A yaml of a served folder: the canonical image it names when the server serves it; nullopt
/// (with a warning) when its image lies outside its folder or its header is refused (a bad
/// origin, a bad resolution, not a map_server yaml).
std::optional<std::string> servable_yaml_image(const fs::path& yaml, const std::string& name) {
    try {
        const std::string text = read_file_limited(yaml.string(), 1 << 20);
        // The header's checks (resolution, origin and its yaw) are the reader's own.
        const RosMapInfo info = parse_ros_map_info(text, name);
        return ros_image_path(yaml.string(), info, yaml.parent_path().string());
    } catch (const Error& e) {
        warn_once("--maps: " + quote_path(name) +
                  " is not served: " + replace_all(e.what(), yaml.string(), name));
        return std::nullopt;
    }
}

/// The readable maps of the folders, sorted by name (the first folder wins a name). Names that
/// are not valid UTF-8 are left out (no request can name them).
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
            const std::string name = it->path().lexically_relative(root).generic_string();
            if (!http::valid_utf8(name)) continue;
            if (ext == ".yaml" || ext == ".yml") {
                const auto image = servable_yaml_image(it->path(), name);
                if (!image) continue;
                images.push_back(*image);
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
        name.front() == '/' || name.find('\\') != std::string::npos || !http::valid_utf8(name))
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

/// A loaded map and, built on first demand, its map document (GET /api/maps/NAME), shared by
/// every request for it: twenty clients of one large map hold one map and one document.
struct CachedMap {
    std::shared_ptr<const PlanningMap> map;
    double bytes = 0.0;  ///< the map's estimated memory, and the document's

    std::shared_ptr<const std::string> document() const {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!doc_) doc_ = std::make_shared<const std::string>(build());
        return doc_;
    }

    /// An idle planner object of configuration `key` that planned on this map, or null. Plans on
    /// a cached map reuse them: a warm map, whose per-map tables (jps's jump distances) are built
    /// once instead of per request.
    std::unique_ptr<Planner> take_planner(const std::string& key) const {
        std::lock_guard<std::mutex> lock(mutex_);
        const auto it = idle_.find(key);
        if (it == idle_.end() || it->second.empty()) return nullptr;
        std::unique_ptr<Planner> p = std::move(it->second.back());
        it->second.pop_back();
        return p;
    }
    /// Back to the idle ones; a few per configuration (one per concurrent request) are kept.
    void give_back(const std::string& key, std::unique_ptr<Planner> planner) const {
        std::lock_guard<std::mutex> lock(mutex_);
        auto& pool = idle_[key];
        if (pool.size() < kIdlePlanners) pool.push_back(std::move(planner));
    }

  private:
    static constexpr std::size_t kIdlePlanners = 2;
    std::string build() const;
    mutable std::mutex mutex_;
    mutable std::shared_ptr<const std::string> doc_;
    mutable std::map<std::string, std::vector<std::unique_ptr<Planner>>> idle_;
};

/// `json::dump`, with bytes that are not UTF-8 (a file name) replaced, never thrown on.
std::string dump(const json& doc, int indent = -1) {
    return doc.dump(indent, ' ', false, json::error_handler_t::replace);
}

std::string CachedMap::build() const {
    const PlanningMap& m = *map;
    const std::int32_t w = m.grid.width(), h = m.grid.height();
    const json meta = {{"name", m.file},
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
                       {"default_goal", {w - 1, h - 1}}};
    std::string doc = dump(meta);
    doc.pop_back();  // the closing brace: the cells go last, written straight into the text
    doc += ",\"cells\":\"";
    const std::size_t first = doc.size();
    doc.resize(first + static_cast<std::size_t>(w) * static_cast<std::size_t>(h), '0');
    for (std::int32_t y = 0; y < h; ++y) {
        for (std::int32_t x = 0; x < w; ++x) {
            const Cell c{x, y};
            char& v = doc[first + static_cast<std::size_t>(y) * static_cast<std::size_t>(w) +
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
    doc += "\"}";
    return doc;
}

/// The maps loaded, least recently used dropped past `capacity` maps or `max_bytes` of them
/// (the newest is always kept). A map being loaded is loaded once: requests for it meanwhile
/// wait for that load instead of reading it again.
class MapCache {
  public:
    MapCache(std::size_t capacity, double max_bytes) : capacity_(capacity), max_bytes_(max_bytes) {}

    std::shared_ptr<const CachedMap> get(const std::string& key,
                                         const std::function<std::shared_ptr<CachedMap>()>& load) {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            if (const auto it = index_.find(key); it != index_.end()) {
                lru_.splice(lru_.begin(), lru_, it->second);  // most recent first
                return it->second->second;
            }
            if (loading_.count(key) == 0) break;
            done_.wait(lock);  // then look again: a load cut short or failed is not kept
        }
        loading_.insert(key);
        lock.unlock();
        std::shared_ptr<CachedMap> entry;
        try {
            entry = load();
        } catch (...) {
            lock.lock();
            loading_.erase(key);
            done_.notify_all();
            throw;
        }
        lock.lock();
        loading_.erase(key);
        if (entry->map->complete) put(key, entry);
        done_.notify_all();
        return entry;
    }

  private:
    void put(const std::string& key, std::shared_ptr<const CachedMap> entry) {
        total_ += entry->bytes;
        lru_.emplace_front(key, std::move(entry));
        index_[key] = lru_.begin();
        while (lru_.size() > 1 && (lru_.size() > capacity_ || total_ > max_bytes_)) {
            total_ -= lru_.back().second->bytes;
            index_.erase(lru_.back().first);
            lru_.pop_back();
        }
    }

    using Item = std::pair<std::string, std::shared_ptr<const CachedMap>>;
    std::mutex mutex_;
    std::condition_variable done_;
    std::size_t capacity_;
    double max_bytes_;
    double total_ = 0.0;
    std::list<Item> lru_;
    std::map<std::string, std::list<Item>::iterator> index_;
    std::set<std::string> loading_;
};

/// Uploaded files, in a private folder (mode 0700) removed at the end; at most `capacity` kept
/// (the oldest file removed first).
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
    const fs::path& folder() const { return dir_; }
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

std::string format_seconds(double s) {
    char buf[32];
    format_c(buf, sizeof buf, "%g", s);
    return buf;
}

class Server {
  public:
    Server(const Config& cfg, const std::atomic<bool>& stopping)
        : cfg_(cfg),
          gate_(cfg.workers, cfg.queue),
          cache_(cfg.cache, static_cast<double>(cfg.max_memory_bytes)),
          uploads_(std::max<std::size_t>(cfg.cache, 8)),
          stopping_(stopping) {}

    /// The file a request names (a listed map or an upload; `what`: "map", "costmap" in the
    /// NotFound message) and the folder its yaml's image must lie in.
    std::pair<fs::path, std::string> locate(const std::string& name, const char* what) {
        if (const auto up = uploads_.find(name))
            return {*up, uploads_.folder().string()};  // an upload's image is an upload
        if (name.rfind("upload/", 0) == 0)
            throw NotFound(std::string("unknown ") + what + " " + quote_path(name) +
                           " (uploads are kept while they are among the latest)");
        try {
            const fs::path path = resolve_name(cfg_, name);
            return {path, path.parent_path().string()};
        } catch (const NotFound&) {
            if (std::string_view(what) == "map") throw;
            throw NotFound(std::string("unknown ") + what + " " + quote_path(name) +
                           " (see GET /api/maps)");
        }
    }

    /// A message without the server's folders: names as a client gives them.
    std::string client_text(std::string text) const {
        for (const fs::path& root : cfg_.folders) text = replace_all(text, root.string() + "/", "");
        return replace_all(text, uploads_.folder().string() + "/", "upload/");
    }

    /// The map `name` (a listed one or an upload) inflated as asked, from the cache or read.
    /// A read runs under a worker (unless the caller holds one: `admitted`) and under `stop`
    /// (null: the server's own time budget); a read cut short by it comes back incomplete for
    /// a plan (`stop` given) and is TimeUp otherwise. Incomplete maps are not cached.
    std::shared_ptr<const CachedMap> map(const std::string& name, const PlanningMapOptions& prep,
                                         const StopCondition* stop, bool admitted,
                                         const std::string& costmap_name = {}) {
        // Not a structured binding: the loader's lambda captures them (clang 14 refuses it).
        const auto located = locate(name, "map");
        const fs::path& path = located.first;
        const std::string& image_folder = located.second;
        const std::string key = path.string() + "\n" + preparation_key(prep);
        auto entry = cache_.get(key, [&] {
            std::optional<Admitted> gate;
            if (!admitted) gate.emplace(gate_);
            StopCondition own;
            own.set_time_budget(cfg_.time_budget);
            own.set_cancel_flag(&stopping_);
            const StopCondition* budget = stop != nullptr ? stop : &own;
            PlanningMapOptions o = prep;
            o.stop = budget;
            o.read.stop = budget;
            o.read.image_folder = image_folder;
            RunMemoryPlan memory;  // the map alone; each plan checks its own memory
            o.read.memory = run_memory_budget(cfg_.max_memory_bytes, memory);
            PlanningMap loaded;
            // Messages name the files as the client did, never by the server's paths.
            const auto named = [&](const char* what) {
                std::string text = replace_all(what, path.string(), name);
                if (!prep.costmap.empty()) text = replace_all(text, prep.costmap, costmap_name);
                return client_text(std::move(text));
            };
            try {
                loaded = load_planning_map(path.string(), o);
            } catch (const ParseError& e) {
                throw ConfigError(named(e.what()));
            } catch (const IoError& e) {
                throw ConfigError(named(e.what()));
            } catch (const LimitError& e) {
                throw LimitError(named(e.what()));
            } catch (const ConfigError& e) {
                throw ConfigError(named(e.what()));
            }
            if (budget->has_fired()) loaded.complete = false;  // cut short after the read
            loaded.file = name;  // the JSON names the map as the client did, not the path
            if (!loaded.costmap.empty()) loaded.costmap = costmap_name;
            for (std::string& w : loaded.warnings) w = named(w.c_str());
            auto out = std::make_shared<CachedMap>();
            const double cells = static_cast<double>(loaded.grid.width()) * loaded.grid.height();
            // + the document, + the cost layer
            out->bytes =
                (kLoadedMapBytesPerCell + 1.0 + (loaded.costs.empty() ? 0.0 : 1.0)) * cells;
            out->map = std::make_shared<const PlanningMap>(std::move(loaded));
            return out;
        });
        if (!entry->map->complete && stop == nullptr) {
            throw TimeUp(stopping_.load()
                             ? "the server is stopping"
                             : "map " + quote_path(name) +
                                   " could not be read and prepared within the server's "
                                   "--time-budget of " +
                                   format_seconds(cfg_.time_budget) + " s");
        }
        return entry;
    }

    /// What makes two preparations of one file differ, as text: the cache's key.
    static std::string preparation_key(const PlanningMapOptions& o) {
        char text[400];
        const MapFrame f = o.frame.value_or(MapFrame{});
        const CostInflation c = o.cost_inflation.value_or(CostInflation{-1.0, -1.0, 0.0, 0.0});
        saco::format_c(text, sizeof text,
                       "%d %d %d %lld %.17g %d %.17g %d %.17g %.17g %.17g %.17g %.17g %.17g",
                       static_cast<int>(o.read.format), o.read.unknown_is_blocked ? 1 : 0,
                       o.read.strict ? 1 : 0, static_cast<long long>(o.read.max_cells),
                       o.inflate.value_or(-1.0), o.rule ? static_cast<int>(*o.rule) : -1,
                       o.robot_radius.value_or(-1.0), o.frame ? 1 : 0, f.resolution, f.origin_x,
                       f.origin_y, f.origin_yaw, c.inflation_radius, c.cost_scaling_factor);
        // The cost layer's file (a canonical path) and its image folder.
        return std::string(text) + "\n" + o.costmap + "\n" + o.costmap_image_folder;
    }

    /// GET /api/maps/NAME's and an upload's ?inflate= and ?inflation_rule=.
    static PlanningMapOptions preparation_params(const http::Request& req) {
        // Checked as a plan request's are, with the same messages.
        PlanRequest r;
        r.spelling = OptionSpelling::Key;
        if (const std::string* t = req.param("inflate")) {
            double v = 0.0;
            const auto [end, ec] = std::from_chars(t->data(), t->data() + t->size(), v);
            if (ec != std::errc() || end != t->data() + t->size())
                throw ConfigError("inflate '" + *t + "' is not a number");
            r.inflate = v;
        }
        if (const std::string* t = req.param("inflation_rule")) r.inflation_rule = *t;
        return check_plan_request(r).map_options;
    }

    PlanDocument plan(const std::string& body) {
        const json body_json = parse_json(body, "plan request");
        PlanRequest request = plan_request_from_json(body_json);
        // The server's own limits: a request may lower them, not raise them.
        if (request.threads > cfg_.max_threads && request.threads <= 256)
            throw ConfigError("threads " + std::to_string(request.threads) +
                              " is over this server's limit of " +
                              std::to_string(cfg_.max_threads) + " (its hardware threads)");
        const double server_mib = static_cast<double>(cfg_.max_memory_bytes) / (1024.0 * 1024.0);
        if (!body_json.contains("max_memory")) {
            request.max_memory = server_mib;
        } else if (request.max_memory > server_mib) {
            char text[160];
            saco::format_c(text, sizeof text,
                           "max_memory %g MiB is over this server's limit of %g MiB (--max-memory)",
                           request.max_memory, server_mib);
            throw ConfigError(text);
        }
        PlanSetup setup = check_plan_request(request);
        setup.warm = true;  // a cached map's planners are reused (CachedMap::take_planner)
        // One budget for the whole request, from when a worker takes it: reading the map (when
        // it is not cached), preparing it and planning.
        Admitted admitted(gate_);
        StopCondition stop;
        stop.set_time_budget(request.time_budget > 0.0
                                 ? std::min(request.time_budget, cfg_.time_budget)
                                 : cfg_.time_budget);
        stop.set_cancel_flag(&stopping_);
        PlanningMapOptions prep = setup.map_options;
        if (request.costmap) {
            // Named as a map is: a listed file or an upload, its yaml's image beside it.
            const auto [path, folder] = locate(*request.costmap, "costmap");
            prep.costmap = path.string();
            prep.costmap_image_folder = folder;
        }
        const auto entry = map(request.map, prep, &stop, true, request.costmap.value_or(""));
        std::string key = setup.info->name;  // the configuration: its name and parameters
        for (const auto& [k, v] : setup.params.values()) {
            char value[40];
            saco::format_c(value, sizeof value, "%.17g", v);
            key += "\n" + k + "=" + value;
        }
        std::unique_ptr<Planner> planner = entry->take_planner(key);
        if (!planner) planner = setup.make_planner();
        const PlanOutcome outcome = run_plan_request(setup, *entry->map, *planner, &stop);
        // Only after a plan that ended normally: a LimitError or a stop leaves it unreturned.
        entry->give_back(key, std::move(planner));
        return plan_document_parts(outcome, *entry->map);
    }

    std::shared_ptr<const std::string> upload(const http::Request& req) {
        const std::string* file = req.param("name");
        if (file == nullptr || file->empty() || file->size() > 255 ||
            file->find('/') != std::string::npos || file->find('\0') != std::string::npos)
            throw ConfigError("POST /api/maps needs ?name=FILE.EXT (a file name, no folder)");
        const std::string ext = extension_of(*file);
        if (listed_format(ext).empty())
            throw ConfigError("upload " + quote_path(*file) +
                              ": the extension must be one of .txt, .map, .yaml, .pgm, .png, "
                              ".json");
        const auto [name, path] = uploads_.add(req.body, ext);
        return map(name, preparation_params(req), nullptr, false)->document();
    }

    const Config& cfg_;
    Gate gate_;
    MapCache cache_;
    Uploads uploads_;
    const std::atomic<bool>& stopping_;
};

// --- who may ask -------------------------------------------------------------------------------

bool is_ipv4_literal(std::string_view s) {
    int parts = 0;
    std::size_t i = 0;
    while (i <= s.size()) {
        std::size_t j = i;
        while (j < s.size() && s[j] >= '0' && s[j] <= '9') ++j;
        if (j == i || j - i > 3) return false;
        ++parts;
        if (j == s.size()) break;
        if (s[j] != '.') return false;
        i = j + 1;
    }
    return parts == 4;
}

bool is_ipv6_literal(std::string_view s) {  // "[...]"
    if (s.size() < 4 || s.front() != '[' || s.back() != ']') return false;
    for (char c : s.substr(1, s.size() - 2))
        if (!std::isxdigit(static_cast<unsigned char>(c)) && c != ':' && c != '.') return false;
    return true;
}

/// The Host and Origin values a request to this server may carry. A page of another site can
/// make a browser send requests here (DNS rebinding points one of its names at 127.0.0.1), but
/// the browser names that site in Host and Origin: only this server's own names pass.
class Access {
  public:
    Access(const std::string& host, int port, const std::vector<std::string>& extra) {
        std::vector<std::string> names{"localhost", "127.0.0.1", "[::1]"};
        std::string h = http::lower_ascii(host);
        if (h.find(':') != std::string::npos && h.front() != '[') h = "[" + h + "]";
        names.push_back(h);
        for (const std::string& e : extra) names.push_back(http::lower_ascii(e));
        wildcard_ = h == "0.0.0.0" || h == "[::]";
        port_ = std::to_string(port);
        for (const std::string& n : names) {
            hosts_.insert(n + ":" + port_);
            if (port == 80) hosts_.insert(n);
        }
        for (const std::string& n : names) names_ += (names_.empty() ? "" : ", ") + n;
        names_ += " with port " + port_;
    }

    /// Empty when the request may be served; else why not.
    std::string refusal(const http::Request& req) const {
        if (const std::string* host = req.header("host"); host != nullptr && !allowed(*host))
            return "Host " + quote_path(*host) + " is not a name of this server (" + names_ +
                   "; more with --allow-host)";
        if (const std::string* origin = req.header("origin")) {
            const std::string o = http::lower_ascii(*origin);
            if (o.rfind("http://", 0) != 0 || !allowed(o.substr(7)))
                return "a request from the page of another site (Origin " + quote_path(*origin) +
                       ") is refused";
        }
        if (req.path.rfind("/api/", 0) == 0) {
            // Browsers say where a request comes from; an API call must come from the viewer.
            if (const std::string* site = req.header("sec-fetch-site")) {
                if (*site != "same-origin" && *site != "none")
                    return "a request from the page of another site (Sec-Fetch-Site " +
                           quote_path(*site) + ") is refused";
            }
        }
        return {};
    }

  private:
    bool allowed(const std::string& value) const {
        const std::string v = http::lower_ascii(value);
        if (hosts_.count(v) != 0) return true;
        if (!wildcard_) return false;
        // Bound to every address: any IP literal with the port (no name can be rebound).
        const std::size_t colon = v.rfind(':');
        if (colon == std::string::npos || v.substr(colon + 1) != port_) return false;
        const std::string name = v.substr(0, colon);
        return is_ipv4_literal(name) || is_ipv6_literal(name);
    }

    std::set<std::string> hosts_;
    std::string names_;
    std::string port_;
    bool wildcard_ = false;
};

/// The media type of a Content-Type value, in lower case, without parameters.
std::string media_type(const std::string* value) {
    if (value == nullptr) return {};
    return http::lower_ascii(http::trim_ows(std::string_view(*value).substr(0, value->find(';'))));
}

// --- answers -----------------------------------------------------------------------------------

/// A JSON document already written as text.
http::Response json_text_response(std::string text, int status = 200) {
    http::Response r;
    r.status = status;
    r.body = std::move(text);
    return r;
}

http::Response json_response(const json& doc, int status = 200) {
    return json_text_response(dump(doc), status);
}

http::Response error_response(int status, const std::string& message) {
    http::Response r = json_response(json{{"error", message}}, status);
    if (status == 503) r.headers.emplace_back("Retry-After", "1");
    return r;
}

/// Runs a handler, turning every exception into its status and {"error": ...}.
template <class F>
http::Response guarded(F&& f) {
    try {
        return f();
    } catch (const NotFound& e) {
        return error_response(404, e.what());
    } catch (const Forbidden& e) {
        return error_response(403, e.what());
    } catch (const Busy& e) {
        return error_response(503, e.what());
    } catch (const TimeUp& e) {
        http::Response r = error_response(503, e.what());
        r.headers.clear();  // not a moment's congestion: retrying at once would not help
        return r;
    } catch (const Error& e) {  // ConfigError, ParseError, LimitError, IoError
        return error_response(400, e.what());
    } catch (const std::bad_alloc&) {
        return error_response(500, "out of memory");
    } catch (const std::exception& e) {
        return error_response(500, e.what());
    } catch (...) {
        return error_response(500, "unexpected error");
    }
}

const char* content_type(const std::string& file) {
    const std::string ext = extension_of(file);
    if (ext == ".html") return "text/html; charset=utf-8";
    if (ext == ".js") return "text/javascript; charset=utf-8";
    if (ext == ".css") return "text/css; charset=utf-8";
    return "application/octet-stream";
}

/// Logs refused requests on stderr, at most one line a second (a hostile page may send many).
void log_refusal(const http::Request& req, const std::string& why) {
    static std::mutex mutex;
    static auto last = std::chrono::steady_clock::time_point{};
    static long skipped = 0;
    std::lock_guard<std::mutex> lock(mutex);
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::seconds(1)) {
        ++skipped;
        return;
    }
    last = now;
    std::string line =
        "saco serve: refused " + req.method + " " + printable_path(req.path) + ": " + why;
    if (skipped > 0) line += " (and " + std::to_string(skipped) + " more refused before)";
    skipped = 0;
    std::fprintf(stderr, "%s\n", line.c_str());
}

void serve(const ViewerServerOptions& options) {
    Config cfg;
    for (const std::string& dir : options.maps) cfg.folders.push_back(fs::weakly_canonical(dir));
    const int hardware = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    cfg.workers = options.workers > 0 ? options.workers : std::max(2, hardware);
    cfg.max_threads = hardware;
    cfg.queue = options.queue;
    cfg.time_budget = options.time_budget;
    cfg.max_memory_bytes = memory_limit_bytes(options.max_memory_mib);
    cfg.max_body = static_cast<std::size_t>(options.max_body_mib * 1048576.0);
    cfg.cache = static_cast<std::size_t>(options.cache);

    static const std::atomic<bool> never{false};
    const std::atomic<bool>& stopping = options.stop != nullptr ? *options.stop : never;
    Server server(cfg, stopping);

    http::ServerLimits limits;
    limits.request.max_body_bytes = cfg.max_body;
    limits.handler_threads = static_cast<std::size_t>(cfg.workers + cfg.queue + kSpareThreads);
    // Request bytes held at once: a few bodies of the largest size, at least 64 MiB.
    limits.max_buffered_bytes = std::max<std::size_t>(std::size_t{64} << 20, 4 * cfg.max_body);
    std::unique_ptr<http::Server> http_server;
    std::shared_ptr<Access> access;
    const auto handle = [&](const http::Request& req) -> http::Response {
        return guarded([&]() -> http::Response {
            if (const std::string why = access->refusal(req); !why.empty()) {
                log_refusal(req, why);
                throw Forbidden(why);
            }
            const bool get = req.method == "GET" || req.method == "HEAD";
            const bool post = req.method == "POST";
            const auto method_not_allowed = [&](const char* allow) {
                http::Response r =
                    error_response(405, req.method + " is not served at " +
                                            printable_path(req.path) + " (allowed: " + allow + ")");
                r.headers.emplace_back("Allow", allow);
                return r;
            };
            for (const ViewerAsset& asset : kViewerAssets) {
                const std::string file = asset.name;
                if (req.path != "/" + file && !(file == "index.html" && req.path == "/")) continue;
                if (!get) return method_not_allowed("GET, HEAD");
                http::Response r;
                r.content_type = content_type(file);
                r.body.assign(reinterpret_cast<const char*>(asset.data), asset.size);
                return r;
            }
            if (req.path == "/api/planners") {
                if (!get) return method_not_allowed("GET, HEAD");
                std::vector<const PlannerInfo*> planners;
                for (const auto& info : planner_registry()) planners.push_back(&info);
                http::Response r;
                r.body = dump(planners_json(planners), 2) + "\n";
                return r;
            }
            if (req.path == "/api/maps") {
                if (post) {
                    if (media_type(req.header("content-type")) != "application/octet-stream")
                        throw Forbidden(
                            "POST /api/maps takes the file as Content-Type: "
                            "application/octet-stream (the types a web page may send to "
                            "another site without asking are refused)");
                    http::Response r;
                    r.status = 201;
                    r.shared_body = server.upload(req);
                    return r;
                }
                if (!get) return method_not_allowed("GET, HEAD, POST");
                json maps = json::array();
                for (const MapEntry& e : list_maps(cfg))
                    maps.push_back({{"name", e.name}, {"format", e.format}});
                return json_response({{"maps", std::move(maps)}});
            }
            if (req.path.rfind("/api/maps/", 0) == 0 && req.path.size() > 10) {
                if (!get) return method_not_allowed("GET, HEAD");
                http::Response r;
                r.shared_body =
                    server
                        .map(req.path.substr(10), Server::preparation_params(req), nullptr, false)
                        ->document();
                return r;
            }
            if (req.path == "/api/plan") {
                if (!post) return method_not_allowed("POST");
                if (media_type(req.header("content-type")) != "application/json")
                    throw Forbidden(
                        "POST /api/plan takes Content-Type: application/json (the types a web "
                        "page may send to another site without asking are refused)");
                // The document's text straight from its numbers: dump()'s bytes.
                return json_text_response(server.plan(req.body).text());
            }
            throw NotFound("no such page or API path");
        });
    };

    try {
        http_server = std::make_unique<http::Server>(options.host, options.port, limits, handle);
    } catch (const std::runtime_error& e) {
        throw IoError(e.what());
    }
    access = std::make_shared<Access>(options.host, http_server->port(), options.allow_hosts);
    const bool v6 = options.host.find(':') != std::string::npos && options.host.front() != '[';
    const std::string url = "http://" + (v6 ? "[" + options.host + "]" : options.host) + ":" +
                            std::to_string(http_server->port()) + "/";
    if (options.on_listening != nullptr) options.on_listening(url.c_str(), options.user);
    http_server->run(stopping);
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
