#!/usr/bin/env python3
"""Many A* queries on one saco.Map: total wall time against the sum of the planner runtimes
(docs/python.md). Usage: query_throughput.py MAP [QUERIES]."""
import random
import sys
import time

import numpy as np
import saco

t0 = time.perf_counter()
m = saco.load_map(sys.argv[1])
t_load = time.perf_counter() - t0
print(m, f"load {t_load:.3f} s")
free = np.argwhere(m.grid == 0)
rng = random.Random(1)
diag = (m.width ** 2 + m.height ** 2) ** 0.5
pairs = []
while len(pairs) < int(sys.argv[2]) if len(sys.argv) > 2 else 1000:
    (sy, sx), (gy, gx) = free[rng.randrange(len(free))], free[rng.randrange(len(free))]
    if ((sx - gx) ** 2 + (sy - gy) ** 2) ** 0.5 >= 0.5 * diag:
        pairs.append(((int(sx), int(sy)), (int(gx), int(gy))))
m.plan(*pairs[0], planner="astar")  # first query: the planner object is made
total_rt = 0.0
solved = 0
t0 = time.perf_counter()
for s, g in pairs:
    r = m.plan(s, g, planner="astar")
    total_rt += r.stats["runtime_ms"]
    solved += r.solved
wall = time.perf_counter() - t0
print(f"{len(pairs)} queries ({solved} solved): wall {wall:.3f} s, sum of runtime_ms "
      f"{total_rt / 1e3:.3f} s, ratio {wall / (total_rt / 1e3):.3f}")
