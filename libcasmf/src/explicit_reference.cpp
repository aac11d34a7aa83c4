#include "casmf/explicit_reference.hpp"

#include <algorithm>
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/model/elasticity.hpp"
#include "casmf/model/flow.hpp"
#include "casmf/model/yield.hpp"

namespace casmf {

namespace {

struct Partials {
  double F, Fp, Fq, Fp0, Fsi;  // yield function and its partials (R at its current value)
};

Partials yield_partials(const CasmfParams& P, double p, double q, double p0, double si, double R) {
  using D = Dual<4>;
  const D pd = D::variable(p, 0), qd = D::variable(q, 1), p0d = D::variable(p0, 2),
          sid = D::variable(si, 3);
  const D pc = preconsolidation_pc(p0d, lambda_si(sid, P), P);
  const D F = yield_function(pd, qd, pc, P.kt * sid, D(R), P);
  return {F.v, F.d[0], F.d[1], F.d[2], F.d[3]};
}

double state_R(const CasmfParams& P, const MaterialState& s, double si) {
  const double ps = P.kt * si;
  const double p = mean_pressure(s.sig);
  const double pc = preconsolidation_pc(s.p0, P.lambda_of(si), P);
  return subloading_ratio(p, deviatoric_q(s.sig), pc, ps, P);
}

}  // namespace

RateIncrement rate_form(const CasmfParams& P, const MaterialState& s, double si, double v,
                        const Vec6& deps_m, double dsi) {
  RateIncrement out;
  const double Sr = P.sfcc.from_suction(si).Sr;
  const double lam = P.lambda_of(si);
  const double ps = P.kt * si;
  const double p = mean_pressure(s.sig);
  const Vec6 sdev = deviator(s.sig);
  const double q = std::sqrt(1.5 * ddot(sdev, sdev));
  const double Pt = p + ps;
  const double K = tangent_bulk_modulus(p, Sr, v, P);
  const double G = P.shear_factor() * K;
  const double dev = volumetric_strain(deps_m);
  const Vec6 de = deviator(deps_m);
  const double qscale = std::max(Pt, P.p_min);
  const bool has_q = q > 1e-12 * qscale;
  const double dq_tr = has_q ? 1.5 * ddot(sdev, 2.0 * G * de) / q : 0.0;

  double m_v = 0.0, m_q = 0.0;
  {
    const FlowDirection<double> f = lc_flow(q, Pt, P);
    m_v = f.m_v;
    m_q = has_q ? f.m_q : 0.0;
  }
  const double R = P.subloading ? std::min(state_R(P, s, si), 1.0) : 1.0;
  const Partials F = yield_partials(P, p, q, s.p0, si, R);
  const double hp0 = s.p0 * v / (P.lambda0 - P.kappa);
  // d(ln rc F) / dR for the apex and literal forms: F_R = ... - ln(size)/ln rc.
  const double pc = preconsolidation_pc(s.p0, lam, P);
  const double FR = P.subloading_form == SubloadingForm::apex ? -1.0 / (R * P.ln_rc())
                                                              : -pc / ((R * pc + ps) * P.ln_rc());
  const double hR = P.subloading ? (1.0 - R) * P.R0 * (std::abs(m_v) + m_q) : 0.0;

  auto dF = [&](double dl, double dls) {
    const double dp = K * (dev - m_v * dl + dls);
    const double dq = dq_tr - 3.0 * G * m_q * dl;
    const double dp0 = hp0 * (-Sr * dls + m_v * dl);
    return F.Fp * dp + F.Fq * dq + F.Fp0 * dp0 + F.Fsi * dsi + (P.subloading ? FR * hR * dl : 0.0);
  };
  // SI active: ds0 = dsi fixes dlambda_s = c0 + c1 dlambda.
  bool si_on = si >= s.s0 * (1.0 - 1e-12) && dsi >= 0.0 && si > 0.0;
  double c0 = 0.0, c1 = 0.0;
  double dl = 0.0, dls = 0.0;
  for (int pass = 0; pass < 2; ++pass) {
    c0 = si_on ? dsi * (lam - P.kappa_s) / ((s.s0 + kAtmosphere) * v) : 0.0;
    c1 = si_on ? Sr * m_v : 0.0;
    dl = 0.0;
    const double f0 = dF(0.0, c0);
    const bool on_surface = P.subloading || F.F >= -1e-9;
    if (on_surface && f0 > 0.0) {
      const double f1 = dF(1.0, c0 + c1) - f0;
      if (f1 < 0.0) dl = -f0 / f1;
    }
    dls = c0 + c1 * dl;
    if (si_on && dls < 0.0) {
      si_on = false;
      continue;
    }
    break;
  }
  out.lc = dl > 0.0;
  out.si = si_on;
  out.dev_mp = m_v * dl;
  out.deq_mp = m_q * dl;
  out.dev_sp = -dls;
  const double dp = K * (dev - out.dev_mp - out.dev_sp);
  Vec6 ds = 2.0 * G * de;
  if (has_q) ds -= 2.0 * G * out.deq_mp * 1.5 * sdev / q;
  out.dsig = -dp * identity6() + ds;
  out.dp0 = hp0 * (Sr * out.dev_sp + out.dev_mp);
  out.ds0 =
      si_on ? dsi : -(s.s0 + kAtmosphere) * v / (lam - P.kappa_s) * (out.dev_sp + Sr * out.dev_mp);
  return out;
}

ExplicitResult integrate_explicit(const CasmfParams& P, const MaterialState& n, const StepInput& in,
                                  const ExplicitOptions& opt) {
  ExplicitResult res;
  const double si0 = in.prescribed_suction ? in.si_n : P.sfcc.cc.suction(in.T_n);
  const double si1 = in.prescribed_suction ? in.si_np1 : P.sfcc.cc.suction(in.T_np1);
  const Vec6 deps_m = in.deps - (P.alpha_T / 3.0) * (in.T_np1 - in.T_n) * identity6();
  const double dev_tot = volumetric_strain(in.deps);
  const double vn = 1.0 + n.e;
  MaterialState s = n;
  double T = 0.0, dT = 1.0;
  auto F_of = [&](const MaterialState& st, double si) -> double {
    const double ps = P.kt * si;
    const double p = mean_pressure(st.sig);
    if (p + ps <= 0.0) return INFINITY;
    const double pc = preconsolidation_pc(st.p0, P.lambda_of(si), P);
    return yield_function(p, deviatoric_q(st.sig), pc, ps, 1.0, P);
  };
  auto apply = [&](const MaterialState& a, const RateIncrement& k, double w) {
    MaterialState b = a;
    b.sig += w * k.dsig;
    b.p0 += w * k.dp0;
    b.s0 += w * k.ds0;
    b.ev_p += w * (k.dev_mp + k.dev_sp);
    b.eq_p += w * k.deq_mp;
    b.ev_sp += w * k.dev_sp;
    return b;
  };
  while (T < 1.0) {
    dT = std::min(dT, 1.0 - T);
    if (dT < opt.min_dT || res.substeps + res.rejected > opt.max_substeps) return res;
    const double sa = si0 + T * (si1 - si0), sb = si0 + (T + dT) * (si1 - si0);
    const double va = vn * std::exp(-T * dev_tot), vb = vn * std::exp(-(T + dT) * dev_tot);
    const Vec6 d = dT * deps_m;
    const RateIncrement k1 = rate_form(P, s, sa, va, d, sb - sa);
    const MaterialState s1 = apply(s, k1, 1.0);
    const RateIncrement k2 = rate_form(P, s1, sb, vb, d, sb - sa);
    MaterialState s2 = apply(s, k1, 0.5);
    s2 = apply(s2, k2, 0.5);
    const double scale = std::max(std::sqrt(ddot(s2.sig, s2.sig)), P.p_min);
    double err = std::sqrt(ddot(k2.dsig - k1.dsig, k2.dsig - k1.dsig)) / (2.0 * scale);
    err = std::max(err, std::abs(k2.dp0 - k1.dp0) / (2.0 * s2.p0));
    err = std::max(err, std::abs(k2.ds0 - k1.ds0) / (2.0 * (s2.s0 + kAtmosphere)));
    bool crossed = false;
    if (!P.subloading && F_of(s, sa) < -opt.ftol && F_of(s2, sb) > opt.ftol) crossed = true;
    if (!std::isfinite(err)) err = 1e300;
    if (err <= opt.tolerance && !crossed) {
      s = s2;
      T += dT;
      ++res.substeps;
      const double f = err > 0.0 ? 0.9 * std::sqrt(opt.tolerance / err) : 2.0;
      dT *= std::clamp(f, 0.1, 2.0);
    } else {
      ++res.rejected;
      const double f = crossed ? 0.5 : 0.9 * std::sqrt(opt.tolerance / err);
      dT *= std::clamp(f, 0.05, 0.5);
    }
  }
  s.e = vn * std::exp(-dev_tot) - 1.0;
  s.s0 = std::max(s.s0, 0.0);
  const double Rs = state_R(P, s, si1);
  s.R = P.subloading ? Rs : std::min(Rs, 1.0);
  res.state = s;
  res.si = si1;
  res.ok = true;
  return res;
}

}  // namespace casmf
