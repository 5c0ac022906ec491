#!/usr/bin/python3
"""Writes the fair-map bench presets, bench/experiments/fair_*.json, from
data/maps/fair/manifest.json (scripts/make_fair_maps.py, docs/fair-maps.md).

    scripts/make_fair_presets.py [--check]

--check: write nothing, exit 1 when a preset differs from what this script makes.

One preset per random map size (a bench request has one planner list, and the paper's M and T
depend on the size): fair_random_{20x20,30x30,40x40}.json on the evaluation instances,
fair_random_heldback_{...}.json on the held-back ones (the same classes, to check that the
verdicts replicate), fair_dam.json and fair_dam_heldback.json on the dam sites (the 40x40
parameters). The paper-literal rows take Table 2's parameters exactly as the paper presets set
them (bench/experiments/paper_table{4,6,8}_*.json). Run seeds 2001-2010: no tuning round used
them (bench/tuning/tuning_set.json: 1-20; evaluation_set.json: 1001-1010).
"""

import argparse
import json
import os
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
EXPERIMENTS = os.path.join(ROOT, "bench", "experiments")
MANIFEST = os.path.join(ROOT, "data", "maps", "fair", "manifest.json")
SEEDS = {"base": 2001, "count": 10}
# The paper preset whose parameter blocks each size takes.
PAPER_PRESET = {20: "paper_table4_20x20.json", 30: "paper_table6_30x30.json",
                40: "paper_table8_40x40.json"}
PAPER_ROWS = (("aco", "ACO", "ACO (paper)"), ("iaco", "IACO", "IACO (paper)"),
              ("saco-paper", "SACO", "SACO (paper)"), ("saco", "saco", "saco (engineered)"))
ASTAR_ROWS = (("astar-manhattan", "A* Manhattan"), ("astar-euclidean", "A* Euclidean"),
              ("astar-chebyshev", "A* Chebyshev"), ("astar", "A* (optimal)"))


def planners(size):
    """The planner rows with the paper preset's parameter blocks for a map of `size`."""
    with open(os.path.join(EXPERIMENTS, PAPER_PRESET[size]), encoding="utf-8") as f:
        paper = {p["label"]: p for p in json.load(f)["planners"]}
    rows = []
    for planner, paper_label, label in PAPER_ROWS:
        p = paper[paper_label]
        assert p["planner"] == planner, (paper_label, p["planner"])
        rows.append({"planner": planner, "label": label, "params": dict(p["params"])})
    rows += [{"planner": planner, "label": label} for planner, label in ASTAR_ROWS]
    return rows


def map_class(inst):
    """The class an instance belongs to, e.g. 'random 30x30 20%' or 'dam 60x40': the
    string a per-map "group" key will carry."""
    return inst["class"]


def map_entry(inst):
    """A bench map entry; its label encodes the class ('random 30x30 20% #03', 'dam 60x40 #2')."""
    label = (f"{map_class(inst)} #{inst['instance']:02d}" if inst["kind"] == "random"
             else f"{map_class(inst)} #{inst['instance']}")
    entry = {"file": "../../data/maps/fair/" + inst["file"], "label": label}
    if inst["kind"] == "random":
        entry["problems"] = ["corners"]
    else:
        entry["problems"] = [{"id": "entrance-gate", "start": inst["start"], "goal": inst["goal"]}]
    # The class for the per-map grouping (the request parser does not take the key yet):
    # entry["group"] = map_class(inst)
    return entry


def preset(name, description, size, instances):
    return {
        "schema_version": 1,
        "name": name,
        "description": description,
        "planners": planners(size),
        "maps": [map_entry(i) for i in instances],
        "seeds": dict(SEEDS),
        "smoothing": "prune",
        "reference": "SACO (paper)",
        "outputs": {"max_path_pictures": 2},
    }


ROWS_NOTE = (
    " Rows: 'ACO (paper)', 'IACO (paper)' and 'SACO (paper)' are the paper's algorithms as "
    "printed (aco, iaco, saco-paper) with Table 2's parameters as bench/experiments/{paper} sets "
    "them; 'saco (engineered)' is saco's engineered default (not the paper's algorithm) given "
    "the same M and T; A* with the Manhattan, Euclidean and Chebyshev heuristics are Fig. 12's "
    "baselines and 'A* (optimal)' (octile) gives the optimum. Run seeds 2001-2010, which no "
    "tuning used.")


def presets():
    with open(MANIFEST, encoding="utf-8") as f:
        instances = json.load(f)["instances"]
    out = {}
    for size in (20, 30, 40):
        for which, file_part, words in (
                ("evaluation", "", "the evaluation instances (the fresh held-out set: no tuning "
                 "round and no choice of saco's looked at them)"),
                ("held-back", "_heldback", "the held-back instances (the same classes as the "
                 "evaluation; never used for tuning or for choosing anything, run to check that "
                 "the evaluation's verdicts replicate)")):
            chosen = [i for i in instances if i["kind"] == "random" and i["width"] == size
                      and i["set"] == which]
            name = f"fair_random{file_part}_{size}x{size}"
            out[name + ".json"] = preset(
                name.replace("_", "-"),
                f"Fair random-obstacle maps {size}x{size} (data/maps/fair/, docs/fair-maps.md): "
                f"{words}, each density class, from the top-left to the bottom-right cell."
                + ROWS_NOTE.format(paper=PAPER_PRESET[size]),
                size, chosen)
    for which, file_part, words in (
            ("evaluation", "", "the evaluation instances (the fresh held-out set)"),
            ("held-back", "_heldback", "the held-back instances (never used for tuning or for "
             "choosing anything)")):
        chosen = [i for i in instances if i["kind"] == "dam" and i["set"] == which]
        name = f"fair_dam{file_part}"
        out[name + ".json"] = preset(
            name.replace("_", "-"),
            f"Fair dam-site scenes (data/maps/fair/, docs/fair-maps.md) at each scale: {words}, "
            "from the basin's entrance to an inspection point in front of a gate (the manifest's "
            "start and goal), after each scene's margin. The paper's 40x40 parameters."
            + ROWS_NOTE.format(paper=PAPER_PRESET[40]),
            40, chosen)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true")
    a = ap.parse_args()
    stale = []
    for name, doc in presets().items():
        path = os.path.join(EXPERIMENTS, name)
        text = json.dumps(doc, indent=2) + "\n"
        if a.check:
            try:
                with open(path, encoding="utf-8") as f:
                    if f.read() != text:
                        stale.append(name)
            except FileNotFoundError:
                stale.append(name)
            continue
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        print(f"wrote bench/experiments/{name}: {len(doc['maps'])} maps")
    if stale:
        print("stale (run scripts/make_fair_presets.py): " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
