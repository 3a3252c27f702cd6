#!/usr/bin/env bash
# Installs xacro (ROS's own implementation, from PyPI) for the robot files that need it, into a
# virtual environment of its own, and prints the environment to export:
#
#   eval "$(scripts/install-xacro.sh)"          # then: cargo test, cosim inspect robot.urdf.xacro
#
# cosim runs the executable named by COSIM_XACRO, else `xacro` on PATH (a user can just
# `pip install xacro`). cosim supplies $(find PKG) itself (a stand-in for ROS's package index
# over its package roots), so nothing from ROS is needed.
#
# Cache: $XACRO_CACHE_DIR (default ~/.cache/cosim/xacro); a second run downloads nothing.
# Needs: python3 with venv and pip. Only stdout carries the export line; progress goes to stderr.
set -euo pipefail

version=${XACRO_VERSION:-2.2.0}
cache=${XACRO_CACHE_DIR:-$HOME/.cache/cosim/xacro}
venv="$cache/$version"
exe="$venv/bin/xacro"

if ! "$venv/bin/python" -c "import xacro" >/dev/null 2>&1 || [ ! -x "$exe" ]; then
    echo "install-xacro: installing xacro $version from PyPI into $venv" >&2
    rm -rf "$venv"
    mkdir -p "$cache"
    python3 -m venv "$venv" >&2
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "xacro==$version" >&2
fi
[ -x "$exe" ] || {
    echo "install-xacro: $exe was not installed" >&2
    exit 1
}
echo "install-xacro: xacro $version at $exe" >&2
echo "export COSIM_XACRO=$exe"
