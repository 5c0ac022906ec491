#include "saco/io/map_io.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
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

namespace {

/// What a file that is not a regular one is, for "'x' is a FIFO, not a regular file".
const char* file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "a special file";
}

[[noreturn]] void throw_errno(const char* what, const std::string& path, int err) {
    throw IoError(std::string(what) + " " + quote_path(path) + ": " +
                  (err != 0 ? errno_text(err) : std::string("unknown error")));
}

void require_regular(const std::string& path, const struct stat& st) {
    if (S_ISREG(st.st_mode)) return;
    throw IoError(quote_path(path) + " is " + file_kind(st.st_mode) + ", not a regular file");
}

LimitError too_large(const std::string& path, const std::string& size, std::int64_t max_bytes) {
    return LimitError(quote_path(path) + " is too large (" + size + " bytes, the limit is " +
                      std::to_string(max_bytes) + " for this kind of file and --max-cells)");
}

struct FdCloser {
    int fd = -1;
    ~FdCloser() {
        if (fd >= 0) ::close(fd);
    }
};

/// Reads fd to its end or until `limit` bytes; `whole`: more than `limit` is a LimitError.
std::string read_fd(int fd, const std::string& path, std::int64_t limit, std::int64_t size_hint,
                    bool whole, const StopCondition* stop) {
    // Reading a file's pages in costs page faults (tens of ms for a few MB on a loaded VM):
    // polled once per chunk.
    ReadPoll poll(stop);
    std::string data;
    if (size_hint > 0) data.reserve(static_cast<std::size_t>(std::min(size_hint, limit)));
    char chunk[1 << 16];
    while (true) {
        // One byte past the limit tells "exactly the limit" from "more".
        const std::int64_t room = limit - static_cast<std::int64_t>(data.size()) + (whole ? 1 : 0);
        if (room <= 0) break;
        poll(WorkPoll::kEvery);  // every chunk
        const ssize_t n =
            ::read(fd, chunk, static_cast<std::size_t>(std::min<std::int64_t>(room, sizeof chunk)));
        if (n < 0) {
            if (errno == EINTR) continue;
            if (errno == EAGAIN) {  // a non-blocking stdin: wait for data (a pipe's writer)
                // A bounded wait, so a silent writer cannot hold off the stop condition.
                pollfd p{fd, POLLIN, 0};
                ::poll(&p, 1, 100);
                continue;
            }
            throw_errno("cannot read", path, errno);
        }
        if (n == 0) break;
        if (whole && static_cast<std::int64_t>(data.size()) + n > limit) {
            throw too_large(path, "more than " + std::to_string(limit), limit);
        }
        data.append(chunk, static_cast<std::size_t>(n));
    }
    return data;
}

/// read_file_limited and read_file_head: one place that opens input files.
std::string read_input(const std::string& path, std::int64_t max_bytes, bool whole,
                       const StopCondition* stop = nullptr) {
    max_bytes = std::max<std::int64_t>(max_bytes, 0);
    if (path == "-") {
        // Standard input is whatever the caller connected (pipe, FIFO, terminal, file): read
        // it to its end, bounded by max_bytes.
        struct stat st {};
        const bool regular = ::fstat(STDIN_FILENO, &st) == 0 && S_ISREG(st.st_mode);
        if (whole && regular && st.st_size > max_bytes) {
            throw too_large(path, std::to_string(st.st_size), max_bytes);
        }
        return read_fd(STDIN_FILENO, path, max_bytes, regular ? st.st_size : 0, whole, stop);
    }
    // stat first: a FIFO or a device is refused without opening it (opening a FIFO for
    // reading blocks until a writer appears).
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw_errno("cannot open", path, errno);
    require_regular(path, st);
    if (whole && st.st_size > max_bytes) {
        throw too_large(path, std::to_string(st.st_size), max_bytes);
    }
    // Non-blocking, and checked again on the descriptor: the path may have been swapped for a
    // FIFO or a device since the stat.
    FdCloser file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
    if (file.fd < 0) throw_errno("cannot open", path, errno);
    if (::fstat(file.fd, &st) != 0) throw_errno("cannot read", path, errno);
    require_regular(path, st);
    if (whole && st.st_size > max_bytes) {
        throw too_large(path, std::to_string(st.st_size), max_bytes);
    }
    return read_fd(file.fd, path, max_bytes, st.st_size, whole, stop);
}

}  // namespace

namespace {

/// The length of the valid UTF-8 sequence at path[i] (1..4), or 0 when the byte there does not
/// start one (a stray continuation byte, an overlong form, a surrogate, past U+10FFFF, cut off).
std::size_t utf8_length(std::string_view s, std::size_t i) {
    const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = at(i);
    if (c < 0x80) return 1;
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xbf;  // the second byte's range
    if (c >= 0xc2 && c <= 0xdf) {
        n = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        if (c == 0xe0) lo = 0xa0;  // overlong
        if (c == 0xed) hi = 0x9f;  // surrogates
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        if (c == 0xf0) lo = 0x90;  // overlong
        if (c == 0xf4) hi = 0x8f;  // past U+10FFFF
    } else {
        return 0;
    }
    if (i + n > s.size() || at(i + 1) < lo || at(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (at(i + k) < 0x80 || at(i + k) > 0xbf) return 0;
    return n;
}

/// printable_path and printable_text: `escape_backslash` tells them apart.
std::string printable(std::string_view text, bool escape_backslash) {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char ch = text[i];
        const auto c = static_cast<unsigned char>(ch);
        if (c >= 0x80) {
            // UTF-8 prints as it is; a byte that is not UTF-8 (a file name is any bytes) as
            // \xNN, so messages and the documents that quote them stay valid UTF-8.
            const std::size_t n = utf8_length(text, i);
            if (n == 0) {
                out += "\\x";
                out += kHex[c >> 4];
                out += kHex[c & 15];
            } else {
                out.append(text.substr(i, n));
                i += n - 1;
            }
        } else if (c == '\\' && escape_backslash) {
            out += "\\\\";
        } else if (c == '\n') {
            out += "\\n";
        } else if (c == '\t') {
            out += "\\t";
        } else if (c == '\r') {
            out += "\\r";
        } else if (c < 0x20 || c == 0x7f) {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        } else {
            out += ch;
        }
    }
    return out;
}

}  // namespace

std::string printable_path(std::string_view path) {
    if (path == "-") return "<stdin>";
    return printable(path, true);
}

std::string printable_text(std::string_view text) { return printable(text, false); }

std::string quote_path(std::string_view path) {
    return path == "-" ? "<stdin>" : "'" + printable_path(path) + "'";
}

std::string format_number(double value) { return detail::format_real(value); }

std::string read_file_limited(const std::string& path, std::int64_t max_bytes,
                              const StopCondition* stop) {
    return read_input(path, max_bytes, true, stop);
}

std::string read_file_head(const std::string& path, std::int64_t max_bytes) {
    return read_input(path, max_bytes, false);
}

namespace {

LoadedMap read_map_or_stop(const std::string& path, const MapReadOptions& options) {
    if (options.max_cells <= 0) {
        throw ConfigError("max_cells must be positive, found " + std::to_string(options.max_cells));
    }
    MapFormat format = options.format;
    if (format == MapFormat::Auto) format = format_from_extension(path);
    if (options.memory.limited() && path != "-") {
        // The file is held whole while it is parsed: one over the memory limit is not read.
        std::error_code ec;
        const auto size = std::filesystem::file_size(path, ec);
        if (!ec) options.memory.check_file(static_cast<double>(size), printable_path(path));
    }
    std::string bytes =
        read_file_limited(path, max_file_bytes(format, options.max_cells), options.stop);
    if (format == MapFormat::Auto) {
        format = format_from_content(bytes);
        if (static_cast<std::int64_t>(bytes.size()) > max_file_bytes(format, options.max_cells)) {
            throw LimitError(quote_path(path) + " is too large (" + std::to_string(bytes.size()) +
                             " bytes) for a " + std::string(to_string(format)) +
                             " map of at most " + std::to_string(options.max_cells) + " cells");
        }
    }

    if (format == MapFormat::RosYaml) return parse_ros_yaml(bytes, path, options);
    const std::string name = printable_path(path);  // messages only; m.file keeps the path
    LoadedMap m;
    m.file = path;
    m.format = format;
    OccupancyThresholds t;
    t.unknown_is_blocked = options.unknown_is_blocked;
    switch (format) {
        case MapFormat::Matrix:
            m.grid = parse_matrix(bytes, name, options.max_cells, &options.memory, options.stop);
            break;
        case MapFormat::MovingAI:
            m.grid =
                parse_movingai_map(bytes, name, options.max_cells, &options.memory, options.stop);
            break;
        case MapFormat::Pgm:
        case MapFormat::Png: {
            OccupancyImage image = format == MapFormat::Pgm
                                       ? parse_pgm_occupancy(bytes, name, t, options.max_cells,
                                                             &options.memory, options.stop)
                                       : decode_png_occupancy(bytes, name, t, options.max_cells,
                                                              &options.memory, options.stop);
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

}  // namespace

LoadedMap read_map(const std::string& path, const MapReadOptions& options) {
    try {
        return read_map_or_stop(path, options);
    } catch (const ReadStopped& stopped) {
        // Only the map's size is of use (a result names it): no grid is allocated for it.
        LoadedMap m;
        m.file = path;
        MapFormat format = options.format;
        if (format == MapFormat::Auto) format = format_from_extension(path);
        m.format = format == MapFormat::Auto ? MapFormat::Matrix : format;
        m.complete = false;
        m.cut_width = static_cast<std::int32_t>(stopped.width());
        m.cut_height = static_cast<std::int32_t>(stopped.height());
        return m;
    }
}

}  // namespace saco
