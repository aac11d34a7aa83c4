#!/usr/bin/python3
"""The thaw closed forms of docs/thaw-mechanism.md as a figure (closed forms only; the SPH
points are to be added when the scenes exist).

(a) u(X)/(gamma' X) = 1/(1 + 1/(2R^2)) and U = 1/(1 + 2R^2) against R (section 3);
(b) FS of the thawed layer against the slope angle for the slope scenes' clay (gamma'/gamma_sat
    0.4975, M 0.87), seepage parallel to the surface, R = 0, 0.3, 1, with the triaxial-compression
    and the simple-shear friction (sections 4-6); the scenes' 19.4 and 30.5 deg marked.

Usage: plot_thaw_closed_forms.py OUT.png"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(out):
    R = np.logspace(-2, 1.5, 200)
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.6))
    ax[0].semilogx(R, 1 / (1 + 1 / (2 * R**2)), label="u(X) / (gamma' X)")
    ax[0].semilogx(R, 1 / (1 + 2 * R**2), "--", label="U = 1 / (1 + 2 R^2)")
    for r in (0.3, 1.0, 3.0):
        ax[0].axvline(r, color="0.8", lw=0.8)
    ax[0].set_xlabel("R = alpha / (2 sqrt(cv))")
    ax[0].set_ylabel("fraction")
    ax[0].set_title("(a) Morgenstern-Nixon, sigma'_0 = 0")
    ax[0].legend()
    M, ratio = 0.87, (1990.0 - 1000.0) / 1990.0
    s_tc = 3 * M / (6 + M)
    phis = {"triaxial compression": s_tc / math.sqrt(1 - s_tc**2), "simple shear": M / math.sqrt(3)}
    beta = np.linspace(3.0, 35.0, 300)
    for (name, tp), style in zip(phis.items(), ("-", "--")):
        for r, colour in zip((0.0, 0.3, 1.0), ("C0", "C1", "C2")):
            fs = ratio * tp / np.tan(np.radians(beta)) / (1 + 2 * r**2)
            ax[1].plot(beta, fs, style, color=colour, label=f"{name}, R = {r:g}")
    ax[1].axhline(1.0, color="k", lw=0.8)
    for b in (19.44, 30.47):
        ax[1].axvline(b, color="0.6", lw=0.8, ls=":")
    ax[1].set_ylim(0, 3)
    ax[1].set_xlabel("slope angle beta (deg)")
    ax[1].set_ylabel("FS of the thawed layer")
    ax[1].set_title("(b) infinite thawing slope, Table 5 clay, seepage parallel")
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
