"""An independent integrator of the CASM-F rate equations, written from docs/casmf-model.md.

Written without reading libcasmf, the driver or their tests: every equation below is the one
stated in docs/casmf-model.md (section "Equations") or docs/path-files.md, in rate form, and
each place where those pages leave a choice open is marked "DOC GAP" (listed again in
docs/independent-check.md).

Conventions (docs/casmf-model.md, "Conventions"): tension-positive tensors in Voigt order
xx, yy, zz, xy, yz, zx with tensor shear components; p = -tr(sigma)/3, q = sqrt(3/2 s:s),
eps_v = -tr(eps). A double contraction of two such vectors weighs the shear entries by 2.
"""

import json
import math

import numpy as np

DELTA = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
WEIGHT = np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])  # a:b = sum(WEIGHT * a * b)
_DD = np.outer(DELTA, DELTA)
_DEV = np.eye(6) - _DD / 3.0  # deviatoric projector on tensor-component Voigt vectors
KELVIN = 273.15
# DOC GAP: docs/casmf-model.md uses patm (s0 hardening, SI multiplier) but gives no value.
PATM = 101325.0


def strip_comments(text):
    """Remove // comments outside JSON strings (docs/material-files.md allows them)."""
    out, in_str, esc, i = [], False, False, 0
    while i < len(text):
        c = text[i]
        if in_str:
            out.append(c)
            esc = (c == "\\") and not esc
            if c == '"' and not esc:
                in_str = False
        elif c == '"':
            in_str, esc = True, False
            out.append(c)
        elif text.startswith("//", i):
            while i < len(text) and text[i] != "\n":
                i += 1
            continue
        else:
            out.append(c)
        i += 1
    return "".join(out)


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.loads(strip_comments(f.read()))


def merge_patch(target, patch):
    """JSON merge patch (docs/path-files.md, material_overrides)."""
    if not isinstance(patch, dict):
        return patch
    out = dict(target) if isinstance(target, dict) else {}
    for k, v in patch.items():
        if v is None:
            out.pop(k, None)
        else:
            out[k] = merge_patch(out.get(k), v)
    return out


class Material:
    """The parameters of docs/material-files.md and the relations of docs/casmf-model.md."""

    def __init__(self, d):
        self.d = d
        for key in ("lambda0", "kappa", "kappa_s", "Ki", "nu", "M", "kt", "r", "beta", "Pr",
                    "rc", "nc", "R0", "Lf", "rho_i", "alpha_T"):
            setattr(self, key, float(d[key]))
        self.subloading = bool(d["subloading"])
        self.flow_rule = d["flow_rule"]
        self.form = d.get("subloading_form", "apex")
        self.p_min = float(d.get("p_min", 1e3))
        self.Tf = float(d["Tf_C"]) + KELVIN
        self.lnrc = math.log(self.rc)
        sf = d["sfcc"]
        self.sfcc = sf["type"]
        if self.sfcc == "van_genuchten":
            self.ga, self.gn, self.gc = float(sf["ga"]), float(sf["gn"]), float(sf["gc"])
            self.Sres = 1.0 - float(sf["Simax"])
        elif self.sfcc == "fixed":
            self.Sr_fixed = float(sf["Sr"])
        else:
            raise NotImplementedError("freezing curve %r not implemented here" % self.sfcc)

    # --- suction and saturation (docs/casmf-model.md, "Equations", first item)
    def suction(self, T):
        """si = -Lf rho_i ln(T/Tf) below Tf (T in K), 0 above."""
        return -self.Lf * self.rho_i * math.log(T / self.Tf) if T < self.Tf else 0.0

    def dsuction_dT(self, T):
        return -self.Lf * self.rho_i / T if T < self.Tf else 0.0

    def temperature_of_suction(self, si):
        return self.Tf * math.exp(-si / (self.Lf * self.rho_i))

    def saturation(self, si):
        if self.sfcc == "fixed":
            return self.Sr_fixed
        x = (self.ga * max(si, 0.0)) ** self.gn
        return self.Sres + (1.0 - self.Sres) * (1.0 + x) ** (-self.gc)

    def d_srsi_dsi(self, si):
        """d(Sr si)/dsi = Sr + si dSr/dsi; the second term is finite at si = 0 for any gn."""
        if self.sfcc == "fixed":
            return self.Sr_fixed
        x = (self.ga * max(si, 0.0)) ** self.gn
        si_dsr = -(1.0 - self.Sres) * self.gc * self.gn * x * (1.0 + x) ** (-self.gc - 1.0)
        return self.saturation(si) + si_dsr

    # --- LC (docs/casmf-model.md: ps, P, lambda(si), pc)
    def lam(self, si):
        return self.lambda0 * ((1.0 - self.r) * math.exp(-self.beta * si) + self.r)

    def dlam_dsi(self, si):
        return -self.lambda0 * (1.0 - self.r) * self.beta * math.exp(-self.beta * si)

    def pc(self, p0, si):
        a = (self.lambda0 - self.kappa) / (self.lam(si) - self.kappa)
        return self.Pr * (p0 / self.Pr) ** a

    def R_of_stress(self, p, q, p0, si):
        """The R for which F_R(p, q) = 0 (the subloading surface through the stress)."""
        ps = self.kt * si
        P = p + ps
        X = (q / (self.M * P)) ** self.nc
        pc = self.pc(p0, si)
        if self.form == "apex":
            return P / (pc + ps) * self.rc ** X
        return (P * self.rc ** X - ps) / pc

    def yield_gradients(self, p, q, p0, si, R):
        """Partial derivatives of F_R: (F_p, F_q, F_p0, F_si, F_R)."""
        M, nc, L, kt = self.M, self.nc, self.lnrc, self.kt
        ps = kt * si
        P = p + ps
        X = (q / (M * P)) ** nc
        F_P = -nc * X / P + 1.0 / (P * L)
        F_q = nc * (q / (M * P)) ** (nc - 1.0) / (M * P) if q > 0.0 else 0.0
        lam = self.lam(si)
        a = (self.lambda0 - self.kappa) / (lam - self.kappa)
        pc = self.Pr * (p0 / self.Pr) ** a
        dpc_dp0 = a * pc / p0
        da_dsi = -(self.lambda0 - self.kappa) / (lam - self.kappa) ** 2 * self.dlam_dsi(si)
        dpc_dsi = pc * math.log(p0 / self.Pr) * da_dsi
        if self.form == "apex":  # ln(P / (R (pc + ps))) / ln rc
            den = pc + ps
            F_p0 = -dpc_dp0 / (den * L)
            F_si = F_P * kt - (dpc_dsi + kt) / (den * L)
            F_R = -1.0 / (R * L)
        else:  # "literal": ln(P / (R pc + ps)) / ln rc
            den = R * pc + ps
            F_p0 = -R * dpc_dp0 / (den * L)
            F_si = F_P * kt - (R * dpc_dsi + kt) / (den * L)
            F_R = -pc / (den * L)
        return F_P, F_q, F_p0, F_si, F_R

    # --- flow (docs/casmf-model.md: Rowe and associated)
    def flow(self, p, q, si):
        """(m_v, m_q): d eps_v^mp = dlambda m_v, d eps_q^mp = dlambda m_q."""
        M = self.M
        P = p + self.kt * si
        eta = q / P
        if self.flow_rule == "rowe":
            eta = min(eta, 0.9 * (9.0 + 3.0 * M) / (2.0 * M))
            return 9.0 * (M - eta) / (9.0 + 3.0 * M - 2.0 * M * eta), 1.0
        eb = eta / M
        return 1.0 / self.lnrc - self.nc * eb ** self.nc, self.nc * eb ** (self.nc - 1.0) / M

    # --- elasticity (docs/casmf-model.md: K, G; rate form of the step formula)
    def elastic_matrix(self, p, v, Sr):
        K = v * max(p, self.p_min) / self.kappa + (1.0 - Sr) * self.Ki
        G = 3.0 * K * (1.0 - 2.0 * self.nu) / (2.0 * (1.0 + self.nu))
        return K * _DD + 2.0 * G * _DEV


def invariants(sig):
    p = -(sig[0] + sig[1] + sig[2]) / 3.0
    s = sig + p * DELTA
    q = math.sqrt(1.5 * float(np.sum(WEIGHT * s * s)))
    return p, q, s
