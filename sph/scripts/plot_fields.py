#!/usr/bin/python3
"""Field snapshots of a coupled SPH run (the manner of the paper's Figs. 22-26).

plot_fields.py RUN_DIR [--fields T_C,eq_p,pl_Pa,p_star_Pa] [--max 6]
Reads particles.pvd and its VTU files (real particles only: kind 0) and writes fields.png: one
row per field, one column per output time (at most --max, spread over the run), particles
drawn as squares of the lattice spacing, coloured on one scale per field."""
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABELS = {"T_C": "T (degC)", "eq_p": "equivalent plastic strain", "pl_Pa": "pl (kPa)",
          "p_star_Pa": "p* (kPa)", "uy_m": "uy (m)", "ux_m": "ux (m)", "Si": "Si", "pi_Pa": "pi (kPa)"}
SCALE = {"pl_Pa": 1e-3, "p_star_Pa": 1e-3, "pi_Pa": 1e-3}


def read_vtu(path):
    t = open(path).read()
    d = {}
    for m in re.finditer(r'Name="(\w+)" format="ascii">\n(.*?)</DataArray>', t, re.S):
        d[m.group(1)] = np.array(m.group(2).split(), float)
    pts = re.search(r'NumberOfComponents="3" format="ascii">\n(.*?)</DataArray>', t, re.S)
    p = np.array(pts.group(1).split(), float).reshape(-1, 3)
    return d, p


def main(argv):
    d = argv[0]
    fields = ["T_C", "eq_p", "pl_Pa", "p_star_Pa"]
    nmax = 6
    for k, a in enumerate(argv):
        if a == "--fields":
            fields = argv[k + 1].split(",")
        if a == "--max":
            nmax = int(argv[k + 1])
    pvd = open(os.path.join(d, "particles.pvd")).read()
    sets = [(float(t), f) for t, f in re.findall(r'timestep="([^"]+)" part="0" file="([^"]+)"', pvd)]
    if len(sets) > nmax:
        idx = np.linspace(0, len(sets) - 1, nmax).round().astype(int)
        sets = [sets[i] for i in idx]
    snaps = [(t, *read_vtu(os.path.join(d, f))) for t, f in sets]
    fields = [f for f in fields if f in snaps[0][1]]
    fig, ax = plt.subplots(len(fields), len(snaps), figsize=(3.2 * len(snaps), 2.6 * len(fields)),
                           squeeze=False)
    for r, f in enumerate(fields):
        sc = SCALE.get(f, 1.0)
        vals = [s[1][f][s[1]["kind"] == 0] * sc for s in snaps]
        lo = min(v.min() for v in vals)
        hi = max(v.max() for v in vals)
        if hi <= lo:
            hi = lo + 1e-12
        for c, (t, data, p) in enumerate(snaps):
            real = data["kind"] == 0
            a = ax[r][c]
            im = a.scatter(p[real, 0], p[real, 1], c=data[f][real] * sc, s=2, marker="s",
                           vmin=lo, vmax=hi, cmap="viridis" if f != "T_C" else "coolwarm")
            a.set_aspect("equal")
            a.set_xticks([])
            a.set_yticks([])
            if r == 0:
                a.set_title("t = %.3g h" % (t / 3600.0) if t > 7200 else "t = %.3g s" % t,
                            fontsize=9)
        fig.colorbar(im, ax=list(ax[r]), label=LABELS.get(f, f), shrink=0.9)
    tmp = os.path.join(d, ".fields.tmp.png")
    fig.savefig(tmp, dpi=100)
    os.replace(tmp, os.path.join(d, "fields.png"))


if __name__ == "__main__":
    main(sys.argv[1:])
