#!/usr/bin/python3
"""Writes the thaw-slope scenes (paper Lian et al. 2025, section 5.5; docs/slope-scenes.md).

One geometry for every variant: an active layer (6 m thick, measured vertically) over a rock
layer that follows the slope. All vertices are multiples of 1.2 m so that the lattices of the
two bodies coincide at dx = 0.3, 0.6 and 1.2 m, and no particle centre lies on the shared edge.

    /usr/bin/python3 sph/scripts/make_slope_scenes.py   (from the repository root)
"""
import json
import math
import os

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
OUT = os.path.join(ROOT, "data", "scenes")

# geometry (m)
L = 66.0  # width
X_CREST, X_TOE = 16.8, 37.2  # the slope runs between these x
Y_TOE = 8.4  # surface height at the toe
T_ACTIVE = 6.0  # vertical thickness of the active layer
# crest heights: the slope (12 m over 20.4 m, 30.5 degrees) and a gentle one (7.2 m,
# 19.4 degrees) whose thawed, drained surface stands (Table 5's M = 0.87 is a friction angle of
# about 22 degrees: the steep slope's thawed surface cannot stand; docs/slope-scenes.md). Both
# rises over 20.4 m (10/17, 6/17) put no particle centre on the shared edge.
Y_CREST = {"steep": 20.4, "gentle": 15.6}


def active(yc):
    return [[0.0, yc - T_ACTIVE], [X_CREST, yc - T_ACTIVE], [X_TOE, Y_TOE - T_ACTIVE],
            [L, Y_TOE - T_ACTIVE], [L, Y_TOE], [X_TOE, Y_TOE], [X_CREST, yc], [0.0, yc]]


def rock(yc):
    return [[0.0, 0.0], [L, 0.0], [L, Y_TOE - T_ACTIVE], [X_TOE, Y_TOE - T_ACTIVE],
            [X_CREST, yc - T_ACTIVE], [0.0, yc - T_ACTIVE]]


def surface_y(x, yc):
    if x <= X_CREST:
        return yc
    if x >= X_TOE:
        return Y_TOE
    return yc - (x - X_CREST) * (yc - Y_TOE) / (X_TOE - X_CREST)


# Table 5 variants: material file, porosity
SOILS = {"clay": ("../params/table5_clay.json", 0.40), "sand": ("../params/table5_sand.json", 0.50)}
N_OVER_KL = 2.57e-7  # 1/Pa (Table 5)
ACCELERATION = 2000.0  # the paper's factor on conductivities and permeabilities
K_ROCK = 2.5e-10  # m/s, frozen rock (and the soil's initial value, which we set to 0)
K_THAWED = 2.5e-8  # m/s, thawed active layer
# The clock-matched reading (docs/slope-scenes.md, "The thermal clock"): conductivities x 240 and
# a Robin exchange with the 5 degC environment through the detected surface, h = 820 W/m^2/K,
# fitted on the thermal-only slope at dx 0.3 (the full scenes' spacing) to the paper's 0 degC
# times at MNo1-3 (12.6, 69, 125 h). Permeabilities keep the stated x 2000.
CLOCK = {"factor": 240.0, "h_W_m2K": 820.0}


def probes(dx, yc):
    out = []
    for name, x in (("High", 18.0), ("Middle", 27.0), ("Low", 36.0)):
        out.append({"name": name, "at_m": [x, surface_y(x, yc) - 0.5 * dx], "follow": "particle"})
    for prefix, x in (("MNo", 27.0), ("BNo", 33.0)):
        for k, depth in enumerate((1.2, 3.0, 4.2), start=1):
            out.append({"name": "%s%d" % (prefix, k), "at_m": [x, surface_y(x, yc) - depth],
                        "follow": "particle"})
    return out


def accel_text(factor, clock):
    if not clock:
        return "conductivities and permeabilities x %g (the paper's acceleration)" % ACCELERATION
    out = "conductivities x %g, permeabilities x %g (the thermal clock" % (factor, ACCELERATION)
    if "h_W_m2K" in clock:
        out += "; surface: Robin exchange with 5 degC, h = %g W/m^2/K" % clock["h_W_m2K"]
    return out + ")"


def scene(soil, variant, slope="steep", clock=None):
    """One scene. clock: a reading of the paper's thermal set-up (docs/slope-scenes.md, "The
    thermal clock"): "factor" (on the conductivities; default the stated 2000), "threshold" (of
    the free-surface detection, default 0.84), "h_W_m2K" (a Robin exchange with the 5 degC
    environment on the detected surface instead of holding it there)."""
    clock = clock or {}
    factor = clock.get("factor", ACCELERATION)
    file, n = SOILS[soil]
    yc = Y_CREST[slope]
    rho = (1.0 - n) * 2650.0 + n * 1000.0  # saturated bulk density (kg/m^3)
    if variant == "full":
        dx, end, outs, probe_dt = 0.3, 200 * 3600.0, [4 * 3600.0 * k for k in range(1, 51)], 600.0
        # backward-Euler heat lifts the explicit heat limit (3.9 s at dx 0.3): the macro step
        # is then S N_m dt_m = 14 s at S = 1e4 (docs/slope-scenes.md, "Full runs")
        dt_h_max, nm, smax = 30.0, 10, 1e4
    elif variant == "quick":
        dx, end, outs, probe_dt = 0.6, 1800.0, [600.0, 1200.0, 1800.0], 60.0
        dt_h_max, nm, smax = 2.0, 5, 2000.0
    else:  # tiny: the test scene
        dx, end, outs, probe_dt = 1.2, 20.0, [10.0, 20.0], 5.0
        dt_h_max, nm, smax = 2.0, 2, 2000.0
    name = "slope_%s%s%s" % (soil, "" if slope == "steep" else "_" + slope,
                             "" if variant == "full" else "_" + variant)
    if clock:
        name += "_clock"
    if variant == "tiny":
        name = "slope_tiny"
    heat_mat = {"file": file, "porosity": n, "conductivity_factor": factor}
    mech_mat = {"model": "casm-f", "file": file, "rho_kg_m3": rho}
    # the fixed bottom first: its rows past the corners are no-slip
    walls = [{"body": "rock", "side": "y_min", "type": "no_slip"},
             {"body": "active", "side": "x_min", "type": "free_slip"},
             {"body": "rock", "side": "x_min", "type": "free_slip"},
             {"body": "active", "side": "x_max", "type": "free_slip"},
             {"body": "rock", "side": "x_max", "type": "free_slip"}]
    return name, {
        "name": name,
        "description": ("Thaw-induced failure of a hypothetical slope (Lian et al. 2025, section "
                        "5.5), %s active layer (Table 5) over an elastic rock layer, %s slope (%.1f "
                        "degrees), dx = %g m; "
                        "%s. Written by sph/scripts/make_slope_scenes.py; docs/slope-scenes.md."
                        % (soil, slope, math.degrees(math.atan((yc - Y_TOE) / (X_TOE - X_CREST))),
                           dx, accel_text(factor, clock))),
        "dimension": 2,
        "dx_m": dx,
        "physics": ["thermal", "hydraulic", "mechanical"],
        "materials": {"soil": heat_mat, "rock": dict(heat_mat)},
        "bodies": [{"name": "active", "polygon_m": active(yc), "material": "soil"},
                   {"name": "rock", "polygon_m": rock(yc), "material": "rock"}],
        "boundaries": [
            {"name": "left", "body": "active", "side": "x_min", "condition": "zero_flux"},
            {"name": "left_rock", "body": "rock", "side": "x_min", "condition": "zero_flux"},
            {"name": "bottom", "body": "rock", "side": "y_min", "condition": "zero_flux"},
            {"name": "right", "body": "active", "side": "x_max", "condition": "zero_flux"},
            {"name": "right_rock", "body": "rock", "side": "x_max", "condition": "zero_flux"}],
        "thermal": {"free_surface": dict({"T_C": 5.0, "threshold": clock.get("threshold", 0.84)},
                                         **({"h_W_m2K": clock["h_W_m2K"]}
                                            if "h_W_m2K" in clock else {}))},
        "initial": {"T_C": -5.0},
        # implicit pore water (backward Euler in the undrained split) instead of the paper's
        # explicit update: the same histories on the quick clay scene (Middle |u| at 30 min
        # within 3 %, failure at 524 s against 532 s) without the explicit limit of the thawed
        # soil (0.65 s at dx 0.3 where pl > 0); docs/slope-scenes.md
        "hydraulic": {
            "integrator": "implicit",
            "Kl_Pa": n / N_OVER_KL,
            "Cs_u_1_Pa": 4e-6,
            "thaw_front_impermeable": True,
            "shepard_every": 1000,
            "materials": {"soil": {"k_m_s": K_THAWED * ACCELERATION, "k_frozen_m_s": 0.0},
                          "rock": {"k_m_s": K_ROCK * ACCELERATION,
                                   "k_frozen_m_s": K_ROCK * ACCELERATION}},
            "ponding": {"surface": True, "head_m": 0.0},
            "initial": {"water_table_m": 0.0}},
        "mechanical": {
            "materials": {"soil": mech_mat, "rock": dict(mech_mat, plastic=False)},
            "initial": {"active": {"p_star_Pa": 1000.0}, "rock": {"p_star_Pa": 1000.0}},
            "gravity_m_s2": [0.0, -9.81],
            "damping": {"eta": 0.05, "materials": ["rock"]},
            "gravity_loading": {"eta": 0.1, "ke_tolerance": 1e-6, "max_steps": 400000,
                                "elastic": True,
                                "p0_reset": {"OCR": 2.1, "p0_min_Pa": 10000.0}},
            "walls": walls},
        # failure: the mid-slope surface probe moving faster than 0.36 m/h (arrest below
        # 0.036 m/h); the time scaling halves when the mechanics' rms speed passes 1 m/s on its
        # own clock (about 1 % of the solid wave speed: the thaw settlement of the quick clay
        # scene runs at 0.2 m/s there, and 0.05 m/s held S at its floor throughout) and grows
        # back after 20 quiet macro steps, never below 10
        "coupling": {"dt_h_max_s": dt_h_max, "mechanical_steps": nm, "time_scaling_max": smax,
                     "time_scaling_min": 10.0,
                     "adaptive_scaling": {"v_rms_m_s": 1.0, "grow": 1.5, "quiet_steps": 20},
                     "failure": {"probe": "Middle", "rate_m_s": 1e-4, "arrest_rate_m_s": 1e-5},
                     "checkpoint_interval_s": 14400.0 if variant == "full" else 600.0},
        "time": dict({"end_s": end, "output_times_s": outs, "probe_interval_s": probe_dt},
                     **({"integrator": "implicit"} if variant == "full" else {})),
        "outputs": {"probes": probes(dx, yc)},
    }


def main():
    for soil in ("clay", "sand"):
        for variant in ("full", "quick"):
            name, j = scene(soil, variant)
            with open(os.path.join(OUT, name + ".json"), "w") as f:
                json.dump(j, f, indent=2)
                f.write("\n")
    for soil in ("clay", "sand"):
        name, j = scene(soil, "quick", "gentle")
        with open(os.path.join(OUT, name + ".json"), "w") as f:
            json.dump(j, f, indent=2)
            f.write("\n")
    for soil in ("clay", "sand"):  # the clock-matched reading
        name, j = scene(soil, "full", clock=CLOCK)
        with open(os.path.join(OUT, name + ".json"), "w") as f:
            json.dump(j, f, indent=2)
            f.write("\n")
    name, j = scene("clay", "tiny")
    with open(os.path.join(OUT, name + ".json"), "w") as f:
        json.dump(j, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
