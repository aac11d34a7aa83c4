# Writes data/scenes/pending/*.json (issue 14 parts 1-2; docs/thaw-mechanism.md section 13).
# Run from the repository root: /usr/bin/python3 data/scenes/pending/make_pending.py
import json, math
ALPHA = 0.4965
MV, NKL, GW = 1e-6, 1e-8, 9810.0
SOIL = {
    "porosity": 0.4, "Tf_C": 0.0, "Lf_J_kg": 334000.0, "rho_i_kg_m3": 1000.0,
    "conductivity_factor": 4e6,
    "thermal": {"lambda_s": 4.8, "lambda_l": 0.6, "lambda_i": 2.22, "c_s": 837.0, "c_l": 4190.0,
                "c_i": 2095.0, "rho_s": 2650.0, "rho_l": 1000.0, "mixing": "geometric"},
    "sfcc": {"type": "linear", "Tf_C": 0.0, "Tm_C": -0.05, "Sres": 0.0}}
def law(rho, M=None):
    m = {"model": "thaw-elastic", "E_frozen_Pa": 5e7, "nu_frozen": 0.3, "mv_thawed_1_Pa": MV,
         "nu_thawed": 0.3, "sigma0_thaw_Pa": 0.0, "rho_kg_m3": rho}
    if M is not None: m["M"] = M
    return m
def k_for(R):
    cv = (ALPHA / (2 * R)) ** 2
    return cv * (MV + NKL) * GW
def boundaries():
    return [{"name": "top", "side": "y_max", "condition": "temperature", "T_C": 2.0},
            {"name": "bottom", "side": "y_min", "condition": "zero_flux"},
            {"name": "left", "side": "x_min", "condition": "zero_flux"},
            {"name": "right", "side": "x_max", "condition": "zero_flux"}]
def hydraulic(R, elevation):
    return {"integrator": "implicit", "elevation_head": elevation,
            "negative_pressure_stabilisation": False, "Kl_Pa": 0.4 / NKL,
            "thaw_front_impermeable": True, "dT_tol_K": 0.025,
            "materials": {"soil": {"k_m_s": k_for(R), "k_frozen_m_s": 0.0}},
            "boundaries": [{"boundary": "top", "type": "drained", "pl_Pa": 0.0},
                           {"boundary": "bottom", "type": "impermeable"}],
            "initial": {"pl_Pa": 0.0}}
def walls(body, sides):
    return [{"body": body, "side": "x_min", "type": "free_slip"},
            {"body": body, "side": "x_max", "type": "free_slip"},
            {"body": body, "side": "y_min", "type": "no_slip"}] if sides else \
           [{"body": body, "side": "y_min", "type": "no_slip"}]
def column(name, R, H=4.0, dx=0.1, end=36.5, outs=(4.06, 16.2, 36.5)):
    return {
        "name": name,
        "description": f"Issue 14 part 1 (pending the thaw-elastic law): thaw consolidation of a {H} m x 0.6 m saturated frozen column thawed from a drained surface at 2 degC (one-phase Neumann, alpha = {ALPHA} m/s^0.5), buoyant weight (rho 1000, no elevation head: pl is the excess pore pressure), mv = 1e-6 1/Pa thawed, R = {R} (k = {k_for(R):.4g} m/s); reference: Morgenstern and Nixon, u(X) / (gamma' X) = {1/(1+1/(2*R*R)):.4f}. docs/thaw-mechanism.md sections 7 and 13.",
        "dimension": 2, "dx_m": dx, "physics": ["thermal", "hydraulic", "mechanical"],
        "materials": {"soil": SOIL},
        "bodies": [{"name": "column", "rectangle_m": [0.0, 0.0, 0.6, H], "material": "soil"}],
        "boundaries": boundaries(),
        "initial": {"T_C": -0.05},
        "hydraulic": hydraulic(R, False),
        "mechanical": {
            "materials": {"soil": law(1000.0)},
            "initial": {"column": {"p_star_Pa": 0.0}},
            "gravity_m_s2": [0.0, -9.81],
            "gravity_loading": {"eta": 0.1, "ke_tolerance": 1e-6, "max_steps": 400000},
            "damping": {"eta": 0.01},
            "walls": walls("column", True)},
        "coupling": {"mechanical_steps": 100, "time_scaling_max": 1.0,
                     "reference": {"type": "thaw_consolidation", "profile": "centre",
                                   "T_front_C": -0.025, "alpha_m_s05": ALPHA}},
        "time": {"end_s": end, "output_times_s": list(outs), "probe_interval_s": 0.5,
                 "integrator": "implicit"},
        "outputs": {"profiles": [{"name": "centre", "from_m": [0.3, dx / 2], "to_m": [0.3, H - dx / 2],
                                   "points": int(round(H / dx))}],
                    "probes": [{"name": "top", "at_m": [0.25, H - dx / 2], "follow": "particle"}]}}
def strip(name, R, FS, tan_beta, H=3.0, L=30.0, dx=0.3, end=36.5, outs=(4.06, 16.2, 36.5)):
    b = math.atan(tan_beta)
    s = column(name, R, H=H, dx=dx, end=end, outs=outs)
    s["description"] = (f"Issue 14 part 2 (pending the thaw-elastic law with its cone and periodic x): an infinite thawing slope, a {H} m layer on a fixed base, {L} m long and periodic in x, gravity tilted by beta = {math.degrees(b):.2f} deg (tan {tan_beta:.4f}), seepage parallel to the surface (elevation head along the tilted gravity, surface drained), rho_sat 2000, M 0.87 (tan phi' = M/sqrt(3)), R = {R}: closed-form FS = {FS}. Loss of equilibrium by coupling.quasi_static. docs/thaw-mechanism.md sections 9 and 13.")
    s["bodies"][0]["rectangle_m"] = [0.0, 0.0, L, H]
    s["bodies"][0]["name"] = "strip"
    s["periodic"] = {"axis": "x", "length_m": L}
    s["hydraulic"] = hydraulic(R, "gravity")
    s["hydraulic"]["initial"] = {"water_table_m": H}
    s["mechanical"]["materials"]["soil"] = law(2000.0, M=0.87)
    s["mechanical"]["initial"] = {"strip": {"p_star_Pa": 0.0}}
    s["mechanical"]["gravity_m_s2"] = [9.81 * math.sin(b), -9.81 * math.cos(b)]
    s["mechanical"]["walls"] = walls("strip", False)
    s["coupling"] = {"dt_h_max_s": 0.5,
                     "quasi_static": {"alpha": 0.8, "eta": 0.0, "v_tol_m_s": 1e-3,
                                      "min_steps": 10, "max_steps": 5000}}
    s["outputs"] = {"profiles": [{"name": "centre", "from_m": [L / 2, dx / 2], "to_m": [L / 2, H - dx / 2],
                                  "points": int(round(H / dx))}],
                    "probes": [{"name": "surface", "at_m": [L / 2, H - dx / 2], "follow": "particle"},
                               {"name": "base", "at_m": [L / 2, dx / 2], "follow": "particle"}]}
    return s
def gsat_ratio(): return (2000 * 9.81 - GW) / (2000 * 9.81)
def tanb(R, FS): return gsat_ratio() * (0.87 / math.sqrt(3)) / (FS * (1 + 2 * R * R))
scenes = [column("thaw_consolidation_r03", 0.3), column("thaw_consolidation_r1", 1.0),
          column("thaw_consolidation_r3", 3.0),
          column("thaw_consolidation_r1_quick", 1.0, H=1.2, dx=0.2, end=4.06, outs=(1.0, 2.0, 4.06))]
for tag, R in (("drained", 0.05), ("r1", 1.0)):
    for kind, FS in (("stable", 1.15), ("unstable", 0.85)):
        scenes.append(strip(f"infinite_slope_{tag}_{kind}", R, FS, tanb(R, FS)))
scenes.append(strip("infinite_slope_drained_unstable_quick", 0.05, 0.85, tanb(0.05, 0.85), H=1.5, L=15.0, dx=0.3, end=9.2, outs=(1.0, 4.06, 9.2)))
for s in scenes:
    with open(f"data/scenes/pending/{s['name']}.json", "w") as f:
        json.dump(s, f, indent=2); f.write("\n")
    print(s["name"], s["hydraulic"]["materials"]["soil"]["k_m_s"], s["mechanical"]["gravity_m_s2"])
