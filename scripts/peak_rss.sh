#!/usr/bin/env bash
# Peak resident memory of `cosim run` on straight paths of 10, 100 and 1000 m driven at 1 m/s
# (dt = 1 ms: about 12 000, 102 000 and 1 002 000 samples), read by GNU time. Prints a Markdown
# table. Usage: scripts/peak_rss.sh [path/to/cosim]   (default: target/debug/cosim)
set -euo pipefail
cd "$(dirname "$0")/.."
cosim=${1:-target/debug/cosim}
command -v /usr/bin/time >/dev/null || { echo "needs GNU time (/usr/bin/time; Debian package time)"; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| path | samples | peak RSS | timeseries.csv | wall |"
echo "|---|---|---|---|---|"
for length in 10 100 1000; do
    cat > "$work/line$length.toml" <<TOML
name = "line$length"
[robot]
urdf = "$PWD/urdf/ddmr.urdf"
[friction]
mu = 0.355
[trajectory]
points_m = [[0.0, 0.0], [$((length / 3)).0, 0.0], [$((2 * length / 3)).0, 0.0], [$length.0, 0.0]]
cruise_speed_mps = 1.0
accel_limit_mps2 = 0.5
TOML
    # Exit 1 (a gate fails: a long open path drifts past the track's default bound) is a result.
    status=0
    /usr/bin/time -f "%M %e" -o "$work/time" "$cosim" run "$work/line$length.toml" --out "$work/out$length" >/dev/null || status=$?
    [ "$status" -le 1 ] || { echo "cosim run exited with $status"; exit "$status"; }
    read -r rss_kb wall_s < <(tail -n 1 "$work/time")
    samples=$(( $(wc -l < "$work/out$length/timeseries.csv") - 1 ))
    csv_mb=$(( $(stat -c %s "$work/out$length/timeseries.csv") / 1000000 ))
    echo "| $length m | $samples | $(( rss_kb / 1024 )) MiB | $csv_mb MB | $wall_s s |"
done
