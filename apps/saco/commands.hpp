#pragma once
// The saco command line: a thin shell over the library. Each subcommand registers its options
// and a callback that sets the process exit code.

#include <CLI/CLI.hpp>

namespace saco::cli {

/// Exit codes (documented in README and `saco --help`).
inline constexpr int kExitFound = 0;   ///< path found / command succeeded
inline constexpr int kExitError = 1;   ///< bad input or configuration (one `error:` line)
inline constexpr int kExitNoPath = 2;  ///< no path exists, or none was found within the limits
/// `saco bench` stopped by a signal: 128 + its number (130 SIGINT, 143 SIGTERM), as a shell
/// reports a command killed by it; the completed runs are kept for --resume.
inline constexpr int kExitSignalBase = 128;

/// Flushes stdout; throws IoError naming it when that or an earlier write to it failed (a full
/// disk, /dev/full), so lost output is an error exit. main() closes it checked as well.
void flush_stdout();

/// Ends saco by `sig` as its default action would, after removing the temporary files of the
/// outputs being written (saco/io/atomic_file.hpp), so no NAME.tmp-* is left behind.
/// Async-signal-safe. main() installs it for SIGINT, SIGTERM and SIGHUP (unless ignored at
/// start, as under nohup); a command that handles one itself (bench) ends through it.
[[noreturn]] void end_by_signal(int sig) noexcept;

void add_plan_command(CLI::App& app, int& exit_code);
void add_scen_command(CLI::App& app, int& exit_code);
void add_planners_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);
void add_generate_command(CLI::App& app, int& exit_code);

}  // namespace saco::cli
