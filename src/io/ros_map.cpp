// ROS map_server yaml, read with yaml-cpp as map_server does: the keys naming an occupancy image
// and how to read it. docs/environment.md ("ROS") lists saco's readings of map_server.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"
#include "saco/core/frame.hpp"
#include "saco/core/real_text.hpp"
#include "saco/io/map_io.hpp"

namespace saco {

namespace {

constexpr std::array<std::string_view, 7> kKeys = {
    "image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"};

/// yaml-cpp's 0-based line as saco's 1-based one; 0 (the whole file) for yaml-cpp's null mark.
std::int64_t line_of(const YAML::Mark& mark) { return mark.line >= 0 ? mark.line + 1 : 0; }

std::string kind_of(const YAML::Node& n) {
    switch (n.Type()) {
        case YAML::NodeType::Sequence:
            return "a list";
        case YAML::NodeType::Map:
            return "a mapping";
        case YAML::NodeType::Null:
            return "nothing";
        case YAML::NodeType::Scalar:
            return detail::quote(n.Scalar());
        case YAML::NodeType::Undefined:
            break;
    }
    return "nothing";
}

/// yaml-cpp takes a quoted scalar that is never closed as running to the end of the file;
/// saco refuses it. `text` is what yaml-cpp parsed (Mark::pos are byte offsets into it).
void check_closed_quote(const YAML::Node& n, std::string_view text, const std::string& name) {
    if (!n.IsScalar()) return;
    const YAML::Mark mark = n.Mark();
    if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= text.size()) return;
    const auto start = static_cast<std::size_t>(mark.pos);
    const char q = text[start];
    if (q != '"' && q != '\'') return;
    for (std::size_t i = start + 1; i < text.size(); ++i) {
        if (q == '"' && text[i] == '\\') {
            ++i;
        } else if (text[i] == q) {
            if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
                ++i;  // '' is a quote inside '...'
            } else {
                return;
            }
        }
    }
    const std::size_t eol = text.find_first_of("\r\n", start);
    throw ParseError(name, line_of(mark),
                     "unterminated quoted value " +
                         detail::quote(detail::trim(text.substr(start, eol - start))));
}

/// Case-insensitive optimal string alignment distance (edits and swaps of neighbours).
std::size_t key_distance(std::string_view a, std::string_view b) {
    const auto lower = [](char c) {
        return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    };
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1])) {
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        }
    }
    return d[a.size()][b.size()];
}

/// The known key an unknown one is probably a misspelling of: another case, one edit away
/// (two for keys longer than 4 characters), or the known key with a short suffix
/// (`occupied_threshold`, `image_file`).
std::optional<std::string_view> close_key(std::string_view key) {
    if (key.size() > 64) return std::nullopt;
    std::optional<std::string_view> best;
    std::size_t best_distance = 0;
    for (const std::string_view known : kKeys) {
        std::size_t d = key_distance(key, known);
        const std::size_t allowed = known.size() <= 4 ? 1 : 2;
        const bool suffixed = known.size() >= 5 && key.size() <= known.size() + 5 &&
                              key.substr(0, known.size()) == known;
        if (d > allowed && !suffixed) continue;
        if (suffixed) d = std::min(d, allowed);
        if (!best || d < best_distance) {
            best = known;
            best_distance = d;
        }
    }
    return best;
}

/// A finite number from a scalar's text (a leading '+' allowed, as yaml's floats allow it).
std::optional<double> finite_number(const std::string& text) {
    std::string_view s = text;
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double d = 0.0;
    if (!detail::parse_finite_double(s, d)) return std::nullopt;
    return d;
}

/// The keys of the document's top-level mapping that saco reads, with their lines.
class RosKeys {
  public:
    RosKeys(const YAML::Node& root, std::string_view text, const std::string& name, bool strict)
        : name_(name), root_line_(line_of(root.Mark())), strict_(strict) {
        if (root.IsNull()) {
            root_line_ = 0;
            return;
        }
        if (root.IsScalar()) {
            throw ParseError(name, line_of(root.Mark()),
                             "expected 'key: value', found " + detail::quote(root.Scalar(), 40));
        }
        if (!root.IsMap()) {
            throw ParseError(name, line_of(root.Mark()),
                             "expected 'key: value' lines, found " + kind_of(root));
        }
        for (auto it = root.begin(); it != root.end(); ++it) {
            const YAML::Node key = it->first;
            const YAML::Node value = it->second;
            check_closed_quote(key, text, name);
            check_closed_quote(value, text, name);
            if (value.IsSequence()) {
                for (const YAML::Node& item : value) check_closed_quote(item, text, name);
            }
            if (!key.IsScalar()) continue;  // map_server ignores it, as any key it does not read
            const std::string k = key.Scalar();
            const std::int64_t line = line_of(key.Mark());
            if (std::find(kKeys.begin(), kKeys.end(), k) == kKeys.end()) {
                warn_unknown(k, line);
                continue;
            }
            const auto [found, inserted] = keys_.emplace(k, Entry{value, line});
            if (!inserted) {
                throw ParseError(name, line,
                                 "duplicate key " + detail::quote(k) + " (first on line " +
                                     std::to_string(found->second.line) + ")");
            }
        }
    }

    struct Entry {
        YAML::Node value;
        std::int64_t line = 0;  ///< the key's line
        /// The value's own line (an alias: its anchor's), else the key's.
        std::int64_t value_line() const {
            const std::int64_t l = line_of(value.Mark());
            return l > 0 ? l : line;
        }
    };

    const Entry* find(const char* key) const {
        const auto it = keys_.find(key);
        return it == keys_.end() ? nullptr : &it->second;
    }

    /// The key's entry; ParseError at the mapping's first line when it is missing.
    const Entry& require(const char* key, const char* what) const {
        const Entry* e = find(key);
        if (e == nullptr) {
            // The warning a near miss or a merge key gave is lost with the read: the error
            // carries it.
            std::string hint;
            if (const auto near = near_misses_.find(key); near != near_misses_.end()) {
                hint = "; line " + std::to_string(near->second.second) + " has " +
                       detail::quote(near->second.first) + ": did you mean '" + key + "'?";
            } else if (merge_line_ > 0) {
                hint = "; line " + std::to_string(merge_line_) +
                       " has a merge key '<<', which saco does not read: write the key out";
            }
            throw ParseError(
                name_, root_line_,
                std::string("missing required key '") + key + "' (" + what + ")" + hint);
        }
        return *e;
    }

    /// The value's text; ParseError for an empty value or a list / mapping.
    std::string scalar(const Entry& e, const char* key, const char* expected) const {
        if (e.value.IsNull() || (e.value.IsScalar() && e.value.Scalar().empty())) {
            throw ParseError(name_, e.line, std::string("empty value for '") + key + "'");
        }
        if (!e.value.IsScalar()) {
            throw ParseError(
                name_, e.value_line(),
                std::string(key) + " must be " + expected + ", found " + kind_of(e.value));
        }
        return e.value.Scalar();
    }

    double number(const Entry& e, const char* key) const {
        const std::string text = scalar(e, key, "a number");
        const std::optional<double> v = finite_number(text);
        if (!v) {
            double d = 0.0;
            const RealText status = parse_real(text, d);
            throw ParseError(name_, e.value_line(),
                             std::string(key) + " " +
                                 (status == RealText::TooLarge || status == RealText::TooSmall
                                      ? real_text_problem(text, status)
                                      : detail::quote(text) + " is not a finite number"));
        }
        return *v;
    }

    std::vector<std::string> take_warnings() { return std::move(warnings_); }

  private:
    void warn_unknown(const std::string& key, std::int64_t line) {
        std::string problem;
        if (key == "<<") {
            problem = "merge key '<<' is not supported: the keys it merges are not read";
            if (merge_line_ == 0) merge_line_ = line;
        } else if (const auto close = close_key(key)) {
            problem = "unknown key " + detail::quote(key) + " (did you mean '" +
                      std::string(*close) + "'?)";
            near_misses_.emplace(std::string(*close), std::pair{key, line});
        } else {
            return;  // an extra key of the user's own, as map_server allows
        }
        if (strict_) throw ParseError(name_, line, problem + " (strict: this is an error)");
        warnings_.push_back(line > 0 ? name_ + ":" + std::to_string(line) + ": " + problem
                                     : name_ + ": " + problem);
    }

    const std::string& name_;
    std::int64_t root_line_;
    bool strict_;
    std::map<std::string, Entry, std::less<>> keys_;
    std::vector<std::string> warnings_;
    /// Known key -> the first unknown key close to it, and its line (for a missing key's error).
    std::map<std::string, std::pair<std::string, std::int64_t>, std::less<>> near_misses_;
    std::int64_t merge_line_ = 0;  ///< the first merge key's line (0: none)
};

std::string image_path_for(const std::string& yaml_path, const std::string& image) {
    const std::filesystem::path p(image);
    if (p.is_absolute()) return image;
    const std::filesystem::path dir = std::filesystem::path(yaml_path).parent_path();
    return dir.empty() ? image : (dir / p).string();
}

}  // namespace

std::string ros_image_path(const std::string& yaml_path, const RosMapInfo& info,
                           const std::string& image_folder) {
    const std::string image_path = image_path_for(yaml_path, info.image);
    if (image_folder.empty()) return image_path;
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path root = fs::weakly_canonical(image_folder, ec);
    fs::path canon;
    if (!ec) canon = fs::weakly_canonical(image_path, ec);
    bool inside = !ec && !root.empty();
    if (inside) {
        auto r = root.begin(), q = canon.begin();
        for (; r != root.end(); ++r, ++q) {
            if (q == canon.end() || *q != *r) {
                inside = false;
                break;
            }
        }
        inside = inside && canon != root;
    }
    if (!inside)
        throw ParseError(printable_path(yaml_path), info.image_line,
                         "image " + detail::quote(info.image, 60) +
                             " is not a file in the map's folder (an image must lie beside its "
                             "yaml; for an upload, upload the image first and name it by the "
                             "name the server gave it)");
    return canon.string();
}

namespace {

/// The bytes of a yaml's image (`at`: "yaml:line: image: ", put before the reader's errors);
/// nullopt when options.stop fired.
std::optional<std::string> read_yaml_image(const std::string& image_path, const std::string& at,
                                           const MapReadOptions& options) {
    try {
        // An image of max_cells pixels: at most 8 bytes a pixel (P2 text, RGBA16 PNG) + headers.
        const std::int64_t cells = std::min(options.max_cells, kHardMaxCells);
        return read_file_limited(image_path, 8 * std::max<std::int64_t>(cells, 0) + (1 << 20),
                                 options.stop);
    } catch (const ReadStopped&) {
        return std::nullopt;
    } catch (const IoError& e) {
        throw IoError(at + e.what());
    } catch (const LimitError& e) {
        throw LimitError(at + e.what());
    }
}

YAML::Node load_yaml(std::string_view text, const std::string& name) {
    try {
        return YAML::Load(std::string(text));
    } catch (const YAML::Exception& e) {
        const std::string where =
            e.mark.column >= 0 ? " at column " + std::to_string(e.mark.column + 1) : "";
        throw ParseError(name, line_of(e.mark), "YAML syntax error" + where + ": " + e.msg);
    }
}

}  // namespace

RosMapInfo parse_ros_map_info(std::string_view text, const std::string& name, bool strict) {
    // yaml-cpp's marks count bytes after a byte order mark; without it they index `text`.
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    RosMapInfo m;
    try {
        const YAML::Node root = load_yaml(text, name);
        RosKeys keys(root, text, name, strict);

        const auto& image = keys.require("image", "the occupancy image file");
        m.image = keys.scalar(image, "image", "a file name");
        m.image_line = image.value_line();

        const auto& resolution = keys.require("resolution", "metres per cell");
        m.resolution = keys.number(resolution, "resolution");
        m.resolution_line = resolution.value_line();
        if (!(m.resolution > 0.0)) {
            throw ParseError(
                name, resolution.value_line(),
                "resolution must be positive, found " + detail::quote(resolution.value.Scalar()));
        }

        const auto& origin = keys.require("origin", "[x, y, yaw] of the lower-left pixel");
        m.origin_line = origin.line;
        if (origin.value.IsNull()) {
            throw ParseError(name, origin.line, "empty value for 'origin'");
        }
        if (!origin.value.IsSequence()) {
            throw ParseError(name, origin.value_line(),
                             "origin must be a list [x, y, yaw], found " + kind_of(origin.value));
        }
        if (origin.value.size() != 3) {
            throw ParseError(name, origin.line,
                             "origin must have 3 values [x, y, yaw], found " +
                                 std::to_string(origin.value.size()));
        }
        double v[3] = {0.0, 0.0, 0.0};
        std::int64_t yaw_line = origin.line;
        int n = 0;
        for (const YAML::Node& item : origin.value) {
            const RosKeys::Entry e{item, origin.line};
            v[n++] = keys.number(e, "origin value");
            yaw_line = e.value_line();
        }
        m.origin_x = v[0];
        m.origin_y = v[1];
        m.origin_yaw = v[2];
        // Checked here, not only by the frame: every reader of the yaml (plan, the server's map
        // list, Python) refuses it with the key and line.
        if (const std::string p = yaw_problem(m.origin_yaw); !p.empty())
            throw ParseError(name, yaw_line, "origin " + p);

        OccupancyThresholds& t = m.thresholds;
        if (const auto* e = keys.find("negate")) {
            const std::string s = keys.scalar(*e, "negate", "0 or 1");
            bool b = false;
            if (s == "0" || s == "1") {
                t.negate = s == "1";
            } else if (YAML::convert<bool>::decode(e->value, b)) {
                t.negate = b;  // yaml's true / false / yes / no / on / off, as map_server
            } else {
                throw ParseError(name, e->value_line(),
                                 "negate must be 0 or 1, found " + detail::quote(s));
            }
        }
        const auto threshold = [&](const char* key, double& out) -> const RosKeys::Entry* {
            const auto* e = keys.find(key);
            if (e == nullptr) return nullptr;
            out = keys.number(*e, key);
            if (out < 0.0 || out > 1.0) {
                throw ParseError(name, e->value_line(),
                                 std::string(key) + " must be in [0, 1], found " +
                                     detail::quote(e->value.Scalar()));
            }
            return e;
        };
        const auto* occupied = threshold("occupied_thresh", t.occupied_thresh);
        const auto* free = threshold("free_thresh", t.free_thresh);
        if (t.free_thresh >= t.occupied_thresh) {
            const auto* e = free != nullptr ? free : occupied;
            const std::string f = detail::format_real(t.free_thresh);
            const std::string o = detail::format_real(t.occupied_thresh);
            throw ParseError(
                name, e != nullptr ? e->value_line() : 0,
                t.free_thresh > t.occupied_thresh
                    ? "free_thresh " + f + " is above occupied_thresh " + o
                    : "free_thresh " + f + " equals occupied_thresh " + o + " (it must be below)");
        }
        if (const auto* e = keys.find("mode")) {
            const std::string s = keys.scalar(*e, "mode", "trinary, scale or raw");
            try {
                t.mode = parse_occupancy_mode(s);
            } catch (const ConfigError& err) {
                throw ParseError(name, e->value_line(), err.what());
            }
        }
        m.warnings = keys.take_warnings();
    } catch (const YAML::Exception& e) {
        // Not expected past the parse (saco converts scalars itself); kept a saco error.
        throw ParseError(name, line_of(e.mark), "YAML: " + e.msg);
    }
    return m;
}

LoadedMap parse_ros_yaml(std::string_view text, const std::string& yaml_path,
                         const MapReadOptions& options) {
    const std::string name = printable_path(yaml_path);  // messages; m.file keeps the path
    RosMapInfo info = parse_ros_map_info(text, name, options.strict);
    LoadedMap m;
    m.file = yaml_path;
    m.format = MapFormat::RosYaml;
    m.resolution = info.resolution;
    m.origin_x = info.origin_x;
    m.origin_y = info.origin_y;
    m.origin_yaw = info.origin_yaw;
    m.warnings = std::move(info.warnings);
    OccupancyThresholds t = info.thresholds;
    t.unknown_is_blocked = options.unknown_is_blocked;

    const std::string image_path = ros_image_path(yaml_path, info, options.image_folder);
    const std::string at = name + ":" + std::to_string(info.image_line) + ": image: ";
    std::optional<std::string> read = read_yaml_image(image_path, at, options);
    if (!read) {
        m.complete = false;  // the frame is known, the size not yet
        return m;
    }
    const std::string bytes = std::move(*read);
    std::string ext = std::filesystem::path(image_path).extension().string();
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    const bool png = ext == ".png" || (ext != ".pgm" && bytes.size() >= 8 &&
                                       bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
    const bool pgm = !png && (ext == ".pgm" || (bytes.size() >= 2 && bytes[0] == 'P' &&
                                                (bytes[1] == '2' || bytes[1] == '5')));
    if (!png && !pgm) {
        throw ParseError(name, info.image_line,
                         "unsupported image format " + detail::quote(info.image, 60) +
                             " (saco reads PGM and PNG)");
    }
    OccupancyImage image;
    try {
        const std::string image_name = printable_path(image_path);
        image = png ? decode_png_occupancy(bytes, image_name, t, options.max_cells, &options.memory,
                                           options.stop)
                    : parse_pgm_occupancy(bytes, image_name, t, options.max_cells, &options.memory,
                                          options.stop);
    } catch (const ParseError& e) {
        throw ParseError(name, info.image_line, std::string("image: ") + e.what());
    } catch (const LimitError& e) {
        throw LimitError(at + e.what());
    } catch (const ReadStopped& stopped) {
        // The frame is known: a result of this run can still name the map and its frame.
        m.complete = false;
        m.cut_width = static_cast<std::int32_t>(stopped.width());
        m.cut_height = static_cast<std::int32_t>(stopped.height());
        return m;
    }
    m.grid = std::move(image.grid);
    m.unknown = std::move(image.unknown);
    m.scaled = std::move(image.scaled);
    return m;
}

namespace {

bool yaml_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) {
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
    return ext == ".yaml" || ext == ".yml";
}

}  // namespace

LoadedCostmap read_costmap(const std::string& path, const MapReadOptions& options) {
    if (options.max_cells <= 0) {
        throw ConfigError("max_cells must be positive, found " + std::to_string(options.max_cells));
    }
    LoadedCostmap out;
    out.file = path;
    const std::string name = printable_path(path);
    std::string image_path = path;
    std::string image_name = name;
    std::string at;  // before the image's errors: "yaml:line: image: " for a yaml
    if (yaml_extension(path)) {
        // The yaml as a map's: the same reader, keys, checks and messages.
        const std::string text = read_file_limited(path, std::int64_t{1} << 20, options.stop);
        RosMapInfo info = parse_ros_map_info(text, name, options.strict);
        image_path = ros_image_path(path, info, options.image_folder);
        image_name = printable_path(image_path);
        at = name + ":" + std::to_string(info.image_line) + ": image: ";
        out.warnings = std::move(info.warnings);
        out.yaml = std::move(info);
    }
    if (options.memory.limited()) {
        // The file is held whole while it is decoded: one over the memory limit is not read.
        std::error_code ec;
        const auto size = std::filesystem::file_size(image_path, ec);
        if (!ec) options.memory.check_file(static_cast<double>(size), image_name);
    }
    std::optional<std::string> bytes;
    if (at.empty()) {
        const std::int64_t cells = std::min(options.max_cells, kHardMaxCells);
        try {
            bytes = read_file_limited(image_path, 8 * cells + (1 << 20), options.stop);
        } catch (const ReadStopped&) {
        }
    } else {
        bytes = read_yaml_image(image_path, at, options);
    }
    if (!bytes) {
        out.complete = false;
        return out;
    }
    try {
        out.costs =
            decode_cost_image(*bytes, image_name, options.max_cells, &options.memory, options.stop)
                .costs;
    } catch (const ReadStopped&) {
        out.complete = false;
    } catch (const ParseError& e) {
        if (at.empty()) throw;
        throw ParseError(name, out.yaml->image_line, std::string("image: ") + e.what());
    } catch (const LimitError& e) {
        if (at.empty()) throw;
        throw LimitError(at + e.what());
    }
    return out;
}

}  // namespace saco
