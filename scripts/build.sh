#!/usr/bin/env bash
# Configures and builds saco (Release) into build/release.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" "$@"
