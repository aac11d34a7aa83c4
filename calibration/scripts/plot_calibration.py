"""Figures of a calibration (Fig. 7 style): measured points against model curves, q-ea and ev-ea.

Usage: plot_calibration.py DIR   (reads DIR/fit.csv and DIR/model_curves.csv, writes
DIR/fit_q_ea.png and DIR/fit_ev_ea.png). Filled markers: fitted experiments; open: predicted.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(s):
    return float(s) if s not in ("", "nan") else float("nan")


def main(d):
    pts, curves = read(d + "/fit.csv"), read(d + "/model_curves.csv")
    names = list(dict.fromkeys(r["experiment"] for r in pts))
    markers = "osD^v<>p*h"
    for qty, ylabel, scale, fname in (("q", "deviatoric stress q (MPa)", 1e-6, "fit_q_ea.png"),
                                      ("ev", "volumetric strain (%, compression +)", 100.0,
                                       "fit_ev_ea.png")):
        fig, ax = plt.subplots(figsize=(6.4, 4.8))
        for i, n in enumerate(names):
            p = [r for r in pts if r["experiment"] == n]
            c = [r for r in curves if r["experiment"] == n]
            fitted = p[0]["role"] == "fit"
            color = "C%d" % (i % 10)
            meas = [num(r[qty + "_measured"]) for r in p]
            if all(v != v for v in meas):
                continue
            ax.plot([100 * num(r["ea"]) for r in p], [scale * v for v in meas],
                    markers[i % len(markers)], color=color, mfc=color if fitted else "none",
                    ms=4, label="%s (%s)" % (n, "fitted" if fitted else "predicted"))
            if c:
                ax.plot([100 * num(r["ea"]) for r in c], [scale * num(r[qty]) for r in c], "-",
                        color=color, lw=1.4)
        ax.set_xlabel("axial strain of the shearing stage (%)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title("markers: measured, lines: model", fontsize=9)
        fig.tight_layout()
        fig.savefig(d + "/" + fname, dpi=130)
        plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
