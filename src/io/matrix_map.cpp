#include "saco/io/matrix_map.hpp"

#include <algorithm>
#include <ostream>
#include <vector>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"

namespace saco {

namespace {

/// The lines of `text` that hold a row (something left once comments are cut): the map's
/// height, for a message given before the rows are all read.
std::int64_t count_rows(std::string_view text) {
    detail::LineReader reader(text);
    std::string_view line;
    std::int64_t rows = 0;
    while (reader.next(line)) {
        const std::size_t hash = line.find('#');
        if (hash != std::string_view::npos) line = line.substr(0, hash);
        if (!detail::trim(line).empty()) ++rows;
    }
    return rows;
}

/// The cells of one row: its tokens between spaces, tabs and commas.
std::int64_t count_cells(std::string_view line) {
    std::int64_t cells = 0;
    bool in_token = false;
    for (const char c : line) {
        const bool sep = c == ' ' || c == '\t' || c == ',';
        if (!sep && !in_token) ++cells;
        in_token = !sep;
    }
    return cells;
}

}  // namespace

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
            // Refuse the row before reading it when it would take the map over the limit; the
            // message names the whole map's size (its rows counted), not the rows read so far.
            if (rows > 0 && !fill && (width > cap / (rows + 1)))
                detail::check_size_at(width, count_rows(text), max_cells, name, ln);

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
                    if (count > cap)
                        detail::check_size_at(count_cells(line), count_rows(text), max_cells, name,
                                              ln);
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
