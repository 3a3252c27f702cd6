#!/usr/bin/env bash
# Installs the MuJoCo shared library that the `mujoco` cargo feature links (through mujoco-rs),
# from MuJoCo's PyPI wheel of exactly the version mujoco-rs binds, and prints the environment to
# export:
#
#   eval "$(scripts/install-mujoco.sh)"         # then: cargo test --features mujoco
#
# The wheel (a zip) ships `mujoco/libmujoco.so.<version>` and `mujoco/include/`; mujoco-rs's
# build script wants a folder holding a file named exactly `libmujoco.so`
# (MUJOCO_DYNAMIC_LINK_DIR), and the binary finds the library at run time through
# LD_LIBRARY_PATH. The version is read from Cargo.lock's mujoco-rs (`X+mj-<version>`), so the
# two cannot drift apart; mujoco-rs also checks the library's version at run time.
#
# Cache: $MUJOCO_CACHE_DIR (default ~/.cache/cosim/mujoco); a second run downloads nothing.
# Needs: python3 with pip (to download from PyPI), unzip or python3's zipfile. Only stdout
# carries the export lines; progress goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/.."

version=${MUJOCO_VERSION:-$(sed -n '/^name = "mujoco-rs"$/{n;s/^version = ".*+mj-\(.*\)"$/\1/p}' Cargo.lock)}
if [ -z "$version" ]; then
    echo "install-mujoco: no mujoco-rs in Cargo.lock (set MUJOCO_VERSION)" >&2
    exit 2
fi
cache=${MUJOCO_CACHE_DIR:-$HOME/.cache/cosim/mujoco}
dir="$cache/$version"
lib="$dir/mujoco/libmujoco.so.$version"

if [ ! -f "$lib" ]; then
    mkdir -p "$dir"
    tmp=$(mktemp -d "$dir/.download-XXXXXX")
    trap 'rm -rf "$tmp"' EXIT
    echo "install-mujoco: downloading MuJoCo $version's wheel from PyPI into $dir" >&2
    # Any CPython wheel for this platform carries the same C library; ask for a manylinux x86_64
    # binary of this interpreter's version (pip never builds one: --only-binary).
    python3 -m pip download --quiet --disable-pip-version-check --no-deps --only-binary=:all: \
        --dest "$tmp" "mujoco==$version" >&2
    wheel=$(ls "$tmp"/mujoco-"$version"-*.whl)
    python3 - "$wheel" "$tmp/unpacked" <<'EOF'
import sys, zipfile
with zipfile.ZipFile(sys.argv[1]) as z:
    names = [n for n in z.namelist() if n.startswith("mujoco/libmujoco.so") or n.startswith("mujoco/include/")]
    z.extractall(sys.argv[2], names)
EOF
    [ -f "$tmp/unpacked/mujoco/libmujoco.so.$version" ] || {
        echo "install-mujoco: the wheel holds no mujoco/libmujoco.so.$version" >&2
        exit 1
    }
    rm -rf "$dir/mujoco"
    mv "$tmp/unpacked/mujoco" "$dir/mujoco"
fi
ln -sfn "libmujoco.so.$version" "$dir/mujoco/libmujoco.so"
echo "install-mujoco: MuJoCo $version at $dir/mujoco" >&2
echo "export MUJOCO_DYNAMIC_LINK_DIR=$dir/mujoco"
echo "export LD_LIBRARY_PATH=$dir/mujoco\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
