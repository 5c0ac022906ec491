#!/usr/bin/python3
"""Writes the bench presets that put the paper's claims to the test (docs/results.md, "The
paper's claims"): the same planners and the same claims on the reconstructed paper maps
(bench/experiments/paper_claims.json) and, when data/maps/fair/manifest.json lists them, on the
fair maps (fair_maps.json: the evaluation instances; fair_maps_heldback.json: the held-back
ones, which only check that the verdicts replicate).

    scripts/make_claims_presets.py        # rewrites the presets; run it after changing this file

Only the Python standard library (Debian's /usr/bin/python3)."""

import json
import os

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


def write(name, doc):
    path = os.path.join(OUT, name + ".json")
    with open(path + ".tmp", "w") as f:
        json.dump(doc, f, indent=2)
        f.write("\n")
    os.replace(path + ".tmp", path)
    print("wrote", os.path.relpath(path, ROOT))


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
    write("paper_claims", preset(
        "paper-claims-reconstructed",
        "The paper's claims on the reconstructions of its 20x20, 30x30 and 40x40 maps "
        "(data/maps/paper: made so that the published paths are feasible, 69-76% of each map "
        "blocked): the paper-literal ACO (paper), IACO (paper) and SACO (paper) with Table 2's "
        "parameters (M and T by map size, through each map's params), saco's engineered default "
        "(saco (engineered), not the paper's algorithm, given the same M and T) and A* with the "
        "paper's three heuristics and the octile one (the optimum). 20 seeds. Written by "
        "scripts/make_claims_presets.py.",
        paper_maps(), {"base": 1, "count": 20}))


if __name__ == "__main__":
    main()
