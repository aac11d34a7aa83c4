#!/usr/bin/python3
"""Geometry figure of a slope scene: particles coloured by material (real particles; mirrors
grey), the detected free-surface particles (held at the surface temperature) outlined, and the
probes of the scene marked at their starting points.

    /usr/bin/python3 sph/scripts/plot_slope_geometry.py SCENE.json OUT_DIR/particles/step_00000.vtu \
        FIGURE.png

The VTU is the first one a run writes (t = 0, after the gravity-loading stage).
"""
import json
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_vtu(path):
    root = ET.parse(path).getroot()
    piece = root.find("UnstructuredGrid/Piece")
    data = {}
    for arr in piece.find("PointData"):
        data[arr.get("Name")] = [float(v) for v in arr.text.split()]
    pts = [float(v) for v in piece.find("Points/DataArray").text.split()]
    data["x"], data["y"] = pts[0::3], pts[1::3]
    return data


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        scene = json.load(f)
    d = read_vtu(sys.argv[2])
    names = sorted(scene["materials"].keys())  # the scene reader's material order
    colours = ["tab:orange", "tab:grey", "tab:blue", "tab:green"]
    T_surface = scene.get("thermal", {}).get("free_surface", {}).get("T_C")
    fig, ax = plt.subplots(figsize=(11, 4.6))
    kind = d["kind"]
    mx = [x for x, k in zip(d["x"], kind) if k != 0]
    my = [y for y, k in zip(d["y"], kind) if k != 0]
    ax.scatter(mx, my, s=1.5, c="0.85", label="mirrors (zero flux, impermeable)")
    size = 4.0 * (0.3 / scene["dx_m"]) ** -1.0
    for m, name in enumerate(names):
        xs = [x for x, k, mm in zip(d["x"], kind, d["material"]) if k == 0 and mm == m]
        ys = [y for y, k, mm in zip(d["y"], kind, d["material"]) if k == 0 and mm == m]
        ax.scatter(xs, ys, s=size, c=colours[m % len(colours)],
                   label="%s (%d particles)" % (name, len(xs)))
    if T_surface is not None and "T_C" in d:
        sx = [x for x, k, T in zip(d["x"], kind, d["T_C"]) if k == 0 and abs(T - T_surface) < 1e-9]
        sy = [y for y, k, T in zip(d["y"], kind, d["T_C"]) if k == 0 and abs(T - T_surface) < 1e-9]
        ax.scatter(sx, sy, s=size * 2.5, facecolors="none", edgecolors="tab:red", linewidths=0.6,
                   label="surface particles (%g degC, ponding)" % T_surface)
    for p in scene.get("outputs", {}).get("probes", []):
        x, y = p["at_m"]
        ax.plot(x, y, "k^" if p["name"] in ("High", "Middle", "Low") else "ks", ms=5)
        ax.annotate(p["name"], (x, y), xytext=(4, 3), textcoords="offset points", fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("%s: dx = %g m, %d real particles" %
                 (scene["name"], scene["dx_m"], sum(1 for k in kind if k == 0)))
    ax.legend(loc="upper right", fontsize=7, markerscale=2)
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=150)


if __name__ == "__main__":
    main()
