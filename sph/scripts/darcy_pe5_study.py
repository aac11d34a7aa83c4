#!/usr/bin/env python3
"""Where the error of the grid-Peclet-5 Darcy column comes from (docs/sph-model.md section 3.6).

Runs variants of data/scenes/darcy_advection_pe5.json (computed flux, rigid thermal-hydraulic
loop) and of the same column with the flux prescribed (thermal-only scene, so the time scheme can
be chosen), one at a time, on one thread, and prints e_inf against van Genuchten-Alves with the
step count and wall time. Scenes are written to a temporary directory; nothing in the repository
changes.

usage: darcy_pe5_study.py CASMF_BINARY OUT_DIR [variant ...]
"""
import copy
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "..", "..", "data", "scenes")
Q = 0.8333333333333334  # k dh / L of the Pe-5 column (m/s)


def darcy_scene():
    with open(os.path.join(SCENES, "darcy_advection_pe5.json")) as f:
        return json.load(f)


def prescribed_scene():
    s = darcy_scene()
    s["physics"] = ["thermal"]
    del s["hydraulic"]
    s["thermal"]["advection"] = {"darcy_flux_m_s": [Q, 0.0]}
    return s


def variant(kind, cfl=0.1, scheme=None, stab=True, delta0=0.1, dx=None):
    s = darcy_scene() if kind == "darcy" else prescribed_scene()
    s["time"]["cfl"] = cfl
    if scheme:
        s["time"]["scheme"] = scheme
    s["thermal"]["stabilisation"] = {"enabled": stab, "delta0": delta0}
    name = f"{kind}_cfl{cfl}_{scheme or 'euler'}_{'d' + str(delta0) if stab else 'nostab'}"
    if dx:
        name += f"_dx{dx}"
    return name, s, dx


VARIANTS = {
    "darcy_cfl": [variant("darcy", c) for c in (0.1, 0.05, 0.02, 0.01)],
    "presc_euler": [variant("presc", c) for c in (0.1, 0.05, 0.02, 0.01)],
    "presc_rk3": [variant("presc", c, "ssprk3") for c in (0.1, 0.05, 0.02)],
    "presc_stab": [variant("presc", 0.02, "ssprk3", False)]
    + [variant("presc", 0.02, "ssprk3", True, d) for d in (0.03, 0.3, 1.0)],
    "presc_dx": [variant("presc", 0.05, "ssprk3", True, 0.1, d) for d in (0.015, 0.0075)],
}


def run(binary, out, name, scene, dx):
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f, indent=1)
    cmd = [binary, "sph", path, "--out", os.path.join(out, name)]
    if dx:
        cmd += ["--dx", str(dx)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.time()
    subprocess.run(["nice", "-n", "10"] + cmd, env=env, check=True, stdout=subprocess.DEVNULL)
    wall = time.time() - t0
    with open(os.path.join(out, name, "summary.json")) as f:
        summ = json.load(f)
    e = summ["reference"]["errors"][-1]
    print(f"{name:45s} steps {summ['steps']:7d} e_inf {e['e_inf']:.4e} e_2 {e['e_2']:.4e} "
          f"over {e['overshoot']:.2e} wall {wall:6.1f} s", flush=True)


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    binary, out = sys.argv[1], sys.argv[2]
    groups = sys.argv[3:] or list(VARIANTS)
    for g in groups:
        for name, scene, dx in VARIANTS[g]:
            run(binary, out, name, scene, dx)
    return 0


if __name__ == "__main__":
    sys.exit(main())
