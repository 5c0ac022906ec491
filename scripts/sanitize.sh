#!/usr/bin/env bash
# Builds and runs the test suite under the sanitizers. Usage: scripts/sanitize.sh [asan|tsan|all]
# (default all); extra arguments go to ctest (e.g. scripts/sanitize.sh asan -R Cli).
#   asan: AddressSanitizer + UndefinedBehaviorSanitizer (+ LeakSanitizer), build/asan, every test
#         except the labels `package` (installs and builds a consumer without sanitizer flags),
#         `browser` (the page in Chromium: the server's C++ is covered by the `serve` label) and
#         `slow` (none at the moment).
#   tsan: ThreadSanitizer, build/tsan, only the threaded tests: the colony tests (aco_colony_test,
#         aco_equations_test) and the planner contract suite; labels `unit|contract`, not `slow`.
# Any sanitizer report fails its test (halt_on_error / abort_on_error in the test presets).
set -euo pipefail
cd "$(dirname "$0")/.."
pass=${1:-all}
[ $# -gt 0 ] && shift
bash scripts/deps.sh
jobs=$(nproc)

run_asan() {
    echo "== sanitize: asan (ASan + UBSan)"
    cmake --preset asan >/dev/null
    cmake --build --preset asan -j "$jobs"
    ctest --preset asan -j "$jobs" "$@"
}
run_tsan() {
    echo "== sanitize: tsan (threaded tests)"
    cmake --preset tsan >/dev/null
    cmake --build --preset tsan -j "$jobs"
    ctest --preset tsan -j "$jobs" "$@"
}
case "$pass" in
    asan) run_asan "$@" ;;
    tsan) run_tsan "$@" ;;
    all) run_asan "$@" && run_tsan "$@" ;;
    *) echo "error: unknown pass '$pass' (valid: asan, tsan, all)" >&2; exit 1 ;;
esac
