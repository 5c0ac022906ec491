#include "saco/experiment/run_log.hpp"

#include <cmath>
#include <limits>

#include "saco/core/error.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"

namespace saco::experiment {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Larger than any runs log saco writes for kMaxRuns runs of reasonable size.
constexpr std::int64_t kMaxRunLogBytes = std::int64_t{1} << 36;
constexpr std::int64_t kMaxRunLineValues = std::int64_t{1} << 26;

/// A number field; null (how non-finite values are written) is NaN.
double number(const json& obj, const char* key) {
    const json& v = obj.at(key);
    if (v.is_null()) return kNaN;
    if (!v.is_number()) throw ConfigError(std::string(key) + " must be a number or null");
    return v.get<double>();
}

std::optional<double> optional_number(const json& obj, const char* key) {
    const json& v = obj.at(key);
    if (v.is_null()) return std::nullopt;
    return number(obj, key);
}

std::uint64_t count(const json& obj, const char* key) {
    const json& v = obj.at(key);
    if (!v.is_number_unsigned()) throw ConfigError(std::string(key) + " must be an integer >= 0");
    return v.get<std::uint64_t>();
}

const json& array(const json& obj, const char* key) {
    const json& v = obj.at(key);
    if (!v.is_array()) throw ConfigError(std::string(key) + " must be a list");
    return v;
}

Cell cell(const json& v) {
    if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer()) {
        throw ConfigError("a cell must be [x, y]");
    }
    return {v[0].get<std::int32_t>(), v[1].get<std::int32_t>()};
}

Point point(const json& v) {
    if (!v.is_array() || v.size() != 2) throw ConfigError("a point must be [x, y]");
    const auto coord = [](const json& c) {
        if (c.is_null()) return kNaN;
        if (!c.is_number()) throw ConfigError("a point must be [x, y]");
        return c.get<double>();
    };
    return {coord(v[0]), coord(v[1])};
}

std::optional<PathMetrics> metrics(const json& v) {
    if (v.is_null()) return std::nullopt;
    PathMetrics m;
    m.length = number(v, "length");
    const json& ip = v.at("inflection_points");
    if (!ip.is_number_integer()) throw ConfigError("inflection_points must be an integer");
    m.inflection_points = ip.get<int>();
    m.turn_deg = number(v, "turn_deg");
    m.max_turn_deg = number(v, "max_turn_deg");
    m.min_clearance = optional_number(v, "min_clearance");
    return m;
}

template <class Enum, std::size_t N>
Enum enum_value(const json& v, const Enum (&values)[N], const char* what) {
    if (v.is_string()) {
        for (Enum e : values) {
            if (to_string(e) == v.get<std::string>()) return e;
        }
    }
    throw ConfigError(std::string("unknown ") + what + " " + v.dump());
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
    try {
        r.status = enum_value(line.at("status"), kStatuses, "status");
        r.stop_reason = enum_value(line.at("stop_reason"), kReasons, "stop_reason");
        r.seed = spec.seed;
        for (const json& c : array(line, "path")) r.path.push_back(cell(c));
        r.cost = r.solved() ? number(line, "cost") : 0.0;
        const json& st = line.at("stats");
        r.stats.runtime_ms = number(st, "runtime_ms");
        // Logs written before these figures existed lack them.
        if (st.contains("setup_ms")) r.stats.setup_ms = number(st, "setup_ms");
        if (st.contains("region_cells")) r.stats.region_cells = count(st, "region_cells");
        if (line.contains("diagnosis") && line.at("diagnosis").is_string())
            r.diagnosis = line.at("diagnosis").get<std::string>();
        if (line.contains("cold_runtime_ms") && line.at("cold_runtime_ms").is_number())
            rec.cold_runtime_ms = line.at("cold_runtime_ms").get<double>();
        r.stats.expansions = count(st, "expansions");
        r.stats.generated = count(st, "generated");
        r.stats.iterations = count(st, "iterations");
        r.stats.ant_steps = count(st, "ant_steps");
        r.stats.dead_end_ants = count(st, "dead_end_ants");
        if (!st.at("best_found_at_iteration").is_null()) {
            r.stats.best_found_at_iteration = count(st, "best_found_at_iteration");
        }
        for (const json& t : array(line, "trace")) {
            TracePoint p;
            p.iteration = count(t, "iteration");
            p.best_fitness = number(t, "best_fitness");
            p.mean_fitness = number(t, "mean_fitness");
            p.best_so_far_fitness = number(t, "best_so_far_fitness");
            p.best_length = optional_number(t, "best_length");
            p.successful_ants = static_cast<std::uint32_t>(count(t, "successful_ants"));
            r.trace.push_back(p);
        }
        rep.metrics = metrics(line.at("metrics"));
        const json& sm = line.at("smoothing");
        if (!sm.is_string()) throw ConfigError("smoothing must be a name");
        rep.smoothing = parse_smooth_mode(sm.get<std::string>());
        for (const json& p : array(line, "waypoints")) rep.waypoints.push_back(point(p));
        rep.smoothed_metrics = metrics(line.at("smoothed_metrics"));
    } catch (const json::exception& e) {
        throw ConfigError(std::string("not a run record: ") + e.what());
    } catch (const Error& e) {
        throw ConfigError(std::string("not a run record: ") + e.what());
    }
    return rec;
}

}  // namespace saco::experiment
