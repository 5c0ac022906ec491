#!/usr/bin/python3
"""Times one-shot `saco plan` processes on large maps and prints where the time goes.

For each map and problem: the whole process's wall time (best and median of --repeat runs,
from the parent's clock around fork and wait) beside the phases that the plan's JSON reports in
`stats` (load_ms, setup_ms, runtime_ms, smooth_ms, metrics_ms, write_ms: whichever this saco
writes) and what is left beyond the planner's own runtime_ms (setup_ms is part of it): the
process's start and exit, reading the map, the metrics and writing the output. The command run
is the user's: `saco plan MAP --planner P --start S --goal G --json F` (default smoothing).
Standard library only.

    scripts/phase_table.py [--saco build/release/saco] [--repeat 9] [--planner jps] [--maps KEY,..]
"""

import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "maps")

# key: (label, file, [(start, goal)], [more arguments]): far-apart corners of the free space.
MAPS = [
    ("depot", "Nav2 depot 604x307", "data/maps/ros/depot.yaml", [((30, 30), (570, 270))], []),
    ("office", "office 1132x1217", "data/maps/synthetic/office.yaml",
     [((10, 10), (1120, 1200))], []),
    ("warehouse", "Nav2 warehouse 1006x1674", os.path.join(SHARED, "ros", "warehouse.yaml"),
     [((60, 120), (940, 1560))], []),
]

PHASES = ["load_ms", "setup_ms", "runtime_ms", "smooth_ms", "metrics_ms", "write_ms"]


def run(cmd):
    start = time.perf_counter()
    proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    return time.perf_counter() - start, proc.returncode, proc.stderr.decode()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--saco", default=os.path.join(ROOT, "build", "release", "saco"))
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--planner", default="jps")
    ap.add_argument("--maps", default="")
    ap.add_argument("--extra", default="", help="more saco plan arguments, space separated")
    a = ap.parse_args()
    keys = set(a.maps.split(",")) if a.maps else None
    print(f"planner {a.planner}, {a.repeat} runs each; times in ms (phases: median)")
    print()
    print("| map | process best | process median | " + " | ".join(PHASES) +
          " | beyond runtime_ms (best) |")
    print("|---|---|---|" + "---|" * len(PHASES) + "---|")
    for key, label, rel, problems, more in MAPS:
        if keys and key not in keys:
            continue
        file = rel if os.path.isabs(rel) else os.path.join(ROOT, rel)
        if not os.path.exists(file):
            print(f"| {label} | (not here: {rel}) |" + " |" * (len(PHASES) + 2))
            continue
        for start, goal in problems:
            walls, phases = [], {p: [] for p in PHASES}
            with tempfile.TemporaryDirectory() as tmp:
                out = os.path.join(tmp, "plan.json")
                cmd = [a.saco, "plan", file, "--planner", a.planner, "--start",
                       "%d,%d" % start, "--goal", "%d,%d" % goal, "--json", out]
                cmd += [os.path.join(ROOT, m) if m.startswith("data/") else m for m in more]
                cmd += a.extra.split()
                for _ in range(a.repeat):
                    wall, code, err = run(cmd)
                    if code not in (0, 2):
                        raise SystemExit(f"{' '.join(cmd)}: exit {code}: {err.strip()}")
                    walls.append(wall * 1e3)
                    with open(out) as f:
                        stats = json.load(f)["stats"]
                    for p in PHASES:
                        if p in stats:
                            phases[p].append(stats[p])
            best = min(walls)
            best_i = walls.index(best)
            cells = [f"{statistics.median(phases[p]):.2f}" if phases[p] else "-" for p in PHASES]
            beyond = best - phases["runtime_ms"][best_i]
            print(f"| {label} | {best:.1f} | {statistics.median(walls):.1f} | " +
                  " | ".join(cells) + f" | {beyond:.1f} |")


if __name__ == "__main__":
    main()
