#!/usr/bin/env python3
"""Prints the rapier-vs-MuJoCo table of docs/mujoco.md from the confirm.json that
`cosim check --confirm --out DIR` writes (default DIR: out/check):

    eval "$(scripts/install-mujoco.sh)"
    cargo run --features mujoco -- check --confirm --out out/check
    scripts/mujoco-table.py out/check/confirm.json
"""
import json
import sys

path = sys.argv[1] if len(sys.argv) > 1 else "out/check/confirm.json"
d = json.load(open(path))
print("| scenario | engine slip (rapier / MuJoCo) | onset Δ s (L / R) | slip IoU (L / R) "
      "| normal RMS Δ N (L / R / casters) | lateral RMS Δ N (L / R) | final position Δ m "
      "| final error m (rapier / MuJoCo) | steps/s (rapier / MuJoCo) | agree |")
print("|---|---|---|---|---|---|---|---|---|---|")


def f(x, p=3):
    return "–" if x is None else f"{x:.{p}f}"


for name, c in d.items():
    if "error" in c:
        print(f"| {name} | MuJoCo: {c['error']} | | | | | | | | no |")
        continue
    w = c["wheels"]
    slip = " / ".join("yes" if s else "no" for s in c["engine_slip"])
    print(
        f"| {name} | {slip} | {f(w[0]['onset_difference_s'])} / {f(w[1]['onset_difference_s'])} "
        f"| {f(w[0]['iou'], 2)} / {f(w[1]['iou'], 2)} "
        f"| {w[0]['normal_rms_difference_n']:.3f} / {w[1]['normal_rms_difference_n']:.3f} / "
        f"{c['caster_normal_rms_difference_n']:.3f} "
        f"| {w[0]['lateral_rms_difference_n']:.3f} / {w[1]['lateral_rms_difference_n']:.3f} "
        f"| {c['final_position_difference_m']:.4f} "
        f"| {c['final_position_error_m'][0]:.4f} / {c['final_position_error_m'][1]:.4f} "
        f"| {c['steps_per_s'][0]:.0f} / {c['steps_per_s'][1]:.0f} "
        f"| {'yes' if c['agree'] else 'no'} |"
    )
