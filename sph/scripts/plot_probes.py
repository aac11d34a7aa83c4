#!/usr/bin/python3
"""Monitoring time series of a coupled SPH run: probes.png from probes.csv, one panel per
field (displacements, T, Si, pl, pi), one line per probe that carries the field.

read_probes() reads every form probes.csv has had (docs/sph-scenes.md, "Output files"): the
long form `t_s,probe,<field>...` with unit-suffixed field names (current), the mechanical
scenes' long form with bare names (`ux`, `p_star`, ...: renamed to the suffixed ones here), and
the wide form `time,<probe>.<field>...` of runs before the change."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = [("ux_m", "ux (m)", 1.0), ("uy_m", "uy (m)", 1.0), ("T_C", "T (degC)", 1.0),
          ("Si", "Si", 1.0), ("pl_Pa", "pl (kPa)", 1e-3), ("pi_Pa", "pi (kPa)", 1e-3)]
# bare names of the mechanical probes.csv and their suffixed names
BARE = {"ux": "ux_m", "uy": "uy_m", "vx": "vx_m_per_s", "vy": "vy_m_per_s", "p_star": "p_star_Pa",
        "q": "q_Pa", "sxx": "sxx_Pa", "syy": "syy_Pa", "szz": "szz_Pa", "sxy": "sxy_Pa"}


def number(s):
    try:
        return float(s)
    except ValueError:
        return s  # a text field (the mechanical probes' status)


def read_probes(path):
    """{probe: {"t_s": [...], field: [...]}} in the order the probes first appear."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    out = {}
    if not rows:
        return out
    head = rows[0]
    if head[:2] == ["t_s", "probe"]:
        names = [BARE.get(h, h) for h in head[2:]]
        for r in rows[1:]:
            p = out.setdefault(r[1], {"t_s": []})
            p["t_s"].append(float(r[0]))
            for n, v in zip(names, r[2:]):
                p.setdefault(n, []).append(number(v))
        return out
    if head[0] != "time":
        raise ValueError("%s: expected a header t_s,probe,... or time,<probe>.<field>,..." % path)
    for k, h in enumerate(head[1:], start=1):
        probe, field = h.rsplit(".", 1)
        p = out.setdefault(probe, {"t_s": [float(r[0]) for r in rows[1:]]})
        p[field] = [number(r[k]) for r in rows[1:]]
    return out


def main(d):
    probes = read_probes(os.path.join(d, "probes.csv"))
    if not probes:
        return
    t = next(iter(probes.values()))["t_s"]
    if not t:
        return
    hours = t[-1] > 7200
    present = [f for f in FIELDS if any(f[0] in p for p in probes.values())]
    if not present:
        return
    fig, ax = plt.subplots(1, len(present), figsize=(4 * len(present), 3.5), squeeze=False)
    for a, (f, label, sc) in zip(ax[0], present):
        for name, p in probes.items():
            if f in p:
                tt = [x / 3600.0 for x in p["t_s"]] if hours else p["t_s"]
                a.plot(tt, [v * sc for v in p[f]], label=name, lw=1)
        a.set_xlabel("t (h)" if hours else "t (s)")
        a.set_ylabel(label)
    ax[0][0].legend(fontsize=7)
    fig.tight_layout()
    tmp = os.path.join(d, ".probes.tmp.png")
    fig.savefig(tmp, dpi=100)
    plt.close(fig)
    os.replace(tmp, os.path.join(d, "probes.png"))


if __name__ == "__main__":
    main(sys.argv[1])
