#!/usr/bin/python3
"""Figures for the report of `casmf reproduce` / `casmf verify` (docs/reproduce-report.md).

usage: report_figures.py OUT_DIR
Walks OUT_DIR and draws, with the runs' own plotting scripts, what a run left undrawn: the
paths' and calibrations' figures of a --quick run, the SPH temperature profiles, the simple
shear comparison, and one figure per field of the runs that wrote particles.pvd. One Python
process for all of them; a figure that fails is reported on stderr and the rest are drawn."""
import glob
import json
import os
import sys
import traceback

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
for sub in ("driver/scripts", "calibration/scripts", "sph/scripts"):
    sys.path.insert(0, os.path.join(ROOT, sub))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def has(d, name):
    return os.path.exists(os.path.join(d, name))


def coupled(d):
    """A coupled SPH run (its summary has a "coupled" block): the runs with field figures."""
    try:
        with open(os.path.join(d, "summary.json")) as f:
            return "coupled" in json.load(f)
    except (OSError, ValueError):
        return False


def jobs(out):
    import plot_calibration
    import plot_fields
    import plot_path
    import plot_profiles
    import plot_simple_shear
    for d in sorted(glob.glob(os.path.join(out, "**", ""), recursive=True)):
        if has(d, "path.csv") and has(d, "summary.json") and not has(d, "p_q.png"):
            yield d, plot_path.main, d
        if has(d, "fit.csv") and has(d, "model_curves.csv") and not has(d, "fit_q_ea.png"):
            yield d, plot_calibration.main, d
        if has(d, "comparison.csv") and not has(d, "simple_shear.png"):
            yield d, plot_simple_shear.main, d
        if has(d, "profiles.csv") and not has(d, "profiles.png"):
            yield d, plot_profiles.main, d
        if (has(d, "particles.pvd") and coupled(d)
                and not glob.glob(os.path.join(d, "fields_*.png"))):
            yield d, plot_fields.main, [d]


def main(out):
    bad = 0
    for d, fn, arg in jobs(out):
        try:
            fn(arg)
        except Exception:  # one figure's failure must not stop the others
            bad += 1
            sys.stderr.write("report_figures.py: %s in %s failed:\n%s" %
                             (fn.__module__, d, traceback.format_exc()))
        plt.close("all")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
