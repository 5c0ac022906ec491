#!/usr/bin/env bash
# Configures and builds saco (Release) into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
bash scripts/browser-test-deps.sh ||
    echo "warning: browser test dependencies not installed; the browser tests will be skipped" >&2
# SACO_WERROR=ON (set by .ci/run) makes every compiler warning an error.
cmake --preset release -DSACO_WERROR="${SACO_WERROR:-OFF}" >/dev/null
cmake --build --preset release -j "$(nproc)" "$@"
