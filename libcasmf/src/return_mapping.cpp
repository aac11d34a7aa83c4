// Implicit (backward-Euler) return mapping of CASM-F on the reduced isotropic system, and its
// consistent tangent by implicit differentiation of the same residual (docs/casmf-model.md).
//
// The residual, its unknowns X = (p*/pref, q/pref, dlambda_m, dlambda_s) and the strain
// measures z = (de_v, s_n:de, de:de, si) are in residual.hpp. The deviatoric direction is that of
// the trial deviator s_n + 2 G de, G the step's secant shear modulus. The Jacobian dr/dX and
// dr/dz come from the chain rule in residual.hpp (checked against dual numbers in the tests), so
// they are exact for this residual. The tangent: dX/dz = -J^-1 dr/dz, then
// sigma* = -p I + (q / q_tr) s_tr is differentiated through z(eps).
#include <algorithm>
#include <cmath>

#include "casmf/integrate.hpp"
#include "lu4.hpp"
#include "residual.hpp"
#include "tangent.hpp"

namespace casmf {

namespace {

using detail::Ctx;
using detail::linearise;
using detail::Linearised;
using detail::Lu4;
using detail::Mat4;
using detail::tangent;
using detail::Vec4;

// p0*_{n+1} and s0_{n+1} at a solution (model/hardening.hpp).
double p0_value(const Ctx& c, const Linearised& e) {
  return harden_p0(c.p0n, e.dev_sp, e.dev_mp, c.Sr, c.v, *c.P);
}
double s0_value(const Ctx& c, const Linearised& e) {
  if (c.si) return e.s0;
  return harden_s0(c.s0n, e.dev_sp, e.dev_mp, c.Sr, c.lam, c.v, *c.P);
}

double residual_norm(const Linearised& e) {
  double m = 0.0;
  for (double r : e.r) {
    if (!std::isfinite(r)) return INFINITY;
    m = std::max(m, std::abs(r));
  }
  return m;
}

// Merit function of the line search: the Newton step is a descent direction of |r|^2.
double merit(const Linearised& e) {
  double m = 0.0;
  for (double r : e.r) m += r * r;
  return std::isfinite(m) ? m : INFINITY;
}

Mat4 jacobian(const Linearised& e) {
  Mat4 J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = e.gr[i][j];
  return J;
}

// Newton with a backtracking line search that keeps P = p* + ps > 0 and the residual falling.
// On return E holds the values at X. When the quadratic model predicts the last step, the trial
// is evaluated in values alone, or with dr/dX and dr/dz if the tangent is wanted (then *full is
// set: E is linearised at the solution, and the tangent need not evaluate it again).
bool newton(const Ctx& c, double* X, const IntegrateOptions& opt, int& iters, Linearised& E,
            double& min_P, bool& hit_q0, bool* full) {
  const double ps = c.P->kt * c.z[3];
  const int rows = c.si ? 4 : 3;
  // two buffers: the accepted point and the line-search trial, swapped on acceptance
  Linearised buf;
  Linearised* cur = &E;
  Linearised* trial = &buf;
  bool trial_full = false;
  *full = false;
  auto done = [&](bool ok) {
    if (cur != &E) E = *cur;
    return ok;
  };
  linearise<4>(c, X, E);
  double rn = residual_norm(E);
  double phi = merit(E);
  auto record = [&](double v) {
    if (opt.trace && opt.trace_count && *opt.trace_count < 64) opt.trace[(*opt.trace_count)++] = v;
  };
  record(rn);
  for (int it = 0; it < opt.max_iterations; ++it) {
    if (rn < opt.tolerance) return done(true);
    const Mat4 J = jacobian(*cur);
    Vec4 rhs;
    for (int i = 0; i < 4; ++i) rhs[i] = -cur->r[i];
    Lu4 lu;
    if (!lu.factor(J, rows)) return done(false);
    const Vec4 dX = lu.solve(rhs);
    if (!dX.allFinite()) return done(false);
    double alpha = 1.0;
    bool accepted = false;
    double Xn[4];
    // The Jacobian dr/dX at the solution is not needed by Newton. When the quadratic model
    // says this step is the last one (rn^2 < tolerance), the trial point is evaluated in values
    // first (with dr/dz too when the tangent is wanted), and again with dr/dX only if Newton
    // has to go on.
    const bool values_first = rn * rn < opt.tolerance;
    for (int ls = 0; ls < 20; ++ls) {
      for (int k = 0; k < 4; ++k) Xn[k] = X[k] + alpha * dX[k];
      if (c.corner) Xn[1] = 0.0;  // q = 0 exactly in the corner
      min_P = std::min(min_P, (Xn[0] * c.pref + ps) / c.pref);
      if (Xn[1] < 0.0) hit_q0 = true;
      if (Xn[0] * c.pref + ps > 0.0 && Xn[1] >= 0.0) {
        trial_full = values_first && opt.tangent;
        if (trial_full)
          linearise<8>(c, Xn, *trial);
        else if (values_first)
          linearise<0>(c, Xn, *trial);
        else
          linearise<4>(c, Xn, *trial);
        double rnn = residual_norm(*trial);
        double phin = merit(*trial);
        if (phin < (1.0 - 2e-4 * alpha) * phi || rnn < opt.tolerance) {
          if (values_first && !trial_full && !(rnn < opt.tolerance)) {
            linearise<4>(c, Xn, *trial);
            rnn = residual_norm(*trial);
            phin = merit(*trial);
          }
          rn = rnn;
          phi = phin;
          record(rn);
          accepted = true;
          break;
        }
      }
      alpha *= 0.5;
    }
    ++iters;
    if (!accepted) return done(false);
    for (int k = 0; k < 4; ++k) X[k] = Xn[k];
    std::swap(cur, trial);
    *full = trial_full;
  }
  return done(rn < opt.tolerance);
}

bool finite_state(const MaterialState& s) {
  return s.sig.allFinite() && std::isfinite(s.p0) && std::isfinite(s.s0) && std::isfinite(s.R) &&
         std::isfinite(s.e);
}

// A purely elastic step in closed form: stress and tangent without the Newton machinery.
// Duals carry d/d eps_v (direction 0) and d/d si (direction 1, through Sr).
void elastic_step_closed_form(const Ctx& c, const ElasticStep<Dual<2>>& el, const MaterialState& n,
                              const StepInput& in, const Vec6& sn, const Vec6& de, double dsi_dT,
                              StepResult& out) {
  using D2 = Dual<2>;
  const CasmfParams& P = *c.P;
  const D2 G = P.shear_factor() * el.K_sec;
  const Vec6 I = identity6();
  MaterialState& s = out.state;
  s = n;
  s.sig = -el.p.v * I + sn + 2.0 * G.v * de;
  s.e = c.v * std::exp(-volumetric_strain(in.deps)) - 1.0;
  out.pc = preconsolidation_pc(n.p0, c.lam, P);
  out.si_active = false;
  out.status = Status::elastic;
  // d eps_v / d eps_J = -1 for the normal components
  Mat6& C = out.tangent;
  C.setZero();
  C.topLeftCorner<3, 3>().setConstant(el.p.d[0]);
  for (int j = 0; j < 3; ++j) C.col(j) -= 2.0 * de * G.d[0];
  for (int i = 0; i < 6; ++i) C(i, i) += 2.0 * G.v;
  C.topLeftCorner<3, 3>().array() -= 2.0 * G.v / 3.0;
  out.dsig_dsi = -el.p.d[1] * I + 2.0 * G.d[1] * de;
  out.dsig_dT = out.dsig_dsi * dsi_dT - C * ((P.alpha_T / 3.0) * I);
  if (!s.sig.allFinite() || !C.allFinite()) out.status = Status::failed;
}

}  // namespace

const char* status_name(Status s) {
  switch (s) {
    case Status::elastic:
      return "elastic";
    case Status::plastic:
      return "plastic";
    case Status::substepped:
      return "substepped";
    case Status::apex:
      return "apex";
    case Status::failed:
      return "failed";
  }
  return "?";
}

CasmfModel::CasmfModel(const CasmfParams& p) : p_(p) {
  p_.validate();
  ln_rc_ = p_.ln_rc();
}

double CasmfModel::pc(double p0, double si) const {
  return preconsolidation_pc(p0, lambda_si(si, p_), p_);
}

double CasmfModel::ratio_through(const Vec6& sig, double p0, double si) const {
  const double ps = p_.kt * si;
  const double p = mean_pressure(sig);
  if (p + ps <= 0.0) return INFINITY;
  return subloading_ratio(p, deviatoric_q(sig), pc(p0, si), ps, p_);
}

MaterialState CasmfModel::initial_state(const Vec6& sig, double p0, double s0, double e,
                                        double si) const {
  MaterialState s;
  s.sig = sig;
  s.p0 = p0;
  s.s0 = s0;
  s.e = e;
  if (!(p0 > 0.0)) throw ParameterError("initial.p0", "expected a positive p0* (Pa)");
  if (!(e > 0.0)) throw ParameterError("initial.e0", "expected a positive void ratio (-)");
  if (!(s0 >= 0.0)) throw ParameterError("initial.s0", "expected a non-negative s0 (Pa)");
  if (!(si <= s0))
    throw ParameterError("initial.s0",
                         "expected s0 >= the initial suction si = " + std::to_string(si) +
                             " Pa (s0 is the largest suction the soil has seen)");
  const double R = ratio_through(sig, p0, si);
  if (!std::isfinite(R))
    throw ParameterError("initial", "the stress is in tension beyond ps = kt si (p* + ps <= 0)");
  if (R > 1.0 + 1e-9)
    throw ParameterError("initial", "the stress lies outside the reference yield surface (R = " +
                                        std::to_string(R) + " > 1)");
  s.R = std::min(R, 1.0);
  return s;
}

StepResult CasmfModel::integrate(const MaterialState& n, const StepInput& in,
                                 const IntegrateOptions& opt) const {
  StepResult r = integrate_once(n, in, opt);
  if (r.status != Status::failed) return r;
  int iters = r.iterations;
  for (int level = 1; level <= opt.max_substep_level; ++level) {
    const int N = 1 << level;
    MaterialState s = n;
    StepResult rk;
    bool ok = true;
    for (int k = 0; k < N; ++k) {
      const double a = double(k) / N, b = double(k + 1) / N;
      StepInput sub;
      sub.deps = in.deps / N;
      sub.T_n = in.T_n + a * (in.T_np1 - in.T_n);
      sub.T_np1 = in.T_n + b * (in.T_np1 - in.T_n);
      sub.prescribed_suction = in.prescribed_suction;
      sub.si_n = in.si_n + a * (in.si_np1 - in.si_n);
      sub.si_np1 = in.si_n + b * (in.si_np1 - in.si_n);
      rk = integrate_once(s, sub, opt);
      iters += rk.iterations;
      if (rk.status == Status::failed) {
        ok = false;
        break;
      }
      s = rk.state;
    }
    if (ok) {
      // The tangent returned is the last sub-step's (an approximation of the step's tangent).
      rk.status = Status::substepped;
      rk.substeps = N;
      rk.iterations = iters;
      rk.step_factor = 1.0 / N;
      r = rk;
      return r;  // every path returns r: the result is built in place (no copy on the usual path)
    }
  }
  r.state = n;
  r.iterations = iters;
  r.status = Status::failed;
  r.step_factor = 0.25;
  return r;
}

void CasmfModel::integrate_many(const MaterialState* n, const StepInput* in, StepResult* out,
                                std::size_t count, const IntegrateOptions& opt) const {
  for (std::size_t i = 0; i < count; ++i) out[i] = integrate(n[i], in[i], opt);
}

StepResult CasmfModel::integrate_once(const MaterialState& n, const StepInput& in,
                                      const IntegrateOptions& opt) const {
  const CasmfParams& P = p_;
  StepResult out;
  const double si1 = in.prescribed_suction ? in.si_np1 : P.sfcc.cc.suction(in.T_np1);
  const double dsi_dT = in.prescribed_suction ? 0.0 : P.sfcc.cc.dsuction_dT(in.T_np1);
  const SaturationValue sv1 = P.sfcc.from_suction(si1);
  const double Sr1 = sv1.Sr;
  out.si = si1;
  out.Sr = Sr1;
  const double v = 1.0 + n.e;
  const Vec6 I = identity6();
  const Vec6 deps_m = in.deps - (P.alpha_T / 3.0) * (in.T_np1 - in.T_n) * I;
  const Vec6 sn = deviator(n.sig);
  const Vec6 de = deviator(deps_m);
  const double pn = mean_pressure(n.sig);
  const double ps = P.kt * si1;
  const Dual<1> lam_d = lambda_si(Dual<1>::variable(si1, 0), P);  // with d lambda / d si
  const double lam = lam_d.v;

  Ctx c;
  c.P = &P;
  c.pn = pn;
  c.ss = ddot(sn, sn);
  c.z[0] = volumetric_strain(deps_m);
  c.z[1] = ddot(sn, de);
  c.z[2] = ddot(de, de);
  c.z[3] = si1;
  c.v = v;
  c.p0n = n.p0;
  c.s0n = n.s0;
  c.Rn = n.R;
  c.Sr = Sr1;
  c.dSr = sv1.dSr;
  c.lam = lam;
  c.dlam = lam_d.d[0];
  c.ln_rc = ln_rc_;
  c.shear = P.shear_factor();
  c.ln_p0n = std::log(n.p0 / P.Pr);

  // Elastic predictor with the step's final suction; SI plastic if si exceeds s0.
  c.si = !opt.elastic_only && si1 > n.s0;
  const double dls0 =
      c.si ? (lam - P.kappa_s) / v * std::log((si1 + kAtmosphere) / (n.s0 + kAtmosphere)) : 0.0;
  // The predictor carries d/d eps_v and d/d si: a purely elastic step needs nothing more.
  using D2 = Dual<2>;
  D2 Sr_d(Sr1);
  Sr_d.d[1] = sv1.dSr;
  const ElasticStep<D2> el_d = elastic_step(pn, D2::variable(c.z[0] + dls0, 0), Sr_d, v, P);
  const ElasticStep<double> el{el_d.p.v, el_d.K_sec.v};
  const double G_tr = P.shear_factor() * el.K_sec;
  const double q_tr =
      std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * G_tr * c.z[1] + 4.0 * G_tr * G_tr * c.z[2])));
  // pc of the trial p0* = p0*_n exp(-v/(lambda0 - kappa) Sr dlambda_s) (model/hardening.hpp),
  // from its logarithm as in the residual
  const double pc_tr = P.Pr * std::exp((P.lambda0 - P.kappa) / (lam - P.kappa) *
                                       (c.ln_p0n + v / (P.lambda0 - P.kappa) * (Sr1 * -dls0)));
  c.pref = std::max({std::abs(pn), std::abs(el.p), pc_tr + ps, P.p_min});

  auto finish = [&](const double* X, const Linearised& E, bool full, Status st) {
    MaterialState& s = out.state;
    s = n;
    const double p = E.p, q = E.q, G = E.G, qtr = E.qtr;
    const Vec6 str = sn + 2.0 * G * de;
    s.sig = -p * I + (qtr > 0.0 ? (q / qtr) * str : str);
    s.p0 = p0_value(c, E);
    s.s0 =
        c.si ? si1 : std::max(s0_value(c, E), 0.0);  // compaction cannot push the threshold below 0
    s.e = v * std::exp(-volumetric_strain(in.deps)) - 1.0;
    s.ev_p += E.dev_mp + E.dev_sp;
    s.eq_p += E.deq_mp;
    s.ev_sp += E.dev_sp;
    out.pc = E.pc;
    out.si_active = c.si;
    out.status = st;
    if (opt.tangent) {
      tangent(c, X, E, full, sn, de, out.tangent, out.dsig_dsi);
      // d sigma/dT at fixed strain: through the suction, and the thermal strain (alpha_T/3) dT I
      out.dsig_dT = out.dsig_dsi * dsi_dT;
      if (P.alpha_T != 0.0)
        out.dsig_dT -= (P.alpha_T / 3.0) * out.tangent.leftCols<3>().rowwise().sum();
    }
    // without the tangent, out.tangent keeps its zero initial value
    if (!finite_state(s) || (opt.tangent && !out.tangent.allFinite())) out.status = Status::failed;
  };

  // Return to the apex of the subloading surface (p* = -ps, q = 0): the stress cannot carry
  // tension beyond ps. Returns false if the apex is not a consistent answer (compaction).
  auto apex_return = [&](bool require_dilation) {
    MaterialState& s = out.state;
    s = n;
    const double eps_e = elastic_strain_to(pn, -ps, Sr1, v, P);
    const ElasticStep<double> ea = elastic_step(pn, eps_e, Sr1, v, P);
    const double G = P.shear_factor() * ea.K_sec;
    const double qt =
        std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * G * c.z[1] + 4.0 * G * G * c.z[2])));
    const double dev_sp = -dls0;
    const double dev_mp = c.z[0] - eps_e - dev_sp;
    if (require_dilation && dev_mp > 0.0) return false;
    const double deq = qt / (3.0 * G);
    s.sig = ps * I;
    s.p0 = harden_p0(n.p0, dev_sp, dev_mp, Sr1, v, P);
    s.s0 = c.si ? si1 : std::max(harden_s0(n.s0, dev_sp, dev_mp, Sr1, lam, v, P), 0.0);
    s.R = P.subloading ? evolve_R(n.R, dev_mp, deq, P) : 1.0;
    s.e = v * std::exp(-volumetric_strain(in.deps)) - 1.0;
    s.ev_p += dev_mp + dev_sp;
    s.eq_p += deq;
    s.ev_sp += dev_sp;
    out.pc = pc(s.p0, si1);
    out.si_active = c.si;
    out.status = Status::apex;
    out.tangent.setZero();
    out.dsig_dsi = P.kt * I;
    out.dsig_dT = out.dsig_dsi * dsi_dT;
    out.step_factor = 0.5;
    if (!finite_state(s)) out.status = Status::failed;
    return true;
  };

  if (opt.elastic_only) {
    elastic_step_closed_form(c, el_d, n, in, sn, de, dsi_dT, out);
    out.state.R = n.R;
    return out;
  }
  // Tension beyond ps in the elastic predictor.
  if (!(el.p + ps > 1e-12 * c.pref)) {
    apex_return(false);
    return out;
  }

  const double R_tr = subloading_ratio(el.p, q_tr, pc_tr, ps, P, c.ln_rc);
  c.lc = P.subloading ? R_tr > n.R : R_tr > 1.0;
  double X[4] = {el.p / c.pref, q_tr / c.pref, 0.0, dls0};
  Linearised E;
  if (!c.lc && !c.si) {
    elastic_step_closed_form(c, el_d, n, in, sn, de, dsi_dT, out);
    out.state.R = P.subloading ? R_tr : std::min(R_tr, 1.0);
    out.step_factor = 2.0;
    return out;
  }
  if (!c.lc) {
    linearise<0>(c, X, E);
    finish(X, E, false, c.si ? Status::plastic : Status::elastic);
    out.state.R = P.subloading ? R_tr : std::min(R_tr, 1.0);
    out.step_factor = 2.0;
    return out;
  }

  // LC plastic: Newton, with the SI mechanism switched on or off until the active set is
  // consistent (multiplier >= 0, surface <= 0, complementarity).
  int iters = 0;
  bool full = false;
  double min_P = INFINITY;
  c.corner = !(q_tr > 0.0);
  const double X_tr[4] = {X[0], X[1], X[2], X[3]};
  for (int pass = 0; pass < 6; ++pass) {
    bool hit_q0 = false;
    const bool ok = newton(c, X, opt, iters, E, min_P, hit_q0, &full);
    if (!ok && hit_q0 && !c.corner) {
      // the deviator wants to pass through zero: solve again with the corner active
      c.corner = true;
      for (int k = 0; k < 4; ++k) X[k] = X_tr[k];
      X[1] = 0.0;
      continue;
    }
    if (!ok) {
      // Newton driven towards P = 0: the step collapses onto the apex (for example, segregation
      // heave unloading a lightly stressed, dilating sample).
      if (min_P < 1e-3 && apex_return(true)) {
        out.iterations = iters;
        return out;
      }
      out.status = Status::failed;
      out.iterations = iters;
      return out;
    }
    if (c.si && X[3] < 0.0) {
      c.si = false;
      X[3] = 0.0;
      continue;
    }
    if (!c.si && si1 > 0.0 && s0_value(c, E) < si1) {
      c.si = true;
      continue;
    }
    if (c.corner && q_tr > 0.0) {
      // the corner is consistent only if the flow rule can supply the deviatoric plastic strain
      const FlowDirection<double> f = lc_flow(0.0, E.p + ps, P);
      if (E.deq_mp > X[2] * f.m_q * (1.0 + 1e-9) + 1e-300) {
        // not in the corner after all: restart the regular return from the corner solution,
        // with the small positive q that its multiplier implies
        c.corner = false;
        X[1] = std::max(q_tr - 3.0 * E.G * X[2] * f.m_q, 0.0) / c.pref;
        continue;
      }
    }
    break;
  }
  if (!(X[2] >= 0.0) || !(E.R > 0.0)) {
    out.status = Status::failed;
    out.iterations = iters;
    return out;
  }
  finish(X, E, full, Status::plastic);
  out.state.R = E.R;
  out.iterations = iters;
  out.step_factor = iters <= 4 ? 1.5 : (iters <= 8 ? 1.0 : 0.7);
  return out;
}

}  // namespace casmf
