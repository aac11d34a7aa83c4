#!/usr/bin/env python3
"""The 2D freezing section with seepage (data/scenes/freezing_seepage_2d.json) against its
no-flow run (freezing_seepage_2d_noflow.json), with the convergence in dx and dt
(docs/sph-hydraulic-results.md, "Freezing above a seeping aquifer").

The answer is the frozen depth, the depth below the surface of the 0 degC isotherm, on the
vertical profiles x = 0.5, 1.0 and 1.5 m at 2, 5 and 10 days (linear interpolation between the
profile points). Runs one at a time on one thread; scenes are written to OUT_DIR.

usage: freezing_seepage_study.py CASMF_BINARY OUT_DIR [group ...]
groups: flow (flow and no-flow at dx 0.05), dx (0.1, 0.05, 0.025 with and without flow),
dt (cfl and |dT| cap scaled together at dx 0.05)
"""
import csv
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "..", "data", "scenes")
DAYS = (2, 5, 10)
XS = ("x050", "x100", "x150")


def scene(flow, cfl=0.1, cap=0.25):
    name = "freezing_seepage_2d" + ("" if flow else "_noflow")
    with open(os.path.join(SCENES, name + ".json")) as f:
        s = json.load(f)
    s["time"]["cfl"] = cfl
    s["time"]["max_dT_K"] = cap
    return s


def frozen_depth(points):
    """Depth below y = 1 m of the first 0 degC crossing from the surface down."""
    pts = sorted(points, key=lambda p: -p[0])
    for (y0, t0), (y1, t1) in zip(pts, pts[1:]):
        if t0 < 0.0 <= t1:
            return 1.0 - (y0 + (0.0 - t0) * (y1 - y0) / (t1 - t0))
    return 0.0 if pts[0][1] >= 0.0 else 1.0


def depths(out):
    prof = {}
    with open(os.path.join(out, "profiles.csv")) as f:
        for r in csv.DictReader(f):
            key = (r["profile"], round(float(r["time"]) / 86400.0))
            prof.setdefault(key, []).append((float(r["y"]), float(r["T_C"])))
    return {k: frozen_depth(v) for k, v in prof.items() if k[0] in XS and k[1] in DAYS}


def run(binary, out_dir, label, s, dx):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, label + ".json")
    with open(path, "w") as f:
        json.dump(s, f, indent=1)
    out = os.path.join(out_dir, label)
    cmd = ["nice", "-n", "10", binary, "sph", path, "--out", out, "--quiet", "--dx", str(dx)]
    t0 = time.time()
    subprocess.run(cmd, env=dict(os.environ, OMP_NUM_THREADS="1"), check=True,
                   stdout=subprocess.DEVNULL)
    wall = time.time() - t0
    with open(os.path.join(out, "summary.json")) as f:
        steps = json.load(f)["steps"]
    d = depths(out)
    cells = " ".join(f"{d[(x, 10)]:.4f}" for x in XS)
    early = " ".join(f"{d[(x, 2)]:.4f}" for x in XS)
    print(f"| {label} | {dx} | {s['time']['cfl']} | {s['time']['max_dT_K']} | {steps} | "
          f"{early} | {cells} | {wall:.0f} |", flush=True)
    return d


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary, out_dir = sys.argv[1], sys.argv[2]
    groups = sys.argv[3:] or ["flow", "dx", "dt"]
    print("| run | dx (m) | cfl | max_dT_K | steps | depth 2 d at x 0.5/1.0/1.5 (m) | "
          "depth 10 d at x 0.5/1.0/1.5 (m) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for g in groups:
        if g == "flow":
            for flow in (True, False):
                run(binary, out_dir, "flow" if flow else "noflow", scene(flow), 0.05)
        elif g == "dx":
            for dx in (0.1, 0.05, 0.025):
                for flow in (True, False):
                    label = f"{'flow' if flow else 'noflow'}_dx{dx}"
                    run(binary, out_dir, label, scene(flow), dx)
        elif g == "dt":
            for f in (2.0, 1.0, 0.5, 0.25):
                run(binary, out_dir, f"flow_dt{f}", scene(True, 0.1 * f, 0.25 * f), 0.05)
    return 0


if __name__ == "__main__":
    sys.exit(main())
