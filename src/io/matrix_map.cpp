#include "saco/io/matrix_map.hpp"

#include <algorithm>
#include <ostream>
#include <vector>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"

namespace saco {

Grid parse_matrix(std::string_view text, const std::string& name, std::int64_t max_cells,
                  const MemoryBudget* memory, const StopCondition* stop) {
    ReadPoll poll(stop);
    const std::int64_t cap = std::min(max_cells, kHardMaxCells);
    std::int64_t width = 0;
    std::int64_t rows = 0;
    std::int64_t first_row_line = 0;
    // Pass 1 checks every row and stores nothing, so the grid is allocated once its size is
    // known and within the limits; pass 2 fills it.
    Grid grid;
    for (const bool fill : {false, true}) {
        rows = 0;
        detail::LineReader reader(text);
        std::string_view line;
        while (reader.next(line)) {
            const std::int64_t ln = reader.line();
            const std::size_t hash = line.find('#');
            if (hash != std::string_view::npos) line = line.substr(0, hash);
            if (detail::trim(line).empty()) continue;
            poll(std::max<std::int64_t>(width, 1));
            // Refuse the row before reading it when it would take the map over the limit.
            if (rows > 0 && !fill) detail::check_size_at(width, rows + 1, max_cells, name, ln);

            std::int64_t count = 0;
            bool cell_since_comma = false;  // a cell was seen since the last comma or line start
            std::size_t i = 0;
            while (i < line.size()) {
                const char c = line[i];
                if (c == ' ' || c == '\t') {
                    ++i;
                    continue;
                }
                if (c == ',') {
                    if (!cell_since_comma) {
                        throw ParseError(
                            name, ln,
                            "empty cell before the comma at column " + std::to_string(i + 1));
                    }
                    cell_since_comma = false;
                    ++i;
                    continue;
                }
                std::size_t j = i;
                while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',') ++j;
                const std::string_view token = line.substr(i, j - i);
                if (token != "0" && token != "1") {
                    throw ParseError(name, ln,
                                     "bad cell " + detail::quote(token) + " at column " +
                                         std::to_string(i + 1) + " (expected 0 or 1)");
                }
                cell_since_comma = true;
                ++count;
                if (rows == 0) {
                    if (count > cap) detail::check_size_at(count, 1, max_cells, name, ln);
                } else if (count > width) {
                    throw ParseError(name, ln,
                                     "row " + std::to_string(rows) + " has more than " +
                                         std::to_string(width) + " cells, expected " +
                                         std::to_string(width) + " (as on line " +
                                         std::to_string(first_row_line) + ")");
                }
                if (fill && token[0] == '1')
                    grid.set_blocked(
                        {static_cast<std::int32_t>(count - 1), static_cast<std::int32_t>(rows)});
                i = j;
            }
            if (rows == 0) {
                width = count;
                first_row_line = ln;
            } else if (count != width) {
                throw ParseError(name, ln,
                                 "row " + std::to_string(rows) + " has " + std::to_string(count) +
                                     " cells, expected " + std::to_string(width) + " (as on line " +
                                     std::to_string(first_row_line) + ")");
            }
            ++rows;
        }
        if (fill) break;
        if (rows == 0)
            throw ParseError(name, 0, "no map rows (the file is empty or only comments)");
        detail::check_size_at(width, rows, max_cells, name, first_row_line);
        if (memory != nullptr) {
            memory->check(width, rows, 0,
                          static_cast<double>(text.size()) + static_cast<double>(width) *
                                                                 static_cast<double>(rows) *
                                                                 kGridBytesPerCell,
                          name);
        }
        poll.size(width, rows);
        grid = poll.grid(width, rows);
    }
    return grid;
}

void write_matrix(const Grid& grid, std::ostream& out) {
    std::string row;
    row.reserve(static_cast<std::size_t>(grid.width()) * 2);
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        row.clear();
        for (std::int32_t x = 0; x < grid.width(); ++x) {
            if (x > 0) row += ' ';
            row += grid.is_blocked({x, y}) ? '1' : '0';
        }
        row += '\n';
        out << row;
    }
}

}  // namespace saco
