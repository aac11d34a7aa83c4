"""Figures of one `casmf sph` run: the temperature profiles at each output time, with the
reference where the scene declares one.

usage: plot_profiles.py DIR   (reads DIR/profiles.csv and DIR/reference.csv, writes
DIR/profiles.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def load(path):
    if not os.path.exists(path):
        return {}
    out = {}
    for r in csv.DictReader(open(path)):
        out.setdefault((r["profile"], float(r["time"])), []).append(r)
    return out


def main(d):
    prof = load(os.path.join(d, "profiles.csv"))
    ref = load(os.path.join(d, "reference.csv"))
    names = sorted({p for p, _ in prof})
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 4 * len(names)), squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        for (p, t), rows in sorted(prof.items()):
            if p != name or t == 0.0:
                continue
            x = [float(r["x"]) for r in rows]
            line, = ax.plot(x, [float(r["T_C"]) for r in rows], "o", ms=2.5, label=f"SPH t = {t:g} s")
            if (p, t) in ref:
                rr = ref[(p, t)]
                ax.plot([float(r["x"]) for r in rr], [float(r["T_C"]) for r in rr], "-",
                        color=line.get_color(), lw=1, label=f"reference t = {t:g} s")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("T (degC)")
        ax.set_title(f"{os.path.basename(os.path.normpath(d))}: profile {name}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "profiles.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
