#!/usr/bin/python3
"""Writes a synthetic office floor plan as a ROS map_server pair (PNG + YAML).

Rooms of random sizes between corridors, walls two cells thick, doors of 4-10 cells, desks and
shelves inside the rooms: the open rooms and long corridors of a real site map, at any size, for
saco's real-map suite and benchmarks. Standard library only; the same arguments write the same
bytes on every machine (Python's Mersenne Twister with a fixed seed).

    scripts/make_office_map.py OUT_STEM [--width 1132] [--height 1217] [--seed 1]
"""

import argparse
import random
import struct
import zlib


def office(width, height, seed):
    rnd = random.Random(seed)
    free = [bytearray(b"\x01" * width) for _ in range(height)]

    def block(x0, y0, x1, y1):
        for y in range(max(0, y0), min(height, y1)):
            row = free[y]
            for x in range(max(0, x0), min(width, x1)):
                row[x] = 0

    def clear(x0, y0, x1, y1):
        for y in range(max(0, y0), min(height, y1)):
            row = free[y]
            for x in range(max(0, x0), min(width, x1)):
                row[x] = 1

    # Outer wall.
    block(0, 0, width, 2)
    block(0, height - 2, width, height)
    block(0, 0, 2, height)
    block(width - 2, 0, width, height)
    # Blocks of rooms between corridors 12-20 cells wide.
    ys = [2]
    while ys[-1] < height - 120:
        ys.append(ys[-1] + rnd.randint(140, 260))
    ys.append(height - 2)
    for bi in range(len(ys) - 1):
        top, bottom = ys[bi], ys[bi + 1]
        corridor = rnd.randint(12, 20)
        rooms_bottom = bottom - corridor
        if rooms_bottom - top < 40:
            continue
        x = 2
        while x < width - 40:
            w = rnd.randint(60, 180)
            x1 = min(width - 2, x + w)
            # Room walls (two cells) and its door(s) onto the corridor below.
            block(x, top, x1, top + 2)
            block(x, rooms_bottom - 2, x1, rooms_bottom)
            block(x, top, x + 2, rooms_bottom)
            block(x1 - 2, top, x1, rooms_bottom)
            for _ in range(rnd.randint(1, 2)):
                dw = rnd.randint(4, 10)
                dx = rnd.randint(x + 4, max(x + 5, x1 - dw - 4))
                clear(dx, rooms_bottom - 2, dx + dw, rooms_bottom)
            # A door to the neighbouring room now and then.
            if rnd.random() < 0.5 and x1 < width - 40:
                dh = rnd.randint(4, 10)
                dy = rnd.randint(top + 6, max(top + 7, rooms_bottom - dh - 6))
                clear(x1 - 2, dy, x1, dy + dh)
            # Furniture: desks and shelves, leaving a margin along the walls.
            for _ in range(rnd.randint(2, 8)):
                fw, fh = rnd.randint(4, 24), rnd.randint(3, 14)
                fx = rnd.randint(x + 8, max(x + 9, x1 - fw - 8))
                fy = rnd.randint(top + 8, max(top + 9, rooms_bottom - fh - 8))
                block(fx, fy, fx + fw, fy + fh)
            x = x1
        # Cross-corridors through the block of rooms, so the floor is one connected space.
        for _ in range(rnd.randint(1, 3)):
            cx = rnd.randint(40, width - 60)
            clear(cx, top, cx + rnd.randint(10, 16), rooms_bottom)
    return free


def write_png(path, rows):
    height, width = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(254 if v else 0 for v in row) for row in rows)

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_stem")
    ap.add_argument("--width", type=int, default=1132)
    ap.add_argument("--height", type=int, default=1217)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rows = office(a.width, a.height, a.seed)
    stem = a.out_stem
    name = stem.rsplit("/", 1)[-1]
    write_png(stem + ".png", rows)
    with open(stem + ".yaml", "w") as f:
        f.write(
            "# Synthetic office floor plan: scripts/make_office_map.py %s --width %d --height %d "
            "--seed %d\nimage: %s.png\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n"
            % (name, a.width, a.height, a.seed, name)
        )


if __name__ == "__main__":
    main()
