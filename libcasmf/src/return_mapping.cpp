// Implicit (backward-Euler) return mapping of CASM-F on the reduced isotropic system, and its
// consistent tangent by implicit differentiation of the same residual.
//
// Unknowns X = (p*/pref, q/pref, dlambda_m, dlambda_s). The deviatoric direction is that of the
// trial deviator s_n + 2 G de, G the step's secant shear modulus, so that the strain enters the
// residual only through z = (de_v, s_n:de, de:de, si). Residuals:
//   r0 = (p - p_el(p_n, de_v - de_v^mp - de_v^sp)) / pref            elasticity, volumetric
//   r1 = (q - (q_tr(G) - 3 G de_q^mp)) / pref                         elasticity, deviatoric
//   r2 = F_R(p, q, pc(p0*_{n+1}, si), ps, R_{n+1})      or dlambda_m   LC consistency (if active)
//   r3 = (s0_{n+1} - si) / (si + patm)                  or dlambda_s   SI consistency (if active)
// Derivatives come from dual numbers, so the Jacobian and the tangent are exact for this
// residual. The tangent: dX/dz = -J^-1 dr/dz, then sigma* = -p I + (q / q_tr) s_tr is
// differentiated through z(eps).
#include <algorithm>
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/integrate.hpp"
#include "casmf/model/elasticity.hpp"
#include "casmf/model/flow.hpp"
#include "casmf/model/hardening.hpp"
#include "casmf/model/yield.hpp"

namespace casmf {

namespace {

using D4 = Dual<4>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Vec4 = Eigen::Matrix<double, 4, 1>;

struct Ctx {
  const CasmfParams* P;
  double pn, ss;           // p*_n and s_n:s_n
  double z[4];             // de_v, s_n:de, de:de, si
  double v, p0n, s0n, Rn;  // start-of-step specific volume and internal variables
  double pref;             // stress scale of the residual
  // Functions of the end-of-step suction only, evaluated once per step with their derivatives.
  double Sr, dSr, lam, dlam;
  // Constants of the step: ln rc and ln(p0*_n / Pr) (pc is evaluated from the latter, so that
  // p0*_{n+1} itself is needed only once, at the converged point).
  double ln_rc, ln_p0n, shear;  // shear: G / K
  bool lc = false, si = false;  // active mechanisms
  bool corner = false;          // Rowe corner at q = 0: the stress returns to the p axis
};

// The residual and its intermediate quantities, all carrying d/dX or d/dz. p0*_{n+1} and, when
// the SI mechanism is inactive, s0_{n+1} are not part of the residual: see p0_value, s0_value.
template <class S>
struct Eval {
  S r[4];
  S p, q, G, qtr, s0, R, dev_mp, deq_mp, dev_sp, pc;
};

// expm1 with its derivative, exp = 1 + expm1, from the same call.
inline double expm1_d(double x) {
  return std::expm1(x);
}
template <int N>
inline Dual<N> expm1_d(const Dual<N>& x) {
  const double e = std::expm1(x.v);
  return Dual<N>::chain(e, 1.0 + e, x);
}

// elastic_step (model/elasticity.hpp) with the saturation of its own type (a constant in the
// Newton evaluations, so its derivative arithmetic is skipped) and one transcendental call on the
// usual branch: p = p_n + (p_n + c) expm1(a eps), K_sec = (p_n + c) a expm1(a eps) / (a eps).
template <class S, class SR>
ElasticStep<S> elastic_step_mixed(double pn, const S& eps, const SR& Sr, double v,
                                  const CasmfParams& P) {
  using std::exp;
  using std::log;
  const double a = v / P.kappa;
  const double pm = P.p_min;
  const SR ki = (1.0 - Sr) * P.Ki;
  const SR c = ki / a;
  const SR Kmin = a * pm + ki;
  auto secant = [&](const S& p) -> S {
    return std::abs(value(eps)) > 1e-13 ? S((p - pn) / eps) : S(Kmin);
  };
  if (pn >= pm) {
    const S x = a * eps;
    const S em1 = expm1_d(x);
    const SR pnc = pn + c;
    const S p = pnc * em1 + pn;
    if (value(p) >= pm) {
      const S ratio = std::abs(value(x)) < 1e-4
                          ? S(1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0))))
                          : S(em1 / x);
      return {p, pnc * a * ratio};
    }
    const SR eps1 = log((pm + c) / (pn + c)) / a;  // strain at which p reaches p_min
    const S p2 = pm + Kmin * (eps - eps1);
    return {p2, secant(p2)};
  }
  const S p = pn + Kmin * eps;
  if (value(p) <= pm) return {p, S(Kmin)};
  const SR eps1 = (pm - pn) / Kmin;
  const S p2 = (pm + c) * exp(a * (eps - eps1)) - c;
  return {p2, secant(p2)};
}

// The residual. X and z each either carry derivatives (Dual<4>) or are constants (double): the
// Newton iterations differentiate with respect to X, the tangent with respect to z.
// With both constant (S = double) it gives the values alone.
template <class S, class SX, class SZ>
void evaluate(const Ctx& c, const SX* X, const SZ* z, Eval<S>& e) {
  using std::exp;
  const CasmfParams& P = *c.P;
  const SZ& dev = z[0];
  const SZ& b = z[1];
  const SZ& cc = z[2];
  const SZ& si = z[3];
  const SZ Sr = chain(c.Sr, c.dSr, si);
  const SZ lam = chain(c.lam, c.dlam, si);
  const SZ ps = P.kt * si;

  const SX p = X[0] * c.pref;
  const SX q = X[1] * c.pref;
  e.p = p;
  e.q = q;
  const SX& dl = X[2];
  const SX& dls = X[3];
  const S Pt = p + ps;
  S m_v(0.0), m_q(0.0);
  if (c.lc) {
    const FlowDirection<S> f = lc_flow(e.q, Pt, P);
    m_v = f.m_v;
    m_q = f.m_q;
  }
  e.dev_mp = dl * m_v;
  e.dev_sp = -dls;
  const S eps_e = dev - e.dev_mp - e.dev_sp;
  const ElasticStep<S> el = elastic_step_mixed(c.pn, eps_e, Sr, c.v, P);
  e.G = c.shear * el.K_sec;
  using std::sqrt;
  S q2 = 1.5 * (c.ss + 4.0 * e.G * b + 4.0 * e.G * e.G * cc);
  if (value(q2) < 0.0) q2 = S(0.0);
  e.qtr = sqrt(q2);
  // In the corner the deviator is returned to zero: its plastic strain is whatever that takes
  // (no more than dlambda m_q, checked after convergence), and q = 0 is the equation.
  e.deq_mp = S(0.0);
  if (c.lc && value(e.qtr) > 0.0) e.deq_mp = c.corner ? e.qtr / (3.0 * e.G) : dl * m_q;
  e.r[0] = (e.p - el.p) / c.pref;
  e.r[1] = c.corner ? S(X[1]) : (e.q - (e.qtr - 3.0 * e.G * e.deq_mp)) / c.pref;
  // pc(p0*_{n+1}) with ln(p0*_{n+1}/Pr) = ln(p0*_n/Pr) + v/(lambda0 - kappa) (Sr de_v^sp + de_v^mp)
  // (model/hardening.hpp, model/yield.hpp)
  const S h = c.v / (P.lambda0 - P.kappa) * (Sr * e.dev_sp + e.dev_mp);
  e.pc = P.Pr * exp((P.lambda0 - P.kappa) / (lam - P.kappa) * (c.ln_p0n + h));
  e.R = P.subloading ? evolve_R(c.Rn, e.dev_mp, e.deq_mp, P) : S(1.0);
  if (c.lc) {
    // yield_function of model/yield.hpp
    using std::log;
    const S size = P.subloading_form == SubloadingForm::apex ? e.R * (e.pc + ps) : e.R * e.pc + ps;
    e.r[2] = eta_bar_pow(e.q, Pt, P) + log(Pt / size) / c.ln_rc;
  } else {
    e.r[2] = dl;
  }
  if (c.si) {
    e.s0 = (c.s0n + kAtmosphere) * exp(-c.v / (lam - P.kappa_s) * (e.dev_sp + Sr * e.dev_mp)) -
           kAtmosphere;
    e.r[3] = (e.s0 - si) / (si + kAtmosphere);
  } else {
    e.r[3] = dls;
  }
}

// p0*_{n+1} and s0_{n+1} at a solution (model/hardening.hpp).
double p0_value(const Ctx& c, const Eval<D4>& e) {
  return harden_p0(c.p0n, e.dev_sp.v, e.dev_mp.v, c.Sr, c.v, *c.P);
}
double s0_value(const Ctx& c, const Eval<D4>& e) {
  if (c.si) return e.s0.v;
  return harden_s0(c.s0n, e.dev_sp.v, e.dev_mp.v, c.Sr, c.lam, c.v, *c.P);
}

template <class S>
double residual_norm(const Eval<S>& e) {
  double m = 0.0;
  for (const S& r : e.r) {
    if (!std::isfinite(value(r))) return INFINITY;
    m = std::max(m, std::abs(value(r)));
  }
  return m;
}

// Merit function of the line search: the Newton step is a descent direction of |r|^2.
template <class S>
double merit(const Eval<S>& e) {
  double m = 0.0;
  for (const S& r : e.r) m += value(r) * value(r);
  return std::isfinite(m) ? m : INFINITY;
}

// The values of a residual evaluation, without derivatives.
void copy_values(const Eval<double>& a, Eval<D4>& b) {
  for (int i = 0; i < 4; ++i) b.r[i] = a.r[i];
  b.p = a.p;
  b.q = a.q;
  b.G = a.G;
  b.qtr = a.qtr;
  b.s0 = a.s0;
  b.R = a.R;
  b.dev_mp = a.dev_mp;
  b.deq_mp = a.deq_mp;
  b.dev_sp = a.dev_sp;
  b.pc = a.pc;
}

void eval_seeded_X(const Ctx& c, const double* X, Eval<D4>& e) {
  D4 Xd[4];
  for (int k = 0; k < 4; ++k) Xd[k] = D4::variable(X[k], k);
  evaluate(c, Xd, c.z, e);
}

// LU with partial pivoting of a 4x4 matrix in place (Eigen's generic path is slow at this
// size). Returns false if singular. With n = 3 the last row must be (0, 0, 0, 1), as it is when
// the SI mechanism is inactive (r3 = dlambda_s): it is then left out of the elimination, which
// gives the same factors as the full elimination, without its operations on zeros.
struct Lu4 {
  double a[4][4];  // row-major: rows are swapped whole
  int piv[4] = {0, 1, 2, 3};
  int n = 4;
  bool factor(const Mat4& m, int rows = 4) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) a[i][j] = m(i, j);
    n = rows;
    return n == 3 ? eliminate<3>() : eliminate<4>();
  }
  Vec4 solve(const Vec4& b) const { return n == 3 ? substitute<3>(b) : substitute<4>(b); }

 private:
  template <int N>
  bool eliminate() {
    for (int k = 0; k < N; ++k) {
      int p = k;
      for (int i = k + 1; i < N; ++i)
        if (std::abs(a[i][k]) > std::abs(a[p][k])) p = i;
      piv[k] = p;
      if (!(std::abs(a[p][k]) > 0.0)) return false;
      if (p != k)
        for (int j = 0; j < 4; ++j) std::swap(a[p][j], a[k][j]);
      const double inv = 1.0 / a[k][k];
      for (int i = k + 1; i < N; ++i) {
        a[i][k] *= inv;
        for (int j = k + 1; j < 4; ++j) a[i][j] -= a[i][k] * a[k][j];
      }
    }
    return true;
  }
  template <int N>
  Vec4 substitute(Vec4 b) const {
    // rows were swapped whole (L included), so P b first, then L y = P b
    for (int k = 0; k < N; ++k) std::swap(b[k], b[piv[k]]);
    for (int k = 0; k < N; ++k)
      for (int i = k + 1; i < N; ++i) b[i] -= a[i][k] * b[k];
    for (int k = 3; k >= 0; --k) {
      for (int j = k + 1; j < 4; ++j) b[k] -= a[k][j] * b[j];
      b[k] /= a[k][k];
    }
    return b;
  }
};

Mat4 jacobian(const Eval<D4>& e) {
  Mat4 J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) J(i, j) = e.r[i].d[j];
  return J;
}

// Newton with a backtracking line search that keeps P = p* + ps > 0 and the residual falling.
bool newton(const Ctx& c, double* X, const IntegrateOptions& opt, int& iters, Eval<D4>& E,
            double& min_P, bool& hit_q0) {
  const double ps = c.P->kt * c.z[3];
  const int rows = c.si ? 4 : 3;
  // two buffers: the accepted point and the line-search trial, swapped on acceptance
  Eval<D4> buf;
  Eval<D4>* cur = &E;
  Eval<D4>* trial = &buf;
  Eval<double> Ev{};  // values-only trial evaluations
  auto done = [&](bool ok) {
    if (cur != &E) E = *cur;
    return ok;
  };
  eval_seeded_X(c, X, E);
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
    for (int i = 0; i < 4; ++i) rhs[i] = -cur->r[i].v;
    Lu4 lu;
    if (!lu.factor(J, rows)) return done(false);
    const Vec4 dX = lu.solve(rhs);
    if (!dX.allFinite()) return done(false);
    double alpha = 1.0;
    bool accepted = false;
    double Xn[4];
    // Without the tangent, the derivatives at the solution are never used. When the quadratic
    // model says this step is the last one (rn^2 < tolerance), the trial point is evaluated in
    // values first, and again with derivatives only if Newton has to go on.
    const bool values_first = !opt.tangent && rn * rn < opt.tolerance;
    for (int ls = 0; ls < 20; ++ls) {
      for (int k = 0; k < 4; ++k) Xn[k] = X[k] + alpha * dX[k];
      if (c.corner) Xn[1] = 0.0;  // q = 0 exactly in the corner
      min_P = std::min(min_P, (Xn[0] * c.pref + ps) / c.pref);
      if (Xn[1] < 0.0) hit_q0 = true;
      if (Xn[0] * c.pref + ps > 0.0 && Xn[1] >= 0.0) {
        double rnn, phin;
        if (values_first) {
          evaluate(c, Xn, c.z, Ev);
          rnn = residual_norm(Ev);
          phin = merit(Ev);
        } else {
          eval_seeded_X(c, Xn, *trial);
          rnn = residual_norm(*trial);
          phin = merit(*trial);
        }
        if (phin < (1.0 - 2e-4 * alpha) * phi || rnn < opt.tolerance) {
          if (values_first && rnn < opt.tolerance) {
            copy_values(Ev, *trial);
          } else if (values_first) {
            eval_seeded_X(c, Xn, *trial);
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
  }
  return done(rn < opt.tolerance);
}

// Consistent tangent and suction sensitivity from the converged point.
void tangent(const Ctx& c, const double* X, const Eval<D4>& Ex, const Vec6& sn, const Vec6& de,
             Mat6& C, Vec6& dsig_dsi) {
  D4 zs[4];
  for (int k = 0; k < 4; ++k) zs[k] = D4::variable(c.z[k], k);
  Eval<D4> Ez;
  evaluate(c, X, zs, Ez);
  const Mat4 J = jacobian(Ex);
  Mat4 Rz;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) Rz(i, k) = Ez.r[i].d[k];
  Lu4 lu;
  Mat4 dXdz;
  if (lu.factor(J, c.si ? 4 : 3)) {
    for (int k = 0; k < 4; ++k) dXdz.col(k) = -lu.solve(Rz.col(k));
  } else {
    dXdz.setConstant(NAN);  // flagged by the finite check of the caller
  }
  auto total = [&](const D4& ox, const D4& oz) {
    Vec4 g;
    for (int k = 0; k < 4; ++k) {
      g[k] = oz.d[k];
      for (int j = 0; j < 4; ++j) g[k] += ox.d[j] * dXdz(j, k);
    }
    return g;
  };
  const Vec4 gp = total(Ex.p, Ez.p);
  const Vec4 gq = total(Ex.q, Ez.q);
  const Vec4 gG = total(Ex.G, Ez.G);
  const Vec4 gqt = total(Ex.qtr, Ez.qtr);
  const double G = Ez.G.v, q = Ez.q.v, qtr = Ez.qtr.v;
  double ratio = 1.0;
  Vec4 gratio = Vec4::Zero();
  if (qtr > 0.0) {
    ratio = q / qtr;
    gratio = (gq - ratio * gqt) / qtr;
  }
  // dz/deps_J: (-1 for normal J, w_J s_n,J, 2 w_J de_J, 0); the rows of d(p, q/q_tr, G)/deps
  double dp[6], dr[6], dG[6];
  for (int j = 0; j < 6; ++j) {
    const double w = ddot_weight(j);
    const double z0 = j < 3 ? -1.0 : 0.0, z1 = w * sn[j], z2 = 2.0 * w * de[j];
    dp[j] = gp[0] * z0 + gp[1] * z1 + gp[2] * z2;
    dr[j] = gratio[0] * z0 + gratio[1] * z1 + gratio[2] * z2;
    dG[j] = gG[0] * z0 + gG[1] * z1 + gG[2] * z2;
  }
  // C = -I (x) dp + s_tr (x) dr + ratio (2 de (x) dG + 2 G P_dev)
  const double g2 = 2.0 * G * ratio;
  for (int i = 0; i < 6; ++i) {
    const double str_i = sn[i] + 2.0 * G * de[i];
    const double de2_i = 2.0 * ratio * de[i];
    for (int j = 0; j < 6; ++j) {
      double v = str_i * dr[j] + de2_i * dG[j];
      if (i < 3) v -= dp[j];
      if (i == j) v += g2;
      if (i < 3 && j < 3) v -= g2 / 3.0;
      C(i, j) = v;
    }
    dsig_dsi[i] = str_i * gratio[3] + de2_i * gG[3] - (i < 3 ? gp[3] : 0.0);
  }
}

// subloading_ratio of model/yield.hpp with ln rc given.
double subloading_ratio_ln(double p, double q, double pc, double ps, const CasmfParams& P,
                           double ln_rc) {
  const double Pt = p + ps;
  const double g = Pt * std::exp(ln_rc * eta_bar_pow(q, Pt, P));
  return P.subloading_form == SubloadingForm::apex ? g / (pc + ps) : (g - ps) / pc;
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
      return rk;
    }
  }
  r.state = n;
  r.iterations = iters;
  r.status = Status::failed;
  r.step_factor = 0.25;
  return r;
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
  const double ebeta = std::exp(-P.beta * si1);
  const double lam = P.lambda0 * ((1.0 - P.r) * ebeta + P.r);  // lambda(si), eq. 43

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
  c.dlam = -P.lambda0 * (1.0 - P.r) * P.beta * ebeta;
  c.ln_rc = P.ln_rc();
  c.shear = P.shear_factor();
  c.ln_p0n = std::log(n.p0 / P.Pr);

  // Elastic predictor with the step's final suction; SI plastic if si exceeds s0.
  c.si = !opt.elastic_only && si1 > n.s0;
  const double dls0 =
      c.si ? (lam - P.kappa_s) / v * std::log((si1 + kAtmosphere) / (n.s0 + kAtmosphere)) : 0.0;
  const double p0_tr = harden_p0(n.p0, -dls0, 0.0, Sr1, v, P);
  // The predictor carries d/d eps_v and d/d si: a purely elastic step needs nothing more.
  using D2 = Dual<2>;
  D2 Sr_d(Sr1);
  Sr_d.d[1] = sv1.dSr;
  const ElasticStep<D2> el_d = elastic_step_mixed(pn, D2::variable(c.z[0] + dls0, 0), Sr_d, v, P);
  const ElasticStep<double> el{el_d.p.v, el_d.K_sec.v};
  const double G_tr = P.shear_factor() * el.K_sec;
  const double q_tr =
      std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * G_tr * c.z[1] + 4.0 * G_tr * G_tr * c.z[2])));
  const double pc_tr = preconsolidation_pc(p0_tr, lam, P);
  c.pref = std::max({std::abs(pn), std::abs(el.p), pc_tr + ps, P.p_min});

  auto finish = [&](const double* X, const Eval<D4>& E, Status st) {
    MaterialState& s = out.state;
    s = n;
    const double p = E.p.v, q = E.q.v, G = E.G.v, qtr = E.qtr.v;
    const Vec6 str = sn + 2.0 * G * de;
    s.sig = -p * I + (qtr > 0.0 ? (q / qtr) * str : str);
    s.p0 = p0_value(c, E);
    s.s0 =
        c.si ? si1 : std::max(s0_value(c, E), 0.0);  // compaction cannot push the threshold below 0
    s.e = v * std::exp(-volumetric_strain(in.deps)) - 1.0;
    s.ev_p += E.dev_mp.v + E.dev_sp.v;
    s.eq_p += E.deq_mp.v;
    s.ev_sp += E.dev_sp.v;
    out.pc = E.pc.v;
    out.si_active = c.si;
    out.status = st;
    if (opt.tangent) {
      tangent(c, X, E, sn, de, out.tangent, out.dsig_dsi);
      out.dsig_dT = out.dsig_dsi * dsi_dT - out.tangent * ((P.alpha_T / 3.0) * I);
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

  const double R_tr = subloading_ratio_ln(el.p, q_tr, pc_tr, ps, P, c.ln_rc);
  c.lc = P.subloading ? R_tr > n.R : R_tr > 1.0;
  double X[4] = {el.p / c.pref, q_tr / c.pref, 0.0, dls0};
  Eval<D4> E;
  if (!c.lc && !c.si) {
    elastic_step_closed_form(c, el_d, n, in, sn, de, dsi_dT, out);
    out.state.R = P.subloading ? R_tr : std::min(R_tr, 1.0);
    out.step_factor = 2.0;
    return out;
  }
  if (!c.lc) {
    eval_seeded_X(c, X, E);
    finish(X, E, c.si ? Status::plastic : Status::elastic);
    out.state.R = P.subloading ? R_tr : std::min(R_tr, 1.0);
    out.step_factor = 2.0;
    return out;
  }

  // LC plastic: Newton, with the SI mechanism switched on or off until the active set is
  // consistent (multiplier >= 0, surface <= 0, complementarity).
  int iters = 0;
  double min_P = INFINITY;
  c.corner = !(q_tr > 0.0);
  const double X_tr[4] = {X[0], X[1], X[2], X[3]};
  for (int pass = 0; pass < 6; ++pass) {
    bool hit_q0 = false;
    const bool ok = newton(c, X, opt, iters, E, min_P, hit_q0);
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
      const FlowDirection<double> f = lc_flow(0.0, E.p.v + ps, P);
      if (E.deq_mp.v > X[2] * f.m_q * (1.0 + 1e-9) + 1e-300) {
        // not in the corner after all: restart the regular return from the corner solution,
        // with the small positive q that its multiplier implies
        c.corner = false;
        X[1] = std::max(q_tr - 3.0 * E.G.v * X[2] * f.m_q, 0.0) / c.pref;
        continue;
      }
    }
    break;
  }
  if (!(X[2] >= 0.0) || !(E.R.v > 0.0)) {
    out.status = Status::failed;
    out.iterations = iters;
    return out;
  }
  finish(X, E, Status::plastic);
  out.state.R = E.R.v;
  out.iterations = iters;
  out.step_factor = iters <= 4 ? 1.5 : (iters <= 8 ? 1.0 : 0.7);
  return out;
}

}  // namespace casmf
