// The occupancy readers classify pixels through a table computed once per image: every pixel
// value, in every layout and under every reading, must come out as classify_pixel says.

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "saco/io/image.hpp"
#include "saco/io/map_io.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

/// The readings a ROS yaml can give: every mode and negate, the bundled maps' thresholds, the
/// extremes, thresholds on pixel boundaries and a near-empty in-between band.
std::vector<OccupancyThresholds> readings() {
    const std::vector<std::pair<double, double>> thresholds = {
        {0.65, 0.196},       {0.65, 0.25},
        {0.65, 0.1},         {0.9, 0.1},
        {1.0, 0.0},          {0.5, 0.49},
        {0.2, 0.1},          {1.0 - 100.0 / 255.0, 50.0 / 255.0},
        {0.5, 0.0},          {1.0, 1.0 - 1.0 / 255.0},
        {0.65, 0.65 - 1e-12}};
    std::vector<OccupancyThresholds> out;
    for (auto mode : {OccupancyMode::Trinary, OccupancyMode::Scale, OccupancyMode::Raw}) {
        for (bool negate : {false, true}) {
            for (auto [occupied, free] : thresholds) {
                for (bool unknown_blocked : {true, false}) {
                    OccupancyThresholds t;
                    t.mode = mode;
                    t.negate = negate;
                    t.occupied_thresh = occupied;
                    t.free_thresh = free;
                    t.unknown_is_blocked = unknown_blocked;
                    out.push_back(t);
                }
            }
        }
    }
    return out;
}

std::string describe(const OccupancyThresholds& t) {
    return std::string(to_string(t.mode)) + (t.negate ? " negate" : "") + " occupied " +
           std::to_string(t.occupied_thresh) + " free " + std::to_string(t.free_thresh) +
           (t.unknown_is_blocked ? " unknown blocked" : " unknown free");
}

TEST(PixelClassTable, IsClassifyPixelForEveryValue) {
    struct Layout {
        std::uint32_t maxval;
        int colours;
        bool alpha;
    };
    // Every key of 8-bit gray, gray + alpha, RGB and RGBA, 16-bit gray and PGM maxvals.
    const std::vector<Layout> layouts = {{255, 1, false}, {255, 1, true},    {255, 3, false},
                                         {255, 3, true},  {65535, 1, false}, {1, 1, false},
                                         {100, 1, false}, {1000, 1, false}};
    for (const OccupancyThresholds& t : readings()) {
        if (!t.unknown_is_blocked) continue;  // not an input of the class
        for (const Layout& l : layouts) {
            const std::vector<PixelClass> table =
                pixel_class_table(l.maxval, l.colours, l.alpha, t);
            const std::uint64_t alphas = l.alpha ? std::uint64_t{l.maxval} + 1 : 1;
            ASSERT_EQ(table.size(), (l.colours * std::uint64_t{l.maxval} + 1) * alphas);
            std::size_t mismatches = 0;
            for (std::size_t k = 0; k < table.size(); ++k) {
                const double value = static_cast<double>(k / alphas) / l.colours;
                const std::optional<double> alpha =
                    l.alpha ? std::optional<double>(static_cast<double>(k % alphas)) : std::nullopt;
                if (table[k] != classify_pixel(value, l.maxval, alpha, t)) ++mismatches;
            }
            EXPECT_EQ(mismatches, 0u) << describe(t) << " maxval " << l.maxval << " colours "
                                      << l.colours << (l.alpha ? " alpha" : "");
        }
    }
}

// --- images of every value ------------------------------------------------------------------

void put32(std::string& out, std::uint32_t v) {
    for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xff);
}

void chunk(std::string& out, const char* type, const std::string& data) {
    put32(out, static_cast<std::uint32_t>(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    put32(out, static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(body.data()),
                                                static_cast<uInt>(body.size()))));
}

/// A pixel: its colour samples and its alpha sample (when the layout has one).
struct Pixel {
    std::vector<std::uint32_t> samples;
};

/// A PNG of colour type `type` (0 gray, 2 RGB, 4 gray + alpha, 6 RGBA) at `depth` 8 or 16.
std::string png_of(std::uint32_t w, std::uint32_t h, int type, int depth,
                   const std::vector<Pixel>& pixels) {
    std::string raw;
    for (std::uint32_t y = 0; y < h; ++y) {
        raw += '\0';  // filter: none
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t s : pixels[static_cast<std::size_t>(y) * w + x].samples) {
                if (depth == 16) raw += static_cast<char>(s >> 8);
                raw += static_cast<char>(s & 0xff);
            }
        }
    }
    uLongf n = compressBound(raw.size());
    std::string idat(n, '\0');
    EXPECT_EQ(compress2(reinterpret_cast<Bytef*>(idat.data()), &n,
                        reinterpret_cast<const Bytef*>(raw.data()), raw.size(), 1),
              Z_OK);
    idat.resize(n);
    std::string out = "\x89PNG\r\n\x1a\n";
    std::string ihdr;
    put32(ihdr, w);
    put32(ihdr, h);
    ihdr += static_cast<char>(depth);
    ihdr += static_cast<char>(type);
    ihdr += std::string("\0\0\0", 3);  // deflate, no filter, not interlaced
    chunk(out, "IHDR", ihdr);
    chunk(out, "IDAT", idat);
    chunk(out, "IEND", "");
    return out;
}

std::string pgm_of(std::uint32_t w, std::uint32_t h, std::uint32_t maxval,
                   const std::vector<Pixel>& pixels, bool ascii) {
    std::string out = std::string(ascii ? "P2" : "P5") + "\n# every value\n" + std::to_string(w) +
                      " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
    for (const Pixel& p : pixels) {
        const std::uint32_t v = p.samples[0];
        if (ascii) {
            out += std::to_string(v) + " ";
        } else {
            if (maxval > 255) out += static_cast<char>(v >> 8);
            out += static_cast<char>(v & 0xff);
        }
    }
    return out;
}

/// Checks every cell of a decoded image against classify_pixel of its pixel.
void expect_classes(const OccupancyImage& image, const std::vector<Pixel>& pixels, int colours,
                    bool alpha, std::uint32_t maxval, const OccupancyThresholds& t,
                    const std::string& what) {
    ASSERT_EQ(static_cast<std::size_t>(image.grid.size()), pixels.size()) << what;
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        const Pixel& p = pixels[i];
        std::uint32_t sum = 0;
        for (int k = 0; k < colours; ++k) sum += p.samples[static_cast<std::size_t>(k)];
        const std::optional<double> a =
            alpha ? std::optional<double>(p.samples[static_cast<std::size_t>(colours)])
                  : std::nullopt;
        const PixelClass c = classify_pixel(static_cast<double>(sum) / colours, maxval, a, t);
        const bool blocked =
            c == PixelClass::Occupied || (c == PixelClass::Unknown && t.unknown_is_blocked);
        const auto at = [i](const std::vector<std::uint8_t>& mask) {
            return mask.empty() ? 0 : mask[i];
        };
        if (image.grid.data()[i] != (blocked ? 1 : 0) ||
            at(image.unknown) != (c == PixelClass::Unknown ? 1 : 0) ||
            at(image.scaled) != (c == PixelClass::Scaled ? 1 : 0))
            ++mismatches;
    }
    EXPECT_EQ(mismatches, 0u) << what << ": " << describe(t);
}

struct Image {
    std::string name;
    std::string bytes;
    std::vector<Pixel> pixels;
    int colours;
    bool alpha;
    std::uint32_t maxval;
    bool png;
};

std::vector<Image> every_value_images() {
    std::vector<Image> images;
    const auto add = [&](std::string name, std::uint32_t w, std::uint32_t h, int type, int depth,
                         std::vector<Pixel> pixels) {
        const int colours = type == 2 || type == 6 ? 3 : 1;
        const bool alpha = type == 4 || type == 6;
        const std::uint32_t maxval = depth == 16 ? 65535 : 255;
        std::string bytes = png_of(w, h, type, depth, pixels);
        images.push_back(
            {std::move(name), std::move(bytes), std::move(pixels), colours, alpha, maxval, true});
    };
    std::vector<Pixel> p;
    for (std::uint32_t v = 0; v < 256; ++v) p.push_back({{v}});
    add("gray8.png", 256, 1, 0, 8, p);
    p.clear();
    for (std::uint32_t v = 0; v < 65536; ++v) p.push_back({{v}});
    add("gray16.png", 256, 256, 0, 16, p);  // a table of 65536
    add("gray16_small.png", 16, 1, 0, 16,
        {p.begin() + 32760, p.begin() + 32776});  // fewer pixels than keys: classified one by one
    p.clear();
    for (std::uint32_t v = 0; v < 256; ++v)
        for (std::uint32_t a = 0; a < 256; ++a) p.push_back({{v, a}});
    add("gray_alpha8.png", 256, 256, 4, 8, p);
    p.clear();
    for (std::uint32_t s = 0; s <= 765; ++s) {
        const std::uint32_t r = std::min<std::uint32_t>(s, 255),
                            g = std::min<std::uint32_t>(s - r, 255);
        p.push_back({{r, g, s - r - g}});
        p.push_back({{s - r - g, r, g}});
    }
    add("rgb8.png", 766, 2, 2, 8, p);
    p.clear();
    for (std::uint32_t a = 0; a < 256; ++a) {
        for (std::uint32_t s = 0; s <= 765; ++s) {
            const std::uint32_t r = std::min<std::uint32_t>(s, 255),
                                g = std::min<std::uint32_t>(s - r, 255);
            p.push_back({{g, s - r - g, r, a}});
        }
    }
    add("rgba8.png", 766, 256, 6, 8, p);
    p.clear();
    for (std::uint32_t i = 0; i < 1024 * 193; ++i) {
        const std::uint32_t s = std::min<std::uint32_t>(i, 3 * 65535);
        const std::uint32_t r = std::min<std::uint32_t>(s, 65535),
                            g = std::min<std::uint32_t>(s - r, 65535);
        p.push_back({{r, g, s - r - g}});
    }
    add("rgb16.png", 1024, 193, 2, 16, p);
    p.clear();
    for (std::uint32_t i = 0; i < 64; ++i) p.push_back({{i * 1021 % 65536, i * 4099 % 65536}});
    p.push_back({{30000, 65535}});
    p.push_back({{0, 65535}});
    add("gray_alpha16.png", 66, 1, 4, 16, p);

    const auto add_pgm = [&](std::string name, std::uint32_t maxval, bool ascii,
                             std::uint32_t first = 0, std::uint32_t count = 0) {
        std::vector<Pixel> px;
        const std::uint32_t n = count != 0 ? count : maxval + 1;
        for (std::uint32_t v = first; v < first + n; ++v) px.push_back({{v}});
        std::string bytes = pgm_of(n, 1, maxval, px, ascii);
        images.push_back(
            {std::move(name), std::move(bytes), std::move(px), 1, false, maxval, false});
    };
    add_pgm("p5_255.pgm", 255, false);
    add_pgm("p5_100.pgm", 100, false);
    add_pgm("p5_1.pgm", 1, false);
    add_pgm("p5_65535.pgm", 65535, false);
    add_pgm("p5_1000.pgm", 1000, false);
    add_pgm("p5_65535_small.pgm", 65535, false, 40000, 9);
    add_pgm("p2_255.pgm", 255, true);
    add_pgm("p2_300.pgm", 300, true);
    return images;
}

TEST(PixelClassTable, ReadersClassifyEveryValueInEveryLayout) {
    const std::vector<Image> images = every_value_images();
    for (const OccupancyThresholds& t : readings()) {
        for (const Image& im : images) {
            // Unknown-free readings differ only in the blocked bit: on the small images alone.
            if (!t.unknown_is_blocked && im.pixels.size() > 4096) continue;
            const OccupancyImage decoded =
                im.png ? decode_png_occupancy(im.bytes, im.name, t, kHardMaxCells)
                       : parse_pgm_occupancy(im.bytes, im.name, t, kHardMaxCells);
            expect_classes(decoded, im.pixels, im.colours, im.alpha, im.maxval, t, im.name);
        }
    }
}

TEST(PixelClassTable, CostImagesKeepEveryValue) {
    for (const Image& im : every_value_images()) {
        const CostImage costs = decode_cost_image(im.bytes, im.name, kHardMaxCells);
        ASSERT_EQ(costs.costs.data().size(), im.pixels.size()) << im.name;
        std::size_t mismatches = 0;
        for (std::size_t i = 0; i < im.pixels.size(); ++i) {
            std::uint32_t sum = 0;
            for (int k = 0; k < im.colours; ++k)
                sum += im.pixels[i].samples[static_cast<std::size_t>(k)];
            const double value = static_cast<double>(sum) / im.colours;
            if (costs.costs.data()[i] != std::lround(value * 255.0 / im.maxval)) ++mismatches;
        }
        EXPECT_EQ(mismatches, 0u) << im.name;
    }
}

TEST(PixelClassTable, AValueAboveMaxvalIsStillRefusedWhereItIs) {
    // maxval 100, the fourth pixel of the second row 101: one byte each (P5).
    std::string pgm = "P5\n4 2\n100\n";
    for (int v : {0, 10, 20, 30, 40, 50, 60, 101}) pgm += static_cast<char>(v);
    try {
        parse_pgm_occupancy(pgm, "m.pgm");
        FAIL() << "no error";
    } catch (const ParseError& e) {
        EXPECT_STREQ(e.what(), "m.pgm: pixel (3,1) has value 101 above maxval 100");
    }
}

// --- checksums ------------------------------------------------------------------------------

/// The length of the data of `png`'s first IDAT chunk, and where that data starts.
std::pair<std::size_t, std::size_t> idat_of(const std::string& png) {
    const std::size_t type = png.find("IDAT");
    std::size_t size = 0;
    for (std::size_t i = type - 4; i < type; ++i)
        size = size << 8 | static_cast<unsigned char>(png[i]);
    return {type + 4, size};
}

/// `png` with the byte at `at` of its IDAT chunk's data XOR-ed with `mask`; the chunk's CRC-32
/// (over its type and data) recomputed when `fix_crc`.
std::string with_idat_byte(std::string png, std::size_t at, unsigned char mask, bool fix_crc) {
    const auto [data, size] = idat_of(png);
    png[data + at] = static_cast<char>(png[data + at] ^ mask);
    if (fix_crc) {
        std::string crc;
        put32(crc,
              static_cast<std::uint32_t>(crc32(0, reinterpret_cast<const Bytef*>(&png[data - 4]),
                                               static_cast<uInt>(size + 4))));
        png.replace(data + size, 4, crc);
    }
    return png;
}

TEST(PngChecksums, TheChunkCrcGuardsTheDataAndTheStreamsAdler32IsNotReadTwice) {
    std::vector<Pixel> pixels;
    for (std::uint32_t i = 0; i < 64; ++i) pixels.push_back({{i % 3 == 0 ? 0u : 254u}});
    const std::string png = png_of(8, 8, 0, 8, pixels);
    const std::size_t size = idat_of(png).second;
    const OccupancyImage good = decode_png_occupancy(png, "m.png");
    // A stream whose Adler-32 trailer (its last four bytes) is wrong while the chunk's CRC-32
    // matches: the pixels are the ones the CRC vouches for.
    const OccupancyImage adler =
        decode_png_occupancy(with_idat_byte(png, size - 1, 0x5a, true), "m.png");
    EXPECT_GT(good.grid.blocked_count(), 0);
    EXPECT_TRUE(adler.grid == good.grid);
    // Any byte changed after the CRC was written is refused: by zlib or the row filters when
    // the stream no longer decodes, by the CRC-32 when it does (the trailer: nothing else reads
    // it now).
    for (const std::size_t at : {std::size_t{2}, size / 2, size - 4, size - 1}) {
        try {
            decode_png_occupancy(with_idat_byte(png, at, 0x01, false), "m.png");
            FAIL() << "no error at byte " << at;
        } catch (const ParseError& e) {
            EXPECT_EQ(std::string(e.what()).rfind("m.png: corrupt PNG: ", 0), 0u) << e.what();
            if (at >= size - 4) {
                EXPECT_STREQ(e.what(), "m.png: corrupt PNG: IDAT: CRC error");
            }
        }
    }
}

// --- the bundled maps, as the per-pixel readers decoded them ---------------------------------

std::uint64_t digest(const std::vector<std::uint8_t>& v) {
    std::uint64_t h = 1469598103934665603ULL;
    for (const std::uint8_t b : v) {
        h ^= b;
        h *= 1099511628211ULL;
    }
    return h ^ v.size();
}

TEST(PixelClassTable, BundledMapsDecodeAsTheyDidPixelByPixel) {
    // FNV-1a digests of the grid, unknown and scaled masks, recorded from the readers that
    // called classify_pixel for each pixel.
    struct Expected {
        const char* map;
        bool unknown_blocked;
        std::uint64_t grid, unknown, scaled;
    };
    const std::vector<Expected> expected = {
        {"ros/depot.yaml", false, 0x26867a86172351feULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.yaml", true, 0x26867a86172351feULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.yaml", false, 0x2a244b238cc84e03ULL, 0x258668de651f46f8ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.yaml", true, 0x46080ca6b6c89c98ULL, 0x258668de651f46f8ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.yaml", false, 0xf287cdab73034bb6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.yaml", true, 0xf287cdab73034bb6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
    };
    for (const Expected& e : expected) {
        MapReadOptions o;
        o.unknown_is_blocked = e.unknown_blocked;
        const LoadedMap m = read_map(test::map_path(e.map), o);
        EXPECT_EQ(digest(m.grid.data()), e.grid) << e.map << " " << e.unknown_blocked;
        EXPECT_EQ(digest(m.unknown), e.unknown) << e.map << " " << e.unknown_blocked;
        EXPECT_EQ(digest(m.scaled), e.scaled) << e.map << " " << e.unknown_blocked;
    }
    // The images under every mode and negate (default thresholds, unknown blocked).
    struct ExpectedImage {
        const char* image;
        int mode, negate;
        std::uint64_t grid, unknown, scaled;
    };
    const std::vector<ExpectedImage> images = {
        {"ros/depot.pgm", 0, 0, 0x07d96f7bfd5c292cULL, 0x61260c55f4a7dc19ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.pgm", 0, 1, 0x171a69d9b4433976ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.pgm", 1, 0, 0x26867a86172351feULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.pgm", 1, 1, 0x171a69d9b4433976ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.pgm", 2, 0, 0x171a69d9b4433976ULL, 0x171a69d9b4433976ULL,
         0x14650fb0739d0383ULL},
        {"ros/depot.pgm", 2, 1, 0x171a69d9b4433976ULL, 0x171a69d9b4433976ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 0, 0, 0x46080ca6b6c89c98ULL, 0x258668de651f46f8ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 0, 1, 0x86202fbffc75dc83ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 1, 0, 0x2a244b238cc84e03ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 1, 1, 0x86202fbffc75dc83ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 2, 0, 0x86202fbffc75dc83ULL, 0x86202fbffc75dc83ULL,
         0x14650fb0739d0383ULL},
        {"ros/tb3_sandbox.pgm", 2, 1, 0x86202fbffc75dc83ULL, 0x86202fbffc75dc83ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 0, 0, 0xf287cdab73034bb6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 0, 1, 0xc250edd8ddde3ba6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 1, 0, 0xf287cdab73034bb6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 1, 1, 0xc250edd8ddde3ba6ULL, 0x14650fb0739d0383ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 2, 0, 0xc250edd8ddde3ba6ULL, 0xc250edd8ddde3ba6ULL,
         0x14650fb0739d0383ULL},
        {"synthetic/office.png", 2, 1, 0xc250edd8ddde3ba6ULL, 0xc250edd8ddde3ba6ULL,
         0x14650fb0739d0383ULL},
    };
    for (const ExpectedImage& e : images) {
        OccupancyThresholds t;
        t.mode = static_cast<OccupancyMode>(e.mode);
        t.negate = e.negate != 0;
        const std::string bytes = test::read_bytes(test::map_path(e.image));
        const std::string name(e.image);
        const OccupancyImage m = name.ends_with(".png")
                                     ? decode_png_occupancy(bytes, name, t, kHardMaxCells)
                                     : parse_pgm_occupancy(bytes, name, t, kHardMaxCells);
        EXPECT_EQ(digest(m.grid.data()), e.grid) << name << " " << describe(t);
        EXPECT_EQ(digest(m.unknown), e.unknown) << name << " " << describe(t);
        EXPECT_EQ(digest(m.scaled), e.scaled) << name << " " << describe(t);
    }
    // NavFn's Willow Garage costmap, read as costs.
    const std::string navfn = test::read_bytes(test::map_path("synthetic/office_navfn_costs.png"));
    EXPECT_EQ(
        digest(decode_cost_image(navfn, "office_navfn_costs.png", kHardMaxCells).costs.data()),
        0x60acfab54bfdbbdbULL);
}

}  // namespace
}  // namespace saco
