#include "saco/io/map_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>
#include <utility>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"

namespace saco {

namespace {

constexpr MapFormat kFormats[] = {MapFormat::Auto,    MapFormat::Matrix, MapFormat::MovingAI,
                                  MapFormat::RosYaml, MapFormat::Pgm,    MapFormat::Png};

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return ext;
}

MapFormat format_from_extension(const std::string& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".map") return MapFormat::MovingAI;
    if (ext == ".yaml" || ext == ".yml") return MapFormat::RosYaml;
    if (ext == ".pgm") return MapFormat::Pgm;
    if (ext == ".png") return MapFormat::Png;
    return MapFormat::Auto;
}

MapFormat format_from_content(std::string_view bytes) {
    if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
    if (bytes.size() >= 8 && bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n") return MapFormat::Png;
    if (bytes.size() >= 2 && (bytes.substr(0, 2) == "P2" || bytes.substr(0, 2) == "P5")) {
        return MapFormat::Pgm;
    }
    if (bytes.substr(0, 5) == "type " || bytes.substr(0, 5) == "type\t") {
        return MapFormat::MovingAI;
    }
    return MapFormat::Matrix;
}

/// The largest file that can hold a map of max_cells cells in the given format.
std::int64_t max_file_bytes(MapFormat format, std::int64_t max_cells) {
    constexpr std::int64_t kSlack = std::int64_t{1} << 20;  // headers, comments
    const std::int64_t cells = std::clamp<std::int64_t>(max_cells, 0, kHardMaxCells);
    switch (format) {
        case MapFormat::RosYaml:
            return kSlack;
        case MapFormat::MovingAI:
            return 2 * cells + kSlack;  // a character and CR or LF
        case MapFormat::Matrix:
            return 4 * cells + kSlack;  // "0, " and line ends
        case MapFormat::Pgm:            // P2: up to "65535\r\n"
        case MapFormat::Png:            // RGBA16 stored uncompressed
        case MapFormat::Auto:
            return 8 * cells + kSlack;
    }
    return kSlack;
}

std::string errno_text(int err) { return std::strerror(err); }

struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

std::string_view to_string(MapFormat format) {
    switch (format) {
        case MapFormat::Auto:
            return "auto";
        case MapFormat::Matrix:
            return "matrix";
        case MapFormat::MovingAI:
            return "movingai";
        case MapFormat::RosYaml:
            return "ros";
        case MapFormat::Pgm:
            return "pgm";
        case MapFormat::Png:
            return "png";
    }
    return "auto";
}

MapFormat parse_map_format(std::string_view text) {
    for (const MapFormat f : kFormats) {
        if (text == to_string(f)) return f;
    }
    throw ConfigError("unknown map format " + detail::quote(text) +
                      " (valid: auto, matrix, movingai, ros, pgm, png)");
}

std::string read_file_limited(const std::string& path, std::int64_t max_bytes) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw IoError("cannot read '" + path + "': " + errno_text(EISDIR));
    }
    errno = 0;
    std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) {
        const int err = errno;
        throw IoError("cannot open '" + path +
                      "': " + (err != 0 ? errno_text(err) : std::string("unknown error")));
    }
    const auto too_large = [&](const std::string& size) {
        return LimitError("'" + path + "' is too large (" + size + " bytes, the limit is " +
                          std::to_string(max_bytes) + " for this format and --max-cells)");
    };
    // Regular files: refuse by size before reading anything.
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && std::filesystem::is_regular_file(path, ec) &&
        size > static_cast<std::uintmax_t>(std::max<std::int64_t>(max_bytes, 0))) {
        throw too_large(std::to_string(size));
    }
    std::string data;
    if (!ec && size > 0) data.reserve(static_cast<std::size_t>(size));
    char chunk[1 << 16];
    while (true) {
        const std::size_t n = std::fread(chunk, 1, sizeof chunk, file.get());
        if (n > 0) {
            if (static_cast<std::int64_t>(data.size() + n) > max_bytes) {
                throw too_large("more than " + std::to_string(max_bytes));
            }
            data.append(chunk, n);
        }
        if (n < sizeof chunk) {
            if (std::ferror(file.get())) {
                const int err = errno;
                throw IoError("cannot read '" + path +
                              "': " + (err != 0 ? errno_text(err) : std::string("read error")));
            }
            break;
        }
    }
    return data;
}

LoadedMap read_map(const std::string& path, const MapReadOptions& options) {
    if (options.max_cells <= 0) {
        throw ConfigError("max_cells must be positive, found " + std::to_string(options.max_cells));
    }
    MapFormat format = options.format;
    if (format == MapFormat::Auto) format = format_from_extension(path);
    std::string bytes = read_file_limited(path, max_file_bytes(format, options.max_cells));
    if (format == MapFormat::Auto) {
        format = format_from_content(bytes);
        if (static_cast<std::int64_t>(bytes.size()) > max_file_bytes(format, options.max_cells)) {
            throw LimitError("'" + path + "' is too large (" + std::to_string(bytes.size()) +
                             " bytes) for a " + std::string(to_string(format)) +
                             " map of at most " + std::to_string(options.max_cells) + " cells");
        }
    }

    if (format == MapFormat::RosYaml) return parse_ros_yaml(bytes, path, options);
    LoadedMap m;
    m.file = path;
    m.format = format;
    OccupancyThresholds t;
    t.unknown_is_blocked = options.unknown_is_blocked;
    switch (format) {
        case MapFormat::Matrix:
            m.grid = parse_matrix(bytes, path, options.max_cells);
            break;
        case MapFormat::MovingAI:
            m.grid = parse_movingai_map(bytes, path, options.max_cells);
            break;
        case MapFormat::Pgm:
        case MapFormat::Png: {
            OccupancyImage image = format == MapFormat::Pgm
                                       ? parse_pgm_occupancy(bytes, path, t, options.max_cells)
                                       : decode_png_occupancy(bytes, path, t, options.max_cells);
            m.grid = std::move(image.grid);
            m.unknown = std::move(image.unknown);
            m.scaled = std::move(image.scaled);
            break;
        }
        case MapFormat::Auto:
        case MapFormat::RosYaml:
            break;
    }
    return m;
}

}  // namespace saco
