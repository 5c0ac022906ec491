#!/usr/bin/env bash
# The main job on a bundled map: installs what is missing, builds, plans with SACO on the
# reconstruction of the paper's 20x20 map, prints the metrics and draws the path.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --target saco
mkdir -p out
./build/release/saco plan data/maps/paper/paper20_recon.txt \
    --planner saco --start-index 1 --goal-index 400 --seed 1 --indices \
    --png out/demo.png --svg out/demo.svg --json out/demo.json "$@"
