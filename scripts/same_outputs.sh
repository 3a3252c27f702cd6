#!/usr/bin/env bash
# Byte-identity check of a refactor: run every shipped scenario, a sweep and `findings` with one
# binary into one folder; run it for the binary before and after, then compare the folders:
#   scripts/same_outputs.sh /tmp/cosim-before /tmp/out-before
#   scripts/same_outputs.sh target/debug/cosim /tmp/out-after
#   diff -r -x timings.json -x recording.rrd -x '*.stdout' -x '*.stderr' /tmp/out-before /tmp/out-after
#   for f in /tmp/out-before/*.std*; do diff <(scripts/same_outputs.sh --mask "$f") \
#     <(scripts/same_outputs.sh --mask "/tmp/out-after/${f##*/}") || echo "differs: $f"; done
# (`timings.json` holds wall-clock times and `recording.rrd` its own time stamps; `--mask` prints
# a captured stdout with the output folder and the wall times and rates masked.)
set -u
if [ "${1:-}" = --mask ]; then
  sed -E 's#/tmp/out-[a-z]+#OUT#g; s/[0-9.]+ steps\/s/N steps\/s/; s/steps in [0-9.]+ s/steps in T s/;
    s/\([0-9.]+ s\)$/(T s)/; s/in [0-9.]+ s/in T s/' "$2"
  exit 0
fi
bin=$(realpath "$1"); out=$2
mkdir -p "$out"
for s in scenarios/*.toml; do
  n=$(basename "$s" .toml)
  nice "$bin" run "$s" --out "$out/run/$n" --force >"$out/run_$n.stdout" 2>"$out/run_$n.stderr"
  echo "exit $?" >>"$out/run_$n.stdout"
done
nice "$bin" sweep scenarios/paper.toml --vary speed=0.1:0.3:0.1 --vary mu=0.2,0.355 --out "$out/sweep" --force \
  >"$out/sweep.stdout" 2>"$out/sweep.stderr"; echo "exit $?" >>"$out/sweep.stdout"
nice "$bin" findings --out "$out/findings.md" --force >"$out/findings.stdout" 2>"$out/findings.stderr"
echo "exit $?" >>"$out/findings.stdout"
nice "$bin" check --out "$out/check" --force >"$out/check.stdout" 2>"$out/check.stderr"; echo "exit $?" >>"$out/check.stdout"
nice "$bin" profile scenarios/paper_fastest.toml --out "$out/profile" --force >"$out/profile.stdout" 2>"$out/profile.stderr"
echo "exit $?" >>"$out/profile.stdout"
for s in scenarios/paper.toml scenarios/s_bend_slip.toml; do
  n=$(basename "$s" .toml)
  nice "$bin" inspect "$s" >"$out/inspect_$n.stdout" 2>&1
  nice "$bin" path "$s" --out "$out/path/$n" --force >"$out/path_$n.stdout" 2>&1
done
