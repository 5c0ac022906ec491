#!/usr/bin/env bash
# Regenerates docs/results.md and its figures (docs/results/*.png): runs every paper preset of
# bench/experiments with `saco bench`, then puts the tables next to the paper's numbers.
#
#   scripts/results.sh                 # builds build/release/saco if needed, then runs
#   SACO=build/bench/saco scripts/results.sh   # use another saco binary (no build)
#   OUT=/tmp/results scripts/results.sh        # where the full outputs go (default out/results)
#
# The whole set takes a few minutes on 2 cores. The page itself is generated from the
# summaries by scripts/results_page.py: no number or claim is typed into either script.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ -z "${SACO:-}" ]]; then
    bash scripts/build.sh --target saco
    SACO=./build/release/saco
fi
OUT=${OUT:-out/results}
FIG=docs/results
PRESETS=(paper_claims fair_maps fair_maps_heldback paper_table1_orthogonal paper_table4_20x20 paper_table6_30x30 paper_table8_40x40
         paper_fig12_astar_10x10 classic20_all movingai_all evaluation_set ablation cost_tradeoff)
PYTHON=${PYTHON:-/usr/bin/python3}

mkdir -p "$OUT" "$FIG"
declare -A SECONDS_OF
total_start=$(date +%s.%N)
for p in "${PRESETS[@]}"; do
    t0=$(date +%s.%N)
    # The figures are timed whole: an earlier interrupted run is started again, not resumed
    # (saco bench refuses to overwrite an interrupted bench's runs otherwise).
    rm -f "$OUT/$p/runs.jsonl.part"
    "$SACO" bench "bench/experiments/$p.json" --out "$OUT/$p" --quiet
    t1=$(date +%s.%N)
    SECONDS_OF[$p]=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')
    echo "results: $p done in ${SECONDS_OF[$p]} s" >&2
done
total=$(awk -v a="$total_start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')

# Figures for the page: the path picture, the convergence curves and the length box plot of
# each preset's first map.
for p in "${PRESETS[@]}"; do
    for kind in paths convergence box_length pareto_mean_clearance; do
        f=$(ls "$OUT/$p/${kind}.png" "$OUT/$p/${kind}_"*.png 2>/dev/null | head -n 1 || true)
        # The ablation differs most on the room map: its figure is that one.
        [[ $p == ablation && -f "$OUT/$p/${kind}_room-32-32-4.png" ]] && f="$OUT/$p/${kind}_room-32-32-4.png"
        [[ -n "$f" ]] && cp "$f" "$FIG/${p}_${kind}.png"
    done
done

tmp=$(mktemp docs/results.md.tmp-XXXXXX)
trap 'rm -f "$tmp"' EXIT
"$PYTHON" scripts/results_page.py "$OUT" "${PRESETS[@]}" >"$tmp"
mv "$tmp" docs/results.md
trap - EXIT
echo "wrote docs/results.md and $FIG/*.png in ${total} s (full outputs in $OUT)" >&2
