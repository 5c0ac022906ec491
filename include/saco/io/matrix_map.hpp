#pragma once
// The paper's 0/1 matrix text format: one map row per line, 0 = free, 1 = blocked.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

#include "saco/core/grid.hpp"
#include "saco/io/memory_budget.hpp"
#include "saco/io/read_stop.hpp"

namespace saco {

/// Parses matrix text: cells `0`/`1` separated by spaces, tabs or commas (mixed; one trailing
/// comma allowed), `#` starts a comment (a whole line or after a row), blank lines are ignored,
/// CRLF is accepted. `name` prefixes error messages. Throws ParseError (empty, ragged rows, bad
/// tokens) or LimitError (more than max_cells cells, detected row by row; or the run's estimate
/// over `memory`). A first pass checks every row without storing it, so the grid is allocated
/// only once the size is known and within both limits. Polls `stop` as rows are read:
/// ReadStopped when it fires.
Grid parse_matrix(std::string_view text, const std::string& name,
                  std::int64_t max_cells = kDefaultMaxCells, const MemoryBudget* memory = nullptr,
                  const StopCondition* stop = nullptr);

/// Writes the grid in matrix format: cells separated by one space, rows ended by '\n'.
void write_matrix(const Grid& grid, std::ostream& out);

}  // namespace saco
