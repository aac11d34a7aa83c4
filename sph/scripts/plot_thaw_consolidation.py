#!/usr/bin/python3
"""u(X) / (gamma' X) against R: the closed form of Morgenstern and Nixon, 1 / (1 + 1/(2 R^2)),
and the SPH thaw columns (the u(X) rows of `casmf verify --only sph_thaw_columns`, verify.csv).
docs/thaw-mechanism.md section 14.

usage: plot_thaw_consolidation.py VERIFY_CSV OUT_PNG [GAMMA_BUOYANT_N_M3]
"""
import csv
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def measured(path, gamma):
    pts = []
    name_re = re.compile(r"u\(X\) rel\. t = ([0-9.eE+-]+) s \(X = ([0-9.eE+-]+) m\)")
    note_re = re.compile(r"R = ([0-9.eE+-]+), dx = ([0-9.eE+-]+) m, u ([0-9.eE+-]+|nan|-nan) Pa")
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            m = name_re.search(row["case"])
            n = note_re.search(row["note"])
            if not m or not n:
                continue
            t, X = float(m.group(1)), float(m.group(2))
            R, dx, u = float(n.group(1)), float(n.group(2)), float(n.group(3))
            pts.append((R, t, X, dx, u / (gamma * X)))
    return pts


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    gamma = float(sys.argv[3]) if len(sys.argv) > 3 else 9810.0
    pts = measured(sys.argv[1], gamma)
    R = np.logspace(-1.3, 0.8, 200)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(R, 1.0 / (1.0 + 1.0 / (2.0 * R**2)), "k-", label="closed form")
    for t in sorted({p[1] for p in pts}):
        sel = [p for p in pts if p[1] == t and np.isfinite(p[4])]
        if sel:
            ax.semilogx([p[0] for p in sel], [p[4] for p in sel], "o", mfc="none",
                        label="SPH, X = %.1f m" % sel[0][2])
    ax.set_xlabel("R = alpha / (2 sqrt(cv))")
    ax.set_ylabel("u(X) / (gamma' X)")
    ax.set_ylim(0, 1.05)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    tmp = sys.argv[2] + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    import os

    os.replace(tmp, sys.argv[2])


if __name__ == "__main__":
    main()
