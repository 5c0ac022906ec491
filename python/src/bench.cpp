// saco._saco's benches: a bench run as `saco bench` runs it, and the distributed bench
// (saco.distributed): a driver's session over its folder and the runs computed on workers.

#include <pybind11/stl.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "convert.hpp"
#include "saco/core/error.hpp"
#include "saco/experiment/bench_lock.hpp"
#include "saco/experiment/report.hpp"
#include "saco/experiment/request.hpp"
#include "saco/experiment/runner.hpp"
#include "saco/io/json.hpp"

namespace saco::python {
namespace {

/// What saco.bench and a distributed bench return (docs/python.md); `timing` adds the wall
/// seconds and threads of a bench run here (a distributed one has its workers').
py::dict bench_dict(const std::string& out_dir, const experiment::BenchResult& result,
                    std::size_t resumed, const std::string& markdown, bool timing) {
    py::dict out;
    out["out_dir"] = path_str(out_dir);
    out["runs"] = result.records.size();
    out["planned_runs"] = result.planned_runs;
    out["resumed_runs"] = resumed;
    out["complete"] = result.complete();
    if (timing) {
        out["wall_seconds"] = result.wall_seconds;
        out["threads"] = result.threads;
    }
    py::list files;
    for (const auto& f : result.files) files.append(path_str(f));
    out["files"] = files;
    out["warning"] = result.warning.empty() ? py::object(py::none()) : text_str(result.warning);
    out["summary_markdown"] = text_str(markdown);
    return out;
}

/// A bench folder and its request, taken as `saco bench` takes them: the folder is locked
/// before a resumed bench reads it, a fresh one once the request is valid (a refused request
/// leaves nothing behind). request_object: a dict, a path, or None to resume.
struct OwnedBench {
    std::optional<experiment::BenchFolderLock> lock;
    std::optional<experiment::Request> request;
};

OwnedBench take_bench(const py::object& request_object, const std::string& out_dir, bool resume) {
    if (out_dir.empty()) throw ConfigError("out_dir is empty (name a folder)");
    if (out_dir == "-")
        throw ConfigError("out_dir cannot be '-': a bench writes a folder of files");
    OwnedBench b;
    if (resume) b.lock.emplace(out_dir, experiment::BenchFolderLock::Mode::Resume);
    if (request_object.is_none()) {
        if (!resume) throw ConfigError("bench needs a request (a file or a dict)");
        py::gil_scoped_release release;
        b.request = experiment::read_bench_request(out_dir);
    } else if (py::isinstance<py::dict>(request_object)) {
        // As a request read from stdin: relative map paths from the working folder.
        const std::string text = py::module_::import("json")
                                     .attr("dumps")(request_object, py::arg("indent") = 1)
                                     .cast<std::string>();
        py::gil_scoped_release release;
        b.request = experiment::parse_request(text, "-");
    } else {
        const std::string path =
            py::module_::import("os").attr("fspath")(request_object).cast<std::string>();
        py::gil_scoped_release release;
        b.request = experiment::read_request(path);
    }
    if (!resume) b.lock.emplace(out_dir, experiment::BenchFolderLock::Mode::Create);
    return b;
}

py::dict bench(const py::object& request_object, const std::string& out_dir,
               std::optional<int> threads, bool pictures, bool resume) {
    if (threads && (*threads < 1 || *threads > 256)) throw ConfigError("threads must be in 1..256");
    OwnedBench owned = take_bench(request_object, out_dir, resume);
    const experiment::Request* request = &*owned.request;
    std::atomic<bool> cancel{false};
    experiment::BenchOptions options;
    options.out_dir = out_dir;
    options.threads = threads.value_or(0);
    options.pictures = pictures;
    options.resume = resume;
    options.cancel = &cancel;
    const experiment::BenchResult result =
        interruptible(cancel, [&] { return experiment::run_bench(*request, options); });
    std::ostringstream md;
    experiment::write_summary_markdown(*request, result.summary, md);
    return bench_dict(out_dir, result, result.resumed_runs, md.str(), true);
}

// --- distributed benches (saco.distributed): a driver session and the workers' runs -----------

/// The bytes of a file (a bench folder's own files), IoError when it cannot be read.
std::string folder_file(const std::string& dir, const char* name) {
    // A request is at most 16 MiB (request.json), its header record about as much.
    return read_file_limited((std::filesystem::path(dir) / name).string(), std::int64_t{32} << 20);
}

/// A bench folder owned by one driver for its whole run: the folder lock, the request, the
/// runs its log still lacks. The runs themselves are computed elsewhere (run_runs, on Dask
/// workers) and appended to the log by the driver; finish() then summarises the folder exactly
/// as `saco bench --resume` does, so its outputs are those of a local bench.
struct BenchSession {
    std::string out_dir;
    std::optional<experiment::BenchFolderLock> lock;
    std::optional<experiment::Request> request;
    std::string text;          ///< the request as the folder keeps it (request.json)
    std::string request_file;  ///< header's request_file: anchors relative paths
    std::string working_dir;   ///< header's working_dir: where relative paths are opened
    std::vector<std::size_t> pending;
    std::size_t planned = 0;
    std::size_t resumed = 0;
};

std::shared_ptr<BenchSession> open_bench_session(const py::object& request_object,
                                                 const std::string& out_dir, bool resume) {
    OwnedBench owned = take_bench(request_object, out_dir, resume);
    auto s = std::make_shared<BenchSession>();
    s->out_dir = out_dir;
    s->lock = std::move(owned.lock);
    s->request = std::move(owned.request);
    {
        py::gil_scoped_release release;
        // A bench stopped before its first run: header.json, request.json and the runs log
        // (a resumed one cut back to its complete, distinct runs), all as `saco bench` has them.
        std::atomic<bool> stopped{true};
        experiment::BenchOptions options;
        options.out_dir = out_dir;
        options.resume = resume;
        options.pictures = false;
        options.cancel = &stopped;
        const experiment::BenchResult started = experiment::run_bench(*s->request, options);
        s->planned = started.planned_runs;
        s->resumed = started.resumed_runs;
        std::vector<bool> done(started.planned_runs, false);
        for (const auto& r : started.records) done[r.spec.index] = true;
        for (std::size_t i = 0; i < done.size(); ++i) {
            if (!done[i]) s->pending.push_back(i);
        }
        const nlohmann::json header =
            parse_json(folder_file(out_dir, "header.json"), out_dir + "/header.json");
        s->request_file = header.value("request_file", std::string());
        const nlohmann::json wd = header.value("working_dir", nlohmann::json());
        s->working_dir = wd.is_string() ? wd.get<std::string>() : std::string();
        s->text = folder_file(out_dir, "request.json");
    }
    return s;
}

py::dict finish_bench_session(BenchSession& s, bool pictures) {
    if (!s.lock) throw ConfigError("this bench session is closed");
    std::atomic<bool> cancel{false};
    experiment::BenchOptions options;
    options.out_dir = s.out_dir;
    options.resume = true;
    options.pictures = pictures;
    options.cancel = &cancel;
    // No run is left to run: this reads the log, summarises and draws, as a resume would.
    const experiment::BenchResult result =
        interruptible(cancel, [&] { return experiment::run_bench(*s.request, options); });
    std::ostringstream md;
    experiment::write_summary_markdown(*s.request, result.summary, md);
    s.lock.reset();
    return bench_dict(s.out_dir, result, s.resumed, md.str(), false);
}

/// Parsed requests a worker process keeps (their maps loaded and inflated once), by
/// (text, request_file, working_dir); a few, the oldest dropped first.
std::shared_ptr<const experiment::Request> cached_request(const std::string& text,
                                                          const std::string& request_file,
                                                          const std::string& working_dir) {
    using Key = std::tuple<std::string, std::string, std::string>;
    static std::mutex mutex;
    static std::vector<std::pair<Key, std::shared_ptr<const experiment::Request>>> cache;
    Key key{text, request_file, working_dir};
    {
        std::lock_guard lock(mutex);
        for (const auto& [k, r] : cache) {
            if (k == key) return r;
        }
    }
    experiment::RequestFiles files;
    files.working_dir = working_dir;
    auto parsed = std::make_shared<const experiment::Request>(
        experiment::parse_request(text, request_file, files));
    std::lock_guard lock(mutex);
    constexpr std::size_t kKept = 4;
    if (cache.size() >= kKept) cache.erase(cache.begin());
    cache.emplace_back(std::move(key), parsed);
    return parsed;
}

/// The runs log lines of the runs `indices` (canonical positions) of a request, computed here
/// on one thread: what `saco bench` writes for them.
std::vector<std::pair<std::size_t, std::string>> run_runs(const std::string& text,
                                                          const std::string& request_file,
                                                          const std::string& working_dir,
                                                          const std::vector<std::size_t>& indices) {
    py::gil_scoped_release release;
    const auto request = cached_request(text, request_file, working_dir);
    const std::vector<experiment::RunSpec> all = experiment::expand_runs(*request);
    std::vector<experiment::RunSpec> runs;
    runs.reserve(indices.size());
    for (const std::size_t i : indices) {
        if (i >= all.size())
            throw ConfigError("run " + std::to_string(i) + " is not a run of the request (it has " +
                              std::to_string(all.size()) + ")");
        runs.push_back(all[i]);
    }
    experiment::RunnerOptions options;
    options.threads = 1;
    const std::vector<experiment::RunRecord> records =
        experiment::run_experiment(*request, runs, options);
    std::vector<std::pair<std::size_t, std::string>> lines;
    lines.reserve(records.size());
    for (const auto& r : records)
        lines.emplace_back(r.spec.index, dump_json(run_json(*request, r)));
    return lines;
}

}  // namespace

void bind_bench(py::module_& m) {
    m.def("bench", &bench, py::arg("request"), py::arg("out_dir"), py::arg("threads"),
          py::arg("pictures"), py::arg("resume"));

    py::class_<BenchSession, std::shared_ptr<BenchSession>>(m, "_BenchSession")
        .def_readonly("out_dir", &BenchSession::out_dir)
        .def_readonly("text", &BenchSession::text)
        .def_readonly("request_file", &BenchSession::request_file)
        .def_readonly("working_dir", &BenchSession::working_dir)
        .def_readonly("pending", &BenchSession::pending)
        .def_readonly("planned", &BenchSession::planned)
        .def_readonly("resumed", &BenchSession::resumed)
        .def_property_readonly("closed", [](const BenchSession& s) { return !s.lock.has_value(); })
        .def("finish", &finish_bench_session, py::arg("pictures"))
        .def("close", [](BenchSession& s) { s.lock.reset(); });
    m.def("_open_bench_session", &open_bench_session, py::arg("request"), py::arg("out_dir"),
          py::arg("resume"));
    m.def("_run_runs", &run_runs, py::arg("text"), py::arg("request_file"), py::arg("working_dir"),
          py::arg("indices"));
}

}  // namespace saco::python
