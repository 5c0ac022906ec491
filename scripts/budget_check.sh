#!/usr/bin/env bash
# Checks that a time budget covers the whole run: on a 2048 x 2048 map of 25% random obstacles
# (generated in a temporary folder), `saco plan --time-budget B` of every registered planner
# (colony planners with 1 and 2 threads) must end, wall time of the whole process, within
# 1.1 B + 50 ms. Prints one line per run; exits 1 on an overrun.
#
#   scripts/budget_check.sh [SACO] [BUDGETS...]   defaults: build/release/saco, 1 0.3 0.1 0.03 0.01
#
# A wall-clock check, so not part of ctest: a loaded machine can overrun it.
set -euo pipefail
saco=${1:-"$(dirname "$0")/../build/release/saco"}
shift || true
budgets=("$@")
[ ${#budgets[@]} -gt 0 ] || budgets=(1 0.3 0.1 0.03 0.01)
[ -x "$saco" ] || { echo "budget_check: no saco at $saco (give its path)" >&2; exit 1; }

dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
map="$dir/random2048.map"
# MovingAI format; srand(7) makes the same map every time; the corners stay free.
awk 'BEGIN {
    n = 2048; srand(7)
    printf "type octile\nheight %d\nwidth %d\nmap\n", n, n
    for (y = 0; y < n; y++) {
        row = ""
        for (x = 0; x < n; x++) {
            c = rand() < 0.25 ? "@" : "."
            if ((x == 0 && y == 0) || (x == n - 1 && y == n - 1)) c = "."
            row = row c
        }
        print row
    }
}' >"$map"

# One planner a line, its name first, options indented below; colony planners are marked
# [stochastic] and run with --threads 1 and 2.
listing=$("$saco" planners)
mapfile -t planners < <(awk '/^[^ ]/ {print $1}' <<<"$listing")
overruns=0
printf '%-18s %7s %7s %9s %9s  %s\n' planner threads budget "elapsed" limit status
for p in "${planners[@]}"; do
    threads=(1)
    if grep -qE "^$p .*\[stochastic\]" <<<"$listing"; then threads=(1 2); fi
    for b in "${budgets[@]}"; do
        for t in "${threads[@]}"; do
            start=$(date +%s%N)
            set +e
            "$saco" plan "$map" --planner "$p" --threads "$t" --time-budget "$b" --start 0,0 \
                --goal 2047,2047 --json "$dir/out.json" >"$dir/out.txt" 2>&1
            rc=$?
            set -e
            end=$(date +%s%N)
            elapsed=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.3f", (b - a) / 1e9}')
            limit=$(awk -v b="$b" 'BEGIN {printf "%.3f", 1.1 * b + 0.05}')
            status=$(sed -n 's/^status \([a-z_]*\) (\([a-z_]*\)).*/\1 (\2)/p' "$dir/out.txt")
            [ -n "$status" ] || status="exit $rc: $(head -c 200 "$dir/out.txt")"
            verdict=ok
            if awk -v e="$elapsed" -v l="$limit" 'BEGIN {exit !(e > l)}'; then
                verdict=OVERRUN
                overruns=$((overruns + 1))
            fi
            printf '%-18s %7s %7s %9s %9s  %s %s\n' "$p" "$t" "$b" "$elapsed" "$limit" \
                "$verdict" "$status"
        done
    done
done
if [ "$overruns" -gt 0 ]; then
    echo "budget_check: $overruns run(s) over 1.1 B + 50 ms" >&2
    exit 1
fi
echo "budget_check: every run within 1.1 B + 50 ms"
