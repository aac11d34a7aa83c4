#!/usr/bin/python3
"""FS against beta for the infinite thawing-slope strips (docs/thaw-mechanism.md section 15).

  /usr/bin/python3 sph/scripts/plot_infinite_slope.py OUT.png BISECT.csv [BISECT.csv ...]

The closed form FS(beta) = (gamma'/gamma_sat)(tan phi'/tan beta)/(1 + 2 R^2) of each R in the
CSV files (written by infinite_slope_bisect.py), with every run's outcome at its angle: filled
where the strip stood, crossed where it lost equilibrium; the dotted lines mark the measured
transition (the bisection bracket's middle). Written through a temporary file.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data",
                                "scenes"))
import make_infinite_slope as mis  # noqa: E402


def read(path):
    rows, middle = [], None
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                middle = float(line.split("middle")[1].split(",")[0])
    with open(path) as f:
        for r in csv.DictReader(l for l in f if not l.startswith("#")):
            rows.append(r)
    return rows, middle


def main():
    if len(sys.argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    out, files = sys.argv[1], sys.argv[2:]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    colours = ["tab:blue", "tab:red", "tab:green", "tab:purple"]
    for c, path in zip(colours, files):
        rows, middle = read(path)
        if not rows:
            continue
        R = float(rows[0]["R"])
        tbs = [float(r["tan_beta"]) for r in rows]
        lo, hi = 0.7 * min(tbs), 1.15 * max(tbs)
        t = [lo + (hi - lo) * k / 200 for k in range(201)]
        ax.plot([math.degrees(math.atan(x)) for x in t], [mis.fs(R, x) for x in t], color=c,
                label=f"closed form, R = {R:g}")
        for r in rows:
            tb = float(r["tan_beta"])
            d, F = math.degrees(math.atan(tb)), mis.fs(R, tb)
            if r["outcome"] == "stands":
                ax.plot(d, F, "o", color=c, ms=6)
            else:
                ax.plot(d, F, "x", color=c, ms=8, mew=2)
        if middle:
            ax.axvline(math.degrees(math.atan(middle)), color=c, ls=":", lw=1)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.plot([], [], "ko", label="SPH strip stands")
    ax.plot([], [], "kx", mew=2, label="SPH strip loses equilibrium")
    ax.set_xlabel("slope angle beta (deg)")
    ax.set_ylabel("FS (closed form)")
    ax.set_title("Infinite thawing slope: closed form and periodic SPH strips")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
