#!/usr/bin/python3
"""The ratio of two planners' mean times per problem, as `saco scen` prints them, over rounds.

Each round runs `saco scen SCEN --planner A --quiet`, then the same with B, and divides A's mean
by B's. One round's ratio moves by a fifth on the virtual machines saco is measured on (the
host's other tenants set the CPUs' speed from one second to the next), so the table gives the
median and quartiles of the rounds' ratios, and the best mean of each planner with their ratio.
Standard library only.

    scripts/scen_ratio.py [--saco build/release/saco] [--rounds 21] [--a astar] [--b jps]
                          data/maps/movingai/den312d.map.scen ...
"""

import argparse
import os
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def mean_ms(saco, scen, planner):
    """The summary's mean per problem (ms) of one `saco scen` run."""
    out = subprocess.run([saco, "scen", scen, "--planner", planner, "--quiet"], check=True,
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        if line.startswith("summary\t"):
            for field in line.split("\t"):
                if field.startswith("mean "):
                    return float(field.split()[1])
    sys.exit(f"error: {scen}: no summary line in saco scen's output")


def quantile(sorted_values, q):
    return sorted_values[round(q * (len(sorted_values) - 1))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scen", nargs="+")
    parser.add_argument("--saco", default=os.path.join(ROOT, "build", "release", "saco"))
    parser.add_argument("--rounds", type=int, default=21)
    parser.add_argument("--a", default="astar")
    parser.add_argument("--b", default="jps")
    args = parser.parse_args()
    if args.rounds < 1:
        sys.exit("error: --rounds must be at least 1")
    print(f"| scenario | {args.a} / {args.b}: median of {args.rounds} rounds (quartiles) "
          f"| best {args.a} ms | best {args.b} ms | best / best |")
    print("|---|---|---|---|---|")
    for scen in args.scen:
        a, b = [], []
        for _ in range(args.rounds):
            a.append(mean_ms(args.saco, scen, args.a))
            b.append(mean_ms(args.saco, scen, args.b))
        ratios = sorted(x / y for x, y in zip(a, b))
        print(f"| {os.path.basename(scen)} | {statistics.median(ratios):.1f} "
              f"({quantile(ratios, 0.25):.1f}-{quantile(ratios, 0.75):.1f}) "
              f"| {min(a):.6f} | {min(b):.6f} | {min(a) / min(b):.1f} |")


if __name__ == "__main__":
    main()
