#include "saco/experiment/runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <unistd.h>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/version.hpp"
#include "saco/planners/registry.hpp"
#include "saco/setup/plan_request.hpp"

namespace saco::experiment {
namespace {

using nlohmann::json;

Problem make_problem(const Request& request, std::size_t planner, const MapSpec& map,
                     const ProblemSpec& p) {
    Problem problem{map.map->grid, p.start, p.goal, request.motion, request.constraints};
    if (!map.map->costs.empty()) {
        problem.costs = &map.map->costs;
        problem.cost_travel_multiplier = request.planners[planner].cost_travel_multiplier;
    }
    return problem;
}

/// One run, as `saco plan` plans it (plan_on_map): the smoothed path keeps the margin from the
/// obstacles as read, and a start or goal inside the margin escapes it (with a warning) unless
/// the request refuses it (then it was refused when read). A configuration the planner refuses
/// (ConfigError) is the record's error.
RunRecord execute(const Request& request, const RunSpec& spec, Planner& planner, bool warm,
                  const std::atomic<bool>* cancel = nullptr) {
    const MapSpec& map = request.maps[spec.map];
    const Problem problem = make_problem(request, spec.planner, map, map.problems[spec.problem]);
    StopCondition stop;
    if (request.time_budget > 0) stop.set_time_budget(request.time_budget);
    stop.set_cancel_flag(cancel);
    PlanContext ctx;
    ctx.seed = spec.seed;
    ctx.threads = request.planner_threads;
    ctx.limits = request.limits;
    ctx.stop = &stop;
    ctx.warm = warm;
    EndpointHandling endpoints;
    endpoints.in_margin = request.in_margin;
    endpoints.spelling = OptionSpelling::Key;
    RunRecord rec;
    rec.spec = spec;
    stop.arm();
    try {
        rec.report = plan_on_map(*map.map, planner, problem, ctx, request.smoothing, endpoints);
    } catch (const ConfigError& e) {
        rec.report = PlanReport{};
        rec.report.smoothing = request.smoothing;
        rec.report.result.status = PlanStatus::NotFound;
        rec.report.result.seed = spec.seed;
        rec.error = e.what();
    }
    return rec;
}

json costs_json(const PlanningMap& map) {
    if (map.costs.empty()) return nullptr;
    const std::optional<CostInflation>& c = map.cost_inflation;
    const auto value = [&c](double CostInflation::*field) {
        return c ? json_number((*c).*field) : json(nullptr);
    };
    return {{"source", c ? "inflation" : "costmap"},
            {"inflation_radius", value(&CostInflation::inflation_radius)},
            {"cost_scaling_factor", value(&CostInflation::cost_scaling_factor)},
            {"inscribed_radius", value(&CostInflation::inscribed_radius)},
            {"costmap", c ? json(nullptr) : json(printable_path(map.costmap))}};
}

/// First line of `cmd`'s output, or nullopt when it fails. Only read-only commands are run.
std::optional<std::string> command_line_output(const std::string& cmd) {
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return std::nullopt;
    char buf[512];
    std::string out;
    while (std::fgets(buf, sizeof buf, pipe)) out += buf;
    const int status = ::pclose(pipe);
    if (status != 0) return std::nullopt;
    while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
    return out;
}

std::string executable_folder() {
    char buf[4096];
    const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string path(buf, static_cast<std::size_t>(n));
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : path.substr(0, slash);
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

std::string cpu_model() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("model name", 0) == 0) {
            const auto colon = line.find(':');
            if (colon != std::string::npos) {
                std::string v = line.substr(colon + 1);
                v.erase(0, v.find_first_not_of(" \t"));
                return v;
            }
        }
    }
    return "unknown";
}

json compiler_json() {
    json c;
#if defined(__clang__)
    c["id"] = "clang";
#elif defined(__GNUC__)
    c["id"] = "gcc";
#else
    c["id"] = "unknown";
#endif
#ifdef __VERSION__
    c["version"] = __VERSION__;
#endif
    c["cplusplus"] = static_cast<long>(__cplusplus);
    json flags = json::array();
#ifdef NDEBUG
    flags.push_back("NDEBUG");
#endif
#ifdef __OPTIMIZE__
    flags.push_back("__OPTIMIZE__");
#endif
#ifdef __OPTIMIZE_SIZE__
    flags.push_back("__OPTIMIZE_SIZE__");
#endif
#ifdef __FAST_MATH__
    flags.push_back("__FAST_MATH__");
#endif
#ifdef __SANITIZE_ADDRESS__
    flags.push_back("__SANITIZE_ADDRESS__");
#endif
#ifdef __AVX2__
    flags.push_back("__AVX2__");
#endif
#ifdef __SSE4_2__
    flags.push_back("__SSE4_2__");
#endif
#ifdef __FMA__
    flags.push_back("__FMA__");
#endif
    c["defines"] = std::move(flags);
    c["note"] =
        "compile flags as seen by predefined macros of the translation unit (saco_io); the "
        "build type is Release when NDEBUG and __OPTIMIZE__ are both present";
    return c;
}

}  // namespace

int effective_threads(const Request& request, std::size_t runs, int override_threads) {
    int t = override_threads > 0 ? override_threads : request.threads;
    if (t <= 0) t = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(runs, std::size_t(t))));
}

std::vector<RunRecord> run_experiment(const Request& request, const std::vector<RunSpec>& runs,
                                      const RunnerOptions& options) {
    const int threads = effective_threads(request, runs.size(), options.threads);
    std::vector<std::optional<RunRecord>> slots(runs.size());
    std::atomic<std::size_t> next{0};
    std::mutex report_mutex;
    std::size_t done = 0;
    std::exception_ptr failure;

    const auto cancelled = [&] {
        return options.cancel != nullptr && options.cancel->load(std::memory_order_relaxed);
    };
    const auto worker = [&] {
        // Planner objects owned by this worker, created on first use, and the (planner, map)
        // pairs it has warmed up.
        std::vector<std::unique_ptr<Planner>> planners(request.planners.size());
        // A map with its own planner params runs planner objects of its own.
        std::map<std::pair<std::size_t, std::size_t>, std::unique_ptr<Planner>> on_map;
        std::set<std::pair<std::size_t, std::size_t>> warmed;
        for (;;) {
            if (cancelled()) return;
            const std::size_t i = next.fetch_add(1);
            if (i >= runs.size()) return;
            const RunSpec& spec = runs[i];
            try {
                const MapSpec& map = request.maps[spec.map];
                const bool own = spec.planner < map.planner_params.size() &&
                                 map.planner_params[spec.planner].has_value();
                auto& planner = own ? on_map[{spec.planner, spec.map}] : planners[spec.planner];
                if (!planner) {
                    const PlannerConfig& cfg = request.planners[spec.planner];
                    planner = find_planner(cfg.planner)
                                  .make(planner_params(request, spec.planner, spec.map));
                }
                // The first run of a planner object on a map builds its tables: with warm-up on,
                // it runs twice and the second is recorded, the first kept as the cold time.
                // The worker's planner objects repeat queries on each map: warm maps, whose
                // per-map tables (SearchStats::precompute_ms) are built once per worker.
                std::optional<double> cold;
                SearchStats built;  // the warm-up's tables, recorded with the run it preceded
                if (request.warmup && warmed.insert({spec.planner, spec.map}).second) {
                    const RunRecord first = execute(request, spec, *planner, true, options.cancel);
                    if (first.error.empty()) cold = first.report.result.stats.runtime_ms;
                    built = first.report.result.stats;
                    if (cancelled()) return;
                }
                RunRecord rec = execute(request, spec, *planner, true, options.cancel);
                rec.cold_runtime_ms = rec.error.empty() ? cold : std::nullopt;
                if (built.precompute_bytes > 0 && rec.error.empty()) {
                    rec.report.result.stats.precompute_ms = built.precompute_ms;
                    rec.report.result.stats.precompute_bytes = built.precompute_bytes;
                }
                std::lock_guard lock(report_mutex);
                // A run that ends once the flag is up may have been cut short by it: it is
                // dropped, never recorded as completed (runs are deterministic, so running it
                // again later gives what it would have given).
                if (cancelled()) return;
                slots[i] = std::move(rec);
                ++done;
                if (options.on_run) options.on_run(*slots[i]);
                if (options.on_progress) options.on_progress(done, runs.size());
            } catch (...) {
                std::lock_guard lock(report_mutex);
                if (!failure) failure = std::current_exception();
                next.store(runs.size());  // stop the other workers
                return;
            }
        }
    };
    if (threads <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(static_cast<std::size_t>(threads));
        try {
            for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
        } catch (const std::exception& e) {
            // A thread that cannot start (no memory for its stack): the started ones finish
            // their runs (recorded, so the bench can be resumed) and the bench stops with an
            // error rather than running on fewer threads than asked.
            {
                std::lock_guard lock(report_mutex);
                if (!failure) {
                    failure = std::make_exception_ptr(LimitError(
                        "cannot start " + std::to_string(threads) + " bench threads (" + e.what() +
                        "): use fewer threads (results do not depend on them)"));
                }
            }
            next.store(runs.size());
        }
        for (auto& th : pool) th.join();
    }
    if (failure) std::rethrow_exception(failure);
    std::vector<RunRecord> out;
    out.reserve(runs.size());
    for (auto& s : slots) {
        if (s) out.push_back(std::move(*s));
    }
    return out;
}

RunRecord run_one(const Request& request, const RunSpec& spec, std::vector<double>* pheromone) {
    const PlannerConfig& cfg = request.planners[spec.planner];
    auto planner = find_planner(cfg.planner).make(planner_params(request, spec.planner, spec.map));
    RunRecord rec = execute(request, spec, *planner, false);  // one query: a cold map
    if (pheromone) *pheromone = planner->cell_pheromone(request.maps[spec.map].map->grid);
    return rec;
}

json run_json(const Request& request, const RunRecord& record) {
    const RunSpec& s = record.spec;
    const PlannerConfig& cfg = request.planners[s.planner];
    const MapSpec& map = request.maps[s.map];
    const ProblemSpec& prob = map.problems[s.problem];
    const PlanReport& rep = record.report;
    const PlanResult& r = rep.result;
    json j;
    j["record"] = "run";
    j["key"] = {{"planner", cfg.label}, {"map", map.label}, {"problem", prob.id}, {"seed", s.seed}};
    j["index"] = s.index;
    j["planner"] = cfg.planner;
    j["label"] = cfg.label;
    j["params"] = params_json(planner_params(request, s.planner, s.map));
    j["map"] = {{"label", map.label},
                {"file", map.file},
                {"width", map.map->grid.width()},
                {"height", map.map->grid.height()},
                {"inflate", json_number(map.map->inflate)}};
    j["problem"] = {{"id", prob.id},
                    {"start", to_json(prob.start)},
                    {"goal", to_json(prob.goal)},
                    {"bucket", prob.bucket >= 0 ? json(prob.bucket) : json(nullptr)},
                    {"optimal_length",
                     prob.optimal_length ? json_number(*prob.optimal_length) : json(nullptr)}};
    j["map"]["costs"] = costs_json(*map.map);
    j["cost_travel_multiplier"] =
        map.map->costs.empty() ? json(0.0) : json_number(cfg.cost_travel_multiplier);
    j["seed"] = s.seed;
    j["status"] = record.error.empty() ? std::string(to_string(r.status)) : std::string("error");
    j["error"] = record.error.empty() ? json(nullptr) : json(record.error);
    j["warnings"] = rep.warnings;
    j["stop_reason"] = std::string(to_string(r.stop_reason));
    j["diagnosis"] = r.diagnosis.empty() ? json(nullptr) : json(r.diagnosis);
    j["cold_runtime_ms"] =
        record.cold_runtime_ms ? json_number(*record.cold_runtime_ms) : json(nullptr);
    j["metrics"] = rep.metrics ? to_json(*rep.metrics) : json(nullptr);
    j["smoothing"] = std::string(to_string(rep.smoothing));
    j["smoothed_metrics"] = rep.smoothed_metrics ? to_json(*rep.smoothed_metrics) : json(nullptr);
    j["cost"] = r.solved() ? json_number(r.cost) : json(nullptr);
    j["stats"] = to_json(r.stats);
    json path = json::array();
    for (Cell c : r.path) path.push_back(to_json(c));
    j["path"] = std::move(path);
    json wp = json::array();
    for (Point p : rep.waypoints) wp.push_back(to_json(p));
    j["waypoints"] = std::move(wp);
    json trace = json::array();
    for (const auto& t : r.trace) trace.push_back(to_json(t));
    j["trace"] = std::move(trace);
    return j;
}

std::string utc_now() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    ::gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
}

json header_json(const Request& request, std::size_t runs, int threads,
                 const std::string& start_time) {
    json h;
    h["record"] = "header";
    h["schema_version"] = kRequestSchemaVersion;
    h["saco_version"] = std::string(version());
    const std::string git = "git -C " + shell_quote(executable_folder());
    const auto commit = command_line_output(git + " rev-parse HEAD 2>/dev/null");
    h["git_commit"] = commit ? json(*commit) : json(nullptr);
    if (commit) {
        const auto dirty = command_line_output(git +
                                               " status --porcelain --untracked-files=no "
                                               "2>/dev/null");
        h["git_dirty"] = dirty ? json(!dirty->empty()) : json(nullptr);
    } else {
        h["git_dirty"] = nullptr;
    }
    h["compiler"] = compiler_json();
    h["cpu"] = cpu_model();
    h["hardware_threads"] = std::thread::hardware_concurrency();
    char host[256] = {0};
    h["host"] = ::gethostname(host, sizeof host - 1) == 0 ? json(std::string(host)) : json(nullptr);
    h["start_time"] = start_time;
    h["threads"] = threads;
    h["runs"] = runs;
    h["name"] = request.name;
    h["request_file"] = request.file;
    std::error_code ec;
    const auto cwd = std::filesystem::current_path(ec);
    h["working_dir"] = ec ? json(nullptr) : json(cwd.string());
    h["request"] = request.echo;
    return h;
}

}  // namespace saco::experiment
