#!/usr/bin/env python3
"""Stability diagnostics of the thaw-slope runs (docs/slope-scenes.md, "Loss of equilibrium").

  slope_stability_diag.py column RUN_DIR [X_M]
      from every checkpoint of RUN_DIR/checkpoints: the mid-slope column (material points that
      started within 0.35 m of x = X_M, default 27 m) at the deepest thawed particle: its
      vertical depth, the SPH stress ratio tau / sigma'_n on the plane parallel to the slope,
      the closed form's factor of safety (docs/thaw-mechanism.md 11.2) with the run's pl and with
      the water table's pl, and pl itself. Prints a Markdown table.
  slope_stability_diag.py probes PROBES_CSV OUT.png [TITLE]
      T, pl and Si at MNo1-3 against time, one field per panel, panels side by side.
  slope_stability_diag.py fields FIELD OUT.png CKPT1 CKPT2 ...
      one field (eq_p, pl_kPa, T_C or ratio: tau / sigma'_n on the slope-parallel plane) at the
      checkpoints' times, panels side by side, x from 10 to 50 m.

Checkpoints are read by their documented format (docs/checkpoints.md). The slope geometry is
that of the slope scenes (crest 20.4 m at x = 16.8 m, 12 m over 20.4 m); tan phi' = M / sqrt 3 =
0.502 with Table 5's M = 0.87 (the simple-shear reading of docs/thaw-mechanism.md section 5).
"""
import csv
import glob
import json
import struct
import sys

import numpy as np

BETA = np.arctan(12.0 / 20.4)
GAMMA_SAT = 1990.0 * 9.81  # N/m^3, the clay scenes' rho g
GAMMA_W = 9810.0
TAN_PHI = 0.87 / np.sqrt(3.0)
TABLE_Y = 8.4  # m, the water table of slope_clay_stable*.json


def read_checkpoint(path):
    """Header (dict) and records (name -> numpy array or scalar) of a casmf checkpoint."""
    b = open(path, "rb").read()
    if b[:8] != b"CASMFCKP":
        raise SystemExit(f"{path}: not a casmf checkpoint")
    o = 12
    (hl,) = struct.unpack_from("<Q", b, o)
    o += 8
    header = json.loads(b[o:o + hl])
    o += hl
    (count,) = struct.unpack_from("<Q", b, o)
    o += 8
    types = {1: "<f8", 2: "u1", 3: "<i4", 4: "<i8", 5: "<f8", 6: "<i8", 7: "u1"}
    rec = {}
    for _ in range(count):
        (nl,) = struct.unpack_from("<I", b, o)
        o += 4
        name = b[o:o + nl].decode()
        o += nl
        tag = b[o]
        o += 1
        (n,) = struct.unpack_from("<Q", b, o)
        o += 8
        a = np.frombuffer(b, dtype=types[tag], count=n, offset=o)
        o += n * np.dtype(types[tag]).itemsize
        rec[name] = a.tobytes().decode() if tag == 7 else (a[0] if tag in (5, 6) else a)
    return header, rec


def column(path, x0=27.0, half=0.35):
    """Rows (z, T_C, pl, sigma'_n, tau, tau/sigma'_n) down the column that started at x0."""
    header, r = read_checkpoint(path)
    n = int(r["n_real"])
    x, y = r["solid.x"][:n], r["solid.y"][:n]
    ux, uy = r["mech.ux"][:n], r["mech.uy"][:n]
    sig = r["mech.state"].reshape(-1, 13)[:n, :6]  # sigma*, tension positive, xx yy zz xy ..
    T = r["heat.T"][:n] - 273.15
    pl = r["water.pl"][:n]
    x_start, y_start = x - ux, y - uy
    y_surface = 20.4 - (x0 - 16.8) * np.tan(BETA)
    normal = np.array([np.sin(BETA), np.cos(BETA)])
    downslope = np.array([np.cos(BETA), -np.sin(BETA)])
    rows = []
    for i in np.where(np.abs(x_start - x0) < half)[0]:
        z = y_surface - y_start[i]
        if z > 6.0:
            continue
        s = np.array([[sig[i, 0], sig[i, 3]], [sig[i, 3], sig[i, 1]]])
        t = s @ normal
        sn = -(t @ normal)  # compression positive
        tau = abs(t @ downslope)
        rows.append((z, T[i], pl[i], sn, tau, tau / max(sn, 1e-9)))
    return header["t_s"], np.array(sorted(rows))


def fs_closed_form(z, pl):
    """docs/thaw-mechanism.md 11.2: FS(z) with the suction -pl in the effective stress."""
    c2 = np.cos(BETA) ** 2
    return TAN_PHI * (GAMMA_SAT * z * c2 - pl) / (GAMMA_SAT * z * np.sin(BETA) * np.cos(BETA))


def cmd_column(run_dir, x0):
    h_table = 20.4 - (x0 - 16.8) * np.tan(BETA) - TABLE_Y
    print("| t (h) | thaw depth z (m) | tau/sigma'_n (SPH) | largest tau/sigma'_n thawed | "
          "FS closed form, run's pl | FS closed form, table's pl | pl run / table (kPa) |")
    print("|---|---|---|---|---|---|---|")
    for p in sorted(glob.glob(f"{run_dir}/checkpoints/checkpoint_*.ckpt")):
        t, a = column(p, x0)
        thawed = a[a[:, 1] > 0.0]
        if len(thawed) == 0:
            continue
        d = thawed[np.argmax(thawed[:, 0])]
        z, pl = d[0], d[2]
        pl_table = -GAMMA_W * (h_table - z)
        print(f"| {t / 3600:.0f} | {z:.2f} | {d[5]:.3f} | {thawed[:, 5].max():.3f} | "
              f"{fs_closed_form(z, pl):.2f} | {fs_closed_form(z, pl_table):.2f} | "
              f"{pl / 1e3:.1f} / {pl_table / 1e3:.1f} |")


def cmd_probes(probes_csv, out_png, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    data = {}
    with open(probes_csv) as f:
        for row in csv.DictReader(f):
            if row["probe"].startswith("MNo"):
                data.setdefault(row["probe"], []).append(
                    (float(row["t_s"]) / 3600, float(row["T_C"]), float(row["pl_Pa"]) / 1e3,
                     float(row["Si"])))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    labels = ["T (°C)", "pl (kPa)", "Si (-)"]
    for name in sorted(data):
        a = np.array(data[name])
        for k, ax in enumerate(axes):
            ax.plot(a[:, 0], a[:, k + 1], label=name)
    for ax, lab in zip(axes, labels):
        ax.set_xlabel("t (h)")
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].legend()
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out_png + ".tmp.png", dpi=110)
    import os
    os.replace(out_png + ".tmp.png", out_png)


def field_values(r, name):
    n = int(r["n_real"])
    st = r["mech.state"].reshape(-1, 13)[:n]
    if name == "eq_p":
        return st[:, 11], "equivalent plastic strain (-)", "viridis", (0.0, None)
    if name == "pl_kPa":
        return r["water.pl"][:n] / 1e3, "pl (kPa)", "coolwarm", (-60.0, 60.0)
    if name == "T_C":
        return r["heat.T"][:n] - 273.15, "T (°C)", "coolwarm", (-5.0, 5.0)
    if name == "ratio":
        normal = np.array([np.sin(BETA), np.cos(BETA)])
        down = np.array([np.cos(BETA), -np.sin(BETA)])
        tx = st[:, 0] * normal[0] + st[:, 3] * normal[1]
        ty = st[:, 3] * normal[0] + st[:, 1] * normal[1]
        sn = -(tx * normal[0] + ty * normal[1])
        tau = np.abs(tx * down[0] + ty * down[1])
        return tau / np.maximum(sn, 1.0), "tau / sigma'_n, slope-parallel plane (-)", "magma", (
            0.0, 0.6)
    raise SystemExit(f"unknown field {name}: expected eq_p, pl_kPa, T_C or ratio")


def cmd_fields(name, out_png, ckpts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(ckpts), figsize=(6.0 * len(ckpts) + 1.2, 3.6), squeeze=False,
                             layout="constrained")
    im = None
    for ax, path in zip(axes[0], ckpts):
        header, r = read_checkpoint(path)
        n = int(r["n_real"])
        v, label, cmap, (lo, hi) = field_values(r, name)
        im = ax.scatter(r["solid.x"][:n], r["solid.y"][:n], c=v, s=44, marker="s", linewidths=0, cmap=cmap,
                        vmin=lo, vmax=hi if hi is not None else max(float(np.max(v)), 1e-6))
        ax.set_xlim(10, 50)
        ax.set_ylim(0, 21)
        ax.set_aspect("equal")
        ax.set_title(f"t = {header['t_s'] / 3600:.0f} h")
        ax.set_xlabel("x (m)")
    axes[0][0].set_ylabel("y (m)")
    fig.colorbar(im, ax=axes[0].tolist(), label=label, shrink=0.95, pad=0.01)
    fig.savefig(out_png + ".tmp.png", dpi=110)
    import os
    os.replace(out_png + ".tmp.png", out_png)


def main(argv):
    if len(argv) >= 2 and argv[0] == "column":
        cmd_column(argv[1], float(argv[2]) if len(argv) > 2 else 27.0)
    elif len(argv) >= 4 and argv[0] == "fields":
        cmd_fields(argv[1], argv[2], argv[3:])
    elif len(argv) >= 3 and argv[0] == "probes":
        cmd_probes(argv[1], argv[2], argv[3] if len(argv) > 3 else "")
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
