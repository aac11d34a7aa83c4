"""Work-precision figure of `casmf bench consolidation`: largest error against wall time,
log-log, one line per variant through its dx values (markers labelled with dx), two panels:
pore pressure (max e_pl) and settlement (max e_uy).

usage: plot_consolidation_bench.py work_precision.csv out.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

STYLE = {
    "terzaghi_explicit": ("tab:blue", "o", "-"),
    "terzaghi_tpi_s1": ("tab:orange", "s", "-"),
    "terzaghi_tpi_s4": ("tab:green", "^", "-"),
    "terzaghi_tpi_s4_S4": ("tab:green", "v", "--"),
    "thermo_tpi_s4": ("tab:red", "D", "-"),
    "thermo_tpi_s4_S4": ("tab:red", "d", "--"),
    "thermo_implicit_N10_S4": ("tab:purple", "P", "-."),
}


def main(src, dst):
    rows = list(csv.DictReader(open(src)))
    series = {}
    for r in rows:
        series.setdefault(r["variant"], []).append(r)
    fig, axes = plt.subplots(1, 2, figsize=(12, 5), sharex=True)
    for ax, key, label in ((axes[0], "max_e_pl", "max e_pl (over q)"),
                           (axes[1], "max_e_uy", "max e_uy (over the settlement)")):
        for name, rs in series.items():
            rs = sorted(rs, key=lambda r: -float(r["dx_m"]))
            colour, marker, line = STYLE.get(name, (None, "o", "-"))
            x = [max(float(r["wall_s"]), 1e-3) for r in rs]
            y = [float(r[key]) for r in rs]
            ax.loglog(x, y, marker=marker, linestyle=line, color=colour, label=name)
            for r, xi, yi in zip(rs, x, y):
                ax.annotate(f"{float(r['dx_m']):g}", (xi, yi), fontsize=7, xytext=(4, 3),
                            textcoords="offset points")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_title("pore pressure")
    axes[1].set_title("settlement")
    axes[1].legend(fontsize=8)
    fig.suptitle("casmf bench consolidation: error at Tv = 0.1, 0.5, 1 against wall time "
                 "(labels: dx in m; S4: time scaling 4)")
    fig.tight_layout()
    fig.savefig(dst, dpi=130)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
