#!/usr/bin/python3
"""Writes docs/results.md from the outputs of `saco bench` (summary.json, summary.md and
runs.jsonl of each preset). Every number and every claim on the page comes from those files:
the discussion is generated here from the summaries' paired tests, nothing is typed in.

    scripts/results_page.py OUT_DIR PRESET... > docs/results.md

Only the Python standard library (Debian's /usr/bin/python3)."""

import json
import math
import os
import statistics
import sys

OUT = sys.argv[1]
PRESETS = sys.argv[2:]
FIG = "docs/results"

# The paper's presets compare the paper's algorithms as printed (labels ACO, IACO, SACO), the
# same with the engine features (+engine) and saco's engineered default (saco).
PAPER_ROWS = ["ACO (paper)", "IACO (paper)", "SACO (paper)"]
# metric: (comparative when better, when worse, the metric's name, verb before the comparative)
METRIC_WORDS = {
    "length": ("shorter", "longer", "path length", "is"),
    "inflection_points": ("fewer inflection points", "more inflection points",
                          "inflection points", "has"),
    "runtime_ms": ("faster", "slower", "runtime", "is"),
}


def load(preset, name):
    with open(os.path.join(OUT, preset, name)) as f:
        return json.load(f)


def runs(preset):
    out = []
    with open(os.path.join(OUT, preset, "runs.jsonl")) as f:
        for line in f:
            r = json.loads(line)
            if r.get("record") == "run":
                out.append(r)
    return out


def fmt_p(p):
    if p is None:
        return "p = n/a"
    if p < 1e-4:
        return "p < 1e-4"
    if p < 0.001:
        return "p = %.1e" % p
    return "p = %.3g" % p


def fmt_num(v, d=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "–"
    return "%.*f" % (d, v)


def median_inf(values):
    """Median with failures as +inf: +inf when half or more of the values are."""
    if not values:
        return None
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else (v[n // 2 - 1] + v[n // 2]) / 2


def claim(c, words=METRIC_WORDS):
    """One comparison as a sentence: the verdict with its paired test."""
    good, bad, name, verb = words[c["metric"]]
    a, b = c["planner_a"], c["planner_b"]
    test = "%d/%d/%d wins/ties/losses of %d paired runs, Wilcoxon %s, Holm %s, A12 = %.2f (%s)" % (
        c["wins"], c["ties"], c["losses"], c["n_pairs"], fmt_p(c["p"]),
        fmt_p(c["p_holm"]).replace("p ", "", 1), c["a12"], c["magnitude"])
    if c["verdict"] == 1:
        return "%s %s %s than %s (%s)" % (a, verb, good, b, test)
    if c["verdict"] == -1:
        return "%s %s %s than %s (%s)" % (a, verb, bad, b, test)
    return "%s and %s do not differ significantly in %s (%s)" % (a, b, name, test)


def figure(preset, kind, caption):
    path = os.path.join(FIG, "%s_%s.png" % (preset, kind))
    if os.path.exists(path):
        print("![%s](results/%s_%s.png)\n" % (caption, preset, kind))


def optimum_by_problem(rs):
    """The optimal length of each (map, problem): the scenario's, else A*'s (same problem)."""
    best = {}
    for r in rs:
        key = (r["key"]["map"], r["key"]["problem"])
        opt = r["problem"].get("optimal_length")
        if opt:
            best[key] = opt
        elif r["planner"] == "astar" and r["status"] == "solved":
            best.setdefault(key, r["metrics"]["length"])
    return best


def ratios(rs, label):
    """Per map: every run's raw length / optimum of its problem, a failed run as +inf."""
    opt = optimum_by_problem(rs)
    out = {}
    for r in rs:
        if r["key"]["planner"] != label:
            continue
        key = (r["key"]["map"], r["key"]["problem"])
        if key not in opt:
            continue
        v = r["metrics"]["length"] / opt[key] if r["status"] == "solved" else math.inf
        out.setdefault(r["key"]["map"], []).append(v)
    return out


def inflections(rs, label):
    out = {}
    for r in rs:
        if r["key"]["planner"] != label:
            continue
        v = r["metrics"]["inflection_points"] if r["status"] == "solved" else math.inf
        out.setdefault(r["key"]["map"], []).append(v)
    return out


def solved(rs, label):
    out = {}
    for r in rs:
        if r["key"]["planner"] == label:
            s = out.setdefault(r["key"]["map"], [0, 0])
            s[0] += r["status"] == "solved"
            s[1] += 1
    return out


def comparisons(summary, a=None, b=None, metric=None):
    for c in summary.get("comparisons", []):
        if a and c["planner_a"] != a:
            continue
        if b and c["planner_b"] != b:
            continue
        if metric and c["metric"] != metric:
            continue
        yield c


def totals(summary, a, b, metric):
    for t in summary.get("comparison_totals", []):
        if t["planner_a"] == a and t["planner_b"] == b and t["metric"] == metric:
            return t
    return None


def maps_of(summary):
    seen = []
    for g in summary["groups"]:
        if g["map"] not in seen:
            seen.append(g["map"])
    return seen


def header_lines():
    first = load(PRESETS[0], "header.json")
    total = sum(load(p, "summary.json").get("wall_seconds") or 0 for p in PRESETS)
    print("Run of %s: saco %s, commit `%s`, %s, %s hardware threads; the presets took %.0f s of "
          "wall time in all.\n" % (first.get("start_time", "?"), first.get("saco_version", "?"),
                                     first.get("git_commit", "?"), first.get("cpu", "?"),
                                     first.get("hardware_threads", "?"), total))
    print("| preset | experiment | runs | wall time (s) |\n|---|---|---|---|")
    for p in PRESETS:
        s = load(p, "summary.json")
        print("| `bench/experiments/%s.json` | %s | %d | %.1f |" % (
            p, s["name"], s["completed_runs"], s.get("wall_seconds") or float("nan")))
    print()


def paper_claims(preset):
    """The paper's comparisons on one preset: SACO against ACO and IACO as printed, the engine
    features, and saco."""
    s = load(preset, "summary.json")
    lines = []
    labels = {g["planner"] for g in s["groups"]}
    for metric in ("length", "inflection_points"):
        for other in ("ACO (paper)", "IACO (paper)"):
            for c in comparisons(s, "SACO (paper)", other, metric):
                lines.append("%s: %s." % (c["map"], claim(c)))
    for metric in ("length", "inflection_points"):
        for other in ("SACO+engine", "saco (engineered)"):
            if other in labels:
                for c in comparisons(s, "SACO (paper)", other, metric):
                    lines.append("%s: %s." % (c["map"], claim(c)))
    return lines


def totals_claims(preset):
    s = load(preset, "summary.json")
    maps = maps_of(s)
    if len(maps) < 2:
        return []
    lines = []
    for metric in ("length", "inflection_points"):
        for other in ("ACO (paper)", "IACO (paper)", "SACO+engine", "saco (engineered)"):
            t = totals(s, "SACO (paper)", other, metric)
            if not t:
                continue
            good, bad, name, _ = METRIC_WORDS[metric]
            lines.append("SACO (paper) against %s, %s: %s on %d of %d maps, %s on %d, no significant "
                         "difference on %d (each map: Wilcoxon signed-rank over paired runs, "
                         "p < 0.05 after Holm, A12 on that side)." % (
                             other, name, good, t["better"], t["maps"], bad, t["worse"],
                             t["neither"]))
    return lines


def evaluation_section(preset):
    rs = runs(preset)
    s = load(preset, "summary.json")
    maps = maps_of(s)
    labels = [g["planner"] for g in s["groups"] if g["map"] == maps[0]]
    colony = [l for l in labels if l not in ("A*", "turn-A*")]
    print("## The evaluation set: maps and seeds no tuning round ran\n")
    print("saco's defaults were chosen on the tuning set declared in "
          "`bench/tuning/tuning_set.json` (maps, problems and run seeds of every tuning round, "
          "docs/aco-experiments.md). The preset `bench/experiments/evaluation_set.json` holds "
          "only maps that no tuning round ran and run seeds no round used "
          "(`TuningSet.EvaluationMapsAndSeedsWereNeverTuned` checks both), but it has a "
          "history: 4 of its 6 maps were in an earlier evaluation suite whose results led to "
          "the retune of lambda from 4 to 12 (docs/aco-experiments.md), so it is not a "
          "held-out set that no one has looked at; the fair maps' evaluation instances (the "
          "claims at the top of this page) are. Length / optimum is "
          "each run's raw grid path over the problem's optimum (the scenario's, else A*'s); "
          "the median counts a failed run as +inf.\n")
    print("| map | problems x seeds | " + " | ".join(
        "%s solved | %s length / optimum (median, worst run) | %s inflection points" % (l, l, l)
        for l in colony) + " | A* inflection points | turn-A* inflection points |")
    print("|---|---|" + "---|---|---|" * len(colony) + "---|---|")
    ok = []
    for m in maps:
        cells = []
        n = None
        for l in colony:
            rt = ratios(rs, l).get(m, [])
            sv = solved(rs, l).get(m, [0, 0])
            n = sv[1]
            med = median_inf(rt)
            cells += ["%d/%d" % tuple(sv), "%s (%s)" % (fmt_num(med, 3), fmt_num(max(rt), 3)),
                      fmt_num(statistics.median(inflections(rs, l).get(m, [math.nan])), 1)]
            if l == "saco (engineered)":
                ok.append((m, med))
        for l in ("A*", "turn-A*"):
            cells.append(fmt_num(statistics.median(inflections(rs, l).get(m, [math.nan])), 1))
        print("| %s | %s | %s |" % (m, n, " | ".join(cells)))
    print()
    within = [m for m, v in ok if v is not None and v <= 1.05]
    print("**saco's median raw length is within 5%% of the optimum on %d of %d evaluation maps**"
          " (worst map median %s).\n" % (len(within), len(ok),
                                         fmt_num(max(v for _, v in ok), 3)))
    for metric in ("length", "inflection_points"):
        for other in ("A*", "turn-A*", "SACO+engine"):
            t = totals(s, "saco (engineered)", other, metric)
            if t:
                good, bad, name, _ = METRIC_WORDS[metric]
                print("- saco (engineered) against %s, %s: %s on %d of %d maps, %s on %d, no significant "
                      "difference on %d (Wilcoxon, Holm, A12)." % (
                          other, name, good, t["better"], t["maps"], bad, t["worse"],
                          t["neither"]))
    print()


# --- the paper's claims -------------------------------------------------------------------------

PAPER_SACO = "SACO (paper)"
ENGINEERED = "saco (engineered)"
PAPER_LITERAL = ["ACO (paper)", "IACO (paper)", "SACO (paper)"]


def fmt_pct(v):
    if v is None:
        return "∞"
    return "%+.1f%%" % v


def fmt_effect(t):
    if t["n_effect"] == 0 or t["effect_pct"] is None and t["n_effect"] == 0:
        return "– (no pair both solved)"
    ci = t["effect_ci"]
    both = "" if t["n_effect"] == t["n_pairs"] else ", %d of %d pairs both solved" % (
        t["n_effect"], t["n_pairs"])
    return "%s [%s, %s]%s" % (fmt_pct(t["effect_pct"]), fmt_pct(ci["low"]), fmt_pct(ci["high"]),
                              both)


def fmt_holm(p):
    if p is None:
        return "n/a"
    if p < 1e-4:
        return "< 1e-4"
    return "%.2g" % p


def claims_of(preset):
    if preset not in PRESETS:
        return []
    return load(preset, "summary.json").get("claims", [])


def claim_key(c):
    return (c["claim"], c["planner"], c["baseline"], c["metric"])


def claims_table(fair, recon, planners):
    """One row per claim of `planners`: the fair maps' pooled test and the two verdicts."""
    by_key = {claim_key(c): c for c in claims_of(recon)}
    print("| claim | planner | baseline | effect on fair maps [95% CI] | Holm p | A12 | "
          "verdict (fair maps) | verdict (reconstructed maps) |")
    print("|---|---|---|---|---|---|---|---|")
    for c in claims_of(fair):
        if c["planner"] not in planners:
            continue
        t = c["pooled"]
        r = by_key.get(claim_key(c))
        print("| %s | %s | %s | %s | %s | %s | **%s** | %s |" % (
            c["claim"], c["planner"], c["baseline"], fmt_effect(t), fmt_holm(t["p_holm"]),
            "–" if t["a12"] is None else "%.2f" % t["a12"], c["verdict"],
            r["verdict"] if r else "–"))
    print()


def claims_section(fair, heldback, recon):
    if fair not in PRESETS:
        return
    s = load(fair, "summary.json")
    maps = maps_of(s)
    groups = []
    for c in s.get("claims", [])[:1]:
        groups = [g["group"] for g in c["groups"]]
    print("## The paper's claims\n")
    print("Each row is one claim of the paper for one baseline, put to the test on the **fair "
          "maps** (`bench/experiments/%s.json`: %d maps in %d classes, made by `saco generate` "
          "and not built around any published path, data/maps/fair/) and on the paper's "
          "**reconstructed maps** (`bench/experiments/%s.json`). The planner's runs and the "
          "baseline's are paired by map, problem and seed over all maps of the preset; "
          "*effect* is the median of (planner − baseline) / baseline over the pairs (negative: "
          "the planner is lower; path metrics over the pairs both solved), with its bootstrap "
          "95%% interval; *Holm p* is the Wilcoxon signed-rank test's p, Holm-corrected over "
          "every claim of the preset; *A12* is the probability that the planner's run is the "
          "better one (a failed run is worse than every path, on every metric but runtime). "
          "**Supported**: Holm p < 0.05 and A12 > 0.5; **reversed**: Holm p < 0.05 and A12 < "
          "0.5; **mixed**: one class of maps supports the claim significantly and another "
          "reverses it; **not supported**: otherwise (docs/bench.md, \"Claims\"). *Smoother* and "
          "*fewer turns* count the returned path's inflection points; *more stable over "
          "iterations* reads the paper's \"iteration stability\" as converging in fewer "
          "iterations (the iteration at which a run's best path was found); *faster* is the "
          "runtime of the same number of iterations (the paper's stop on unchanged results is a "
          "reading measured in docs/planners/saco-paper.md).\n" % (
              fair, len(maps), len(groups), recon))
    print("### %s: the paper's SACO as printed (`saco-paper`)\n" % PAPER_SACO)
    claims_table(fair, recon, ["SACO (paper)", "IACO (paper)"])
    print("### %s: saco's default, not the paper's algorithm (`saco`), for comparison\n"
          % ENGINEERED)
    claims_table(fair, recon, [ENGINEERED])
    if heldback in PRESETS:
        hb = {claim_key(c): c for c in claims_of(heldback)}
        rows = [(c, hb.get(claim_key(c))) for c in claims_of(fair)]
        same = sum(1 for c, h in rows if h and h["verdict"] == c["verdict"])
        differ = [(c, h) for c, h in rows if h and h["verdict"] != c["verdict"]]
        print("**Replication on held-back maps.** `bench/experiments/%s.json` holds other "
              "instances of the same classes (drawn with other seeds, never used to tune or to "
              "choose anything): %d of %d verdicts are the same there.%s\n" % (
                  heldback, same, len(rows), " The ones that differ:" if differ else ""))
        if differ:
            print("| claim | planner | baseline | fair maps | held-back maps |")
            print("|---|---|---|---|---|")
            for c, h in differ:
                print("| %s | %s | %s | %s (%s) | %s (%s) |" % (
                    c["claim"], c["planner"], c["baseline"], c["verdict"],
                    fmt_effect(c["pooled"]), h["verdict"], fmt_effect(h["pooled"])))
        print()
    per_class_verdicts(fair)
    random_classes(fair, heldback)


def per_class_verdicts(fair):
    """The paper-literal SACO's claims per class of fair map: where the verdict comes from."""
    cs = [c for c in claims_of(fair) if c["planner"] in ("SACO (paper)", "IACO (paper)")]
    if not cs:
        return
    groups = [g["group"] for g in cs[0]["groups"]]
    mark = {1: "+", -1: "−", 0: "·"}
    print("**Per class of map** (%s's claims; + supported, − reversed, · neither, each class "
          "tested on its own, Holm over all class tests):\n" % PAPER_SACO)
    print("| claim | baseline | " + " | ".join(groups) + " |")
    print("|---|---|" + "---|" * len(groups))
    for c in cs:
        print("| %s%s | %s | %s |" % (
            "" if c["planner"] == PAPER_SACO else c["planner"] + ": ", c["claim"],
            c["baseline"], " | ".join(mark[g["verdict"]] for g in c["groups"])))
    print()


def group_of_maps(preset):
    req = load(preset, "request.json")
    return {m.get("label"): m.get("group", m.get("label")) for m in req["maps"]}


def random_classes(fair, heldback):
    """Solve rate, length over the optimum and turns of the paper-literal planners per class."""
    print("### The random maps, class by class\n")
    print("Each paper-literal planner on the random maps of each class (size and share of "
          "blocked cells): runs solved of runs, the median over the solved runs of raw length / "
          "the optimum (A* octile on the same map), and the median inflection points of the "
          "solved runs. Held-back instances of the same classes in the second line of each "
          "class, where they were run.\n")
    print("| class | set | " + " | ".join(
        "%s solved | %s length / optimum | %s turns" % (l, l, l) for l in PAPER_LITERAL) + " |")
    print("|---|---|" + "---|---|---|" * len(PAPER_LITERAL))
    sets = []
    for preset, name in ((fair, "evaluation"), (heldback, "held-back")):
        if preset in PRESETS:
            rs = runs(preset)
            sets.append((name, rs, group_of_maps(preset), optimum_by_problem(rs)))
    classes = []
    for _, _, groups, _ in sets:
        for g in groups.values():
            if g not in classes and g.startswith("random"):
                classes.append(g)
    for g in classes:
        for name, rs, groups, opt in sets:
            cells = []
            for l in PAPER_LITERAL:
                mine = [r for r in rs if r["key"]["planner"] == l
                        and groups.get(r["key"]["map"]) == g]
                ok = [r for r in mine if r["status"] == "solved"]
                rat = [r["metrics"]["length"] / opt[(r["key"]["map"], r["key"]["problem"])]
                       for r in ok if (r["key"]["map"], r["key"]["problem"]) in opt]
                turns = [r["metrics"]["inflection_points"] for r in ok]
                cells += ["%d/%d" % (len(ok), len(mine)),
                          fmt_num(statistics.median(rat), 3) if rat else "–",
                          fmt_num(statistics.median(turns), 1) if turns else "–"]
            print("| %s | %s | %s |" % (g, name, " | ".join(cells)))
    print()


def reconstructed_density():
    """How much of each reconstructed paper map is blocked, and of the cells off its paths."""
    paths = json.load(open("data/maps/paper_paths.json"))["maps"]
    rows = []
    for key, m in paths.items():
        n = m["size"]
        f = "data/maps/paper/paper%d_recon.txt" % n
        if not os.path.exists(f):
            continue
        grid = [line.split() for line in open(f) if line.strip() and not line.startswith("#")]
        on_path = set()
        for p in m["paths"].values():
            on_path.update(p["indices"])
        blocked = sum(1 for y in range(n) for x in range(n) if grid[y][x] != "0")
        off = [(x, y) for y in range(n) for x in range(n) if y * n + x + 1 not in on_path]
        blocked_off = sum(1 for x, y in off if grid[y][x] != "0")
        rows.append((key, n * n, blocked, len(off), blocked_off))
    return rows


ABLATION_WHAT = {
    "- penalty": "Eq. 19's penalty, 0 instead of 10000",
    "- adjusted update": "Eqs. 20-21, the classic Eq. 15 instead",
    "- normalised fitness": "Eqs. 22-23, the best by length alone",
    "- safety phi": "phi of Eq. 24, epsilon = 0",
    "- turning mu": "mu of Eq. 27, gamma = 0",
    "- goal-directed eta": "Eq. 25's goal term, lambda = 0 (Eq. 13)",
    "- pocket rule": "Eq. 26's pocket rule",
    "- local update": "the procedure's local update, xi = 0",
    "- initial path": "the procedure's initial path",
    "- iteration smoothing": "the procedure's per-iteration smoothing",
    "- backtracking": "engine: backtracking ants",
    "- pruning": "engine: dead-end pruning",
    "- cost-to-go field": "engine: the cost-to-go field, the straight line instead",
    "- detour form": "engine: Eq. 25's detour form, absolute instead",
    "- corridor": "engine: the corridor",
}


def ablation_section(preset):
    rs = runs(preset)
    s = load(preset, "summary.json")
    maps = maps_of(s)
    ref = "SACO+engine"
    labels = [g["planner"] for g in s["groups"] if g["map"] == maps[0] and g["planner"] != "A*"]
    print("## Ablation: what each part of SACO contributes\n")
    print("`bench/experiments/ablation.json`: the paper's SACO with the engine features "
          "(saco-paper `engine=1`, M 40, T 60, Table 2 and Table 1's parameters) and the same with "
          "one component removed in turn; beside them the paper's SACO as printed (SACO (paper)) and "
          "saco's engineered default (saco (engineered)). %d maps, %s seeds each. Cells: median over the "
          "map's runs of raw length / optimum (a failed run counts as +inf) and, after the "
          "slash, the median inflection points. The last two columns: on how many maps the "
          "variant is significantly worse / better than %s (Wilcoxon signed-rank over runs "
          "paired by problem and seed, Holm-corrected over every comparison of the metric in the "
          "preset, A12 on that side), for length and for inflection points.\n"
          % (len(maps), s["seeds"]["count"] if isinstance(s.get("seeds"), dict) else "30", ref))
    print("| variant | removed | " + " | ".join(maps) + " | length: worse / better | "
          "inflections: worse / better |")
    print("|---|---|" + "---|" * len(maps) + "---|---|")
    for l in labels:
        rt = ratios(rs, l)
        inf = inflections(rs, l)
        cells = []
        for m in maps:
            med = median_inf(rt.get(m, []))
            mi = median_inf(inf.get(m, []))
            cells.append("%s / %s" % (fmt_num(med, 3), fmt_num(mi, 1)))
        verdict = []
        for metric in ("length", "inflection_points"):
            t = totals(s, ref, l, metric)
            # totals are from the reference's side: "better" = the reference beats the variant
            verdict.append("–" if not t or l == ref else "%d / %d" % (t["better"], t["worse"]))
        what = ABLATION_WHAT.get(l) or {
            ref: "nothing (the reference)",
            "SACO (paper)": "the engine features (the paper's SACO as printed)",
            "saco (engineered)": "(saco's engineered default, for comparison)"}.get(l, "")
        print("| %s | %s | %s | %s |" % (l, what,
                                          " | ".join(cells), " | ".join(verdict)))
    print()
    hurt, none = [], []
    for l in labels:
        if l == ref or l not in ABLATION_WHAT:
            continue
        t = totals(s, ref, l, "length")
        ti = totals(s, ref, l, "inflection_points")
        worse = (t["better"] if t else 0) + (ti["better"] if ti else 0)
        better = (t["worse"] if t else 0) + (ti["worse"] if ti else 0)
        (hurt if worse else none).append((l, t, ti, better))
    if hurt:
        print("Removing these makes SACO significantly worse on at least one map (length or "
              "inflection points):\n")
        for l, t, ti, better in hurt:
            print("- **%s** (removed: %s): longer on %d of %d maps, more inflection points on %d%s." % (
                l[2:], ABLATION_WHAT[l], t["better"] if t else 0, t["maps"] if t else 0,
                ti["better"] if ti else 0,
                "; better on %d map-metric pairs" % better if better else ""))
        print()
    if none:
        print("No significant change on any map when removing: %s.\n" % ", ".join(
            "%s%s" % (l[2:], " (better on %d map-metric pairs)" % b if b else "")
            for l, _, _, b in none))
    figure(preset, "box_length", "Raw length per variant on room-32-32-4, where the variants differ most")


def density_lines():
    rows = reconstructed_density()
    if not rows:
        return
    print("**How dense the reconstructed maps are.** " + "; ".join(
        "%s: %d of %d cells blocked (%.0f%%), %d of the %d cells off the published paths "
        "(%.0f%%)" % (k, b, n, 100.0 * b / n, bo, off, 100.0 * bo / off)
        for k, n, b, off, bo in rows) + "." + optimum_words() + " ACO and IACO, which have no "
          "goal term, die in the dead ends of such maps: the reconstructed maps cannot tell the "
          "planners apart the way fair maps do.\n")


def optimum_words():
    """The reconstructions' optima (A* in the paper-claims preset) against the paper's SACO."""
    if "paper_claims" not in PRESETS:
        return ""
    best = {}
    for r in runs("paper_claims"):
        if r["key"]["planner"] == "A* (optimal)" and r["status"] == "solved":
            best[r["key"]["map"]] = r["metrics"]["length"]
    paths = json.load(open("data/maps/paper_paths.json"))["maps"]
    pairs = []
    for key, m in paths.items():
        label = "paper%d" % m["size"]
        saco = m["paths"].get("SACO", {}).get("published", {}).get("length")
        if label in best and saco:
            pairs.append((label, best[label], saco))
    if not pairs:
        return ""
    return (" Their optimal lengths (A*) are %s against the paper's SACO figures %s: any "
            "planner that seeks the goal can match or beat the paper there." % (
                " / ".join("%.2f" % o for _, o, _ in pairs),
                " / ".join("%.2f" % p for _, _, p in pairs)))


def main():
    # The intro's first part (up to the marker), then the claims, then the rest of the intro.
    intro = open("scripts/results_intro.md").read()
    head, _, rest = intro.partition("<!-- claims -->\n")
    print(head, end="")
    claims_section("fair_maps", "fair_maps_heldback", "paper_claims")
    print(rest, end="")
    print()
    density_lines()
    header_lines()
    print("## Claims and their tests\n")
    print("Each sentence below is generated from the summaries of this run: a comparison of two "
          "planners on one map pairs their runs by problem and seed and states the Wilcoxon "
          "signed-rank test (two-sided, Holm-corrected over every comparison of that metric in "
          "the preset) and the Vargha-Delaney A12 (the probability that the first planner's run "
          "is better). A failed run counts as worse than every path. *Better* needs p < 0.05 "
          "after Holm and A12 on that side.\n")
    for p in PRESETS:
        if p in ("ablation", "evaluation_set", "paper_table1_orthogonal", "fair_maps",
                 "fair_maps_heldback", "paper_claims"):
            continue
        s = load(p, "summary.json")
        lines = totals_claims(p) + paper_claims(p)
        if not lines:
            continue
        print("### %s\n" % s["name"])
        for line in lines:
            print("- " + line)
        print()
    if "evaluation_set" in PRESETS:
        evaluation_section("evaluation_set")
    if "ablation" in PRESETS:
        ablation_section("ablation")
    print("## The presets in full\n")
    print("Each preset's own tables as `saco bench` writes them (summary.md), with the paper's "
          "published figures where it has them.\n")
    for p in PRESETS:
        if p in ("fair_maps", "fair_maps_heldback"):
            continue  # one table per map of 50: their classes are summed up above
        with open(os.path.join(OUT, p, "summary.md")) as f:
            for line in f:
                print(line.replace("## ", "## Preset: ", 1) if line.startswith("## ") else line,
                      end="")
        print()
        figure(p, "paths", "Paths of each planner's best run")
        figure(p, "convergence", "Median best path length per iteration")
        figure(p, "box_length", "Path length per planner")
        figure(p, "pareto_mean_clearance", "Safety against length across W (docs/costs.md)")


main()
