#!/usr/bin/python3
"""The temperature of freezing_seepage_2d with and without flow at the end of the runs.

plot_freezing_seepage.py FLOW_RUN_DIR NOFLOW_RUN_DIR OUT.png
Reads the last VTU file of each run (real particles), draws T on the lattice with the 0 degC
isotherm, one panel per run, one colour scale."""
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def last_field(run):
    path = sorted(glob.glob(os.path.join(run, "particles", "step_*.vtu")))[-1]
    text = open(path).read()
    arrays = {m.group(1): np.array(m.group(2).split(), float) for m in re.finditer(
        r'<DataArray[^>]*Name="(\w+)"[^>]*>(.*?)</DataArray>', text, re.S)}
    pts = re.search(r"<Points>\s*<DataArray[^>]*>(.*?)</DataArray>", text, re.S)
    xyz = np.array(pts.group(1).split(), float).reshape(-1, 3)
    real = arrays["kind"] == 0
    return xyz[real, 0], xyz[real, 1], arrays["T_C"][real]


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    fig, axes = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for ax, run, title in zip(axes, sys.argv[1:3], ("with flow (q = 1e-5 m/s)", "no flow")):
        x, y, T = last_field(run)
        xs, ys = np.unique(np.round(x, 9)), np.unique(np.round(y, 9))
        grid = np.full((ys.size, xs.size), np.nan)
        grid[np.searchsorted(ys, np.round(y, 9)), np.searchsorted(xs, np.round(x, 9))] = T
        im = ax.pcolormesh(xs, ys, grid, vmin=-5, vmax=2, cmap="coolwarm", shading="nearest")
        ax.contour(xs, ys, grid, levels=[0.0], colors="k", linewidths=1.2)
        ax.set_title(f"freezing_seepage_2d, 10 days, {title}")
        ax.set_ylabel("y (m)")
        ax.set_aspect("equal")
    axes[-1].set_xlabel("x (m)")
    fig.colorbar(im, ax=axes, label="T (degC); black: 0 degC")
    tmp = sys.argv[3] + ".part.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, sys.argv[3])
    return 0


if __name__ == "__main__":
    sys.exit(main())
