#!/usr/bin/env bash
# Renders a recording headless to a PNG, the way a person sees it when the viewer opens.
#
#   scripts/screenshot.sh out/paper/recording.rrd /tmp/paper.png [WIDTHxHEIGHT]
#
# Needs (Debian): apt-get install -y xvfb mesa-vulkan-drivers libvulkan1 (and xdotool, optional:
# it moves the pointer off the views so no hover tooltip shows)
# and the viewer of the pinned SDK: python3 -m venv /tmp/rr && /tmp/rr/bin/pip install rerun-sdk==0.36.3
# (RERUN=/path/to/rerun overrides the viewer binary). Not part of `cargo test` or CI.
#
# The viewer renders through Mesa's software Vulkan; the PNG is written at 2x the window size
# after about 10 s. rerun 0.36.3 then panics on exit (code 102): a written PNG is success.
set -euo pipefail

if [ $# -lt 2 ]; then
    echo "usage: $0 RECORDING.rrd OUT.png [WIDTHxHEIGHT]" >&2
    exit 2
fi
rrd=$1
png=$2
size=${3:-1600x1000}
rerun_bin=${RERUN:-/tmp/rr/bin/rerun}
display=${DISPLAY_NUM:-}

[ -f "$rrd" ] || { echo "no such recording: $rrd" >&2; exit 2; }
command -v "$rerun_bin" >/dev/null || { echo "no rerun viewer at $rerun_bin (set RERUN)" >&2; exit 2; }
command -v Xvfb >/dev/null || { echo "Xvfb missing: apt-get install -y xvfb mesa-vulkan-drivers libvulkan1" >&2; exit 2; }

# A private X server on the first free display number (unless DISPLAY_NUM names a running one).
xvfb_pid=""
if [ -z "${DISPLAY_NUM:-}" ]; then
    n=99
    while [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ]; do n=$((n + 1)); done
    display=":$n"
    Xvfb "$display" -screen 0 "${size}x24" -nolisten tcp >/dev/null 2>&1 &
    xvfb_pid=$!
    for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$n" ] && break; sleep 0.1; done
fi
cleanup() {
    if [ -n "$xvfb_pid" ]; then
        kill "$xvfb_pid" 2>/dev/null || true
        wait "$xvfb_pid" 2>/dev/null || true
    fi
}
trap cleanup EXIT

rm -f "$png"
set +e
DISPLAY=$display timeout 120 "$rerun_bin" "$rrd" --screenshot-to "$png" --window-size "$size" >/dev/null 2>&1 &
viewer_pid=$!
# The pointer starts at the screen's centre, where a hover tooltip would cover a view: once the
# window is up, move it to the top bar.
if command -v xdotool >/dev/null; then
    for _ in 1 2 3 4 5 6; do
        sleep 1
        DISPLAY=$display xdotool mousemove 400 4 >/dev/null 2>&1 || true
    done
fi
wait "$viewer_pid"
code=$?
set -e
if [ -s "$png" ]; then
    echo "wrote $png (viewer exit code $code; 0.36.3 exits 102 after the screenshot)"
else
    echo "no screenshot written (viewer exit code $code)" >&2
    exit 1
fi
