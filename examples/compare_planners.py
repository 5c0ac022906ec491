#!/usr/bin/env python3
"""Compare planners on a bundled map: paths over the map and the colony planners' convergence,
written to one PNG. CI runs it (ctest label python).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/compare_planners.py --out cmp.png
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import saco  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default=str(ROOT / "data" / "maps" / "paper" / "paper20_recon.txt"))
    ap.add_argument("--inflate", type=float, default=0.0)
    ap.add_argument("--planners", default="astar,jps,aco,iaco,saco")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="compare_planners.png")
    args = ap.parse_args()

    m = saco.load_map(args.map, inflate=args.inflate)
    # Corner to corner, as the paper's experiments: the first and the last free cell.
    free = np.argwhere(m.grid == 0)
    start = tuple(int(v) for v in free[0][::-1])
    goal = tuple(int(v) for v in free[-1][::-1])

    results = {}
    for name in args.planners.split(","):
        r = m.plan(start, goal, planner=name, seed=args.seed)
        results[name] = r
        raw, smooth = r.metrics or {}, r.smoothed_metrics or {}
        print(f"{name:8s} {r.status:8s} grid path: length {raw.get('length', float('nan')):7.3f}"
              f" turns {raw.get('inflection_points', '-')!s:>2};  smoothed: length "
              f"{smooth.get('length', float('nan')):7.3f} turns "
              f"{smooth.get('inflection_points', '-')!s:>2};  {r.stats['runtime_ms']:7.2f} ms")

    fig, (ax_map, ax_conv) = plt.subplots(1, 2, figsize=(13, 6))
    ax_map.imshow(m.grid, cmap="Greys", interpolation="nearest", vmin=0, vmax=1.5)
    for name, r in results.items():
        if not r.solved:
            continue
        # The grid path through cell centres, and its smoothed waypoints dashed on top.
        line, = ax_map.plot(r.path[:, 0], r.path[:, 1], "-", lw=2, alpha=0.6,
                            label=f"{name}: {r.metrics['length']:.1f}, "
                                  f"{r.metrics['inflection_points']} turns")
        if len(r.waypoints):
            ax_map.plot(r.waypoints[:, 0], r.waypoints[:, 1], "--", lw=1, color=line.get_color())
    ax_map.plot(*start, "go", ms=9)
    ax_map.plot(*goal, "r*", ms=12)
    ax_map.set_title(f"{Path(args.map).name}: grid paths (solid), smoothed (dashed)")
    ax_map.legend(loc="lower left", fontsize=8)

    # Convergence: the shortest path found so far, per iteration (fitness includes the penalty of
    # ants that missed the goal, which hides the curve's shape).
    for name, r in results.items():
        best, xs, ys = float("inf"), [], []
        for t in r.trace:
            if t["best_length"] is not None:
                best = min(best, t["best_length"])
            if best < float("inf"):
                xs.append(t["iteration"])
                ys.append(best)
        if xs:
            ax_conv.step(xs, ys, where="post", label=name)
    ax_conv.set_xlabel("iteration")
    ax_conv.set_ylabel("best grid path length so far (cells)")
    ax_conv.set_title("convergence of the colony planners")
    ax_conv.grid(alpha=0.3)
    if ax_conv.lines:
        ax_conv.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
