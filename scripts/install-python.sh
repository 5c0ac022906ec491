#!/usr/bin/env bash
# Installs the Python package saco for ${PYTHON:-/usr/bin/python3} (docs/python.md): the missing
# Debian packages (scripts/deps.sh), a build in build/python, then the package folder saco/ into
# the interpreter's own search path, no network beyond the Debian archive and no pip:
#   root, or a virtual environment:  sysconfig's platlib (Debian: /usr/local/lib/python3.X/dist-packages)
#   another user:                    the user site (~/.local/lib/python3.X/site-packages)
# SACO_PYTHON_TARGET=DIR installs into DIR instead (then put DIR on PYTHONPATH).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-/usr/bin/python3}
bash scripts/deps.sh
if ! command -v "$PYTHON" >/dev/null 2>&1; then
    echo "error: no Python interpreter '$PYTHON' (set PYTHON to one)" >&2
    exit 1
fi
if [ -n "${SACO_PYTHON_TARGET:-}" ]; then
    target=$SACO_PYTHON_TARGET
elif [ "$(id -u)" -eq 0 ] || "$PYTHON" -c 'import sys; sys.exit(sys.prefix == sys.base_prefix)'; then
    target=$("$PYTHON" -c 'import sysconfig; print(sysconfig.get_path("platlib"))')
else
    target=$("$PYTHON" -c 'import site; print(site.getusersitepackages())')
fi
target=$(realpath -m "$target")

cmake -S . -B build/python -G Ninja -DCMAKE_BUILD_TYPE=Release -DSACO_BUILD_APP=OFF \
      -DSACO_BUILD_TESTS=OFF -DSACO_BUILD_BENCH=OFF -DSACO_BUILD_PYTHON=ON \
      -DPython3_EXECUTABLE="$PYTHON" -DSACO_PYTHON_INSTALL_DIR="$target" >/dev/null
cmake --build build/python -j "$(nproc)" --target saco_python
# A previous install's files go first, so a module removed from the package does not linger.
rm -rf "$target/saco"
cmake --install build/python --component python >/dev/null
(cd / && "$PYTHON" -c 'import saco, sys; print(f"saco {saco.__version__} installed in "
                                                f"{saco.__path__[0]} for {sys.executable}")')
