# Writes the infinite thawing-slope strips data/scenes/infinite_slope_*.json (issue 14 part 2,
# docs/thaw-mechanism.md section 15). Run from the repository root:
#   /usr/bin/python3 data/scenes/make_infinite_slope.py
# The strip is the thaw column of part 1 (data/scenes/thaw_consolidation_r1.json: the same soil,
# heat, water and thaw-elastic law) laid along x, periodic in x, under gravity tilted by beta,
# g = 9.81 (sin beta, -cos beta), with the head along that gravity (seepage parallel to the
# surface), rho 2000 (gamma'/gamma_sat = 0.5) and the critical-state cone M = 0.87.
# strip(...) is also used by sph/scripts/infinite_slope_bisect.py for the rotated strips.
import copy
import json
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TEMPLATE = os.path.join(HERE, "thaw_consolidation_r1.json")
ALPHA = 0.4965  # the Neumann thaw constant of the column's heat design (m/s^0.5)
MV, NKL, GW = 1e-6, 1e-8, 9810.0  # mv (1/Pa), n/Kl (1/Pa), gamma_w (N/m^3)
M_CS, RHO = 0.87, 2000.0
G = 9.81


def k_for(R):
    """k (m/s) giving R = alpha / (2 sqrt(cv)), cv = k / (gamma_w (mv + n/Kl))."""
    cv = (ALPHA / (2.0 * R)) ** 2
    return cv * (MV + NKL) * GW


def tan_phi():
    """The infinite slope's friction of the cone q <= M p' in steady simple shear: M / sqrt(3)."""
    return M_CS / math.sqrt(3.0)


def buoyant_ratio():
    return (RHO * G - GW) / (RHO * G)


def fs(R, tan_beta):
    """McRoberts and Morgenstern: (gamma'/gamma_sat) (tan phi'/tan beta) / (1 + 2 R^2)."""
    return buoyant_ratio() * tan_phi() / (tan_beta * (1.0 + 2.0 * R * R))


def tan_beta_for(R, FS):
    return buoyant_ratio() * tan_phi() / (FS * (1.0 + 2.0 * R * R))


def strip(name, R, tan_beta, H=3.0, L=6.0, dx=0.3, end=36.5, outs=(4.06, 16.2, 36.5),
          dt_macro=0.25, note=""):
    with open(TEMPLATE) as f:
        s = copy.deepcopy(json.load(f))
    b = math.atan(tan_beta)
    F = fs(R, tan_beta)
    s["name"] = name
    s["description"] = (
        f"Issue 14 part 2: an infinite thawing slope (McRoberts and Morgenstern). A {H} m layer of "
        f"saturated frozen soil on a fixed, impermeable, no-slip base, {L} m long and periodic in x, "
        f"gravity tilted by beta = {math.degrees(b):.3f} deg (tan beta {tan_beta:.5f}), the head "
        f"along that gravity (seepage parallel to the surface, surface drained at pl 0), thawed from "
        f"the surface at 2 degC (alpha = {ALPHA} m/s^0.5), rho_sat {RHO:g} (gamma'/gamma_sat "
        f"{buoyant_ratio():.4f}), thaw-elastic with the cone M = {M_CS} (tan phi' = M/sqrt(3) = "
        f"{tan_phi():.4f}), R = {R} (k = {k_for(R):.4g} m/s): closed-form FS = {F:.4f}. Loss of "
        f"equilibrium: coupling.quasi_static (summary coupled.quasi_static). "
        f"docs/thaw-mechanism.md section 15.{note}")
    s["dx_m"] = dx
    s["bodies"] = [{"name": "strip", "rectangle_m": [0.0, 0.0, L, H], "material": "soil"}]
    s["periodic"] = {"axis": "x", "length_m": L}
    s["boundaries"] = [
        {"name": "top", "side": "y_max", "condition": "temperature", "T_C": 2.0},
        {"name": "bottom", "side": "y_min", "condition": "zero_flux"}]
    h = s["hydraulic"]
    h["elevation_head"] = "gravity"
    h["materials"]["soil"]["k_m_s"] = k_for(R)
    h["initial"] = {"water_table_m": H}
    mech = s["mechanical"]
    mech["materials"]["soil"]["rho_kg_m3"] = RHO
    mech["materials"]["soil"]["M"] = M_CS
    mech["initial"] = {"strip": {"p_star_Pa": 0.0}}
    mech["gravity_m_s2"] = [G * math.sin(b), -G * math.cos(b)]
    mech["walls"] = [{"body": "strip", "side": "y_min", "type": "no_slip"}]
    s["coupling"] = {"dt_h_max_s": dt_macro,
                     "quasi_static": {"alpha": 0.8, "eta": 0.0, "v_tol_m_s": 1e-2,
                                      "min_steps": 10, "max_steps": 5000,
                                      "split": "fixed_stress"}}
    s["time"]["end_s"] = end
    s["time"]["output_times_s"] = list(outs)
    s["time"]["probe_interval_s"] = dt_macro
    n = int(round(H / dx))
    s["outputs"] = {
        "profiles": [{"name": "centre", "from_m": [L / 2, dx / 2], "to_m": [L / 2, H - dx / 2],
                      "points": n}],
        "probes": [{"name": "surface", "at_m": [L / 2 + dx / 2, H - dx / 2], "follow": "particle"},
                   {"name": "base", "at_m": [L / 2 + dx / 2, dx / 2], "follow": "particle"}]}
    return s


# (tag, R) of the two drainage cases: "drained" is R = 0.05 (FS 0.5 % below R = 0)
CASES = (("drained", 0.05), ("r1", 1.0))


def scenes():
    out = []
    for tag, R in CASES:
        for kind, FS in (("stable", 1.15), ("unstable", 0.85)):
            out.append(strip(f"infinite_slope_{tag}_{kind}", R, tan_beta_for(R, FS)))
    # the ctest variant: a 1.5 m layer, 3 m long, at dx 0.3, to 3 s (X = 0.86 m)
    for tag, R in CASES:
        for kind, FS in (("stable", 1.15), ("unstable", 0.85)):
            out.append(strip(f"infinite_slope_{tag}_{kind}_quick", R, tan_beta_for(R, FS), H=1.5,
                             L=3.0, end=3.0, outs=(1.0, 2.0, 3.0),
                             note=" The fast variant of the ctest."))
    return out


def write(s, path):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(s, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


if __name__ == "__main__":
    for s in scenes():
        write(s, os.path.join(HERE, s["name"] + ".json"))
        print(s["name"], s["mechanical"]["gravity_m_s2"])
