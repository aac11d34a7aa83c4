#!/usr/bin/python3
"""Field snapshots of a coupled SPH run (the manner of the paper's Figs. 22-26).

plot_fields.py RUN_DIR [--fields T_C,eq_p,pl_Pa,p_star_Pa] [--max 4] [--width 11]
Reads particles.pvd and its VTU files (real particles only: kind 0) and writes one figure per
field, fields_<field>.png: one panel per output time (at most --max, spread over the run), the
panels stacked for a domain wider than tall (side by side otherwise), each --width inches along
the domain's long side so that a shear band a few particles wide is visible; particles are drawn
as squares of the lattice spacing, on one colour scale for all times."""
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {"T_C": "T (degC)", "eq_p": "equivalent plastic strain", "pl_Pa": "pl (kPa)",
          "p_star_Pa": "p* (kPa)", "uy_m": "uy (m)", "ux_m": "ux (m)", "Si": "Si",
          "pi_Pa": "pi (kPa)", "q_Pa": "q (kPa)"}
SCALE = {"pl_Pa": 1e-3, "p_star_Pa": 1e-3, "pi_Pa": 1e-3, "q_Pa": 1e-3}


def read_vtu(path):
    t = open(path).read()
    d = {}
    for m in re.finditer(r'Name="(\w+)" format="ascii">\n(.*?)</DataArray>', t, re.S):
        d[m.group(1)] = np.array(m.group(2).split(), float)
    pts = re.search(r'NumberOfComponents="3" format="ascii">\n(.*?)</DataArray>', t, re.S)
    p = np.array(pts.group(1).split(), float).reshape(-1, 3)
    return d, p


def options(argv):
    o = {"fields": ["T_C", "eq_p", "pl_Pa", "p_star_Pa"], "max": 4, "width": 11.0}
    for k, a in enumerate(argv):
        if a == "--fields":
            o["fields"] = argv[k + 1].split(",")
        if a == "--max":
            o["max"] = int(argv[k + 1])
        if a == "--width":
            o["width"] = float(argv[k + 1])
    return o


def lattice_spacing(p):
    """The smallest distinct coordinate step of the first snapshot (the fill lattice)."""
    steps = []
    for c in (0, 1):
        u = np.unique(np.round(p[:, c], 9))
        if len(u) > 1:
            steps.append(np.min(np.diff(u)))
    return min(steps) if steps else 1.0


def real_of(data, n):
    """Real particles: kind 0 (coupled runs), mode 0 (mechanical runs), else all."""
    for key in ("kind", "mode"):
        if key in data:
            return data[key] == 0
    return np.ones(n, bool)


def one_field(d, f, snaps, dx, width):
    real = [real_of(s[1], len(s[2])) for s in snaps]
    pts = np.vstack([s[2][r, :2] for s, r in zip(snaps, real)])
    lo_x, lo_y = pts.min(axis=0) - dx
    hi_x, hi_y = pts.max(axis=0) + dx
    W, H = hi_x - lo_x, hi_y - lo_y
    n = len(snaps)
    stacked = W >= H
    pw = width if stacked else max(width * W / H, 1.2)  # panel size (in)
    ph = max(width * H / W, 1.2) if stacked else width
    rows, cols = (n, 1) if stacked else (1, n)
    fig, ax = plt.subplots(rows, cols, figsize=(cols * pw + 1.6, rows * (ph + 0.45) + 0.5),
                           squeeze=False, layout="constrained")
    axes = ax[:, 0] if stacked else ax[0]
    sc = SCALE.get(f, 1.0)
    vals = [s[1][f][r] * sc for s, r in zip(snaps, real)]
    lo = min(v.min() for v in vals)
    hi = max(v.max() for v in vals)
    if hi <= lo:
        hi = lo + 1e-12
    side_pt = dx * pw * 72.0 / W  # the lattice spacing in points
    im = None
    for a, (t, data, p), r, v in zip(axes, snaps, real, vals):
        im = a.scatter(p[r, 0], p[r, 1], c=v, s=side_pt ** 2, marker="s", linewidths=0,
                       vmin=lo, vmax=hi, cmap="coolwarm" if f == "T_C" else "viridis")
        a.set_xlim(lo_x, hi_x)
        a.set_ylim(lo_y, hi_y)
        a.set_aspect("equal")
        a.tick_params(labelsize=7)
        a.set_title("t = %.3g h" % (t / 3600.0) if t > 7200 else "t = %.3g s" % t, fontsize=9)
    fig.colorbar(im, ax=list(axes), label=LABELS.get(f, f), shrink=0.9)
    fig.suptitle("%s: %s" % (os.path.basename(os.path.normpath(d)), LABELS.get(f, f)))
    tmp = os.path.join(d, ".fields_%s.tmp.png" % f)
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, os.path.join(d, "fields_%s.png" % f))


def main(argv):
    d = argv[0]
    o = options(argv[1:])
    pvd = open(os.path.join(d, "particles.pvd")).read()
    sets = [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)" part="0" file="([^"]+)"', pvd)]
    if not sets:
        return
    if len(sets) > o["max"]:
        idx = np.linspace(0, len(sets) - 1, o["max"]).round().astype(int)
        sets = [sets[i] for i in idx]
    snaps = [(t, *read_vtu(os.path.join(d, f))) for t, f in sets]
    first = snaps[0]
    dx = lattice_spacing(first[2][real_of(first[1], len(first[2]))])
    for f in o["fields"]:
        if f in first[1]:
            one_field(d, f, snaps, dx, o["width"])


if __name__ == "__main__":
    main(sys.argv[1:])
