"""Work-precision figure of `casmf bench sph`: wall time against L_inf error, log-log.

usage: plot_work_precision.py work_precision.csv out.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    series = {}
    for r in rows:
        series.setdefault((r["scene"], r["method"]), []).append(r)
    fig, ax = plt.subplots(figsize=(7, 5))
    for (scene, method), rs in sorted(series.items()):
        x = [float(r["e_inf"]) for r in rs]
        y = [max(float(r["wall_s"]), 1e-4) for r in rs]
        ax.loglog(x, y, "o-" if method == "explicit" else "s--", label=f"{scene} ({method})")
        for r, xi, yi in zip(rs, x, y):
            tag = r["dx_m"] if method == "explicit" else r["tolerance"]
            ax.annotate(tag, (xi, yi), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("L_inf error / scale at the last output time")
    ax.set_ylabel("wall time (s)")
    ax.set_title("casmf sph: speed against error (labels: dx in m, or CVODE rtol)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=130)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
