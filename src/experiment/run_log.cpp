#include "saco/experiment/run_log.hpp"

#include <cmath>
#include <limits>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/json_reader.hpp"
#include "saco/io/map_io.hpp"

namespace saco::experiment {
namespace {

using nlohmann::json;
/// Larger than any runs log saco writes for kMaxRuns runs of reasonable size.
constexpr std::int64_t kMaxRunLogBytes = std::int64_t{1} << 36;
constexpr std::int64_t kMaxRunLineValues = std::int64_t{1} << 26;

/// A run record's value: the reader has thrown (FirstProblem) if it is absent or wrong.
template <class T>
T got(const std::optional<T>& v, const JsonReader& at) {
    if (!v) at.fail_expected("present");  // throws: only a required() key can be absent here
    return *v;
}

/// A number; null (how non-finite values are written) is NaN.
double number(const JsonReader& obj, const char* key) {
    const JsonReader v = obj.required(key);
    return got(v.number_or_null(), v);
}

std::optional<double> optional_number(const JsonReader& obj, const char* key) {
    const JsonReader v = obj.required(key);
    if (v.is_null()) return std::nullopt;
    return got(v.number(), v);
}

std::uint64_t count(const JsonReader& obj, const char* key) {
    const JsonReader v = obj.required(key);
    return got(v.uint64(), v);
}

Point point(const JsonReader& v) {
    if (!v.is_array() || v.size() != 2) v.fail_expected("a point [x, y]");
    return {got(v[0].number_or_null(), v[0]), got(v[1].number_or_null(), v[1])};
}

std::optional<PathMetrics> metrics(const JsonReader& v) {
    if (v.is_null()) return std::nullopt;
    v.object();
    PathMetrics m;
    m.length = number(v, "length");
    const JsonReader ip = v.required("inflection_points");
    m.inflection_points = static_cast<int>(
        got(ip.integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()), ip));
    m.turn_deg = number(v, "turn_deg");
    m.max_turn_deg = number(v, "max_turn_deg");
    m.min_clearance = optional_number(v, "min_clearance");
    // Logs written before these metrics existed lack them.
    if (v.has("mean_clearance")) m.mean_clearance = optional_number(v, "mean_clearance");
    if (v.has("path_cost")) m.path_cost = optional_number(v, "path_cost");
    if (v.has("near_length")) m.near_length = optional_number(v, "near_length");
    if (m.near_length) m.near_distance = number(v, "near_distance");
    return m;
}

template <class Enum, std::size_t N>
Enum enum_value(const JsonReader& v, const Enum (&values)[N]) {
    std::vector<std::string> names;
    for (Enum e : values) names.emplace_back(to_string(e));
    return values[got(v.one_of(names), v)];
}

}  // namespace

RunLog parse_run_log(std::string_view text, const std::string& name) {
    RunLog log;
    std::size_t pos = 0;
    std::int64_t line = 0;
    while (pos < text.size()) {
        const std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) {
            log.dropped_partial_line = true;  // cut off by a kill: the run is redone
            break;
        }
        ++line;
        const std::string_view body = text.substr(pos, end - pos);
        const std::size_t begin = pos;
        pos = end + 1;
        log.complete_bytes = pos;
        if (body.find_first_not_of(" \t\r") == std::string_view::npos) continue;
        json j;
        try {
            // A run line holds its trace and path: far more values than a request, never
            // deeper.
            j = parse_json(body, name, {kMaxJsonDepth, kMaxRunLineValues}, {}, line);
        } catch (const JsonParseError& e) {
            throw ParseError(name, line, "not a JSON line (" + e.problem() + ")");
        }
        std::string record;
        if (j.is_object() && j.contains("record") && j["record"].is_string()) {
            record = j["record"].get<std::string>();
        }
        if (log.header.is_null() && log.runs.empty()) {
            if (record != "header") {
                throw ParseError(name, line, "not a saco bench runs log (no header record)");
            }
            log.header = std::move(j);
            continue;
        }
        if (record != "run") throw ParseError(name, line, "not a run record");
        log.runs.push_back(std::move(j));
        log.run_lines.push_back(line);
        log.run_bytes.emplace_back(begin, pos);
    }
    return log;
}

std::string kept_run_log_text(std::string_view text, const RunLog& log,
                              const std::vector<std::size_t>& dropped) {
    std::string kept;
    kept.reserve(log.complete_bytes);
    std::size_t from = 0;
    for (const std::size_t k : dropped) {
        const auto [begin, end] = log.run_bytes.at(k);
        kept.append(text.substr(from, begin - from));
        from = end;
    }
    kept.append(text.substr(from, log.complete_bytes - from));
    return kept;
}

RunLog read_run_log(const std::string& path) {
    return parse_run_log(read_file_limited(path, kMaxRunLogBytes), printable_path(path));
}

void check_run_log_header(const Request& request, std::size_t runs, const json& header,
                          const std::string& name) {
    const auto refuse = [&](const std::string& why) {
        throw ConfigError(name + " was written for another request (" + why +
                          "): resume with the request the bench was started with, or use a new "
                          "folder");
    };
    if (!header.is_object() || header.value("record", json()) != "header") {
        throw ConfigError(name + ": not a saco bench runs log (no header record)");
    }
    if (header.value("schema_version", json()) != kRequestSchemaVersion) {
        refuse("schema_version " + header.value("schema_version", json()).dump());
    }
    const json stored = header.value("request", json());
    if (stored != request.echo) {
        const json patch = json::diff(stored, request.echo);
        const std::string where =
            patch.empty() ? std::string("/") : patch[0].value("path", std::string("/"));
        refuse("the requests differ at " + (where.empty() ? std::string("/") : where));
    }
    if (header.value("runs", json()) != runs) {
        refuse("it has " + header.value("runs", json()).dump() + " runs, the request now " +
               std::to_string(runs) + ": did a map or scenario file change?");
    }
}

RunKeyIndex::RunKeyIndex(const Request& request, const std::vector<RunSpec>& runs) {
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const RunSpec& s = runs[i];
        index_.emplace(std::make_tuple(request.planners[s.planner].label, request.maps[s.map].label,
                                       request.maps[s.map].problems[s.problem].id, s.seed),
                       i);
    }
}

std::optional<std::size_t> RunKeyIndex::find(const json& key) const {
    if (!key.is_object()) return std::nullopt;
    const json planner = key.value("planner", json()), map = key.value("map", json()),
               problem = key.value("problem", json()), seed = key.value("seed", json());
    if (!planner.is_string() || !map.is_string() || !problem.is_string() ||
        !seed.is_number_unsigned()) {
        return std::nullopt;
    }
    const auto it =
        index_.find(std::make_tuple(planner.get<std::string>(), map.get<std::string>(),
                                    problem.get<std::string>(), seed.get<std::uint64_t>()));
    if (it == index_.end()) return std::nullopt;
    return it->second;
}

RunRecord run_from_json(const Request& request, const RunSpec& spec, const json& line) {
    static constexpr PlanStatus kStatuses[] = {PlanStatus::Solved, PlanStatus::NoPath,
                                               PlanStatus::NotFound, PlanStatus::InvalidStart,
                                               PlanStatus::InvalidGoal};
    static constexpr StopReason kReasons[] = {StopReason::Completed, StopReason::IterationLimit,
                                              StopReason::Stagnation, StopReason::TimeBudget,
                                              StopReason::Cancelled};
    (void)request;
    RunRecord rec;
    rec.spec = spec;
    PlanReport& rep = rec.report;
    PlanResult& r = rep.result;
    JsonDocument doc("run record");  // the first problem throws: the runs log adds its line
    const JsonReader in(line, doc);
    in.object();
    // A configuration the planner refused: "status": "error" with its message.
    if (in.required("status").is_string() && *in.at("status").string() == "error") {
        const JsonReader error = in.required("error");
        rec.error = got(error.string(), error);
        r.status = PlanStatus::NotFound;
    } else {
        r.status = enum_value(in.required("status"), kStatuses);
    }
    r.stop_reason = enum_value(in.required("stop_reason"), kReasons);
    r.seed = spec.seed;
    const auto path = in.required("path").elements();
    r.path.reserve(path.size());
    for (const JsonReader& c : path) r.path.push_back(got(c.cell(), c));
    r.cost = r.solved() ? number(in, "cost") : 0.0;
    const JsonReader st = in.required("stats");
    st.object();
    r.stats.runtime_ms = number(st, "runtime_ms");
    // Logs written before these figures existed lack them.
    if (st.has("setup_ms")) r.stats.setup_ms = number(st, "setup_ms");
    if (st.has("load_ms")) r.stats.load_ms = number(st, "load_ms");
    if (st.has("smooth_ms")) r.stats.smooth_ms = number(st, "smooth_ms");
    if (st.has("metrics_ms")) r.stats.metrics_ms = number(st, "metrics_ms");
    if (st.has("region_cells")) r.stats.region_cells = count(st, "region_cells");
    if (st.has("precompute_ms")) r.stats.precompute_ms = number(st, "precompute_ms");
    if (st.has("precompute_bytes")) r.stats.precompute_bytes = count(st, "precompute_bytes");
    if (in.at("diagnosis").is_string()) r.diagnosis = *in.at("diagnosis").string();
    if (in.at("cold_runtime_ms").is_number())
        rec.cold_runtime_ms = *in.at("cold_runtime_ms").number();
    r.stats.expansions = count(st, "expansions");
    r.stats.generated = count(st, "generated");
    r.stats.iterations = count(st, "iterations");
    r.stats.ant_steps = count(st, "ant_steps");
    r.stats.dead_end_ants = count(st, "dead_end_ants");
    if (!st.required("best_found_at_iteration").is_null()) {
        r.stats.best_found_at_iteration = count(st, "best_found_at_iteration");
    }
    for (const JsonReader& t : in.required("trace").elements()) {
        t.object();
        TracePoint p;
        p.iteration = count(t, "iteration");
        p.best_fitness = number(t, "best_fitness");
        p.mean_fitness = number(t, "mean_fitness");
        p.best_so_far_fitness = number(t, "best_so_far_fitness");
        p.best_length = optional_number(t, "best_length");
        const JsonReader ants = t.required("successful_ants");
        p.successful_ants =
            static_cast<std::uint32_t>(got(ants.uint64(0, std::uint32_t(-1)), ants));
        r.trace.push_back(p);
    }
    rep.metrics = metrics(in.required("metrics"));
    const JsonReader sm = in.required("smoothing");
    rep.smoothing = got(sm.parsed(parse_smooth_mode), sm);
    for (const JsonReader& p : in.required("waypoints").elements())
        rep.waypoints.push_back(point(p));
    rep.smoothed_metrics = metrics(in.required("smoothed_metrics"));
    // Logs written before the bench let endpoints escape the margin lack them.
    if (in.has("warnings")) {
        for (const JsonReader& w : in.at("warnings").elements())
            rep.warnings.push_back(got(w.string(), w));
    }
    return rec;
}

}  // namespace saco::experiment
