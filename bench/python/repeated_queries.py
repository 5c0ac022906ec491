"""Repeated queries on one Python Map: the wall time of N astar queries on a MovingAI map (the
problems of its scenario, spread over its buckets) against the planners' own runtime_ms. What
Python adds per query: the request's checks, smoothing, metrics, the Result.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python/repeated_queries.py \
        [MAP [QUERIES [SMOOTH]]]
"""

import sys
import time

import saco


def main():
    path = sys.argv[1] if len(sys.argv) > 1 else "data/maps/movingai/arena2.map"
    count = int(sys.argv[2]) if len(sys.argv) > 2 else 300
    smooth = sys.argv[3] if len(sys.argv) > 3 else "prune"
    m = saco.load_map(path)
    problems = []
    with open(path + ".scen") as scen:
        for line in scen.read().split("\n")[1:]:
            f = line.split("\t")
            if len(f) >= 9:
                problems.append(((int(f[4]), int(f[5])), (int(f[6]), int(f[7]))))
    step = max(1, len(problems) // count)
    problems = problems[::step][:count]
    for rep in range(3):
        start = time.perf_counter()
        own = 0.0
        for s, g in problems:
            r = m.plan(s, g, planner="astar", smooth=smooth)
            own += r.stats["runtime_ms"]
            assert r.status == "solved"
        wall = (time.perf_counter() - start) * 1e3
        print(f"{len(problems)} queries ({smooth}): wall {wall:.1f} ms, planners {own:.1f} ms, "
              f"wall / planners {wall / own:.3f}, 1.2 x planners + 30 ms = {1.2 * own + 30:.1f}")


if __name__ == "__main__":
    main()
