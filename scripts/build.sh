#!/usr/bin/env bash
# Configures and builds saco (Release) into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/browser-test-deps.sh ||
    echo "warning: browser test dependencies not installed; the browser tests will be skipped" >&2
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" "$@"
