#!/usr/bin/python3
"""Monitoring time series of a coupled SPH run: probes.png from probes.csv, one panel per
field (displacements, T, Si, pl, pi), one line per probe that carries the field."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = [("ux_m", "ux (m)", 1.0), ("uy_m", "uy (m)", 1.0), ("T_C", "T (degC)", 1.0),
          ("Si", "Si", 1.0), ("pl_Pa", "pl (kPa)", 1e-3), ("pi_Pa", "pi (kPa)", 1e-3)]


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "probes.csv"))))
    if not rows:
        return
    cols = list(rows[0].keys())
    probes = sorted({c.rsplit(".", 1)[0] for c in cols if c != "time"},
                    key=lambda n: cols.index(n + "." + cols[1].rsplit(".", 1)[1]))
    t = [float(r["time"]) for r in rows]
    hours = t[-1] > 7200
    tt = [x / 3600.0 for x in t] if hours else t
    present = [f for f in FIELDS if any(p + "." + f[0] in cols for p in probes)]
    fig, ax = plt.subplots(1, len(present), figsize=(4 * len(present), 3.5), squeeze=False)
    for a, (f, label, sc) in zip(ax[0], present):
        for p in probes:
            c = p + "." + f
            if c in cols:
                a.plot(tt, [float(r[c]) * sc for r in rows], label=p, lw=1)
        a.set_xlabel("t (h)" if hours else "t (s)")
        a.set_ylabel(label)
    ax[0][0].legend(fontsize=7)
    fig.tight_layout()
    tmp = os.path.join(d, ".probes.tmp.png")
    fig.savefig(tmp, dpi=100)
    os.replace(tmp, os.path.join(d, "probes.png"))


if __name__ == "__main__":
    main(sys.argv[1])
