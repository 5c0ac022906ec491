#include "commands.hpp"

namespace saco::cli {

// Placeholder until the experiment runner lands.
void add_bench_command(CLI::App& /*app*/, int& /*exit_code*/) {}

}  // namespace saco::cli
