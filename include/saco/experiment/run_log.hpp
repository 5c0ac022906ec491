#pragma once
// Reading back the runs log of a bench folder (runs.jsonl, or runs.jsonl.part while it is being
// written): its complete lines, the run each names and the record it holds, so an interrupted
// experiment can be resumed without redoing the runs it completed.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "saco/experiment/runner.hpp"

namespace saco::experiment {

/// The complete lines of a runs log.
struct RunLog {
    nlohmann::json header;                ///< line 1, the header record; null if not complete
    std::vector<nlohmann::json> runs;     ///< the run records of the complete lines, in order
    std::vector<std::int64_t> run_lines;  ///< the line number of each (1-based)
    /// The bytes of each run line in the text: [first, second), its '\n' included.
    std::vector<std::pair<std::size_t, std::size_t>> run_bytes;
    std::size_t complete_bytes = 0;     ///< length of the text up to its last complete line
    bool dropped_partial_line = false;  ///< a trailing line without its '\n' was left out
};

/// Parses the text of a runs log. A line is complete when it ends with '\n'; a trailing fragment
/// without one (a run cut off by a kill) is dropped. Blank lines are skipped. Throws ParseError
/// (`name:line`) for a complete line that is not JSON, a first line that is not a header record
/// or a later line that is not a run record.
RunLog parse_run_log(std::string_view text, const std::string& name);
/// Reads the file and parses it (parse_run_log). Throws IoError when it cannot be read.
RunLog read_run_log(const std::string& path);

/// The text of `log` (parsed from `text`) as a resumed bench keeps it: its complete lines (a
/// trailing fragment cut) without the run lines whose position in `log.runs` is in `dropped`
/// (ascending).
std::string kept_run_log_text(std::string_view text, const RunLog& log,
                              const std::vector<std::size_t>& dropped);

/// Throws ConfigError unless `header` (a runs log's header record, from `name`) was written for
/// this request: the same schema version, the same request as read (JSON equality, so layout
/// and key order do not matter) and the same number of runs.
void check_run_log_header(const Request& request, std::size_t runs, const nlohmann::json& header,
                          const std::string& name);

/// Finds the run a run record's `key` {planner, map, problem, seed} names.
class RunKeyIndex {
  public:
    RunKeyIndex(const Request& request, const std::vector<RunSpec>& runs);
    /// Position in `runs`, or nullopt when the key names no run of the request (or is malformed).
    std::optional<std::size_t> find(const nlohmann::json& key) const;

  private:
    std::map<std::tuple<std::string, std::string, std::string, std::uint64_t>, std::size_t> index_;
};

/// The record a run line holds (the inverse of run_json) for the run `spec`. Non-finite numbers,
/// written as null, come back as NaN. Throws ConfigError "run record: '<path>' must be ..."
/// (saco/io/json_reader.hpp) at the first field that is absent or wrong.
RunRecord run_from_json(const Request& request, const RunSpec& spec, const nlohmann::json& line);

}  // namespace saco::experiment
