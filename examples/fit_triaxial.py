# %% [markdown]
# # Fitting CASM-F to a frozen triaxial test from Python
#
# A notebook-style script (cells marked `# %%`, open it in Jupyter or VS Code, or run it whole):
#
#     PYTHONPATH=build/python /usr/bin/python3 examples/fit_triaxial.py [--quick] [--out DIR]
#
# It fits M, kt and R0 of Table 2 to the synthetic drained test at -5 degC
# (data/triaxial/synthetic_table2/, Table 2's model with 2 % noise), predicts the -10 degC test
# with the fitted values, checks the fit by running the calibrated material along the test's
# path with `casmf.run_path`, and draws measured and fitted curves to `fit_triaxial.png`.
# The configuration is that of `casmf calibrate` (README, "Calibrating on your own triaxial
# tests"), here as a Python dict.

# %%
import argparse
import os
import sys

import numpy as np

import casmf

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "data")
args = argparse.ArgumentParser(description=__doc__)
args.add_argument("--quick", action="store_true", help="fewer increments (a few seconds)")
args.add_argument("--out", default=os.path.join("out", "examples", "fit_triaxial"))
opts = args.parse_args(sys.argv[1:] if __name__ == "__main__" else [])
os.makedirs(opts.out, exist_ok=True)

# %% [markdown]
# ## The material and the measurements

# %%
table2 = casmf.load_material(os.path.join(DATA, "params", "table2.json"))
print(table2, "M =", table2["M"], "kt =", table2["kt"], "R0 =", table2["R0"])


def experiment(T_C, role):
    """One drained test: freeze in a rigid mould, confine to 1 MPa, shear to 15 %."""
    name = f"{T_C:g} degC"
    tag = f"m{abs(T_C):g}C"
    return {
        "name": name, "role": role,
        "data": os.path.join(DATA, "triaxial", "synthetic_table2", f"triaxial_{tag}.csv"),
        "columns": {
            "axial_strain": {"column": "axial_strain_percent", "unit": "percent",
                             "sign": "compression_positive"},
            "deviatoric_stress": {"column": "q_MPa", "unit": "MPa",
                                  "sign": "compression_positive"},
            "volumetric_strain": {"column": "volumetric_strain_percent", "unit": "percent",
                                  "sign": "compression_positive"}},
        "weights": {"q": 1.0, "ev": 1.0},
        "initial": {"p": 1.0e5, "temperature_C": 0.0},
        "stages": [
            {"type": "oedometric", "axial_stress": 1.0e5, "to_C": T_C, "increments": 100},
            {"type": "isotropic", "p": 1.0e6, "increments": 50},
            {"type": "triaxial_drained", "axial_strain": 0.15, "increments": 300}]}


config = {
    "name": "python example",
    "material": os.path.join(DATA, "params", "table2.json"),
    # started 30 % away from Table 2 (M 1.5, kt 0.125, R0 50)
    "parameters": [{"name": "M", "lower": 0.8, "upper": 2.5, "start": 1.95},
                   {"name": "kt", "lower": 0.03, "upper": 0.4, "start": 0.0875},
                   {"name": "R0", "lower": 5, "upper": 500, "start": 65, "scale": "log"}],
    "experiments": [experiment(-5.0, "fit"), experiment(-10.0, "predict")],
    "solver": {"increments": 60 if opts.quick else 0, "threads": 2},
}

# %% [markdown]
# ## The fit

# %%
fit = casmf.calibrate(config, out=os.path.join(opts.out, "calibrate"))
for name, x, se in zip(fit.names, fit.x, fit.standard_error):
    print(f"{name:4s} = {x:.5g} +- {se:.2g}")
print(f"cost {fit.cost:.3e}, {fit.iterations} iterations, {fit.evaluations} evaluations, "
      f"{fit.seconds:.2f} s")
print("correlations:\n", np.array2string(fit.correlation, precision=3))
for e in fit.experiments:
    print(f"{e.name} ({e.role}): RMSE q / max q = {e.rmse_q_rel:.4f}, "
          f"RMSE ev / max ev = {e.rmse_ev_rel:.4f}")

# %% [markdown]
# ## The calibrated material along the path of the fitted test
# `casmf.run_path` takes the same stages as a dict; its `q` at the end of shearing is the
# curve calibrate fitted (same increments, one step per increment as in the fit).

# %%
calibrated = casmf.Material(fit.material)
e = config["experiments"][0]
stages = [dict(s) for s in e["stages"]]
if opts.quick:
    for s in stages:
        s["increments"] = 60
run = casmf.run_path({"material": calibrated.to_dict(), "initial": e["initial"],
                      "stages": stages, "substep_tolerance": 0.0})
shear = run["stage"] == 3
q_path, q_fit = run["q"][shear][-1], fit.experiments[0].model["q"][-1]
print(f"run_path: q at 15 % = {q_path / 1e6:.6f} MPa; calibrate's curve: {q_fit / 1e6:.6f} MPa "
      f"(relative difference {abs(q_path / q_fit - 1):.1e})")

# %% [markdown]
# ## The figure

# %%
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, (aq, av) = plt.subplots(1, 2, figsize=(10, 4))
for e, colour in zip(fit.experiments, ("tab:blue", "tab:red")):
    m, c = e.measured, e.model
    label = f"{e.name} ({e.role})"
    aq.plot(100 * m["ea"], m["q"] / 1e6, "o", ms=3, color=colour, label=label + ", data")
    aq.plot(100 * c["ea"], c["q"] / 1e6, "-", color=colour, label=label + ", CASM-F")
    av.plot(100 * m["ea"], -100 * m["ev"], "o", ms=3, color=colour)
    av.plot(100 * c["ea"], -100 * c["ev"], "-", color=colour)
aq.set(xlabel="axial strain (%)", ylabel="q (MPa)", title="deviatoric stress")
av.set(xlabel="axial strain (%)", ylabel="volumetric strain, dilation + (%)",
       title="volume change")
aq.legend(fontsize=7)
values = ", ".join(f"{n} = {v:.4g}" for n, v in fit.fitted.items())
fig.suptitle(f"fit of the -5 degC test (synthetic Table 2 data): {values}", fontsize=9)
fig.tight_layout()
png = os.path.join(opts.out, "fit_triaxial.png")
fig.savefig(png + ".tmp.png", dpi=120)
os.replace(png + ".tmp.png", png)  # never a half-written figure
print("written", png)
