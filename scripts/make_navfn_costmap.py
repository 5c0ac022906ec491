#!/usr/bin/python3
"""A cost image in the style of NavFn's test costmap (its Willow Garage office, values 50 / 253 /
254): every free cell the neutral cost 50, the cells within the robot's radius of an obstacle
253 (the centre rule), the obstacles 254. Written from a saco map with saco's own inflation.

    PYTHONPATH=build/release/python /usr/bin/python3 scripts/make_navfn_costmap.py \
        data/maps/synthetic/office.yaml --robot-radius 0.22 --out data/maps/synthetic/office_navfn_costs.png
"""
import argparse
import struct
import zlib

import numpy as np

import saco


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map")
    ap.add_argument("--robot-radius", type=float, default=0.22)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    m = saco.load_map(a.map, robot_radius=a.robot_radius, inflation_rule="centre")
    grid, original = np.asarray(m.grid), np.asarray(m.original)
    costs = np.full(grid.shape, 50, dtype=np.uint8)
    costs[grid != 0] = 253
    costs[original != 0] = 254
    h, w = costs.shape
    with open(a.out, "xb") as f:
        if a.out.endswith(".png"):
            f.write(png_grey(costs))
        else:
            f.write(b"P5\n%d %d\n255\n" % (w, h))
            f.write(costs.tobytes())


def png_grey(values: np.ndarray) -> bytes:
    """An 8-bit greyscale PNG of `values` (row 0 on top), filter 0 on every row."""
    h, w = values.shape

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    rows = b"".join(b"\x00" + values[y].tobytes() for y in range(h))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(rows, 9)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    main()
