#!/usr/bin/env bash
# Installs the Debian packages saco needs to build and test, when they are missing.
set -euo pipefail

packages=(g++ cmake ninja-build pkg-config libcli11-dev nlohmann-json3-dev libgtest-dev
          libgmock-dev libbenchmark-dev libcairo2-dev libpng-dev libyaml-cpp-dev
          libcpp-httplib-dev)
# The Python package saco (python/, docs/python.md) for Debian's /usr/bin/python3.
packages+=(python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest
           python3-matplotlib python3-distributed)
# `pip install --no-build-isolation .` in a virtual environment (pyproject.toml): the build
# backend (setuptools, wheel) and venv with the pip it seeds.
packages+=(python3-setuptools python3-wheel python3-venv)

# The locale tests need a locale with a decimal comma (they skip without one).
packages+=(locales)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        missing+=("$p")
    fi
done
# de_DE.UTF-8 (decimal comma) for the locale tests: generated once, by localedef.
need_locale=0
locale -a 2>/dev/null | grep -qix 'de_DE.utf8' || need_locale=1
[ ${#missing[@]} -eq 0 ] && [ $need_locale -eq 0 ] && exit 0

if [ "$(id -u)" -eq 0 ]; then
    sudo=()
elif command -v sudo >/dev/null 2>&1; then
    sudo=(sudo)
elif [ ${#missing[@]} -eq 0 ]; then
    echo "saco: no de_DE.UTF-8 locale and no root rights to make it: the locale tests skip" >&2
    exit 0
else
    echo "error: missing packages (${missing[*]}) and no root rights to install them" >&2
    exit 1
fi
if [ ${#missing[@]} -gt 0 ]; then
    echo "saco: installing missing Debian packages: ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    "${sudo[@]}" apt-get update -qq
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ! locale -a 2>/dev/null | grep -qix 'de_DE.utf8'; then
    echo "saco: generating the de_DE.UTF-8 locale (for the locale tests)" >&2
    "${sudo[@]}" localedef -i de_DE -f UTF-8 de_DE.UTF-8 ||
        echo "saco: could not generate de_DE.UTF-8: the locale tests skip" >&2
fi
