#!/usr/bin/python3
"""Generates saco's fair-map family, data/maps/fair/ (docs/fair-maps.md), with `saco generate`.

Writes every map of the family and data/maps/fair/manifest.json, which lists each instance's
class, number, set (tuning, evaluation or held-back), seed, the exact command that makes it, its
file and its start and goal. tests/unit/fair_maps_test.cpp checks that each file is what the
generator makes from its entry; scripts/make_claims_presets.py makes the bench presets from it.

    scripts/make_fair_maps.py [--saco build/release/saco]

The family is fixed here: changing it changes the bundled files (and the presets after them).
Sets: within each class, instances 1..TUNING are the tuning set (the only ones tuning may look
at), the next EVALUATION are the evaluation set, the rest are held back: never used for tuning
or for choosing anything, run only to check that the evaluation's verdicts replicate.
"""

import argparse
import json
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
OUT = os.path.join(ROOT, "data", "maps", "fair")

RANDOM_SIZES = (20, 30, 40)
RANDOM_DENSITIES = (0.1, 0.2, 0.3)
RANDOM_SETS = {"tuning": 4, "evaluation": 5, "held-back": 5}
# (width m, height m, cell m): about 600, 2400 and 9600 cells.
DAM_SCALES = ((30, 20, 1), (60, 40, 1), (90, 60, 0.75))
DAM_SETS = {"tuning": 2, "evaluation": 3, "held-back": 2}

WROTE = re.compile(r"start \((\d+),(\d+)\), goal \((\d+),(\d+)\)")


def set_of(k, sets):
    """The set of instance k (1-based) of a class."""
    for name, n in sets.items():
        if k <= n:
            return name
        k -= n
    raise ValueError("instance beyond the class")


def number(v):
    return f"{v:g}"


def run(saco, args):
    """Runs saco generate ARGS; its cells (start and goal) from the 'wrote' line."""
    done = subprocess.run([saco, "generate"] + args, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        sys.exit(f"saco generate {' '.join(args)}: {done.stderr.strip()}")
    m = WROTE.search(done.stdout)
    if not m:
        sys.exit(f"saco generate {' '.join(args)}: unexpected output {done.stdout!r}")
    x0, y0, x1, y1 = (int(g) for g in m.groups())
    attempt = int(re.search(r"attempt (\d+)", done.stdout).group(1))
    return [x0, y0], [x1, y1], attempt


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--saco", default=os.path.join(ROOT, "build", "release", "saco"))
    a = ap.parse_args()
    instances = []
    for size in RANDOM_SIZES:
        for density in RANDOM_DENSITIES:
            pct = round(density * 100)
            cls = f"random {size}x{size} {pct}%"
            for k in range(1, sum(RANDOM_SETS.values()) + 1):
                seed = size * 10000 + pct * 100 + k  # 201001: 20x20, 10%, instance 1
                rel = f"random/random-{size}-{pct:02d}-{k:02d}.txt"
                args = ["random", "--width", str(size), "--height", str(size), "--density",
                        number(density), "--seed", str(seed)]
                os.makedirs(os.path.dirname(os.path.join(OUT, rel)), exist_ok=True)
                start, goal, attempt = run(a.saco, args + ["--out", os.path.join(OUT, rel)])
                instances.append({
                    "class": cls, "kind": "random", "instance": k, "set": set_of(k, RANDOM_SETS),
                    "file": rel, "seed": seed, "width": size, "height": size, "density": density,
                    "command": "saco generate " + " ".join(args), "attempt": attempt,
                    "start": start, "goal": goal})
    for w, h, cell in DAM_SCALES:
        cls = f"dam {w}x{h}"
        for k in range(1, sum(DAM_SETS.values()) + 1):
            seed = w * 1000 + h * 10 + k  # 30201: 30x20 m, instance 1
            rel = f"dam/dam-{w}x{h}-{k:02d}.json"
            args = ["dam", "--scale", f"{w}x{h}", "--cell-size", number(cell), "--seed", str(seed)]
            os.makedirs(os.path.dirname(os.path.join(OUT, rel)), exist_ok=True)
            start, goal, attempt = run(a.saco, args + ["--out", os.path.join(OUT, rel)])
            instances.append({
                "class": cls, "kind": "dam", "instance": k, "set": set_of(k, DAM_SETS),
                "file": rel, "seed": seed, "scale": f"{w}x{h}", "cell_size": cell,
                "command": "saco generate " + " ".join(args), "attempt": attempt,
                "start": start, "goal": goal})
    manifest = {
        "schema_version": 1,
        "description": (
            "saco's fair-map family (docs/fair-maps.md): random-obstacle grids at the paper's "
            "sizes and dam-site scenes, none built around a published path, each made by the "
            "command given (scripts/make_fair_maps.py writes them all). 'set': tuning (the only "
            "instances tuning may look at), evaluation (the fresh held-out set of "
            "bench/experiments/fair_maps.json) or held-back (the same classes, never used for "
            "tuning or for choosing anything: fair_maps_heldback.json checks that the "
            "evaluation's verdicts replicate). "
            "'start' and 'goal' are grid cells [x, y] (random maps: the corners); 'attempt' is "
            "the draw that connected them."),
        "instances": instances,
    }
    with open(os.path.join(OUT, "manifest.json"), "w", encoding="utf-8") as f:
        json.dump(manifest, f, indent=1)
        f.write("\n")
    print(f"{len(instances)} instances in {os.path.relpath(OUT, ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
