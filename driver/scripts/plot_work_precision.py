#!/usr/bin/python3
"""Log-log work-precision figure of `casmf bench path`: DIR/work_precision.csv -> DIR/*.png."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "work_precision.csv"))))
fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
for ax, key in zip(axs, ("max_err_q", "max_err_ev")):
    for method, mk in (("implicit", "o-"), ("explicit", "s--")):
        sel = [r for r in rows if r["method"] == method and float(r[key]) > 0]
        pts = [(float(r["wall_time_s"]), float(r[key])) for r in sel]
        if pts:
            ax.loglog([p[0] for p in pts], [p[1] for p in pts], mk, label=method)
            for r, p in zip(sel, pts):  # increments per stage, or the explicit tolerance
                text = r["increments_per_stage"] if method == "implicit" else r["tolerance"]
                ax.annotate(text, p, textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(key.replace("_", " ") + " (relative to CVODE, rtol 1e-10)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(d, "work_precision.png"), dpi=130)
