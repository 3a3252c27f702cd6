#!/usr/bin/env bash
# Byte-identity check of a refactor: run every shipped scenario, a sweep and `findings` with one
# binary into one folder; run it for the binary before and after, then compare the folders:
#   scripts/same_outputs.sh /tmp/cosim-before /tmp/out-before
#   scripts/same_outputs.sh target/debug/cosim /tmp/out-after
#   diff -r -x timings.json -x recording.rrd /tmp/out-before /tmp/out-after
# (`timings.json` holds wall-clock times and `recording.rrd` its own time stamps.)
set -u
bin=$(realpath "$1"); out=$2
mkdir -p "$out"
for s in scenarios/*.toml; do
  n=$(basename "$s" .toml)
  nice "$bin" run "$s" --out "$out/run/$n" --force >"$out/run_$n.stdout" 2>"$out/run_$n.stderr"
  echo "exit $?" >>"$out/run_$n.stdout"
done
nice "$bin" sweep scenarios/paper.toml --vary speed=0.1:0.3:3 --out "$out/sweep" --force \
  >"$out/sweep.stdout" 2>"$out/sweep.stderr"; echo "exit $?" >>"$out/sweep.stdout"
nice "$bin" findings --out "$out/findings.md" --force >"$out/findings.stdout" 2>"$out/findings.stderr"
echo "exit $?" >>"$out/findings.stdout"
nice "$bin" check scenarios >"$out/check.stdout" 2>"$out/check.stderr"; echo "exit $?" >>"$out/check.stdout"
for s in scenarios/paper.toml scenarios/s_bend_slip.toml; do
  n=$(basename "$s" .toml)
  nice "$bin" inspect "$s" >"$out/inspect_$n.stdout" 2>&1
  nice "$bin" path "$s" --out "$out/path/$n" --force >"$out/path_$n.stdout" 2>&1
done
