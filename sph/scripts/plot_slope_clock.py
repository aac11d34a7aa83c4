#!/usr/bin/python3
"""Probe temperature histories of the thermal clock study against the paper's four times
(docs/slope-scenes.md, "The thermal clock").

    /usr/bin/python3 sph/scripts/plot_slope_clock.py out/clock docs/figures/slope_clay_clock_probes.png

reads <root>/clock_clay_dx0.6/probes.csv, <root>/clock_clay_dx0.3/probes.csv (if present) and
<root>/stated_clay_dx0.6/probes.csv, written by slope_clock_study.py.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_0C = {"MNo1": 12.6, "MNo2": 69.0, "MNo3": 125.0}
PAPER_RESP = {"MNo1": 0.72, "MNo2": 3.8, "MNo3": 6.3}  # "first responds" (section 5.5.2)
COLOURS = {"MNo1": "tab:red", "MNo2": "tab:blue", "MNo3": "tab:green"}


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time"]) / 3600.0 for r in rows]
    return t, {p: [float(r[p + ".T_C"]) for r in rows] for p in COLOURS}


def main():
    root, png = sys.argv[1], sys.argv[2]
    fig, ax = plt.subplots(1, 2, figsize=(14, 5.5))
    for dx, style in (("0.6", "-"), ("0.3", "--")):
        path = os.path.join(root, "clock_clay_dx%s" % dx, "probes.csv")
        if not os.path.exists(path):
            continue
        t, T = read(path)
        for p, c in COLOURS.items():
            ax[0].plot(t, T[p], style, color=c, label="%s, dx %s m" % (p, dx))
    for p, c in COLOURS.items():
        ax[0].plot([PAPER_0C[p]], [0.0], "o", color=c, ms=9, mfc="none", mew=2)
        ax[0].plot([PAPER_RESP[p]], [-5.0], "v", color=c, ms=9, mfc="none", mew=2)
    ax[0].axhline(0.0, color="0.6", lw=0.8)
    ax[0].set_title("clock reading: conductivities x 240, Robin surface h = 820 W/m$^2$K\n"
                    "open circles: paper's 0 $^\\circ$C times; triangles: paper's first response")
    ax[0].set_xlim(0, 170)
    t, T = read(os.path.join(root, "stated_clay_dx0.6", "probes.csv"))
    for p, c in COLOURS.items():
        ax[1].plot(t, T[p], color=c, label="%s, dx 0.6 m" % p)
        ax[1].plot([PAPER_0C[p] / 10.0], [0.0], "o", color=c, ms=9, mfc="none", mew=2)
    ax[1].axhline(0.0, color="0.6", lw=0.8)
    ax[1].set_title("stated reading: x 2000, 5 $^\\circ$C held on the surface particles\n"
                    "open circles: paper's 0 $^\\circ$C times / 10")
    ax[1].set_xlim(0, 17)
    for a in ax:
        a.set_xlabel("t (h)")
        a.set_ylabel("T ($^\\circ$C)")
        a.set_ylim(-5.5, 5.5)
        a.grid(alpha=0.3)
        a.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=110)
    os.replace(png + ".tmp.png", png)


if __name__ == "__main__":
    main()
