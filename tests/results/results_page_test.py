#!/usr/bin/python3
"""scripts/results_page.py on small benches: the page opens with the claims table, each row's
verdicts are the summaries' (fair maps and reconstructed maps), the replication count is the
held-back summary's, and the reconstructed maps' density is counted from the map files.

    results_page_test.py SACO_BINARY SOURCE_DIR"""

import json
import os
import subprocess
import sys
import tempfile

SACO, SRC = sys.argv[1], os.path.abspath(sys.argv[2])
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def request(name, seeds, maps):
    table2 = {"stagnation": 0, "alpha": 2, "beta": 7, "q": 1, "rho": 0.5}
    return {
        "schema_version": 1, "name": name,
        "planners": [
            {"planner": "aco", "label": "ACO (paper)", "params": dict(table2)},
            {"planner": "saco-paper", "label": "SACO (paper)",
             "params": dict(table2, epsilon=2, gamma=3)},
            {"planner": "saco", "label": "saco (engineered)"},
            {"planner": "astar-manhattan", "label": "A* Manhattan"},
            {"planner": "astar", "label": "A* (optimal)"}],
        "maps": maps, "seeds": seeds, "reference": "SACO (paper)",
        "claims": [
            {"claim": "shorter", "planner": "SACO (paper)", "baseline": "ACO (paper)",
             "metric": "length"},
            {"claim": "faster", "planner": "SACO (paper)", "baseline": "ACO (paper)",
             "metric": "runtime_ms"},
            {"claim": "fewer turns than A*", "planner": "SACO (paper)",
             "baseline": "A* Manhattan", "metric": "inflection_points"},
            {"claim": "shorter", "planner": "saco (engineered)", "baseline": "ACO (paper)",
             "metric": "length"}],
        "outputs": {"pictures": False, "ompl": False},
    }


def a_map(path, label, group):
    return {"file": os.path.join(SRC, "data", "maps", path), "label": label, "group": group,
            "params": {"ants": 8, "iterations": 8}}


with tempfile.TemporaryDirectory() as out:
    presets = {
        "paper_claims": request("recon", {"base": 1, "count": 4},
                                [a_map("paper/paper20_recon.txt", "paper20", "reconstructed")]),
        "fair_maps": request("fair", {"base": 1, "count": 4}, [
            a_map("classic/classic10.txt", "c10", "random 10x10"),
            a_map("classic/classic20.txt", "c20", "random 20x20")]),
        "fair_maps_heldback": request("held", {"base": 11, "count": 4}, [
            a_map("classic/classic10.txt", "c10", "random 10x10"),
            a_map("classic/classic20.txt", "c20", "random 20x20")]),
    }
    for name, doc in presets.items():
        path = os.path.join(out, name + ".json")
        with open(path, "w") as f:
            json.dump(doc, f)
        subprocess.run([SACO, "bench", path, "--out", os.path.join(out, name), "--quiet"],
                       check=True)
    page = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "results_page.py"),
                           out, "paper_claims", "fair_maps", "fair_maps_heldback"], cwd=SRC,
                          check=True, capture_output=True, text=True).stdout
    summaries = {n: json.load(open(os.path.join(out, n, "summary.json"))) for n in presets}

lines = page.splitlines()
claims_at = page.find("## The paper's claims")
check(0 < claims_at < page.find("## About the runs"), "the page opens with the claims")
check(claims_at < page.find("| claim | planner | baseline | effect on fair maps [95% CI] | Holm p "
                            "| A12 | verdict (fair maps) | verdict (reconstructed maps) |"),
      "the claims table has the issue's columns")
recon = {(c["claim"], c["planner"], c["baseline"]): c for c in summaries["paper_claims"]["claims"]}
rows = 0
for c in summaries["fair_maps"]["claims"]:
    prefix = "| %s | %s | %s | " % (c["claim"], c["planner"], c["baseline"])
    row = [l for l in lines if l.startswith(prefix) and "**" in l]
    check(len(row) == 1, "one row for %s" % prefix)
    if len(row) != 1:
        continue
    cells = [x.strip() for x in row[0].strip("|").split("|")]
    rows += 1
    check(cells[6] == "**%s**" % c["verdict"], "fair verdict of %s: %s" % (prefix, cells[6]))
    r = recon[(c["claim"], c["planner"], c["baseline"])]
    check(cells[7] == r["verdict"], "reconstructed verdict of %s: %s" % (prefix, cells[7]))
check(rows == len(summaries["fair_maps"]["claims"]), "every claim has its row")
held = {(c["claim"], c["planner"], c["baseline"]): c["verdict"]
        for c in summaries["fair_maps_heldback"]["claims"]}
same = sum(held[(c["claim"], c["planner"], c["baseline"])] == c["verdict"]
           for c in summaries["fair_maps"]["claims"])
check("%d of %d verdicts are the same there" % (same, rows) in page, "the replication count")
grid = [l.split() for l in open(os.path.join(SRC, "data/maps/paper/paper20_recon.txt"))
        if l.strip() and not l.startswith("#")]
blocked = sum(v != "0" for row in grid for v in row)
check("20x20: %d of 400 cells blocked" % blocked in page, "the density of paper20")
check("| SACO |" not in page and "| saco |" not in page, "no label differs from another by case")

for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
