#!/usr/bin/env python3
"""Writes the image fixtures of tests/data/ros and the broken images of tests/data/maps_bad.

Standard library only (a minimal PNG encoder). Run from anywhere; the outputs are committed, so
this only needs re-running when the fixtures change.
"""
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
BAD = os.path.join(HERE, "..", "maps_bad")

# The 4x2 test pattern (gray levels). With ROS's trinary defaults (occupied 0.65, free 0.196):
#   0 -> occupied, 254 -> free, 205 -> unknown (p = 0.19608, just above free), 100 -> unknown
#   255 -> free, 50 -> occupied, 180 -> unknown, 230 -> free
PATTERN = [[0, 254, 205, 100], [255, 50, 180, 230]]
# Raw mode: pixel = occupancy percent; above 100 unknown.
RAW = [[0, 100, 50, 255], [10, 70, 19, 20]]


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(width, height, color_type, bit_depth, rows, plte=None, trns=None, interlace=0):
    """rows: list of bytes objects, each one unfiltered scanline (or, interlaced, the list of
    reduced images' scanlines in pass order)."""
    out = b"\x89PNG\r\n\x1a\n"
    out += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0,
                                      interlace))
    if plte is not None:
        out += chunk(b"PLTE", bytes(c for rgb in plte for c in rgb))
    if trns is not None:
        out += chunk(b"tRNS", trns)
    raw = b"".join(b"\x00" + r for r in rows)
    out += chunk(b"IDAT", zlib.compress(raw, 9))
    out += chunk(b"IEND", b"")
    return out


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


def gray8_rows(pattern):
    return [bytes(r) for r in pattern]


def main():
    w, h = 4, 2
    # PGM: P2 ascii (with a comment and CRLF), P5 8-bit, P5 16-bit.
    p2 = "P2\r\n# ROS trinary test pattern\r\n4 2\r\n255\r\n"
    p2 += "\r\n".join(" ".join(str(v) for v in r) for r in PATTERN) + "\r\n"
    write(os.path.join(HERE, "pattern_p2.pgm"), p2.encode())
    write(os.path.join(HERE, "pattern_p5.pgm"),
          b"P5\n# binary\n4 2\n255\n" + bytes(v for r in PATTERN for v in r))
    write(os.path.join(HERE, "pattern_p5_16bit.pgm"),
          b"P5 4 2 65535\n" + b"".join(struct.pack(">H", v * 257) for r in PATTERN for v in r))
    raw = "P2\n4 2\n255\n" + "\n".join(" ".join(str(v) for v in r) for r in RAW) + "\n"
    write(os.path.join(HERE, "raw.pgm"), raw.encode())

    # PNG variants of the same pattern.
    write(os.path.join(HERE, "pattern_gray8.png"), png(w, h, 0, 8, gray8_rows(PATTERN)))
    write(os.path.join(HERE, "pattern_gray16.png"),
          png(w, h, 0, 16, [b"".join(struct.pack(">H", v * 257) for v in r) for r in PATTERN]))
    # RGB whose channel mean is the pattern value.
    def rgb(v):
        d = min(v, 255 - v, 10)
        return bytes((v - d, v, v + d))
    write(os.path.join(HERE, "pattern_rgb8.png"),
          png(w, h, 2, 8, [b"".join(rgb(v) for v in r) for r in PATTERN]))
    # RGBA: pixel (1, 0) is fully transparent (trinary averages alpha in, scale makes it unknown).
    rows = []
    for y, r in enumerate(PATTERN):
        rows.append(b"".join(rgb(v) + bytes((0 if (x, y) == (1, 0) else 255,))
                             for x, v in enumerate(r)))
    write(os.path.join(HERE, "pattern_rgba8.png"), png(w, h, 6, 8, rows))
    write(os.path.join(HERE, "pattern_gray_alpha8.png"),
          png(w, h, 4, 8, [b"".join(bytes((v, 255)) for v in r) for r in PATTERN]))
    # Palette, 4 bits per index.
    levels = sorted({v for r in PATTERN for v in r})
    plte = [(v, v, v) for v in levels]
    rows = []
    for r in PATTERN:
        idx = [levels.index(v) for v in r]
        rows.append(bytes((idx[0] << 4 | idx[1], idx[2] << 4 | idx[3])))
    write(os.path.join(HERE, "pattern_palette4.png"), png(w, h, 3, 4, rows, plte=plte))

    # Interlaced (Adam7) 8-bit gray, 9x7, checkerboard-ish: blocked where (x * y) % 3 == 1.
    W, H = 9, 7
    img = [[0 if (x * y) % 3 == 1 else 255 for x in range(W)] for y in range(H)]
    passes = [(0, 0, 8, 8), (4, 0, 8, 8), (0, 4, 4, 8), (2, 0, 4, 4), (0, 2, 2, 4), (1, 0, 2, 2),
              (0, 1, 1, 2)]
    rows = []
    for x0, y0, dx, dy in passes:
        xs = list(range(x0, W, dx))
        if not xs:
            continue
        for y in range(y0, H, dy):
            rows.append(bytes(img[y][x] for x in xs))
    write(os.path.join(HERE, "interlaced_9x7.png"), png(W, H, 0, 8, rows, interlace=1))
    write(os.path.join(HERE, "interlaced_9x7_plain.pgm"),
          b"P5 9 7 255\n" + bytes(v for r in img for v in r))

    # Broken images.
    good = png(w, h, 0, 8, gray8_rows(PATTERN))
    idat = good.index(b"IDAT")
    idat_len = struct.unpack(">I", good[idat - 4 : idat])[0]
    corrupt = bytearray(good)
    corrupt[idat + 4 + idat_len] ^= 0xFF  # the IDAT chunk's CRC
    write(os.path.join(BAD, "png_crc_error.png"), bytes(corrupt))
    # Valid CRC, broken deflate stream.
    body = bytearray(good[idat : idat + 4 + idat_len])
    body[6] ^= 0xFF
    bad_zlib = good[: idat - 4] + struct.pack(">I", idat_len) + bytes(body)
    bad_zlib += struct.pack(">I", zlib.crc32(bytes(body)) & 0xFFFFFFFF) + good[idat + 8 + idat_len :]
    write(os.path.join(BAD, "png_bad_deflate.png"), bad_zlib)
    write(os.path.join(BAD, "png_truncated.png"), good[: idat + 8])
    huge = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 100000, 100000, 8, 0, 0,
                                                               0, 0))
    huge += chunk(b"IDAT", zlib.compress(b"\x00" * 16)) + chunk(b"IEND", b"")
    write(os.path.join(BAD, "png_huge_size.png"), huge)
    write(os.path.join(BAD, "pgm_truncated.pgm"), b"P5\n4 4\n255\n" + bytes(5))
    write(os.path.join(BAD, "pgm_huge_size.pgm"), b"P5\n100000 100000\n255\n" + bytes(16))


if __name__ == "__main__":
    main()
