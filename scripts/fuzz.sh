#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`: clang, ASan + UBSan, build/fuzz) and runs each for
# SECONDS (default 30). Usage: scripts/fuzz.sh [SECONDS] [TARGET...]   (targets: without fuzz_)
# Environment: FUZZ_JOBS=N runs N targets at a time (default 1); FUZZ_BUILD_ONLY=1 only builds;
# FUZZ_TIMEOUT=S is the per-input limit (default 10 s; raise it when the fuzzers share a loaded
# machine at low priority, where a starved process can exceed 10 s of wall time on any input).
# Seeds are generated into build/fuzz/seeds/<target> from data/maps, tests/data and the bench
# presets (bench/experiments); the corpus each run grows is kept in build/fuzz/corpus/<target>
# (reused by later runs), crash inputs go to build/fuzz/artifacts/<target>/, logs to
# build/fuzz/logs/<target>.log. Exits 1 if any target reports a crash, leak, timeout,
# out-of-memory or sanitizer finding.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=${1:-30}
[ $# -gt 0 ] && shift
all_targets=(matrix movingai_map scen ros_yaml pgm png scene params plan bench_request frame http plan_request)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all_targets[@]}")
jobs=${FUZZ_JOBS:-1}

bash scripts/deps.sh
# libFuzzer: clang 14 and its runtime libraries, installed like scripts/deps.sh does.
if ! command -v clang++-14 >/dev/null 2>&1 ||
    ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed"; then
    sudo=()
    [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null 2>&1 && sudo=(sudo)
    if [ "$(id -u)" -ne 0 ] && [ ${#sudo[@]} -eq 0 ]; then
        echo "error: the fuzz targets need clang-14 and libclang-rt-14-dev (libFuzzer)" >&2
        exit 1
    fi
    echo "saco: installing clang-14 libclang-rt-14-dev for the fuzz targets" >&2
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -qq
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev
fi
cmake --preset fuzz >/dev/null
build_targets=()
for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
cmake --build --preset fuzz -j "$(nproc)" --target "${build_targets[@]}"
[ "${FUZZ_BUILD_ONLY:-0}" = 1 ] && exit 0

out=$root/build/fuzz
mkdir -p "$out/logs"

# --- seed corpora (regenerated every run; small, from the bundled maps and the test data)
seed() {  # seed TARGET FILE... : copy files into the target's seed folder
    local t=$1
    shift
    mkdir -p "$out/seeds/$t"
    for f in "$@"; do [ -f "$f" ] && cp "$f" "$out/seeds/$t/"; done
    return 0
}
prefixed() {  # prefixed TARGET BYTE FILE... : seed files with one settings byte in front
    local t=$1 byte=$2
    shift 2
    mkdir -p "$out/seeds/$t"
    for f in "$@"; do
        [ -f "$f" ] && { printf "\\x$byte"; cat "$f"; } >"$out/seeds/$t/$byte-$(basename "$f")"
    done
    return 0
}
map_rows() {  # the first 24 rows x 24 columns of a map's cells (MovingAI header dropped)
    if head -1 "$1" | grep -q '^type '; then
        sed -n '/^map/,$p' "$1" | tail -n +2 | head -24 | cut -c1-24
    else
        grep -v '^#' "$1" | head -24 | cut -c1-48
    fi
}
make_seeds() {
    rm -rf "$out/seeds"
    local M=data/maps D=tests/data
    seed matrix $M/classic/*.txt $M/paper/*.txt $D/maps_bad/*.txt $D/cli_bad/*.txt
    seed movingai_map $M/movingai/*.map $M/peers/*.map $D/maps_bad/*.map $D/cli_bad/*.map
    mkdir -p "$out/seeds/scen"
    for f in $M/movingai/*.scen; do head -40 "$f" >"$out/seeds/scen/$(basename "$f")"; done
    seed scen $D/maps_bad/*.scen $D/cli_bad/*.scen
    seed ros_yaml $D/ros/*.yaml $D/maps_bad/*.yaml $D/cli_bad/*.yaml
    for b in 00 03 05 0a 0d; do
        prefixed pgm $b $D/ros/*.pgm $D/maps_bad/*.pgm $D/cli_bad/*.pgm
        prefixed png $b $D/ros/*.png $D/maps_bad/*.png $D/cli_bad/*.png
    done
    seed scene $D/scenes/*.json $D/cli_bad/*.json
    seed bench_request bench/experiments/*.json $D/bench/*.json
    # Nesting at and past the JSON depth cap (64), small enough for -max_len (the committed
    # 70 000-level files are cut there).
    local deep64 deep65 deep2000
    deep64=$(printf '%.0s[' {1..63})
    deep65=$(printf '%.0s[' {1..64})
    deep2000=$(printf '%.0s{"a":' {1..2000})
    printf '{"cell_size": 1, "bounds": [0, 0, 4, 4], "obstacles": %s%s}' "$deep64" \
        "${deep64//[/]}" >"$out/seeds/scene/deep64.json"
    printf '{"cell_size": 1, "bounds": [0, 0, 4, 4], "obstacles": %s%s}' "$deep65" \
        "${deep65//[/]}" >"$out/seeds/scene/deep65.json"
    printf '{"planners": %s%s, "maps": []}' "$deep64" "${deep64//[/]}" \
        >"$out/seeds/bench_request/deep64.json"
    printf '{"planners": %s%s}' "$deep65" "${deep65//[/]}" >"$out/seeds/bench_request/deep65.json"
    printf '%s1%s' "$deep2000" "$(printf '%.0s}' {1..2000})" >"$out/seeds/bench_request/deep2000.json"
    mkdir -p "$out/seeds/plan_request"
    printf '{"map": "x", "planner": "astar", "start": [0, 0], "goal": [11, 0], "corner": "allow"}' \
        >"$out/seeds/plan_request/astar"
    printf '{"map": "x", "planner": "saco", "seed": "7", "params": {"ants": 4, "iterations": 3}, "trace": {"every": 1, "pheromone_size": 4}, "max_turn": 90}' \
        >"$out/seeds/plan_request/saco"
    printf '{"map": "x", "frame": "map", "start": [0.5, 9.5], "goal": [11.5, 0.5], "resolution": 1, "origin": [0, 0, 0], "max_length": 40, "smooth": "curve", "waypoint_spacing": 0.5}' \
        >"$out/seeds/plan_request/frame"
    printf '{"map": "x", "start_index": 1, "goal_index": 120, "connectivity": 4, "threads": 2, "max_turn_deg": 180}' \
        >"$out/seeds/plan_request/index"
    mkdir -p "$out/seeds/http"
    # The first byte: the size of the pieces the request arrives in.
    printf '\x07GET /api/maps/paper%%2Fpaper20_recon.txt?inflate=0.5 HTTP/1.1\r\nHost: localhost:8080\r\n\r\n' \
        >"$out/seeds/http/get"
    printf '\x03POST /api/plan HTTP/1.1\r\nHost: 127.0.0.1:1\r\nContent-Type: application/json\r\nContent-Length: 13\r\n\r\n{"map": "x"}\n' \
        >"$out/seeds/http/post"
    printf '\x05POST /api/maps?name=a.txt HTTP/1.1\r\nHost: [::1]:1\r\nTransfer-Encoding: chunked\r\nExpect: 100-continue\r\n\r\n4;x=y\r\n0 1\n\r\n3\r\n1 0\r\n0\r\nTrailer: z\r\n\r\n' \
        >"$out/seeds/http/chunked"
    printf '\x01GET / HTTP/1.1\r\nHost: a\r\n\r\nGET /viewer.js HTTP/1.0\r\nConnection: keep-alive\r\n\r\nHEAD /x?%%ff HTTP/1.1\r\n\r\n' \
        >"$out/seeds/http/pipelined"
    # The frame target: an origin option's text, a newline, a ROS yaml.
    mkdir -p "$out/seeds/frame"
    local origins=("0,0" "-1.5,2,0.3" "(1, 2, -3.1)" "[10,-10,1e6]" "0,0,1e300" "+1,-2,nan")
    for f in $D/ros/*.yaml $D/cli_bad/ros_*.yaml; do
        local n=0
        for o in "${origins[@]}"; do
            { printf '%s\n' "$o"; cat "$f"; } >"$out/seeds/frame/$n-$(basename "$f")"
            n=$((n + 1))
        done
    done
    mkdir -p "$out/seeds/params"
    printf '\x00' >"$out/seeds/params/dijkstra"
    printf '\x05w_turn=1\nw_count=0.5' >"$out/seeds/params/turn-astar"
    printf '\x06ants=40\niterations=60\nalpha=2\nbeta=7\nrho=0.5\nq=1\ntau0=1' \
        >"$out/seeds/params/aco"
    printf '\x07omega1=1\nomega2=0\nq0_base=0.1\nq0_amp=2\nq0_centre=0.45' \
        >"$out/seeds/params/iaco"
    printf '\x08deposit=iteration-best\nupdate=classic\npocket=0\nprune=true\nq0=0.5\nzeta=0.3' \
        >"$out/seeds/params/saco"
    mkdir -p "$out/seeds/plan"
    local i=0
    for f in $M/classic/*.txt $M/paper/paper20_recon.txt $M/movingai/room-32-32-4.map \
        $M/movingai/maze-32-32-2.map $M/movingai/random-32-32-10.map $M/peers/pmp51x31.map; do
        for p in 0 1 5 6 7 8; do
            # planner, flags (8-connected, no corner cutting, no turn limit), start (0,0),
            # goal (22,22) or so, seed, length byte; then the map rows.
            { printf "\\x0$p\\x00\\x01\\x01\\x17\\x17\\x01\\x00"; map_rows "$f"; } \
                >"$out/seeds/plan/$p-$(basename "$f")"
            i=$((i + 1))
        done
    done
    # A few with 4-connectivity, turn limits and a length limit.
    for flags in 01 18 20 48 5a; do
        { printf "\\x01\\x$flags\\x01\\x01\\x09\\x09\\x01\\x1e"; map_rows $M/classic/classic10.txt; } \
            >"$out/seeds/plan/f$flags-classic10"
    done
}
make_seeds

# --- run
run_one() {
    local t=$1 log=$out/logs/$1.log
    mkdir -p "$out/corpus/$t" "$out/artifacts/$t"
    local dict=()
    [ -f fuzz/dict/$t.dict ] && dict=(-dict="fuzz/dict/$t.dict")
    local start=$SECONDS rc=0
    "$out/fuzz/fuzz_$t" "$out/corpus/$t" "$out/seeds/$t" "${dict[@]}" \
        -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$out/artifacts/$t/" >"$log" 2>&1 || rc=$?
    local secs=$((SECONDS - start))
    local execs cov ft corpus
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
    ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
    corpus=$(find "$out/corpus/$t" -type f | wc -l)
    local verdict=ok
    [ $rc -ne 0 ] && verdict="FINDING (exit $rc, see $log and $out/artifacts/$t/)"
    printf '%-13s %5ss  execs %-10s cov %-6s ft %-6s corpus %-6s %s\n' "fuzz_$t" "$secs" \
        "${execs:-?}" "${cov:-?}" "${ft:-?}" "$corpus" "$verdict" | tee -a "$out/logs/summary.txt"
    return $rc
}

echo "# $(date -u +%FT%TZ) scripts/fuzz.sh $seconds ${targets[*]}" >>"$out/logs/summary.txt"
failed=0
running=0
pids=()
for t in "${targets[@]}"; do
    run_one "$t" &
    pids+=($!)
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then
        wait -n || failed=1
        running=$((running - 1))
    fi
done
while [ "$running" -gt 0 ]; do
    wait -n || failed=1
    running=$((running - 1))
done
exit $failed
