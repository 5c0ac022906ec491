#include "saco/io/image.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <optional>
#include <vector>

#include "map_io_detail.hpp"
#include "saco/core/error.hpp"
#include "saco/core/format.hpp"

namespace saco {

std::string_view to_string(OccupancyMode mode) {
    return enum_name(kOccupancyModeNames, mode, "trinary");
}

OccupancyMode parse_occupancy_mode(std::string_view text) {
    if (const auto mode = find_enum_name(kOccupancyModeNames, text)) return *mode;
    // Quoted with escapes: the name comes from a map's YAML file.
    throw ConfigError("unknown occupancy mode " + detail::quote(text) +
                      " (valid: " + enum_name_list(kOccupancyModeNames) + ")");
}

PixelClass classify_pixel(double value, std::uint32_t maxval, std::optional<double> alpha,
                          const OccupancyThresholds& t) {
    const double max = maxval == 0 ? 1.0 : static_cast<double>(maxval);
    if (t.mode == OccupancyMode::Raw) {
        // map_server publishes the value itself when it is in 0..100, else -1.
        const double percent = std::round(value * 255.0 / max);
        if (!(percent >= 0.0 && percent <= 100.0)) return PixelClass::Unknown;
        if (percent >= t.occupied_thresh * 100.0) return PixelClass::Occupied;
        return percent == 0.0 ? PixelClass::Free : PixelClass::Scaled;
    }
    if (t.mode == OccupancyMode::Scale && alpha && *alpha < max) return PixelClass::Unknown;
    // Trinary averages the alpha channel in with the three colour channels.
    const double mean =
        t.mode == OccupancyMode::Trinary && alpha ? (3.0 * value + *alpha) / 4.0 : value;
    const double shade = mean / max;
    const double occ = t.negate ? shade : 1.0 - shade;
    if (occ > t.occupied_thresh) return PixelClass::Occupied;
    if (occ < t.free_thresh) return PixelClass::Free;
    if (t.mode == OccupancyMode::Trinary) return PixelClass::Unknown;
    const double span = t.occupied_thresh - t.free_thresh;
    if (!(span > 0.0)) return PixelClass::Occupied;  // occ == both thresholds
    const double cost = std::rint((occ - t.free_thresh) / span * 100.0);
    if (cost >= 100.0) return PixelClass::Occupied;
    return cost <= 0.0 ? PixelClass::Free : PixelClass::Scaled;
}

bool pixel_blocked(double value, std::uint32_t maxval, bool opaque, const OccupancyThresholds& t) {
    const PixelClass c =
        classify_pixel(value, maxval, opaque ? std::nullopt : std::optional<double>(0.0), t);
    return c == PixelClass::Occupied || (c == PixelClass::Unknown && t.unknown_is_blocked);
}

std::vector<PixelClass> pixel_class_table(std::uint32_t maxval, int colours, bool alpha,
                                          const OccupancyThresholds& t) {
    const std::uint64_t alphas = alpha ? std::uint64_t{maxval} + 1 : 1;
    const std::uint64_t sums = static_cast<std::uint64_t>(colours) * maxval + 1;
    std::vector<PixelClass> table(static_cast<std::size_t>(sums * alphas));
    std::size_t k = 0;
    for (std::uint64_t s = 0; s < sums; ++s) {
        // The value as the readers compute it: the mean of the colour samples.
        const double value = static_cast<double>(s) / colours;
        for (std::uint64_t a = 0; a < alphas; ++a) {
            table[k++] = classify_pixel(
                value, maxval, alpha ? std::optional<double>(static_cast<double>(a)) : std::nullopt,
                t);
        }
    }
    return table;
}

namespace {

// A pixel's code: bit 0 blocked, bit 1 unknown, bit 2 scaled (the masks' classes).
constexpr std::uint8_t kBlockedBit = 1;
constexpr std::uint8_t kUnknownBit = 2;
constexpr std::uint8_t kScaledBit = 4;

std::uint8_t code_of(PixelClass c, bool unknown_is_blocked) {
    switch (c) {
        case PixelClass::Free:
            return 0;
        case PixelClass::Occupied:
            return kBlockedBit;
        case PixelClass::Unknown:
            return unknown_is_blocked ? kBlockedBit | kUnknownBit : kUnknownBit;
        case PixelClass::Scaled:
            return kScaledBit;
    }
    return 0;
}

/// out[x] = code where in[x] >= from (a pass the compiler vectorises: in and out apart).
void code_run(const std::uint8_t* __restrict in, std::uint8_t* __restrict out, std::size_t n,
              std::uint8_t from, std::uint8_t code) {
    for (std::size_t x = 0; x < n; ++x) out[x] = in[x] >= from ? code : out[x];
}

/// The codes (and, for cost images, the 0..255 values) of an image's pixels by their key: the
/// sum s of the colour samples and the alpha sample a as s * (maxval + 1) + a (s alone without
/// an alpha channel). A table computed once replaces classify_pixel per pixel; a key space larger
/// than the image (16-bit colour with alpha) is classified pixel by pixel instead.
class PixelCoder {
  public:
    PixelCoder(std::uint32_t maxval, int colours, bool alpha, const OccupancyThresholds& t,
               std::int64_t pixels, bool values)
        : maxval_(maxval), colours_(colours), alpha_(alpha), t_(t) {
        const std::uint64_t keys = (static_cast<std::uint64_t>(colours) * maxval + 1) *
                                   (alpha ? std::uint64_t{maxval} + 1 : 1);
        if (keys > 256 && (keys > static_cast<std::uint64_t>(pixels) || keys > (1U << 20))) return;
        const std::vector<PixelClass> classes = pixel_class_table(maxval, colours, alpha, t);
        codes_.resize(classes.size());
        for (std::size_t k = 0; k < classes.size(); ++k)
            codes_[k] = code_of(classes[k], t.unknown_is_blocked);
        if (values) {
            values_.resize(classes.size());
            for (std::size_t k = 0; k < classes.size(); ++k) values_[k] = value_of(k);
        }
        // A byte's code changes at a few values only (the thresholds): as runs, a row is coded
        // by a vectorised pass per run instead of a lookup per pixel.
        if (codes_.size() <= 256) {
            for (std::size_t k = 1; k < codes_.size(); ++k)
                if (codes_[k] != codes_[k - 1])
                    runs_.push_back({static_cast<std::uint8_t>(k), codes_[k]});
            if (runs_.size() > kMaxRuns) runs_.clear();
        }
    }

    /// The codes of a row of 1-byte keys (all keys in the table).
    void code_bytes(const std::uint8_t* in, std::uint8_t* out, std::size_t n) const {
        if (runs_.empty() && codes_.size() > 1) {
            for (std::size_t x = 0; x < n; ++x) out[x] = codes_[in[x]];
            return;
        }
        std::fill(out, out + n, codes_[0]);
        for (const Run& r : runs_) code_run(in, out, n, r.from, r.code);
    }

    /// The code table, or nullptr when codes are computed pixel by pixel.
    const std::uint8_t* table() const { return codes_.empty() ? nullptr : codes_.data(); }
    std::uint64_t key(std::uint32_t sum, std::uint32_t alpha) const {
        return alpha_ ? std::uint64_t{sum} * (std::uint64_t{maxval_} + 1) + alpha : sum;
    }
    std::uint8_t code(std::uint64_t key) const {
        if (!codes_.empty()) return codes_[static_cast<std::size_t>(key)];
        const auto [value, alpha] = split(key);
        return code_of(classify_pixel(value, maxval_, alpha, t_), t_.unknown_is_blocked);
    }
    /// The pixel's value on the 0..255 scale, rounded (a cost image's cost).
    std::uint8_t value(std::uint64_t key) const {
        return values_.empty() ? value_of(key) : values_[static_cast<std::size_t>(key)];
    }

  private:
    std::pair<double, std::optional<double>> split(std::uint64_t key) const {
        const std::uint64_t alphas = alpha_ ? std::uint64_t{maxval_} + 1 : 1;
        const double value = static_cast<double>(key / alphas) / colours_;
        return {value,
                alpha_ ? std::optional<double>(static_cast<double>(key % alphas)) : std::nullopt};
    }
    std::uint8_t value_of(std::uint64_t key) const {
        return static_cast<std::uint8_t>(std::lround(split(key).first * 255.0 / maxval_));
    }

    std::uint32_t maxval_;
    int colours_;
    bool alpha_;
    OccupancyThresholds t_;
    struct Run {
        std::uint8_t from;  ///< the first key of the run
        std::uint8_t code;
    };
    static constexpr std::size_t kMaxRuns = 8;

    std::vector<std::uint8_t> codes_;
    std::vector<std::uint8_t> values_;
    std::vector<Run> runs_;  ///< after key 0's run; empty: look keys up
};

/// An image's cells decoded in place: a row of pixel codes is written into the grid's own
/// storage, then split into the blocked bit and the masks (allocated on their first cell).
class CellRows {
  public:
    CellRows(std::vector<std::uint8_t> cells, std::int64_t width, std::int64_t height)
        : cells_(std::move(cells)),
          width_(static_cast<std::size_t>(width)),
          height_(static_cast<std::size_t>(height)) {}

    std::uint8_t* row(std::size_t y) { return cells_.data() + y * width_; }

    /// Never throws: a mask that cannot be allocated sets failed().
    void finish(std::size_t y) noexcept {
        // Byte stores may alias the members: the loops run on locals, so they vectorise.
        std::uint8_t* r = row(y);
        const std::size_t n = width_;
        std::uint8_t any = 0;
        for (std::size_t x = 0; x < n; ++x) any |= r[x];
        if ((any & ~kBlockedBit) == 0) return;
        if ((any & kUnknownBit) != 0) split(unknown_, y, 1);
        if ((any & kScaledBit) != 0) split(scaled_, y, 2);
        for (std::size_t x = 0; x < n; ++x) r[x] &= kBlockedBit;
    }
    bool failed() const { return failed_; }

    /// The decoded image (after the last row's finish()).
    OccupancyImage take() {
        OccupancyImage image;
        image.grid = Grid(static_cast<std::int32_t>(width_), static_cast<std::int32_t>(height_),
                          std::move(cells_));
        image.unknown = std::move(unknown_);
        image.scaled = std::move(scaled_);
        return image;
    }

  private:
    void split(std::vector<std::uint8_t>& mask, std::size_t y, int bit) noexcept {
        if (mask.empty()) {
            try {
                mask.assign(width_ * height_, 0);
            } catch (...) {
                failed_ = true;
                return;
            }
        }
        const std::uint8_t* __restrict r = row(y);
        std::uint8_t* __restrict m = mask.data() + y * width_;
        const std::size_t n = width_;
        for (std::size_t x = 0; x < n; ++x) m[x] = static_cast<std::uint8_t>((r[x] >> bit) & 1);
    }

    std::vector<std::uint8_t> cells_;
    std::size_t width_;
    std::size_t height_;
    std::vector<std::uint8_t> unknown_;
    std::vector<std::uint8_t> scaled_;
    bool failed_ = false;
};

void check_masks(const CellRows& rows, const std::string& name) {
    if (rows.failed()) throw LimitError(name + ": cannot allocate the unknown / scaled cell masks");
}

}  // namespace

// --- PGM -----------------------------------------------------------------------------------

namespace {

class PgmReader {
  public:
    PgmReader(std::string_view bytes, const std::string& name) : b_(bytes), name_(&name) {}

    /// Skips whitespace and `#` comments (to the end of their line).
    void skip_space() {
        while (pos_ < b_.size()) {
            const char c = b_[pos_];
            if (c == '#') {
                while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
            } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
                if (c == '\n') ++line_;
                ++pos_;
            } else {
                break;
            }
        }
    }

    /// An unsigned decimal number in 0..max; `what` names it in messages.
    std::int64_t number(const char* what, std::int64_t max, bool limit_error = false,
                        const char* max_name = nullptr) {
        skip_space();
        if (pos_ >= b_.size())
            throw ParseError(*name_, line_, std::string("file ends before ") + what);
        const std::size_t start = pos_;
        std::int64_t v = 0;
        bool too_big = false;
        while (pos_ < b_.size() && b_[pos_] >= '0' && b_[pos_] <= '9') {
            if (v <= max) v = v * 10 + (b_[pos_] - '0');
            if (v > max) too_big = true;
            ++pos_;
        }
        if (pos_ == start) {
            std::size_t end = start;
            while (end < b_.size() && end - start < 16 && !is_space(b_[end])) ++end;
            throw ParseError(
                *name_, line_,
                std::string("expected ") + what + ", found " +
                    detail::quote(b_.substr(start, std::max<std::size_t>(end - start, 1))));
        }
        if (pos_ < b_.size() && !is_space(b_[pos_]) && b_[pos_] != '#') {
            throw ParseError(*name_, line_,
                             std::string(what) + " is followed by " +
                                 detail::quote(b_.substr(pos_, 1)) + " (expected a space)");
        }
        if (too_big) {
            const std::string text(b_.substr(start, std::min<std::size_t>(pos_ - start, 24)));
            const std::string problem =
                std::string(what) + " " + text + (pos_ - start > 24 ? "..." : "") + " exceeds " +
                (max_name != nullptr ? std::string(max_name) + " " : "") + std::to_string(max);
            if (limit_error)
                throw LimitError(*name_ + ":" + std::to_string(line_) + ": " + problem);
            throw ParseError(*name_, line_, problem);
        }
        return v;
    }

    static bool is_space(char c) {
        return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
    }

    std::size_t pos() const { return pos_; }
    void set_pos(std::size_t p) { pos_ = p; }
    std::int64_t line() const { return line_; }
    std::string_view bytes() const { return b_; }

  private:
    std::string_view b_;
    const std::string* name_;
    std::size_t pos_ = 0;
    std::int64_t line_ = 1;
};

}  // namespace

namespace {
/// The readers' own peak on a width x height image: the file held, the grid, the masks and
/// `buffers`.
double image_read_bytes(std::string_view bytes, std::int64_t width, std::int64_t height,
                        double buffers) {
    return static_cast<double>(bytes.size()) +
           static_cast<double>(width) * static_cast<double>(height) *
               (kGridBytesPerCell + kImageMaskBytesPerCell) +
           buffers;
}
}  // namespace

namespace {
OccupancyImage read_pgm(std::string_view bytes, const std::string& name,
                        const OccupancyThresholds& t, std::int64_t max_cells,
                        const MemoryBudget* memory, const StopCondition* stop,
                        std::vector<std::uint8_t>* values) {
    ReadPoll poll(stop);
    if (bytes.size() < 2 || bytes[0] != 'P') {
        throw ParseError(name, 0, "not a PGM image (expected 'P2' or 'P5' at the start)");
    }
    const char kind = bytes[1];
    if (kind != '2' && kind != '5') {
        throw ParseError(name, 1,
                         "unsupported image type " + detail::quote(bytes.substr(0, 2)) +
                             " (only grayscale PGM 'P2' and 'P5')");
    }
    PgmReader r(bytes, name);
    r.set_pos(2);
    if (r.pos() < bytes.size() && !PgmReader::is_space(bytes[2]) && bytes[2] != '#') {
        throw ParseError(name, 1, "expected whitespace after " + detail::quote(bytes.substr(0, 2)));
    }
    const std::int64_t width = r.number("the width", kHardMaxCells, true);
    const std::int64_t height = r.number("the height", kHardMaxCells, true);
    detail::check_size_at(width, height, max_cells, name, r.line());
    poll.size(width, height);
    const std::int64_t maxval = r.number("the maxval", 65535);
    if (maxval < 1) throw ParseError(name, r.line(), "maxval must be in 1..65535, found 0");

    const auto mv = static_cast<std::uint32_t>(maxval);
    if (kind == '5') {
        // Exactly one whitespace byte separates the header from the samples.
        if (r.pos() >= bytes.size()) {
            throw ParseError(name, 0, "truncated: no pixel data after the header");
        }
        if (!PgmReader::is_space(bytes[r.pos()])) {
            throw ParseError(name, r.line(), "expected one whitespace byte after the maxval");
        }
        const std::size_t data = r.pos() + 1;
        const std::int64_t bps = maxval > 255 ? 2 : 1;
        const std::int64_t need = width * height * bps;
        const auto have = static_cast<std::int64_t>(bytes.size() - std::min(data, bytes.size()));
        if (have < need) {
            throw ParseError(name, 0,
                             "truncated: pixel data has " + std::to_string(have) +
                                 " bytes, expected " + std::to_string(need) + " (" +
                                 std::to_string(width) + "x" + std::to_string(height) + ")");
        }
        if (memory != nullptr)
            memory->check(width, height, 0, image_read_bytes(bytes, width, height, 0), name);
        const PixelCoder coder(mv, 1, false, t, width * height, values != nullptr);
        CellRows rows(poll.cells(width, height), width, height);
        if (values != nullptr) values->assign(static_cast<std::size_t>(width * height), 0);
        const auto w = static_cast<std::size_t>(width);
        const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + data);
        const auto bad = [&](std::size_t x, std::int64_t y, std::uint32_t v) {
            return ParseError(name, 0,
                              "pixel (" + std::to_string(x) + "," + std::to_string(y) +
                                  ") has value " + std::to_string(v) + " above maxval " +
                                  std::to_string(maxval));
        };
        for (std::int64_t y = 0; y < height; ++y, p += w * static_cast<std::size_t>(bps)) {
            poll(width);
            std::uint8_t* out = rows.row(static_cast<std::size_t>(y));
            std::uint8_t* value =
                values != nullptr ? values->data() + static_cast<std::size_t>(y) * w : nullptr;
            if (bps == 1) {
                if (mv < 255) {
                    std::uint8_t top = 0;
                    for (std::size_t x = 0; x < w; ++x) top = std::max(top, p[x]);
                    if (top > mv) {
                        const auto x = static_cast<std::size_t>(
                            std::find_if(p, p + w, [mv](std::uint8_t v) { return v > mv; }) - p);
                        throw bad(x, y, p[x]);
                    }
                }
                if (value != nullptr)
                    for (std::size_t x = 0; x < w; ++x) value[x] = coder.value(p[x]);
                coder.code_bytes(p, out, w);
            } else {
                for (std::size_t x = 0; x < w; ++x) {
                    const std::uint32_t v = (std::uint32_t{p[2 * x]} << 8) | p[2 * x + 1];
                    if (v > mv) throw bad(x, y, v);
                    if (value != nullptr) value[x] = coder.value(v);
                    out[x] = coder.code(v);
                }
            }
            rows.finish(static_cast<std::size_t>(y));
        }
        check_masks(rows, name);
        return rows.take();
    }
    // P2. Pass 1 checks every sample without allocating; pass 2 fills the grid.
    const std::int64_t pixels = width * height;
    if (memory != nullptr)
        memory->check(width, height, 0, image_read_bytes(bytes, width, height, 0), name);
    const PgmReader samples_start = r;
    for (std::int64_t i = 0; i < pixels; ++i) {
        poll(1);
        r.skip_space();
        if (r.pos() >= bytes.size()) {
            throw ParseError(name, r.line(),
                             "truncated: file ends after " + std::to_string(i) + " of " +
                                 std::to_string(pixels) + " pixels");
        }
        r.number("pixel value", maxval, false, "the maxval");
    }
    const PixelCoder coder(mv, 1, false, t, pixels, values != nullptr);
    CellRows rows(poll.cells(width, height), width, height);
    if (values != nullptr) values->assign(static_cast<std::size_t>(pixels), 0);
    const auto w = static_cast<std::size_t>(width);
    r = samples_start;
    for (std::int64_t y = 0; y < height; ++y) {
        poll(width);
        std::uint8_t* out = rows.row(static_cast<std::size_t>(y));
        for (std::size_t x = 0; x < w; ++x) {
            const auto v = static_cast<std::uint32_t>(r.number("pixel value", maxval));
            if (values != nullptr) (*values)[static_cast<std::size_t>(y) * w + x] = coder.value(v);
            out[x] = coder.code(v);
        }
        rows.finish(static_cast<std::size_t>(y));
    }
    check_masks(rows, name);
    return rows.take();
}
}  // namespace

OccupancyImage parse_pgm_occupancy(std::string_view bytes, const std::string& name,
                                   const OccupancyThresholds& t, std::int64_t max_cells,
                                   const MemoryBudget* memory, const StopCondition* stop) {
    return read_pgm(bytes, name, t, max_cells, memory, stop, nullptr);
}

Grid parse_pgm(std::string_view bytes, const std::string& name, const OccupancyThresholds& t,
               std::int64_t max_cells) {
    return parse_pgm_occupancy(bytes, name, t, max_cells).grid;
}

// --- PNG -----------------------------------------------------------------------------------
// libpng reports errors by longjmp. The functions that call setjmp below hold no C++ objects
// with destructors and keep no state in locals across the jump; every C++ object lives in
// decode_png, which only sees a false return value.

namespace {

struct PngSource {
    const unsigned char* data = nullptr;
    std::size_t size = 0;
    std::size_t pos = 0;
    char message[256] = {};
};

void png_read_callback(png_structp png, png_bytep out, png_size_t n) {
    auto* src = static_cast<PngSource*>(png_get_io_ptr(png));
    if (n > src->size - src->pos) png_error(png, "truncated file");
    std::memcpy(out, src->data + src->pos, n);
    src->pos += n;
}

[[noreturn]] void png_error_callback(png_structp png, png_const_charp message) {
    auto* src = static_cast<PngSource*>(png_get_error_ptr(png));
    saco::format_c(src->message, sizeof src->message, "%s", message ? message : "error");
    png_longjmp(png, 1);
}

void png_warning_callback(png_structp, png_const_charp) {}

struct PngHandle {
    png_structp png = nullptr;
    png_infop info = nullptr;
    ~PngHandle() {
        if (png != nullptr)
            png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
    }
};

struct PngLayout {
    png_uint_32 width = 0;
    png_uint_32 height = 0;
    int channels = 0;   // after the transformations: 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA
    int bit_depth = 0;  // 8 or 16
    int passes = 1;
    std::size_t rowbytes = 0;
};

bool png_read_header(png_structp png, png_infop info, PngLayout* layout) {
    if (setjmp(png_jmpbuf(png))) return false;
    // Let saco's own limit decide (with a LimitError) rather than libpng's 1e6 default.
    png_set_user_limits(png, 0x7fffffffU, 0x7fffffffU);
#ifdef PNG_IGNORE_ADLER32
    // Every IDAT chunk's CRC-32 (checked: a mismatch is an error) covers the same bytes as the
    // zlib stream's Adler-32; skipping the second saves a third of the decoding.
    png_set_option(png, PNG_IGNORE_ADLER32, PNG_OPTION_ON);
#endif
    png_read_info(png, info);
    layout->width = png_get_image_width(png, info);
    layout->height = png_get_image_height(png, info);
    return true;
}

bool png_setup_transforms(png_structp png, png_infop info, PngLayout* layout) {
    if (setjmp(png_jmpbuf(png))) return false;
    png_set_expand(png);  // palette -> RGB, gray < 8 bit -> 8 bit, tRNS -> alpha
    layout->passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    layout->channels = png_get_channels(png, info);
    layout->bit_depth = png_get_bit_depth(png, info);
    layout->rowbytes = png_get_rowbytes(png, info);
    return true;
}

/// Receives decoded rows; implemented in C++ but never throws. stop() is asked before each row
/// is decoded: true ends the decoding.
class PngRowSink {
  public:
    virtual void row(png_uint_32 y, const unsigned char* data) noexcept = 0;
    virtual bool stop() noexcept = 0;

  protected:
    ~PngRowSink() = default;
};

enum class PngRead { Failed, Done, Stopped };

PngRead png_read_rows(png_structp png, const PngLayout* layout, unsigned char* buffer,
                      PngRowSink* sink) {
    if (setjmp(png_jmpbuf(png))) return PngRead::Failed;
    if (layout->passes <= 1) {
        for (png_uint_32 y = 0; y < layout->height; ++y) {
            if (sink->stop()) return PngRead::Stopped;
            png_read_row(png, buffer, nullptr);
            sink->row(y, buffer);
        }
    } else {
        for (int pass = 0; pass < layout->passes; ++pass) {
            for (png_uint_32 y = 0; y < layout->height; ++y) {
                if (sink->stop()) return PngRead::Stopped;
                png_read_row(png, buffer + static_cast<std::size_t>(y) * layout->rowbytes, nullptr);
            }
        }
        for (png_uint_32 y = 0; y < layout->height; ++y) {
            sink->row(y, buffer + static_cast<std::size_t>(y) * layout->rowbytes);
        }
    }
    png_read_end(png, nullptr);
    return PngRead::Done;
}

class GridRowSink final : public PngRowSink {
  public:
    GridRowSink(CellRows& rows, const PixelCoder& coder, const PngLayout& layout,
                std::uint8_t* values, const StopCondition* stop)
        : rows_(rows), coder_(coder), layout_(layout), values_(values), poll_(stop) {}

    bool stop() noexcept override { return poll_(layout_.width); }

    void row(png_uint_32 y, const unsigned char* data) noexcept override {
        std::uint8_t* out = rows_.row(y);
        const std::size_t w = layout_.width;
        std::uint8_t* value =
            values_ != nullptr ? values_ + static_cast<std::size_t>(y) * w : nullptr;
        const std::uint8_t* codes = coder_.table();
        if (gray8() && codes != nullptr) {
            if (value != nullptr)
                for (std::size_t x = 0; x < w; ++x) value[x] = coder_.value(data[x]);
            coder_.code_bytes(data, out, w);
        } else {
            const int c = layout_.channels;
            const bool has_alpha = c == 2 || c == 4;
            const int colours = has_alpha ? c - 1 : c;
            const bool wide = layout_.bit_depth == 16;
            const std::size_t step = static_cast<std::size_t>(c) * (wide ? 2 : 1);
            for (std::size_t x = 0; x < w; ++x) {
                const unsigned char* px = data + x * step;
                const auto sample = [&](int k) -> std::uint32_t {
                    return wide ? (std::uint32_t{px[2 * k]} << 8) | px[2 * k + 1] : px[k];
                };
                std::uint32_t sum = 0;
                for (int k = 0; k < colours; ++k) sum += sample(k);
                const std::uint64_t key = coder_.key(sum, has_alpha ? sample(colours) : 0);
                if (value != nullptr) value[x] = coder_.value(key);
                out[x] = coder_.code(key);
            }
        }
        rows_.finish(y);
    }

  private:
    bool gray8() const { return layout_.channels == 1 && layout_.bit_depth == 8; }

    CellRows& rows_;
    const PixelCoder& coder_;
    const PngLayout& layout_;
    std::uint8_t* values_;
    WorkPoll poll_;
};

/// The bytes of the IDAT chunks, walking the chunk list as declared (cut at the data's end).
std::uint64_t idat_bytes(std::string_view bytes) {
    std::uint64_t total = 0;
    std::size_t pos = 8;  // after the signature
    while (pos <= bytes.size() && bytes.size() - pos >= 8) {
        const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
        const std::uint64_t length = (std::uint64_t{p[0]} << 24) | (std::uint64_t{p[1]} << 16) |
                                     (std::uint64_t{p[2]} << 8) | p[3];
        const std::uint64_t left = bytes.size() - pos - 8;
        if (std::memcmp(p + 4, "IDAT", 4) == 0) total += std::min(length, left);
        if (std::memcmp(p + 4, "IEND", 4) == 0 || length + 4 > left) break;
        pos += static_cast<std::size_t>(8 + length + 4);
    }
    return total;
}

/// Deflate's largest expansion: a 258-byte match coded in 2 bits.
constexpr double kMaxDeflateRatio = 1032.0;

}  // namespace

namespace {
OccupancyImage read_png(std::string_view bytes, const std::string& name,
                        const OccupancyThresholds& t, std::int64_t max_cells,
                        const MemoryBudget* memory, const StopCondition* stop,
                        std::vector<std::uint8_t>* values) {
    if (bytes.size() < 8 ||
        png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
        throw ParseError(name, 0, "not a PNG image (bad signature)");
    }
    PngSource src;
    src.data = reinterpret_cast<const unsigned char*>(bytes.data());
    src.size = bytes.size();
    PngHandle h;
    h.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &src, png_error_callback,
                                   png_warning_callback);
    if (h.png == nullptr) throw LimitError(name + ": cannot allocate the PNG decoder");
    h.info = png_create_info_struct(h.png);
    if (h.info == nullptr) throw LimitError(name + ": cannot allocate the PNG decoder");
    png_set_read_fn(h.png, &src, png_read_callback);

    PngLayout layout;
    const auto fail = [&]() -> ParseError {
        return ParseError(name, 0, std::string("corrupt PNG: ") + src.message);
    };
    if (!png_read_header(h.png, h.info, &layout)) throw fail();
    detail::check_size_at(layout.width, layout.height, max_cells, name, 0);
    // The image's samples as stored (before the transformations), at least this many bytes once
    // inflated: IDAT data that cannot expand to them is a truncated or forged file, refused
    // before anything is inflated or allocated.
    const double stored_bits =
        static_cast<double>(png_get_bit_depth(h.png, h.info)) * png_get_channels(h.png, h.info);
    const double raw = static_cast<double>(layout.width) * layout.height * stored_bits / 8.0;
    const auto idat = static_cast<double>(idat_bytes(bytes));
    if (raw > kMaxDeflateRatio * (idat + 16.0)) {
        char text[200];
        saco::format_c(text, sizeof text,
                       "truncated or forged PNG: %.0f bytes of image data cannot hold a %ux%u "
                       "image (%.0f bytes once inflated; deflate expands at most 1032:1)",
                       idat, static_cast<unsigned>(layout.width),
                       static_cast<unsigned>(layout.height), raw);
        throw ParseError(name, 0, text);
    }
    if (!png_setup_transforms(h.png, h.info, &layout)) throw fail();
    if (layout.channels < 1 || layout.channels > 4 ||
        (layout.bit_depth != 8 && layout.bit_depth != 16) ||
        layout.rowbytes < static_cast<std::size_t>(layout.width) * layout.channels) {
        throw ParseError(name, 0, "unsupported PNG pixel layout");
    }
    if (memory != nullptr) {
        // The row buffer (the whole image when interlaced) and libpng's two stored rows.
        const double rows = static_cast<double>(layout.rowbytes) *
                                (layout.passes > 1 ? static_cast<double>(layout.height) : 1.0) +
                            2.0 * (layout.width * stored_bits / 8.0 + 1.0) + kPngDecoderBytes;
        memory->check(layout.width, layout.height, 0,
                      image_read_bytes(bytes, layout.width, layout.height, rows), name);
    }
    ReadPoll poll(stop);
    poll.size(layout.width, layout.height);
    const int colours = layout.channels >= 3 ? 3 : 1;
    const PixelCoder coder(layout.bit_depth == 16 ? 65535 : 255, colours,
                           layout.channels == 2 || layout.channels == 4, t,
                           std::int64_t{layout.width} * layout.height, values != nullptr);
    CellRows rows(poll.cells(layout.width, layout.height), layout.width, layout.height);
    std::vector<unsigned char> buffer(layout.rowbytes *
                                      (layout.passes > 1 ? std::size_t{layout.height} : 1));
    if (values != nullptr)
        values->assign(static_cast<std::size_t>(layout.width) * layout.height, 0);
    GridRowSink sink(rows, coder, layout, values != nullptr ? values->data() : nullptr, stop);
    switch (png_read_rows(h.png, &layout, buffer.data(), &sink)) {
        case PngRead::Failed:
            throw fail();
        case PngRead::Stopped:
            throw ReadStopped(layout.width, layout.height);
        case PngRead::Done:
            break;
    }
    check_masks(rows, name);
    return rows.take();
}
}  // namespace

OccupancyImage decode_png_occupancy(std::string_view bytes, const std::string& name,
                                    const OccupancyThresholds& t, std::int64_t max_cells,
                                    const MemoryBudget* memory, const StopCondition* stop) {
    return read_png(bytes, name, t, max_cells, memory, stop, nullptr);
}

CostImage decode_cost_image(std::string_view bytes, const std::string& name, std::int64_t max_cells,
                            const MemoryBudget* memory, const StopCondition* stop) {
    std::vector<std::uint8_t> values;
    const bool png = bytes.size() >= 8 &&
                     png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) == 0;
    const OccupancyImage image =
        png ? read_png(bytes, name, OccupancyThresholds{}, max_cells, memory, stop, &values)
            : read_pgm(bytes, name, OccupancyThresholds{}, max_cells, memory, stop, &values);
    return CostImage{CostLayer(image.grid.width(), image.grid.height(), std::move(values))};
}

Grid decode_png(std::string_view bytes, const std::string& name, const OccupancyThresholds& t,
                std::int64_t max_cells) {
    return decode_png_occupancy(bytes, name, t, max_cells).grid;
}

}  // namespace saco
