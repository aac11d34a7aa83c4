// The elastic predictor and the ways a step ends other than by Newton (step.hpp;
// docs/casmf-model.md, the integration call).
#include <algorithm>
#include <cmath>

#include "step.hpp"
#include "tangent.hpp"

namespace casmf::detail {

namespace {

bool finite_state(const MaterialState& s) {
  return s.sig.allFinite() && std::isfinite(s.p0) && std::isfinite(s.s0) && std::isfinite(s.R) &&
         std::isfinite(s.e);
}

// p0*_{n+1} and s0_{n+1} at a solution (model/hardening.hpp).
double p0_value(const Ctx& c, const Linearised& e) {
  return harden_p0(c.p0n, e.dev_sp, e.dev_mp, c.Sr, c.v, *c.P);
}

// The strain measures of the residual and the start-of-step constants of the context.
void fill_context(const CasmfParams& P, double ln_rc, const MaterialState& n, const Vec6& deps_m,
                  const CasmfModel::SuctionTerms& st, Step& s) {
  Ctx& c = s.c;
  c.P = &P;
  c.pn = mean_pressure(n.sig);
  c.ss = ddot(s.sn, s.sn);
  c.z[0] = volumetric_strain(deps_m);
  c.z[1] = ddot(s.sn, s.de);
  c.z[2] = ddot(s.de, s.de);
  c.z[3] = st.si;
  c.v = 1.0 + n.e;
  c.p0n = n.p0;
  c.s0n = n.s0;
  c.Rn = n.R;
  c.Sr = st.Sr;
  c.dSr = st.dSr;
  c.lam = st.lam;
  c.dlam = st.dlam;
  c.ln_rc = ln_rc;
  c.shear = P.shear_factor();
  c.ln_p0n = std::log(n.p0 / P.Pr);
}

}  // namespace

double s0_value(const Ctx& c, const Linearised& e) {
  if (c.si) return e.s0;
  return harden_s0(c.s0n, e.dev_sp, e.dev_mp, c.Sr, c.lam, c.v, *c.P);
}

CasmfModel::SuctionTerms suction_terms(const CasmfParams& P, const StepInput& in) {
  CasmfModel::SuctionTerms t;
  t.si = in.prescribed_suction ? in.si_np1 : P.sfcc.cc.suction(in.T_np1);
  t.dsi_dT = in.prescribed_suction ? 0.0 : P.sfcc.cc.dsuction_dT(in.T_np1);
  const SaturationValue sv = P.sfcc.from_suction(t.si);
  t.Sr = sv.Sr;
  t.dSr = sv.dSr;
  const Dual<1> lam_d = lambda_si(Dual<1>::variable(t.si, 0), P);  // with d lambda / d si
  t.lam = lam_d.v;
  t.dlam = lam_d.d[0];
  return t;
}

void predict(const CasmfParams& P, double ln_rc, const MaterialState& n, const StepInput& in,
             const CasmfModel::SuctionTerms& st, const IntegrateOptions& opt, Step& s) {
  s.n = &n;
  s.in = &in;
  s.opt = &opt;
  s.si1 = st.si;
  s.dsi_dT = st.dsi_dT;
  s.Sr1 = st.Sr;
  s.lam = st.lam;
  const double v = 1.0 + n.e;
  const Vec6 deps_m = in.deps - (P.alpha_T / 3.0) * (in.T_np1 - in.T_n) * identity6();
  s.sn = deviator(n.sig);
  s.de = deviator(deps_m);
  s.ps = P.kt * s.si1;
  fill_context(P, ln_rc, n, deps_m, st, s);
  Ctx& c = s.c;
  // Elastic predictor with the step's final suction; SI plastic if si exceeds s0.
  c.si = !opt.elastic_only && s.si1 > n.s0;
  s.dls0 =
      c.si ? (s.lam - P.kappa_s) / v * std::log((s.si1 + kAtmosphere) / (n.s0 + kAtmosphere)) : 0.0;
  // The predictor carries d/d eps_v and d/d si: a purely elastic step needs nothing more.
  using D2 = Dual<2>;
  D2 Sr_d(s.Sr1);
  Sr_d.d[1] = st.dSr;
  s.el_d = elastic_step(c.pn, D2::variable(c.z[0] + s.dls0, 0), Sr_d, v, P);
  s.el_p = s.el_d.p.v;
  const double G_tr = P.shear_factor() * s.el_d.K_sec.v;
  s.q_tr =
      std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * G_tr * c.z[1] + 4.0 * G_tr * G_tr * c.z[2])));
  // pc of the trial p0* = p0*_n exp(-v/(lambda0 - kappa) Sr dlambda_s) (model/hardening.hpp),
  // from its logarithm as in the residual
  s.pc_tr = P.Pr * std::exp((P.lambda0 - P.kappa) / (s.lam - P.kappa) *
                            (c.ln_p0n + v / (P.lambda0 - P.kappa) * (s.Sr1 * -s.dls0)));
  c.pref = std::max({std::abs(c.pn), std::abs(s.el_p), s.pc_tr + s.ps, P.p_min});
}

// A purely elastic step in closed form: stress and tangent without the Newton machinery.
// Duals carry d/d eps_v (direction 0) and d/d si (direction 1, through Sr). With the SI
// mechanism inactive the trial pc is pc(p0*_n, lambda(si)) itself, bit for bit.
void elastic_closed_form(const Step& st, StepResult& out) {
  using D2 = Dual<2>;
  const CasmfParams& P = *st.c.P;
  const ElasticStep<D2>& el = st.el_d;
  const Vec6& de = st.de;
  const D2 G = P.shear_factor() * el.K_sec;
  const Vec6 I = identity6();
  MaterialState& s = out.state;
  s = *st.n;
  s.sig = -el.p.v * I + st.sn + 2.0 * G.v * de;
  s.e = st.c.v * std::exp(-volumetric_strain(st.in->deps)) - 1.0;
  out.pc = st.pc_tr;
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
  out.dsig_dT = out.dsig_dsi * st.dsi_dT - C * ((P.alpha_T / 3.0) * I);
  if (!s.sig.allFinite() || !C.allFinite()) out.status = Status::failed;
}

bool apex_return(const Step& st, bool require_dilation, StepResult& out) {
  const CasmfParams& P = *st.c.P;
  const Ctx& c = st.c;
  const MaterialState& n = *st.n;
  MaterialState& s = out.state;
  s = n;
  const double eps_e = elastic_strain_to(c.pn, -st.ps, st.Sr1, c.v, P);
  const ElasticStep<double> ea = elastic_step(c.pn, eps_e, st.Sr1, c.v, P);
  const double G = P.shear_factor() * ea.K_sec;
  const double qt =
      std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * G * c.z[1] + 4.0 * G * G * c.z[2])));
  const double dev_sp = -st.dls0;
  const double dev_mp = c.z[0] - eps_e - dev_sp;
  if (require_dilation && dev_mp > 0.0) return false;
  const double deq = qt / (3.0 * G);
  const Vec6 I = identity6();
  s.sig = st.ps * I;
  s.p0 = harden_p0(n.p0, dev_sp, dev_mp, st.Sr1, c.v, P);
  s.s0 = c.si ? st.si1 : std::max(harden_s0(n.s0, dev_sp, dev_mp, st.Sr1, st.lam, c.v, P), 0.0);
  s.R = P.subloading ? evolve_R(n.R, dev_mp, deq, P) : 1.0;
  s.e = c.v * std::exp(-volumetric_strain(st.in->deps)) - 1.0;
  s.ev_p += dev_mp + dev_sp;
  s.eq_p += deq;
  s.ev_sp += dev_sp;
  out.pc = preconsolidation_pc(s.p0, lambda_si(st.si1, P), P);
  out.si_active = c.si;
  out.status = Status::apex;
  out.tangent.setZero();
  out.dsig_dsi = P.kt * I;
  out.dsig_dT = out.dsig_dsi * st.dsi_dT;
  out.step_factor = 0.5;
  if (!finite_state(s)) out.status = Status::failed;
  return true;
}

void finish(const Step& st, const double* X, const Linearised& E, bool full, Status status,
            StepResult& out) {
  const CasmfParams& P = *st.c.P;
  const Ctx& c = st.c;
  const IntegrateOptions& opt = *st.opt;
  MaterialState& s = out.state;
  s = *st.n;
  const double p = E.p, q = E.q, G = E.G, qtr = E.qtr;
  const Vec6 str = st.sn + 2.0 * G * st.de;
  s.sig = -p * identity6() + (qtr > 0.0 ? (q / qtr) * str : str);
  s.p0 = p0_value(c, E);
  // compaction cannot push the threshold below 0
  s.s0 = c.si ? st.si1 : std::max(s0_value(c, E), 0.0);
  s.e = c.v * std::exp(-volumetric_strain(st.in->deps)) - 1.0;
  s.ev_p += E.dev_mp + E.dev_sp;
  s.eq_p += E.deq_mp;
  s.ev_sp += E.dev_sp;
  out.pc = E.pc;
  out.si_active = c.si;
  out.status = status;
  if (opt.tangent) {
    tangent(c, X, E, full, st.sn, st.de, out.tangent, out.dsig_dsi);
    // d sigma/dT at fixed strain: through the suction, and the thermal strain (alpha_T/3) dT I
    out.dsig_dT = out.dsig_dsi * st.dsi_dT;
    if (P.alpha_T != 0.0)
      out.dsig_dT -= (P.alpha_T / 3.0) * out.tangent.leftCols<3>().rowwise().sum();
  }
  // without the tangent, out.tangent keeps its zero initial value
  if (!finite_state(s) || (opt.tangent && !out.tangent.allFinite())) out.status = Status::failed;
}

}  // namespace casmf::detail
