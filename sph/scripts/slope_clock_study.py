#!/usr/bin/python3
"""The thermal clock of the thaw slopes (docs/slope-scenes.md, "The thermal clock").

Runs thermal-only variants of the slope scenes (the heat physics alone on the same geometry,
backward-Euler heat with fixed steps) for a list of candidate readings of the paper's thermal
set-up, and measures at the mid-slope probes MNo1-3 (1.2, 3.0, 4.2 m below the surface):

  first response  the first time the probe's temperature has risen by 0.05 K above its initial
                  -5 degC (linear interpolation between probe records);
  0 degC          the first time the probe's temperature reaches 0 degC (the ice is gone there:
                  the freezing curve has Si = 0 exactly at 0 degC and above).

The paper's clock (section 5.5.2): MNo1 first response 0.72 h, MNo1 ice gone 12.6 h, MNo2 and
MNo3 at 0 degC at 69 h and 125 h.

    /usr/bin/python3 sph/scripts/slope_clock_study.py [--dx 0.6] [--only NAME ...]
        [--casmf build/bin/casmf] [--csv out/clock/study_dx06.csv]

Each candidate's probe history is kept under out/clock/<candidate>_dx<dx>/probes.csv
(the figure script plot_slope_clock.py reads them).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_slope_scenes as mss  # noqa: E402

PAPER = {"MNo1_resp": 0.72, "MNo1_0C": 12.6, "MNo2_0C": 69.0, "MNo3_0C": 125.0}
RISE_K = 0.05


def thermal_only(soil, dx, clock, end_h, dt_s, depth="vertical"):
    """The heat physics of the slope scene (soil, dx) under a clock reading, thermal only."""
    _, full = mss.scene(soil, "full", clock=clock)
    s = {k: full[k] for k in ("dimension", "materials", "bodies", "boundaries", "thermal",
                              "initial")}
    s["name"] = "slope_%s_thermal" % soil
    s["dx_m"] = dx
    s["physics"] = ["thermal"]
    s["materials"] = {k: dict(v) for k, v in full["materials"].items()}
    for m in s["materials"].values():  # the scene is written elsewhere: absolute file paths
        m["file"] = os.path.normpath(os.path.join(mss.OUT, m["file"]))
    s["time"] = {"end_s": end_h * 3600.0, "integrator": "implicit", "dt_s": dt_s,
                 "probe_interval_s": dt_s, "output_times_s": [end_h * 3600.0]}
    s["outputs"] = {"probes": clock_probes(depth)}
    return s


def clock_probes(depth="vertical"):
    """MNo1-3 as fixed points at their depths below the mid-slope surface (x = 27 m).

    depth "vertical": straight down; "normal": along the inward normal of the slope face."""
    import math
    yc = mss.Y_CREST["steep"]
    tan = (yc - mss.Y_TOE) / (mss.X_TOE - mss.X_CREST)
    sin, cos = math.sin(math.atan(tan)), math.cos(math.atan(tan))
    out = []
    x0, y0 = 27.0, mss.surface_y(27.0, yc)
    for k, d in enumerate((1.2, 3.0, 4.2), start=1):
        if depth == "vertical":
            p = [x0, y0 - d]
        else:
            p = [x0 - d * sin, y0 - d * cos]  # the face descends to +x: inward (-sin, -cos)
        out.append({"name": "MNo%d" % k, "at_m": p, "follow": "point"})
    for name, x in (("Crest", 8.4), ("Toe", 51.6)):  # flat ground, for comparison
        for k, d in enumerate((1.2, 3.0, 4.2), start=1):
            out.append({"name": "%s%d" % (name, k), "at_m": [x, mss.surface_y(x, yc) - d],
                        "follow": "point"})
    return out


def crossing(t, v, level):
    """First time v reaches level (linear interpolation); None if it never does."""
    for k in range(1, len(t)):
        if v[k - 1] < level <= v[k]:
            return t[k - 1] + (level - v[k - 1]) * (t[k] - t[k - 1]) / (v[k] - v[k - 1])
    return None


def measure(probes_csv):
    with open(probes_csv) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time"]) / 3600.0 for r in rows]
    out = {}
    T1 = [float(r["MNo1.T_C"]) for r in rows]
    out["MNo1_resp"] = crossing(t, T1, T1[0] + RISE_K)
    for k in (1, 2, 3):  # a 2 K rise (the paper's "responds" read off its plot; see the docs)
        Tk = [float(r["MNo%d.T_C" % k]) for r in rows]
        out["MNo%d_rise2K" % k] = crossing(t, Tk, Tk[0] + 2.0)
    for k in (1, 2, 3):
        out["MNo%d_0C" % k] = crossing(t, [float(r["MNo%d.T_C" % k]) for r in rows], 0.0)
    for p in ("Crest", "Toe"):
        for k in (1, 2, 3):
            c = "%s%d.T_C" % (p, k)
            if c in rows[0]:
                out["%s%d_0C" % (p, k)] = crossing(t, [float(r[c]) for r in rows], 0.0)
    return out


# candidate readings: name -> (clock options for make_slope_scenes.scene, probe depth, remark).
# Runs of the thermal-only problem are exact copies of each other under (conductivities, h, t)
# -> (c/s, h/s, s t); every candidate runs with its own factor, its step and end scaled by 2000/F.
CANDIDATES = {
    "stated": ({}, "vertical", "x 2000, 5 degC held on the detected surface"),
    "stated_normal": ({}, "normal", "x 2000, held, depths normal to the face"),
    "robin_41786": ({"h_W_m2K": 41786.0}, "vertical", "x 2000, Robin h 41786"),
    "robin_13929": ({"h_W_m2K": 13929.0}, "vertical", "x 2000, Robin h 13929"),
    "robin_4643": ({"h_W_m2K": 4643.0}, "vertical", "x 2000, Robin h 4643"),
    "clock06": ({"factor": 200.0, "h_W_m2K": 970.0}, "vertical", "x 200, Robin h 970 (dx 0.6 fit)"),
    "clock": ({"factor": 240.0, "h_W_m2K": 820.0}, "vertical", "x 240, Robin h 820 (dx 0.3 fit)"),
}

def run(casmf, scene, out_dir):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, "scene.json")
    with open(path + ".tmp", "w") as f:
        json.dump(scene, f, indent=1)
    os.replace(path + ".tmp", path)
    t0 = time.time()
    r = subprocess.run([casmf, "sph", path, "--out", out_dir, "--quiet", "--threads", "1"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("slope_clock_study: %s failed (%d): %s" % (path, r.returncode, r.stderr[-2000:]))
    return time.time() - t0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dx", type=float, default=0.6)
    ap.add_argument("--soil", default="clay")
    ap.add_argument("--end-h", type=float, default=17.0, help="end at factor 2000 (h)")
    ap.add_argument("--dt-s", type=float, default=60.0, help="step at factor 2000 (s)")
    ap.add_argument("--only", nargs="*")
    ap.add_argument("--casmf", default="build/bin/casmf")
    ap.add_argument("--root", default="out/clock")
    ap.add_argument("--csv")
    a = ap.parse_args()
    rows = []
    for name, (clock, depth, remark) in CANDIDATES.items():
        if a.only and name not in a.only:
            continue
        scale = 2000.0 / clock.get("factor", 2000.0)
        sc = thermal_only(a.soil, a.dx, clock, a.end_h * scale, a.dt_s * scale, depth)
        d = os.path.join(a.root, "%s_%s_dx%g" % (name, a.soil, a.dx))
        wall = run(a.casmf, sc, d)
        m = measure(os.path.join(d, "probes.csv"))
        rows.append(dict(name=name, remark=remark, wall_s=round(wall, 1), **m))
        f = lambda v: "> %g" % (a.end_h * scale) if v is None else "%.2f" % v
        print("%-14s resp %s | 2K %s %s %s | MNo1 %s | MNo2 %s | MNo3 %s  (%.0f s)  %s" % (
            name, f(m["MNo1_resp"]), f(m["MNo1_rise2K"]), f(m["MNo2_rise2K"]),
            f(m["MNo3_rise2K"]), f(m["MNo1_0C"]), f(m["MNo2_0C"]), f(m["MNo3_0C"]), wall,
            remark), flush=True)
        print("    flat: " + " ".join("%s %s" % (k, f(v)) for k, v in m.items()
                                     if k.startswith(("Crest", "Toe"))), flush=True)
    if a.csv:
        os.makedirs(os.path.dirname(a.csv) or ".", exist_ok=True)
        with open(a.csv + ".tmp", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
        os.replace(a.csv + ".tmp", a.csv)


if __name__ == "__main__":
    main()
