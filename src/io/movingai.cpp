#include "saco/io/movingai.hpp"
#include <cmath>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <vector>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"
#include "saco/io/map_io.hpp"

namespace saco {

namespace {

/// Splits on runs of spaces and tabs.
std::vector<std::string_view> split_words(std::string_view line) {
    std::vector<std::string_view> words;
    std::size_t i = 0;
    while (i < line.size()) {
        if (line[i] == ' ' || line[i] == '\t') {
            ++i;
            continue;
        }
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
        words.push_back(line.substr(i, j - i));
        i = j;
    }
    return words;
}

/// 1 = blocked, 0 = passable, -1 = not a map character.
int terrain(char c) {
    switch (c) {
        case '.':
        case 'G':
        case 'S':
            return 0;
        case '@':
        case 'O':
        case 'T':
        case 'W':
            return 1;
        default:
            return -1;
    }
}

/// The value of a `height H` / `width W` header line.
std::int64_t header_size(std::string_view value, std::string_view keyword, const std::string& name,
                         std::int64_t line) {
    std::int64_t v = 0;
    switch (detail::parse_int64(value, v)) {
        case detail::NumberStatus::Ok:
            break;
        case detail::NumberStatus::OutOfRange:
            throw LimitError(name + ":" + std::to_string(line) + ": " + std::string(keyword) + " " +
                             detail::quote(value) + " is too large");
        case detail::NumberStatus::NotANumber:
            throw ParseError(
                name, line,
                std::string(keyword) + " " + detail::quote(value) + " is not an integer");
    }
    if (v <= 0) {
        throw ParseError(name, line,
                         std::string(keyword) + " must be positive, found " + std::to_string(v));
    }
    return v;
}

std::string found_text(std::string_view line) {
    return line.empty() ? std::string("an empty line") : detail::quote(line, 40);
}

}  // namespace

Grid parse_movingai_map(std::string_view text, const std::string& name, std::int64_t max_cells,
                        const MemoryBudget* memory, const StopCondition* stop) {
    ReadPoll poll(stop);
    detail::LineReader reader(text);
    std::string_view line;

    // type <word>
    if (!reader.next(line)) throw ParseError(name, 0, "empty file (expected 'type octile')");
    {
        const auto w = split_words(line);
        if (w.size() != 2 || w[0] != "type") {
            throw ParseError(
                name, reader.line(),
                "expected 'type <name>' (e.g. 'type octile'), found " + found_text(line));
        }
        // The only grid type of the MovingAI benchmarks saco plans on: another type (a hex or
        // tile map) would be read as an octile grid and planned with the wrong moves.
        if (w[1] != "octile") {
            throw ParseError(
                name, reader.line(),
                "map type " + detail::quote(w[1], 40) + " is not supported (only 'type octile')");
        }
    }
    // height H and width W, in either order.
    std::int64_t height = -1;
    std::int64_t width = -1;
    std::int64_t size_line = 0;
    for (int k = 0; k < 2; ++k) {
        const char* expected = height < 0 ? "height" : "width";
        if (!reader.next(line)) {
            throw ParseError(name, reader.line() + 1,
                             std::string("file ends before the '") + expected + " N' line");
        }
        const auto w = split_words(line);
        const bool is_height = w.size() == 2 && w[0] == "height" && height < 0;
        const bool is_width = w.size() == 2 && w[0] == "width" && width < 0;
        if (!is_height && !is_width) {
            throw ParseError(
                name, reader.line(),
                std::string("expected '") + expected + " N', found " + found_text(line));
        }
        const std::int64_t v = header_size(w[1], w[0], name, reader.line());
        (is_height ? height : width) = v;
        size_line = reader.line();
    }
    detail::check_size_at(width, height, max_cells, name, size_line);
    poll.size(width, height);
    if (memory != nullptr) {
        // The file held and the grid (pass 1 below allocates nothing).
        memory->check(width, height, 0,
                      static_cast<double>(text.size()) + static_cast<double>(width) *
                                                             static_cast<double>(height) *
                                                             kGridBytesPerCell,
                      name + ":" + std::to_string(size_line));
    }
    if (!reader.next(line)) {
        throw ParseError(name, reader.line() + 1, "file ends before the 'map' line");
    }
    if (detail::trim(line) != "map") {
        throw ParseError(name, reader.line(), "expected 'map', found " + found_text(line));
    }

    // Pass 1 checks every row without allocating, so a short file claiming a big map costs
    // nothing; pass 2 fills the grid.
    const detail::LineReader rows_start = reader;
    for (std::int64_t y = 0; y < height; ++y) {
        poll(width);
        if (!reader.next(line)) {
            throw ParseError(name, reader.line() + 1,
                             "file ends after " + std::to_string(y) + " of " +
                                 std::to_string(height) + " map rows (header says height " +
                                 std::to_string(height) + ")");
        }
        if (static_cast<std::int64_t>(line.size()) != width) {
            throw ParseError(name, reader.line(),
                             "map row " + std::to_string(y) + " has " +
                                 std::to_string(line.size()) + " cells, expected " +
                                 std::to_string(width) + " (header says width " +
                                 std::to_string(width) + ")");
        }
        for (std::size_t x = 0; x < line.size(); ++x) {
            if (terrain(line[x]) < 0) {
                throw ParseError(name, reader.line(),
                                 "column " + std::to_string(x + 1) + ": unknown map character " +
                                     detail::quote(line.substr(x, 1)) +
                                     " (passable: . G S, blocked: @ O T W)");
            }
        }
    }
    while (reader.next(line)) {
        if (!detail::trim(line).empty()) {
            throw ParseError(name, reader.line(),
                             "extra row after the " + std::to_string(height) +
                                 " map rows (header says height " + std::to_string(height) + ")");
        }
    }

    Grid grid = poll.grid(width, height);
    reader = rows_start;
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        poll(width);
        reader.next(line);
        for (std::int32_t x = 0; x < grid.width(); ++x) {
            if (terrain(line[static_cast<std::size_t>(x)]) == 1) grid.set_blocked({x, y});
        }
    }
    return grid;
}

void write_movingai_map(const Grid& grid, std::ostream& out) {
    out << "type octile\nheight " << grid.height() << "\nwidth " << grid.width() << "\nmap\n";
    std::string row;
    for (std::int32_t y = 0; y < grid.height(); ++y) {
        row.clear();
        for (std::int32_t x = 0; x < grid.width(); ++x) row += grid.is_blocked({x, y}) ? '@' : '.';
        row += '\n';
        out << row;
    }
}

namespace {

std::vector<std::string_view> split_scen_fields(std::string_view line) {
    if (line.find('\t') == std::string_view::npos) return split_words(line);
    std::vector<std::string_view> fields;
    std::size_t i = 0;
    while (true) {
        const std::size_t tab = line.find('\t', i);
        const std::string_view f = detail::trim(
            line.substr(i, tab == std::string_view::npos ? std::string_view::npos : tab - i));
        fields.push_back(f);
        if (tab == std::string_view::npos) break;
        i = tab + 1;
    }
    // Tolerate a trailing tab.
    if (fields.size() > 1 && fields.back().empty()) fields.pop_back();
    return fields;
}

std::int32_t scen_int(std::string_view field, const char* what, std::int64_t min,
                      const std::string& name, std::int64_t line) {
    std::int64_t v = 0;
    const auto status = detail::parse_int64(field, v);
    if (status == detail::NumberStatus::NotANumber) {
        throw ParseError(name, line,
                         std::string(what) + " " + detail::quote(field) + " is not an integer");
    }
    if (status == detail::NumberStatus::OutOfRange || v > 2147483647) {
        throw ParseError(name, line,
                         std::string(what) + " " + detail::quote(field) + " is too large");
    }
    if (v < min) {
        throw ParseError(name, line,
                         std::string(what) + " must be at least " + std::to_string(min) +
                             ", found " + std::to_string(v));
    }
    return static_cast<std::int32_t>(v);
}

}  // namespace

std::vector<ScenProblem> parse_scen(std::string_view text, const std::string& name) {
    detail::LineReader reader(text);
    std::string_view line;
    bool have_version = false;
    while (!have_version && reader.next(line)) {
        if (detail::trim(line).empty()) continue;
        const auto w = split_words(detail::trim(line));
        if (w.size() != 2 || w[0] != "version" || (w[1] != "1" && w[1] != "1.0")) {
            throw ParseError(name, reader.line(),
                             "expected 'version 1' as the first line, found " + found_text(line));
        }
        have_version = true;
    }
    if (!have_version) throw ParseError(name, 0, "empty file (expected 'version 1')");

    std::vector<ScenProblem> problems;
    while (reader.next(line)) {
        if (detail::trim(line).empty()) continue;
        const std::int64_t ln = reader.line();
        const auto f = split_scen_fields(line);
        if (f.size() != 9) {
            throw ParseError(name, ln,
                             "expected 9 fields (bucket map width height start_x start_y goal_x "
                             "goal_y optimal_length), found " +
                                 std::to_string(f.size()));
        }
        ScenProblem p;
        p.line = ln;
        p.bucket = scen_int(f[0], "bucket", 0, name, ln);
        if (f[1].empty()) throw ParseError(name, ln, "empty map field");
        p.map = std::string(f[1]);
        p.map_width = scen_int(f[2], "map width", 1, name, ln);
        p.map_height = scen_int(f[3], "map height", 1, name, ln);
        p.start.x = scen_int(f[4], "start x", 0, name, ln);
        p.start.y = scen_int(f[5], "start y", 0, name, ln);
        p.goal.x = scen_int(f[6], "goal x", 0, name, ln);
        p.goal.y = scen_int(f[7], "goal y", 0, name, ln);
        if (!detail::parse_finite_double(f[8], p.optimal_length) || p.optimal_length < 0.0) {
            throw ParseError(
                name, ln,
                "optimal length " + detail::quote(f[8]) + " is not a finite non-negative number");
        }
        if (const std::size_t dot = f[8].find('.'); dot != std::string_view::npos) {
            std::size_t end = dot + 1;
            while (end < f[8].size() && f[8][end] >= '0' && f[8][end] <= '9') ++end;
            p.optimal_decimals = static_cast<int>(std::min<std::size_t>(end - dot - 1, 30));
        }
        const auto outside = [&](Cell c) { return c.x >= p.map_width || c.y >= p.map_height; };
        if (outside(p.start)) {
            throw ParseError(name, ln,
                             "start " + to_string(p.start) + " is outside the " +
                                 std::to_string(p.map_width) + "x" + std::to_string(p.map_height) +
                                 " map");
        }
        if (outside(p.goal)) {
            throw ParseError(name, ln,
                             "goal " + to_string(p.goal) + " is outside the " +
                                 std::to_string(p.map_width) + "x" + std::to_string(p.map_height) +
                                 " map");
        }
        problems.push_back(std::move(p));
    }
    return problems;
}

std::vector<ScenProblem> read_scen(const std::string& path) {
    // A scenario line is at least 18 bytes; 256 MiB is far beyond any real benchmark file.
    return parse_scen(read_file_limited(path, std::int64_t{256} << 20), printable_path(path));
}

double scen_optimum_tolerance(const ScenProblem& problem) {
    // Half a unit of the last printed digit, plus a float's rounding of the optimum (the 2011
    // files summed diagonals in float).
    return 0.5 * std::pow(10.0, -problem.optimal_decimals) +
           std::ldexp(std::max(1.0, problem.optimal_length), -24);
}

bool scen_length_matches(double length, const ScenProblem& problem) {
    return std::abs(length - problem.optimal_length) <= scen_optimum_tolerance(problem);
}

std::string resolve_scen_map(const std::string& scen_path, const std::string& map_field) {
    std::string base = map_field;
    const std::size_t slash = base.find_last_of("/\\");
    if (slash != std::string::npos) base = base.substr(slash + 1);
    const std::filesystem::path dir = std::filesystem::path(scen_path).parent_path();
    return dir.empty() ? base : (dir / base).string();
}

}  // namespace saco
