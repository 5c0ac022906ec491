#!/usr/bin/env bash
# Installs the Python package saco for ${PYTHON:-/usr/bin/python3} (docs/python.md): the missing
# Debian packages (scripts/deps.sh), a build in build/python, then the package folder saco/ into
# the interpreter's own search path, no network beyond the Debian archive and no pip:
#   root, or a virtual environment:  sysconfig's platlib (Debian: /usr/local/lib/python3.X/dist-packages)
#   another user:                    the user site (~/.local/lib/python3.X/site-packages)
# SACO_PYTHON_TARGET=DIR installs into DIR instead (then put DIR on PYTHONPATH).
# SACO_PYTHON_BUILD_DIR=DIR installs the module of an existing saco build in DIR (one with the
# Python module built for PYTHON, e.g. build/release): nothing is installed, configured or built.
# Then it imports the copy it installed (with DIR first on the path for SACO_PYTHON_TARGET) and
# fails when the interpreter would import another copy.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-/usr/bin/python3}
[ -n "${SACO_PYTHON_BUILD_DIR:-}" ] || bash scripts/deps.sh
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

if [ -n "${SACO_PYTHON_BUILD_DIR:-}" ]; then
    build=$SACO_PYTHON_BUILD_DIR
else
    build=build/python
    cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSACO_BUILD_APP=OFF \
          -DSACO_BUILD_TESTS=OFF -DSACO_BUILD_BENCH=OFF -DSACO_BUILD_PYTHON=ON \
          -DPython3_EXECUTABLE="$PYTHON" -DSACO_PYTHON_INSTALL_DIR= >/dev/null
    cmake --build "$build" -j "$(nproc)" --target saco_python
fi
suffix=$("$PYTHON" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))')
if [ ! -f "$build/python/saco/_saco$suffix" ]; then
    echo "error: no $build/python/saco/_saco$suffix: build the target saco_python there for $PYTHON" >&2
    exit 1
fi
# A build configured with SACO_PYTHON_INSTALL_DIR installs there whatever --prefix says.
if grep -q '^SACO_PYTHON_INSTALL_DIR:PATH=.' "$build/CMakeCache.txt" 2>/dev/null; then
    echo "error: $build is configured with SACO_PYTHON_INSTALL_DIR; reconfigure it with -DSACO_PYTHON_INSTALL_DIR=" >&2
    exit 1
fi
# A previous install's files go first, so a module removed from the package does not linger.
rm -rf "$target/saco"
mkdir -p "$target"
cmake --install "$build" --component python --prefix "$target" >/dev/null

# The check imports from a neutral folder, with the target first on the path when it is not
# one of the interpreter's own folders, and names the copy it got.
(cd / && "$PYTHON" - "$target" "${SACO_PYTHON_TARGET:+explicit}" <<'PY'
import os, sys
target, explicit = sys.argv[1], sys.argv[2] == "explicit"
if explicit:
    sys.path.insert(0, target)
import saco
got = os.path.realpath(saco.__path__[0])
want = os.path.realpath(os.path.join(target, "saco"))
if got != want:
    sys.exit(f"error: saco was installed in {want}, but {sys.executable} imports the copy in "
             f"{got} (earlier on sys.path: remove it, or unset PYTHONPATH)")
m = saco.Map([[0, 0], [0, 0]])
assert m.plan((0, 0), (1, 1), planner="astar").status == "solved"
hint = f" (put {target} on PYTHONPATH)" if explicit else ""
print(f"saco {saco.__version__} installed in {got} for {sys.executable}{hint}")
PY
)
