#!/usr/bin/python3
"""study.png for `casmf bench coupling-study`: the failure probe's displacement against time
for every variant, and the failure times against the macro-step cap and N_m."""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_probes import read_probes  # noqa: E402


def main(d):
    rows = list(csv.DictReader(open(os.path.join(d, "study.csv"))))
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.5))
    for k, r in enumerate(rows):
        run = os.path.join(d, r["dir"])
        s = json.load(open(os.path.join(run, "summary.json")))
        probe = s["coupled"].get("failure", {}).get("probe")
        pr = read_probes(os.path.join(run, "probes.csv"))
        if probe is None:
            probe = next((n for n, p in pr.items() if "ux_m" in p), None)
        if probe not in pr:
            continue
        t = [x / 3600.0 for x in pr[probe]["t_s"]]
        u = [math.hypot(x, y) for x, y in zip(pr[probe]["ux_m"], pr[probe]["uy_m"])]
        ax[0].plot(t, u, label="%s (dt_h_max %s s, N_m %s)" % (r["variant"], r["dt_h_max_s"],
                                                                r["mechanical_steps"]))
    ax[0].set_xlabel("t (h)")
    ax[0].set_ylabel("|u| at the failure probe (m)")
    ax[0].legend(fontsize=8)
    x = list(range(len(rows)))
    ft = [float(r["failure_time_s"]) / 3600.0 for r in rows]
    at = [float(r["arrest_time_s"]) / 3600.0 for r in rows]
    ax[1].plot(x, ft, "o-", label="failure")
    ax[1].plot(x, at, "s--", label="arrest")
    ax[1].set_xticks(x)
    ax[1].set_xticklabels([r["variant"] for r in rows])
    ax[1].set_ylabel("time (h)")
    ax[1].legend()
    fig.tight_layout()
    tmp = os.path.join(d, ".study.tmp.png")
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, os.path.join(d, "study.png"))


if __name__ == "__main__":
    main(sys.argv[1])
