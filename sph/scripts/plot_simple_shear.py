#!/usr/bin/python3
"""Simple shear S1-S3 (paper Fig. 9): the SPH element's centre particle against `casmf path`.

usage: plot_simple_shear.py DIR   (reads DIR/comparison.csv, written by the sph_mechanics case
of `casmf reproduce`: gamma, p_star_sph, p_star_driver, q_sph, q_driver, tau_sph, tau_driver;
writes DIR/simple_shear.png: p*, q and the shear stress against gamma, SPH as markers, the
driver as lines, with the largest difference over the driver's largest value in each title)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "comparison.csv"), newline="")))
    if not rows:
        return
    g = [100.0 * float(r["gamma"]) for r in rows]
    fig, ax = plt.subplots(1, 3, figsize=(13, 4))
    for a, key, label in zip(ax, ("p_star", "q", "tau"), ("p* (kPa)", "q (kPa)", "tau_xy (kPa)")):
        sph = [float(r[key + "_sph"]) / 1e3 for r in rows]
        drv = [float(r[key + "_driver"]) / 1e3 for r in rows]
        scale = max(abs(v) for v in drv) or 1.0
        err = max(abs(s - v) for s, v in zip(sph, drv)) / scale
        a.plot(g, drv, "-", color="C0", lw=1.5, label="casmf path")
        step = max(1, len(g) // 40)
        a.plot(g[::step], sph[::step], "o", color="C1", ms=3.5, mfc="none", label="SPH centre")
        a.set_xlabel("shear strain gamma (%)")
        a.set_ylabel(label)
        a.set_title("max |SPH - path| / max |path| = %.2g" % err, fontsize=9)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle(os.path.basename(os.path.normpath(d)) + ": SPH against the stress-path driver")
    fig.tight_layout()
    tmp = os.path.join(d, ".simple_shear.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, os.path.join(d, "simple_shear.png"))


if __name__ == "__main__":
    main(sys.argv[1])
