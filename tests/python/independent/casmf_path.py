"""Stress paths for the independent CASM-F integrator (casmf_rates.py).

The rate form: for the strain rate, the suction rate and the temperature rate, the multipliers
of the LC (subloading) and SI mechanisms follow from the two consistency conditions
(d F_R = 0 with the R hardening law; d s0 = d si), for each active set; the active set is the
one whose multipliers are >= 0 and whose inactive mechanisms would not be violated (the
Kuhn-Tucker conditions). The stress-controlled components of a stage come from the net-stress
targets of docs/path-files.md through sigma* = sigma_n - Sr si I; the other components have
constant strain rates. The path is integrated in stage time t in [0, 1] by scipy's RK45
with error control (default) or by the classical fourth-order Runge-Kutta method with a fixed
number of steps per increment. docs/independent-check.md states the equations as integrated.

State y: sigma* (6), p0*, s0, eps (6), eps_q^mp (accumulated), 15 entries.
"""

import math
import os

import numpy as np

from casmf_rates import DELTA, KELVIN, PATM, WEIGHT, Material, invariants, load_json, merge_patch

COMPONENTS = ("xx", "yy", "zz", "xy", "yz", "zx")
Q_ZERO = 1e-9  # q/P below this: on the isotropic axis (the Rowe vertex, no deviatoric flow)
R_ON_SURFACE = 1e-7  # without subloading: on the reference surface when R >= 1 - this


class LossOfControl(RuntimeError):
    """The stress controls cannot be met (no consistent active set): the stage has failed."""

    def __init__(self, message, t):
        super().__init__(message)
        self.t = t


class Control:
    """What a stage holds: stress-controlled mask, net-stress line, strain rates, T line."""

    def __init__(self, stress_mask, sn0, sn1, eps_rate, T0, T1):
        self.S = np.array(stress_mask, dtype=bool)
        self.E = ~self.S
        self.Si, self.Ei = np.flatnonzero(self.S), np.flatnonzero(self.E)
        self.SS, self.SE = np.ix_(self.Si, self.Si), np.ix_(self.Si, self.Ei)
        self.sn0, self.sn1 = np.asarray(sn0, float), np.asarray(sn1, float)
        self.eps_rate = np.asarray(eps_rate, float)
        self.T0, self.T1 = T0, T1

    def T(self, t):
        return self.T0 + t * (self.T1 - self.T0)


def star_target(mat, ctl, t):
    """sigma*(t) = sigma_n(t) - Sr si I and its rate."""
    T = ctl.T(t)
    si = mat.suction(T)
    sidot = mat.dsuction_dT(T) * (ctl.T1 - ctl.T0)
    sig = ctl.sn0 + t * (ctl.sn1 - ctl.sn0) - mat.saturation(si) * si * DELTA
    dsig = (ctl.sn1 - ctl.sn0) - mat.d_srsi_dsi(si) * sidot * DELTA
    return sig, dsig


def _active_sets(lc_candidate, si_candidate):
    sets = [(True, True), (True, False), (False, True), (False, False)]
    return [(a, b) for a, b in sets if (lc_candidate or not a) and (si_candidate or not b)]


# Deliberate mistakes, to show that the comparison's tolerances catch a wrong equation
# (tests/python/test_independent_integrator.py): each changes one equation of the docs.
MUTANTS = {
    "no_Ki": "elasticity without the ice term (1 - Sr) Ki",
    "lambda0_s0": "lambda0 instead of lambda(si) in the s0 hardening",
    "patm0": "patm = 0 in the s0 hardening and the SI multiplier",
    "p0_no_Sr": "Sr dropped from the SI term of the p0* hardening",
    "R_q_only": "|d eps_v^mp| dropped from the R hardening",
    "no_thermal": "no thermal strain",
    "literal": "the printed subloading form ln(P/(R pc + ps)) instead of the apex form",
    "voigt_weight": "F_sigma : De contracted without the factor 2 on the shear components",
}


def _solve_active_set(A, c, g, De, m, sd_extra, ctl, dsig_target, lc_cand, si_cand, Sr, m_v):
    """The first active set (LC, SI) satisfying the Kuhn-Tucker conditions, with the strain
    rate of the stress-controlled components; None when there is none."""
    De_m, De_d = De @ m, De @ DELTA / 3.0
    for lc, sia in _active_sets(lc_cand, si_cand):
        Lm, l0 = np.zeros((2, 6)), np.zeros(2)
        if lc and sia:
            Ai = np.linalg.inv(A)
            Lm = Ai[:, 0:1] * g[None, :]
            l0 = Ai @ c
        elif lc:
            Lm[0], l0[0] = g / A[0, 0], c[0] / A[0, 0]
        elif sia:
            l0[1] = c[1]
        C = De - De_m[:, None] * Lm[0][None, :] - De_d[:, None] * Lm[1][None, :]
        sd0 = -De_m * l0[0] - De_d * l0[1] + sd_extra
        deps = ctl.eps_rate.copy()
        S, E = ctl.Si, ctl.Ei
        if len(S):
            rhs = dsig_target[S] - sd0[S] - C[ctl.SE] @ deps[E]
            deps[S] = np.linalg.solve(C[ctl.SS], rhs)
        lam = Lm @ deps + l0
        tiny = 1e-12 * (1.0 + np.abs(deps).sum())
        ok = (not lc or lam[0] >= -tiny) and (not sia or lam[1] >= -tiny)
        if ok and lc_cand and not lc:  # elastic LC: R must not grow
            ok = g @ deps + c[0] - A[0, 1] * lam[1] <= tiny * (abs(g).sum() + abs(c[0]) + 1)
        if ok and si_cand and not sia:  # SI off: s0 must not fall behind si
            ok = c[1] + Sr * m_v * lam[0] <= tiny * (abs(c[1]) + 1)
        if ok:
            return lc, sia, C, sd0, deps, np.maximum(lam, 0.0)
    return None


def rates(mat, v0, y, t, ctl, mutant=None):
    """dy/dt and (LC, SI, det ratio) at stage time t; `mutant`: one of MUTANTS or None."""
    sig, p0, s0, eps = y[0:6], y[6], y[7], y[8:14]
    T, Tdot = ctl.T(t), ctl.T1 - ctl.T0
    si = mat.suction(T)
    sidot = mat.dsuction_dT(T) * Tdot
    Sr = mat.saturation(si)
    v = v0 * math.exp(eps[0] + eps[1] + eps[2])  # v = v0 exp(-eps_v)
    p, q, s = invariants(sig)
    De = mat.elastic_matrix(p, v, 1.0 if mutant == "no_Ki" else Sr)
    R_stress = mat.R_of_stress(p, q, p0, si)  # the subloading surface through the stress
    R = R_stress if mat.subloading else 1.0  # without subloading: the reference surface
    F_P, F_q, F_p0, F_si, F_R = mat.yield_gradients(p, q, p0, si, R)
    m_v, m_q = mat.flow(p, q, si)
    epsT = (0.0 if mutant == "no_thermal" else mat.alpha_T / 3.0 * Tdot) * DELTA
    hp = p0 * v / (mat.lambda0 - mat.kappa)  # d p0* = hp (Sr d eps_v^sp + d eps_v^mp)
    lam_s = mat.lambda0 if mutant == "lambda0_s0" else mat.lam(si)
    patm = 0.0 if mutant == "patm0" else PATM
    hs = (s0 + patm) * v / (lam_s - mat.kappa_s)  # d s0 = -hs (d eps_v^sp + Sr d eps_v^mp)
    Sr_h = 1.0 if mutant == "p0_no_Sr" else Sr
    dv_R = 0.0 if mutant == "R_q_only" else abs(m_v)
    hR0 = mat.R0 * (1.0 - R) if mat.subloading else 0.0
    lc_cand = mat.subloading or R_stress >= 1.0 - R_ON_SURFACE
    si_cand = si > 0.0 and si >= s0 * (1.0 - 1e-12)
    dsig_target = star_target(mat, ctl, t)[1]
    # the Rowe vertex (docs/casmf-model.md, departure 1): on the isotropic axis under a
    # prescribed deviatoric strain rate e_dot, either q stays 0 with d eps^mp_dev = e_dot
    # ("corner", valid when dlambda >= |e_dot|_q), or q leaves the axis along e_dot.
    on_axis = q <= Q_ZERO * (p + mat.kt * si)
    e_dot = ctl.eps_rate + ctl.eps_rate[0:3].sum() * (-DELTA / 3.0)
    eq_dot = math.sqrt(2.0 / 3.0 * float(np.sum(WEIGHT * e_dot * e_dot)))
    corner = (on_axis and mat.flow_rule == "rowe" and not len(ctl.Si) and eq_dot > 0.0)
    for mode in (("corner", "leave") if corner else ("regular",)):
        if mode == "regular":
            n_dev = np.zeros(6) if on_axis else 1.5 * s / q  # d q / d sigma
        else:
            n_dev = np.zeros(6) if mode == "corner" else e_dot / eq_dot
        mq_eff = 0.0 if (on_axis and mode != "leave") else m_q
        Fsig = -F_P * DELTA / 3.0 + F_q * n_dev
        g = De @ ((1.0 if mutant == "voigt_weight" else WEIGHT) * Fsig)  # F_sigma : De
        m = -m_v * DELTA / 3.0 + m_q * n_dev
        A = np.array([[g @ m - F_p0 * hp * m_v - F_R * hR0 * (dv_R + mq_eff),
                       g @ DELTA / 3.0 + F_p0 * hp * Sr_h], [-Sr * m_v, 1.0]])
        c = np.array([-g @ epsT + F_si * sidot, sidot / hs])
        sd_extra = -De @ epsT
        eqp_known = 0.0
        if mode == "corner":
            c[0] += F_R * hR0 * eq_dot
            sd_extra = sd_extra - De @ e_dot
            eqp_known = eq_dot
        sol = _solve_active_set(A, c, g, De, m, sd_extra, ctl, dsig_target, lc_cand, si_cand,
                                Sr, m_v)
        if sol is not None and mode == "corner" and not (sol[0] and sol[5][0] >= eq_dot):
            sol = None  # the corner needs dlambda m_q >= eq_dot (m_q = 1)
        if sol is not None:
            break
    else:
        raise LossOfControl("no consistent active set at t = %g" % t, t)
    lc, sia, C, sd0, deps, lam = sol
    dy = np.empty(15)
    dy[0:6] = C @ deps + sd0
    dy[6] = hp * (m_v * lam[0] - Sr_h * lam[1])
    dy[7] = hs * (lam[1] - Sr * m_v * lam[0])
    if s0 <= 0.0 and dy[7] < 0.0:  # s0 floored at 0 (docs/casmf-model.md, departure 2)
        dy[7] = 0.0
    dy[8:14] = deps
    dy[14] = eqp_known if mode == "corner" else mq_eff * lam[0]
    # det of the tangent restricted to the stress-controlled components over the elastic one
    # (for a stress-controlled LC step it is H / A11, H the plastic modulus)
    det_ratio = 1.0
    if len(ctl.Si):
        det_ratio = np.linalg.det(C[ctl.SS]) / np.linalg.det(De[ctl.SS])
    return dy, (lc, sia, det_ratio)


def net_from_pq(p, q):
    return np.array([-(p - q / 3.0), -(p - q / 3.0), -(p + 2.0 * q / 3.0), 0.0, 0.0, 0.0])


def initial_state(mat, ini, mat_ini):
    """docs/path-files.md, `initial`: returns y0, T0, v0."""
    if "temperature_C" in ini:
        T = float(ini["temperature_C"]) + KELVIN
    elif "si" in ini:
        T = mat.temperature_of_suction(float(ini["si"]))
    else:
        T = mat.Tf
    si = float(ini["si"]) if "si" in ini else mat.suction(T)
    Sr = mat.saturation(si)
    q = float(ini.get("q", 0.0))
    if "p" in ini:
        sig = net_from_pq(float(ini["p"]), q) - Sr * si * DELTA
    elif "p_star" in ini:
        sig = net_from_pq(float(ini["p_star"]), q)
    else:
        raise NotImplementedError("initial stress tensors are not implemented here")
    p = invariants(sig)[0]
    if "p0" in ini:
        p0 = float(ini["p0"])
    elif "OCR" in ini:
        p0 = float(ini["OCR"]) * p
    elif "p0" in mat_ini:
        p0 = float(mat_ini["p0"])
    else:
        p0 = float(mat_ini["OCR"]) * p
    s0 = max(float(ini.get("s0", mat_ini.get("s0", 0.0))), si)
    e0 = float(ini.get("e0", mat_ini.get("e0")))
    y = np.zeros(15)
    y[0:6], y[6], y[7] = sig, p0, s0
    R = mat.R_of_stress(p, invariants(sig)[1], p0, si) if mat.subloading else 1.0
    if R > 1.0 + 1e-12:
        raise ValueError("initial state outside the reference surface (R = %g)" % R)
    return y, T, 1.0 + e0


def stage_control(mat, st, y, T0):
    """docs/path-files.md, "Stages" (the types used by the independent check)."""
    si = mat.suction(T0)
    sn0 = y[0:6] + mat.saturation(si) * si * DELTA
    if "to_C" in st:
        T1 = float(st["to_C"]) + KELVIN
    elif "to_si" in st:
        T1 = mat.temperature_of_suction(float(st["to_si"]))
    else:
        T1 = T0
    kind, allS, zero = st["type"], [True] * 6, np.zeros(6)
    if kind == "temperature":
        return Control(allS, sn0, sn0, zero, T0, T1)
    if kind == "isotropic":
        return Control(allS, sn0, -float(st["p"]) * DELTA, zero, T0, T1)
    if kind == "pq":
        return Control(allS, sn0, net_from_pq(float(st["p"]), float(st["q"])), zero, T0, T1)
    if kind == "simple_shear":  # eps_zx grows by gamma/2, every other strain held
        gamma = float(st["shear_strain"])
        return Control([False] * 6, sn0, sn0, [0, 0, 0, 0, 0, gamma / 2.0], T0, T1)
    ea = float(st["axial_strain"])
    if kind == "triaxial_drained":
        mask = [True, True, False, True, True, True]
        return Control(mask, sn0, sn0, [0, 0, -ea, 0, 0, 0], T0, T1)
    if kind == "oedometric":  # lateral and shear strains zero, axial strain increment
        return Control([False] * 6, sn0, sn0, [0, 0, -ea, 0, 0, 0], T0, T1)
    if kind == "triaxial_undrained":
        return Control([False] * 6, sn0, sn0, [ea / 2, ea / 2, -ea, 0, 0, 0], T0, T1)
    raise NotImplementedError("stage type %r not implemented here" % kind)


def row(mat, v0, y, T, stage):
    sig, p0, s0, eps = y[0:6], y[6], y[7], y[8:14]
    si = mat.suction(T)
    Sr = mat.saturation(si)
    p, q, _ = invariants(sig)
    ev = -(eps[0] + eps[1] + eps[2])
    R = mat.R_of_stress(p, q, p0, si)  # reported through the stress, also without subloading
    return dict(stage=stage, T_C=T - KELVIN, si=si, Sr=Sr, e=v0 * math.exp(-ev) - 1.0,
                p_star=p, p_net=p - Sr * si, q=q, ev=ev, ea=-eps[2], p0=p0,
                pc=mat.pc(p0, si), s0=s0, R=R, eq_p=y[14],
                **{"sig_star_" + c: sig[i] for i, c in enumerate(COMPONENTS)})


def _rk4_stage(mat, v0, y, ctl, n_inc, substeps, mutant):
    """Fixed-step classical RK4, `substeps` steps per increment; the stress-controlled
    components are reset to their targets after each step (they are known functions of t)."""
    n = n_inc * substeps
    h = 1.0 / n
    out = []
    for i in range(n):
        t = i * h
        k1 = rates(mat, v0, y, t, ctl, mutant)[0]
        k2 = rates(mat, v0, y + 0.5 * h * k1, t + 0.5 * h, ctl, mutant)[0]
        k3 = rates(mat, v0, y + 0.5 * h * k2, t + 0.5 * h, ctl, mutant)[0]
        k4 = rates(mat, v0, y + h * k3, t + h, ctl, mutant)[0]
        y = y + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        y[0:6][ctl.S] = star_target(mat, ctl, t + h)[0][ctl.S]
        y[7] = max(y[7], 0.0)
        if (i + 1) % substeps == 0:
            out.append((t + h, y.copy()))
    return out, 4 * n


def _adaptive_stage(mat, v0, y, ctl, n_inc, rtol, mutant):
    """scipy's RK45 (Dormand-Prince) with error control on a scaled state; output at the
    increment ends. Returns (t, y) pairs, the right-hand-side count and the failure time: the
    last accepted t before the stress controls cannot be met with a positive determinant ratio
    (None when the stage ends normally)."""
    from scipy.integrate import RK45

    sscale = max(np.abs(y[0:6]).max(), y[6], 1e5)
    scale = np.array([sscale] * 6 + [y[6], max(y[7], 1e5)] + [1.0] * 7)
    atol = rtol * np.array([1.0] * 8 + [1e-2] * 7)
    calls = [0]

    def fun(t, z):
        calls[0] += 1
        dy, (_, _, det_ratio) = rates(mat, v0, z * scale, t, ctl, mutant)
        if det_ratio <= 0.0:
            raise LossOfControl("determinant ratio %g at t = %g" % (det_ratio, t), t)
        return dy / scale

    t_eval = np.arange(1, n_inc + 1) / n_inc
    out, j, t, z, h = [], 0, 0.0, y / scale, min(1e-3, 1.0 / n_inc)
    while t < 1.0:
        # a trial state of a long step may fall where the controls cannot be met: restart from
        # the last accepted state with a quarter of the step; the stage has failed when the
        # step needed falls below 1e-10 of the stage
        solver = RK45(fun, t, z, 1.0, rtol=rtol, atol=atol, first_step=min(h, 1.0 - t))
        try:
            while solver.status == "running":
                msg = solver.step()
                if solver.status == "failed":
                    raise LossOfControl("RK45: %s" % msg, solver.t)
                dense = solver.dense_output()
                while j < n_inc and t_eval[j] <= solver.t + 1e-14:
                    out.append((t_eval[j], dense(t_eval[j]) * scale))
                    j += 1
                t, z, h = solver.t, solver.y, solver.step_size
        except LossOfControl:
            h = 0.25 * min(h, solver.step_size or h)
            if h < 1e-10:
                return out, calls[0], t
    return out, calls[0], None


def run_path(path_file, method="adaptive", rtol=1e-8, substeps=4, increments=None,
             mutant=None, stats=None):
    """Integrate a path file; returns a list of rows (row 0 and one per increment).

    method "adaptive" (RK45, relative tolerance rtol) or "rk4" (substeps per increment)."""
    spec = load_json(path_file)
    mfile = spec["material"]
    md = load_json(os.path.join(os.path.dirname(path_file), mfile)) if isinstance(mfile, str) \
        else mfile
    md = merge_patch(md, spec.get("material_overrides", {}))
    if mutant == "literal":
        md = merge_patch(md, {"subloading_form": "literal"})
    mat = Material(md)
    y, T, v0 = initial_state(mat, spec["initial"], md.get("initial_state", {}))
    rows = [row(mat, v0, y, T, 0)]
    ncalls = 0
    for k, st in enumerate(spec["stages"]):
        ctl = stage_control(mat, st, y, T)
        n_inc = int(increments or st["increments"])
        t_fail = None
        if method == "rk4":
            out, nc = _rk4_stage(mat, v0, y, ctl, n_inc, substeps, mutant)
        else:
            out, nc, t_fail = _adaptive_stage(mat, v0, y, ctl, n_inc, rtol, mutant)
        ncalls += nc
        for t, yk in out:
            rows.append(row(mat, v0, yk, ctl.T(t), k + 1))
        if t_fail is not None:
            if stats is not None:
                T_f = ctl.T(t_fail)
                stats.update(rhs_calls=ncalls, failure_stage=k + 1, failure_t=t_fail,
                             failure_si=mat.suction(T_f), failure_T_C=T_f - KELVIN)
            return rows
        y = out[-1][1].copy()
        y[0:6][ctl.S] = star_target(mat, ctl, 1.0)[0][ctl.S]
        T = ctl.T1
    if stats is not None:
        stats["rhs_calls"] = ncalls
    return rows
