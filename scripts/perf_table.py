#!/usr/bin/python3
"""Times saco's planners one query per process, as a user runs them, and prints a Markdown table.

For each map (smallest first) and each planner: whole-process wall time and peak memory (the
median of --repeat runs, from wait4's rusage), raw length against the optimum and inflection
points, on the map's far-apart problems (saco's own sampler, problem seed --problem-seed) or the
paper's corners. Single thread. Standard library only.

    scripts/perf_table.py [--saco build/release/saco] [--repeat 3] [--problems 2] [--maps KEY,..]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "maps")

# key: (label, file, problems): problems "corners", or "far" (seeded far-apart problems).
MAPS = [
    ("paper20", "paper 20x20", "data/maps/paper/paper20_recon.txt", "corners"),
    ("paper40", "paper 40x40", "data/maps/paper/paper40_recon.txt", "corners"),
    ("pmp", "pmp 51x31", "data/maps/peers/pmp51x31.map", "pmp"),
    ("tb3", "tb3_sandbox 384x384", "data/maps/ros/tb3_sandbox.yaml", "far"),
    ("berlin", "Berlin 512x512", "data/maps/movingai/Berlin_0_512.map", "far"),
    ("random512", "random512 512x512", "data/maps/movingai/random512-20-0.map", "far"),
    ("depot", "depot 604x307", "data/maps/ros/depot.yaml", "far"),
    ("office", "office 1132x1217", "data/maps/synthetic/office.yaml", "far"),
    ("warehouse", "warehouse 1006x1674", os.path.join(SHARED, "ros", "warehouse.yaml"), "far"),
]

ENGINE = ["--param", "goal=field", "--param", "goal_form=detour", "--param", "corridor=0.05",
          "--param", "backtrack=1", "--param", "prune=1", "--param", "stagnation=50",
          "--param", "iterations=400"]
PLANNERS = [
    ("astar", ["--planner", "astar"]),
    ("jps", ["--planner", "jps"]),
    ("turn-astar", ["--planner", "turn-astar"]),
    ("saco", ["--planner", "saco"]),
    ("aco", ["--planner", "aco"]),
    ("iaco", ["--planner", "iaco"]),
    ("aco+engine", ["--planner", "aco", "--param", "lambda=12"] + ENGINE),
    ("iaco+engine", ["--planner", "iaco", "--param", "omega2=12"] + ENGINE),
]


def run(cmd):
    """Runs cmd; returns (wall seconds, peak RSS MiB, exit code)."""
    import time

    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    proc.stderr.close()
    return wall, usage.ru_maxrss / 1024.0, os.waitstatus_to_exitcode(status)


def problems_of(saco, file, kind, count, seed):
    if kind == "corners":
        return [None]
    if kind == "pmp":
        return [((5, 5), (45, 25))]
    with tempfile.TemporaryDirectory() as tmp:
        req = {
            "schema_version": 1, "name": "probe", "planners": ["astar"],
            "maps": [{"file": file, "problems": [{"far_apart": count, "seed": seed}]}],
            "seeds": [1], "threads": 1, "smoothing": "none",
            "outputs": {"pictures": False, "ompl": False},
        }
        path = os.path.join(tmp, "r.json")
        with open(path, "w") as f:
            json.dump(req, f)
        subprocess.run([saco, "bench", path, "--out", os.path.join(tmp, "o"), "--no-pictures",
                        "--quiet"], check=True, stdout=subprocess.DEVNULL)
        out = []
        with open(os.path.join(tmp, "o", "runs.jsonl")) as f:
            for line in f:
                d = json.loads(line)
                if d.get("record") == "run":
                    out.append((tuple(d["problem"]["start"]), tuple(d["problem"]["goal"])))
        return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--saco", default=os.path.join(ROOT, "build", "release", "saco"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--problems", type=int, default=2)
    ap.add_argument("--problem-seed", type=int, default=2)
    ap.add_argument("--maps", default="")
    ap.add_argument("--planners", default="")
    a = ap.parse_args()
    keys = set(a.maps.split(",")) if a.maps else None
    names = set(a.planners.split(",")) if a.planners else None
    print("| map | cells | planner | solved | time (s) | peak memory (MiB) | length / optimum | "
          "inflection points |")
    print("|---|---|---|---|---|---|---|---|")
    for key, label, rel, kind in MAPS:
        if keys and key not in keys:
            continue
        file = rel if os.path.isabs(rel) else os.path.join(ROOT, rel)
        if not os.path.exists(file):
            print(f"| {label} | - | (not here: {rel}) | | | | | |")
            continue
        problems = problems_of(a.saco, file, kind, a.problems, a.problem_seed)
        cells = None
        rows = {}
        optimum = {}
        for name, args in PLANNERS:
            if names and name not in names and name != "astar":
                continue
            times, mems, ratios, turns, solved = [], [], [], [], 0
            for pi, prob in enumerate(problems):
                ends = [] if prob is None else ["--start", "%d,%d" % prob[0], "--goal",
                                                  "%d,%d" % prob[1]]
                with tempfile.TemporaryDirectory() as tmp:
                    out = os.path.join(tmp, "r.json")
                    cmd = [a.saco, "plan", file] + ends + args + ["--smooth", "none", "--json", out]
                    for _ in range(a.repeat):
                        wall, mem, code = run(cmd)
                        times.append(wall)
                        mems.append(mem)
                    if code not in (0, 2):
                        continue
                    with open(out) as f:
                        d = json.load(f)
                cells = d["map"]["width"] * d["map"]["height"]
                if d["status"] != "solved":
                    continue
                solved += 1
                m = d["metrics"]
                if name == "astar":
                    optimum[pi] = m["length"]
                ratios.append(m["length"] / optimum[pi])
                turns.append(m["inflection_points"])
            rows[name] = (
                f"{solved}/{len(problems)}",
                f"{statistics.median(times):.3f}",
                f"{statistics.median(mems):.0f}",
                f"{statistics.median(ratios):.3f}" if ratios else "-",
                f"{statistics.median(turns):.1f}" if turns else "-",
            )
        for name, _ in PLANNERS:
            if name in rows:
                print(f"| {label} | {cells} | {name} | " + " | ".join(rows[name]) + " |")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
