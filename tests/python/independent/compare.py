"""Run `casmf path` and compare its path.csv with the independent integrator's rows."""

import csv
import os
import subprocess

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PATHS = os.path.join(HERE, "paths")
REPO = os.path.abspath(os.path.join(HERE, "..", "..", ".."))

# quantity -> how its difference is normalised (see docs/independent-check.md)
QUANTITIES = ("stress", "ev", "e", "p0", "s0", "R", "eq_p")


def casmf_binary():
    """CASMF_BIN (set by ctest), else the build tree's bin/casmf; None when neither exists."""
    for cand in (os.environ.get("CASMF_BIN"), os.path.join(REPO, "build", "bin", "casmf")):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return cand
    return None


def run_cpp(binary, path_file, out_dir):
    """`casmf path FILE --out DIR --no-plots`; returns the rows of path.csv as float dicts."""
    res = subprocess.run([binary, "path", path_file, "--out", out_dir, "--no-plots"],
                         capture_output=True, text=True, timeout=120)
    if res.returncode != 0:
        raise RuntimeError("casmf path %s exited %d: %s" % (path_file, res.returncode,
                                                           res.stderr.strip()))
    with open(os.path.join(out_dir, "path.csv"), encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    out = []
    for r in rows:
        out.append({k: (float(v) if v not in ("", None) and k != "status" else v)
                    for k, v in r.items()})
    return out


def column(rows, key):
    return np.array([float(r[key]) for r in rows])


def differences(mine, cpp):
    """Largest normalised differences over the path (NaN propagates: a NaN never passes).

    stress: |d p*|, |d q| and |d sigma*_ij| over the largest |p*|, |q| of the C++ path;
    ev, e, R, eq_p: absolute; p0, s0: over the largest value of the C++ path."""
    if len(mine) != len(cpp):
        raise ValueError("row counts differ: %d (python) and %d (C++)" % (len(mine), len(cpp)))
    sscale = max(np.abs(column(cpp, "p_star")).max(), np.abs(column(cpp, "q")).max())
    out = {}
    ds = np.maximum(np.abs(column(mine, "p_star") - column(cpp, "p_star")),
                    np.abs(column(mine, "q") - column(cpp, "q")))
    for comp in ("xx", "yy", "zz", "xy", "yz", "zx"):  # and every component of sigma*
        key = "sig_star_" + comp
        ds = np.maximum(ds, np.abs(column(mine, key) - column(cpp, key)))
    ds = ds / sscale
    out["stress"] = ds
    for key in ("ev", "e", "R", "eq_p"):
        out[key] = np.abs(column(mine, key) - column(cpp, key))
    for key in ("p0", "s0"):
        out[key] = np.abs(column(mine, key) - column(cpp, key)) / np.abs(column(cpp, key)).max()
    return {k: (float(np.max(v)) if not np.isnan(v).any() else float("nan"))
            for k, v in out.items()}


def refined_path(path_file, factor, out_file):
    """A copy of a path file with `factor` times the increments of every stage (material path
    made absolute), to measure the C++ discretisation error."""
    from casmf_rates import load_json
    import json

    spec = load_json(path_file)
    if isinstance(spec["material"], str):
        spec["material"] = os.path.join(os.path.dirname(os.path.abspath(path_file)),
                                        spec["material"])
    for st in spec["stages"]:
        st["increments"] = int(st["increments"]) * factor
    with open(out_file, "w", encoding="utf-8") as f:
        json.dump(spec, f, indent=1)
    return out_file
