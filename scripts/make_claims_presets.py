#!/usr/bin/python3
"""Writes the bench presets that put the paper's claims to the test (docs/results.md, "The
paper's claims"): the same planners and the same claims on the reconstructed paper maps
(bench/experiments/paper_claims.json) and, when data/maps/fair/manifest.json lists them, on the
fair maps (fair_maps.json: the evaluation instances; fair_maps_heldback.json: the held-back
ones, which only check that the verdicts replicate).

    scripts/make_claims_presets.py          # rewrites the presets
    scripts/make_claims_presets.py --check  # writes nothing; exit 1 when a preset is stale

A bench request has one planner list; the paper's M and T depend on the map's size, so each map
entry carries them as its "params" (Table 2's setting of the nearest paper size; the dam sites
take the 40x40 one). The paper-literal rows take Table 2's other parameters as the paper presets
(bench/experiments/paper_table{4,6,8}_*.json) set them. Fair maps: run seeds 2001-2010, which
no tuning used (bench/tuning/tuning_set.json: 1-20; evaluation_set.json: 1001-1010).

Only the Python standard library (Debian's /usr/bin/python3)."""

import argparse
import json
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
OUT = os.path.join(ROOT, "bench", "experiments")

# Table 2 of the paper: alpha 2, beta 7, Q 1, rho 0.5; M and T by map size (20x20: 40, 60;
# 30x30: 100, 150; 40x40: 100, 400). IACO's weights as in the paper presets; SACO's epsilon and
# gamma as Table 1's best row. Stagnation off: every run does all T iterations, as the paper's
# figures count them (docs/planners/saco-paper.md, "stop").
TABLE2 = {"stagnation": 0, "alpha": 2, "beta": 7, "q": 1, "rho": 0.5}
PLANNERS = [
    {"planner": "aco", "label": "ACO (paper)", "params": dict(TABLE2)},
    {"planner": "iaco", "label": "IACO (paper)", "params": dict(TABLE2, omega1=1, omega2=0)},
    {"planner": "saco-paper", "label": "SACO (paper)", "params": dict(TABLE2, epsilon=2, gamma=3)},
    {"planner": "saco", "label": "saco (engineered)"},
    {"planner": "astar-manhattan", "label": "A* Manhattan"},
    {"planner": "astar-euclidean", "label": "A* Euclidean"},
    {"planner": "astar-chebyshev", "label": "A* Chebyshev"},
    {"planner": "astar", "label": "A* (optimal)"},
]


def table2_budget(cells):
    """Table 2's M and T for a map of `cells` cells: the setting of the nearest paper size."""
    if cells <= 25 * 25:
        return {"ants": 40, "iterations": 60}
    if cells <= 35 * 35:
        return {"ants": 100, "iterations": 150}
    return {"ants": 100, "iterations": 400}


# The paper's claims (Sections 5.1-5.4 and the conclusion), one per planner and baseline.
# metric: lower is better; "more stable over iterations" is read as converging in fewer
# iterations (the iteration at which a run's best path was found; Figs. 7, 9, 11).
PAPER_CLAIMS = [
    ("smoother (fewer turns)", "ACO (paper)", "inflection_points"),
    ("smoother (fewer turns)", "IACO (paper)", "inflection_points"),
    ("shorter", "ACO (paper)", "length"),
    ("shorter", "IACO (paper)", "length"),
    ("more stable over iterations", "ACO (paper)", "convergence_iteration"),
    ("more stable over iterations", "IACO (paper)", "convergence_iteration"),
    ("faster", "ACO (paper)", "runtime_ms"),
    ("faster", "IACO (paper)", "runtime_ms"),
    ("fewer turns than A*", "A* Manhattan", "inflection_points"),
    ("fewer turns than A*", "A* Euclidean", "inflection_points"),
    ("fewer turns than A*", "A* Chebyshev", "inflection_points"),
    ("shorter than A* Manhattan", "A* Manhattan", "length"),
]


def claims():
    out = []
    for planner in ("SACO (paper)", "saco (engineered)"):
        for text, baseline, metric in PAPER_CLAIMS:
            out.append({"claim": text, "planner": planner, "baseline": baseline,
                        "metric": metric})
        if planner == "SACO (paper)":
            out.append({"claim": "IACO better than ACO (shorter)", "planner": "IACO (paper)",
                        "baseline": "ACO (paper)", "metric": "length"})
    return out


def preset(name, description, maps, seeds):
    return {
        "schema_version": 1,
        "name": name,
        "description": description,
        "planners": PLANNERS,
        "maps": maps,
        "seeds": seeds,
        "smoothing": "prune",
        "reference": "SACO (paper)",
        "claims": claims(),
        "outputs": {"max_path_pictures": 1},
    }


MANIFEST = os.path.join(ROOT, "data", "maps", "fair", "manifest.json")
FAIR_SEEDS = {"base": 2001, "count": 10}


def fair_maps(which):
    """The map entries of the fair family's `which` set ("evaluation" or "held-back")."""
    with open(MANIFEST, encoding="utf-8") as f:
        instances = json.load(f)["instances"]
    maps = []
    for inst in instances:
        if inst["set"] != which:
            continue
        entry = {"file": "../../data/maps/fair/" + inst["file"],
                 "label": "%s #%02d" % (inst["class"], inst["instance"]),
                 "group": inst["class"]}
        if inst["kind"] == "random":
            entry["params"] = table2_budget(inst["width"] * inst["height"])
            entry["problems"] = ["corners"]
        else:
            entry["params"] = table2_budget(40 * 40)
            entry["problems"] = [{"id": "entrance-gate", "start": inst["start"],
                                  "goal": inst["goal"]}]
        maps.append(entry)
    return maps


def presets():
    out = {"paper_claims": preset(
        "paper-claims-reconstructed",
        "The paper's claims on the reconstructions of its 20x20, 30x30 and 40x40 maps "
        "(data/maps/paper: made so that the published paths are feasible, the other cells mostly "
        "blocked): the paper-literal ACO (paper), IACO (paper) and SACO (paper) with Table 2's "
        "parameters (M and T by map size, through each map's params), saco's engineered default "
        "(saco (engineered), not the paper's algorithm, given the same M and T) and A* with the "
        "paper's three heuristics and the octile one (the optimum). 20 seeds. Written by "
        "scripts/make_claims_presets.py.",
        paper_maps(), {"base": 1, "count": 20})}
    if os.path.exists(MANIFEST):
        for name, which, words in (
                ("fair_maps", "evaluation", "the evaluation instances: the fresh held-out set, "
                 "that no tuning round and no choice of saco's looked at"),
                ("fair_maps_heldback", "held-back", "the held-back instances: the same classes, "
                 "never used for tuning or for choosing anything, run to check that the "
                 "evaluation's verdicts replicate")):
            out[name] = preset(
                name.replace("_", "-"),
                "The paper's claims on the fair maps (data/maps/fair, docs/fair-maps.md), " +
                words + ": random-obstacle grids at the paper's sizes and densities from the "
                "top-left to the bottom-right cell, and dam-site scenes from the basin's entrance "
                "to an inspection point in front of a gate. Each map's class is its group. Rows: "
                "the paper-literal ACO (paper), IACO (paper), SACO (paper) with Table 2's "
                "parameters (M and T by map size), saco (engineered) (saco's default, not the "
                "paper's algorithm, given the same M and T), A* with Fig. 12's three heuristics "
                "and A* (optimal), octile. Run seeds 2001-2010, which no tuning used. Written by "
                "scripts/make_claims_presets.py.",
                fair_maps(which), dict(FAIR_SEEDS))
    return out


def paper_maps():
    maps = []
    for size in (20, 30, 40):
        maps.append({"file": "../../data/maps/paper/paper%d_recon.txt" % size,
                     "label": "paper%d" % size, "group": "reconstructed %dx%d" % (size, size),
                     "params": table2_budget(size * size),
                     "problems": [{"id": "1-%d" % (size * size), "start_index": 1,
                                   "goal_index": size * size}]})
    return maps


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true")
    check = ap.parse_args().check
    stale = []
    for name, doc in presets().items():
        path = os.path.join(OUT, name + ".json")
        text = json.dumps(doc, indent=2) + "\n"
        if check:
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        stale.append(name)
            except FileNotFoundError:
                stale.append(name)
            continue
        with open(path + ".tmp", "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(path + ".tmp", path)
        print("wrote bench/experiments/%s.json: %d maps" % (name, len(doc["maps"])))
    if stale:
        print("stale (run scripts/make_claims_presets.py): " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
