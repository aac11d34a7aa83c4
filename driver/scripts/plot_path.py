#!/usr/bin/python3
"""Figures of a `casmf path` run in the style of the paper's Figs. 5 and 6.

usage: plot_path.py DIR   (reads DIR/path.csv and DIR/summary.json, writes DIR/*.png)
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    with open(os.path.join(d, "path.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(d, "summary.json")) as f:
        summ = json.load(f)
    col = lambda k: [float(r[k]) for r in rows]
    stage = [int(r["stage"]) for r in rows]
    stages = sorted(set(stage) - {0})
    cmap = plt.get_cmap("tab10")
    names = {s["index"]: s["name"] for s in summ["stages"]}

    def by_stage(ax, xk, yk, fx=lambda v: v, fy=lambda v: v):
        x, y = col(xk), col(yk)
        for s in stages:
            idx = [i for i, t in enumerate(stage) if t == s]
            if idx and idx[0] > 0:
                idx = [idx[0] - 1] + idx  # connect to the end of the previous stage
            ax.plot([fx(x[i]) for i in idx], [fy(y[i]) for i in idx], color=cmap((s - 1) % 10),
                    label=f"{s}: {names.get(s, '')}")
        fail = [i for i, r in enumerate(rows) if r["status"] == "failed"]
        for i in fail:
            ax.plot(fx(x[i]), fy(y[i]), "kx", ms=9)

    MPa = lambda v: v / 1e6
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    by_stage(ax, "p_star", "si", MPa, MPa)
    ax.set_xlabel("p* (MPa)")
    ax.set_ylabel("cryogenic suction si (MPa)")
    ax.legend(fontsize=7)
    ax.set_title("p*-si plane")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "p_si.png"), dpi=130)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    by_stage(ax, "p_star", "e", lambda v: math.log(max(v, 1.0)))
    ax.set_xlabel("ln p* (p* in Pa)")
    ax.set_ylabel("void ratio e")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "e_lnp.png"), dpi=130)
    plt.close(fig)

    m = summ["model"]
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    by_stage(ax, "p_star", "q", MPa, MPa)
    for k, sf in enumerate(summ.get("surfaces", [])):
        pc, ps, R = sf["pc"], sf["ps"], sf["R"]
        for size, style in ((pc + ps, "-"), (R * (pc + ps), ":")):
            if size <= 0:
                continue
            P = [size * (i / 200.0) for i in range(1, 201)]
            q = [m["M"] * x * max(-math.log(x / size) / math.log(m["rc"]), 0.0) ** (1.0 / m["nc"])
                 for x in P]
            ax.plot([MPa(x - ps) for x in P], [MPa(v) for v in q], style,
                    color=cmap((sf["stage"] - 1) % 10), lw=0.7, alpha=0.6)
    ax.set_xlabel("p* (MPa)")
    ax.set_ylabel("q (MPa)")
    ax.set_title("reference (solid) and subloading (dotted) surfaces\nat the start and end of each stage",
                 fontsize=8)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "p_q.png"), dpi=130)
    plt.close(fig)

    fig, axs = plt.subplots(1, 2, figsize=(10, 4.2))
    by_stage(axs[0], "eq", "q", lambda v: 100 * v, MPa)
    axs[0].set_xlabel("deviatoric strain eq (%)")
    axs[0].set_ylabel("q (MPa)")
    by_stage(axs[1], "eq", "ev", lambda v: 100 * v, lambda v: 100 * v)
    axs[1].set_xlabel("deviatoric strain eq (%)")
    axs[1].set_ylabel("volumetric strain ev (%, compression +)")
    axs[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "stress_strain.png"), dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main(sys.argv[1])
