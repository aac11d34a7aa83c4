#!/usr/bin/python3
"""Consolidation column against its closed form (casmf sph output folder).

Reads consolidation_reference.csv and summary.json and writes consolidation.png: the probes'
temperature and settlement against Tv = c_v t / L^2 (paper Figs. 18-19) and the centre-line
profiles of T, pl and uy at the output times, SPH as markers, the closed form as lines."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(d):
    s = json.load(open(os.path.join(d, "summary.json")))
    ref = s["consolidation_reference"]
    cv = ref["c_v_m2_s"]
    rows = list(csv.DictReader(open(os.path.join(d, "consolidation_reference.csv"))))
    e0 = ref["errors"][0]
    L = (cv * e0["time_s"] / e0["Tv"]) ** 0.5  # the column height of the closed form
    probes = sorted({r["profile"] for r in rows if r["profile"].startswith("probe:")})
    thermal = "max_e_T" in ref
    fig, ax = plt.subplots(2, 3, figsize=(14, 8))
    for k, name in enumerate(probes):
        pr = [r for r in rows if r["profile"] == name]
        tv = [cv * float(r["time_s"]) / L**2 for r in pr]
        c = "C%d" % k
        lab = name[6:]
        if thermal:
            ax[0, 0].plot(tv, [float(r["T_ref_C"]) for r in pr], c + "-", lw=1)
            ax[0, 0].plot(tv[::3], [float(r["T_C"]) for r in pr][::3], c + "o", ms=3, label=lab)
        ax[0, 1].plot(tv, [1e3 * float(r["uy_ref_m"]) for r in pr], c + "-", lw=1)
        ax[0, 1].plot(tv[::3], [1e3 * float(r["uy_m"]) for r in pr][::3], c + "o", ms=3, label=lab)
        ax[0, 2].plot(tv, [float(r["pl_ref_Pa"]) for r in pr], c + "-", lw=1)
        ax[0, 2].plot(tv[::3], [float(r["pl_Pa"]) for r in pr][::3], c + "o", ms=3, label=lab)
    for a, t in zip(ax[0], ["T (degC)", "uy (mm)", "pl (Pa)"]):
        a.set_xscale("log")
        a.set_xlabel("Tv = c_v t / L^2")
        a.set_ylabel(t)
        a.legend(fontsize=8)
    times = sorted({float(r["time_s"]) for r in rows if not r["profile"].startswith("probe:")})
    for k, t in enumerate(times):
        pr = [r for r in rows if not r["profile"].startswith("probe:") and float(r["time_s"]) == t]
        y = [float(r["y_m"]) for r in pr]
        c = "C%d" % k
        lab = "Tv = %.3g" % (cv * t / L**2)
        for a, f, sc in [(ax[1, 0], "T", 1.0), (ax[1, 1], "pl", 1.0), (ax[1, 2], "uy", 1e3)]:
            key = {"T": "T_C", "pl": "pl_Pa", "uy": "uy_m"}[f]
            kr = {"T": "T_ref_C", "pl": "pl_ref_Pa", "uy": "uy_ref_m"}[f]
            a.plot([sc * float(r[kr]) for r in pr], y, c + "-", lw=1)
            a.plot([sc * float(r[key]) for r in pr][::2], y[::2], c + "o", ms=3, label=lab)
    for a, t in zip(ax[1], ["T (degC)", "pl (Pa)", "uy (mm)"]):
        a.set_xlabel(t)
        a.set_ylabel("y (m)")
    ax[1, 2].legend(fontsize=8)
    if not thermal:
        ax[0, 0].set_visible(False)
        ax[1, 0].set_visible(False)
    fig.suptitle("%s: SPH (markers) against the closed form (lines); max errors pl %.2g, uy %.2g%s"
                 % (s["scene"], ref["max_e_pl"], ref["max_e_uy"],
                    (", T %.2g" % ref["max_e_T"]) if thermal else ""))
    fig.tight_layout()
    tmp = os.path.join(d, ".consolidation.png.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(d, "consolidation.png"))


if __name__ == "__main__":
    main(sys.argv[1])
