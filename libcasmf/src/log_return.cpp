// The LC return onto a yield surface that is small against the trial stress, solved in ln P
// (step.hpp; docs/casmf-model.md, "The return onto a small surface"). Newton on the scaled
// unknowns X = (p*/pref, ...) cannot reach a point at P = p* + ps of order pc when pc is many
// orders of magnitude below pref (a thawed, loosened particle: p0* of 1e-6..10 Pa against trial
// stresses of 1e2..1e5 Pa). The same residual is solved here with the elasticity and deviatoric
// equations eliminated: for u = ln P the elastic strain, the plastic volumetric strain, the
// secant shear modulus and q_tr follow in closed form; the flow rule then fixes eta = q/P, and
// the subloading consistency F_R(u) = 0 is a scalar equation in u, nearly linear. Both scalar
// equations are bracketed and solved by Brent's method. The answer is checked against the
// integrator's own residual (linearise) before it is accepted.
#include <algorithm>
#include <cmath>

#include "step.hpp"

namespace casmf::detail {

namespace {

// Brent's method on [a, b] with f(a), f(b) of opposite signs (or one of them zero). Returns the
// root; counts the function evaluations in *evals.
template <class F>
double brent(F&& f, double a, double b, double fa, double fb, double xtol, int& evals) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < 200; ++it) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b, b = c, c = a;
      fa = fb, fb = fc, fc = fa;
    }
    const double tol = 2.0 * 1e-16 * std::abs(b) + 0.5 * xtol;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // inverse quadratic interpolation, or the secant when a == c
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double r = fb / fc, t = fa / fc;
        p = s * (2.0 * m * t * (t - r) - (b - a) * (r - 1.0));
        q = (t - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0)
        q = -q;
      else
        p = -p;
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = e = m;
      }
    } else {
      d = e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = f(b);
    ++evals;
  }
  return b;
}

// Everything that follows from u = ln P and eta = q/P at the end of the step.
struct AtPressure {
  double P = 0.0, p = 0.0;  // P = p* + ps and p*
  double dev_mp = 0.0;      // plastic volumetric strain: total minus elastic (SI inactive)
  double G = 0.0, qtr = 0.0;
  bool corner = false;  // q = 0: the deviatoric plastic strain is whatever returns q to zero
  double eta = 0.0, dl = 0.0, deq_mp = 0.0;
};

AtPressure at_pressure(const Step& s, double u) {
  const Ctx& c = s.c;
  const CasmfParams& P = *c.P;
  AtPressure a;
  a.P = std::exp(u);
  a.p = a.P - s.ps;
  const double eps_e = elastic_strain_to(c.pn, a.p, c.Sr, c.v, P);
  a.dev_mp = c.z[0] - eps_e;
  a.G = c.shear * elastic_step(c.pn, eps_e, c.Sr, c.v, P).K_sec;
  a.qtr = std::sqrt(std::max(0.0, 1.5 * (c.ss + 4.0 * a.G * c.z[1] + 4.0 * a.G * a.G * c.z[2])));
  return a;
}

// The flow rule as one equation in eta at fixed P: dl m_v = dev_mp and q = q_tr - 3 G dl m_q,
// multiplied through: (q_tr - eta P) m_v(eta) - 3 G dev_mp m_q(eta) = 0.
double flow_residual(const AtPressure& a, double eta, const CasmfParams& P) {
  const FlowDirection<double> f = lc_flow(eta, 1.0, P);
  return (a.qtr - eta * a.P) * f.m_v - 3.0 * a.G * a.dev_mp * f.m_q;
}

// eta at which m_v = 0 (the critical state of the flow rule).
double critical_eta(const CasmfParams& P) {
  if (P.flow_rule == FlowRule::rowe) return P.M;
  return P.M * std::pow(1.0 / (P.nc * P.ln_rc()), 1.0 / P.nc);
}

// Fixes eta, the corner and the multiplier at P (requires compaction, dev_mp > 0).
void solve_flow(AtPressure& a, const CasmfParams& P, int& evals) {
  const double f0 = flow_residual(a, 0.0, P);
  ++evals;
  if (f0 <= 0.0) {  // corner: the stress returns to the p axis
    a.corner = true;
    a.eta = 0.0;
    a.dl = a.dev_mp / lc_flow(0.0, 1.0, P).m_v;
    a.deq_mp = a.qtr / (3.0 * a.G);
    return;
  }
  const double hi = std::min(critical_eta(P), a.qtr / a.P);
  const double fhi = flow_residual(a, hi, P);
  ++evals;
  auto f = [&](double eta) { return flow_residual(a, eta, P); };
  a.eta = brent(f, 0.0, hi, f0, fhi, 1e-15 * std::max(hi, 1e-300), evals);
  const FlowDirection<double> fl = lc_flow(a.eta, 1.0, P);
  // dl from whichever equation is better conditioned (equal at the root)
  a.dl = std::abs(fl.m_v) * a.qtr >= 3.0 * a.G * fl.m_q * std::abs(a.dev_mp) * 1e-3
             ? a.dev_mp / fl.m_v
             : (a.qtr - a.eta * a.P) / (3.0 * a.G * fl.m_q);
  a.deq_mp = a.dl * fl.m_q;
}

// The subloading consistency F_R at the end of the step for u = ln P, with the flow solved.
double consistency(const Step& s, double u, AtPressure& a, int& evals) {
  const Ctx& c = s.c;
  const CasmfParams& P = *c.P;
  a = at_pressure(s, u);
  if (!(a.dev_mp > 0.0)) return NAN;
  solve_flow(a, P, evals);
  const double A = c.v / (P.lambda0 - P.kappa);
  const double kk = (P.lambda0 - P.kappa) / (c.lam - P.kappa);
  const double pc = P.Pr * std::exp(kk * (c.ln_p0n + A * a.dev_mp));
  const double R = P.subloading ? evolve_R(c.Rn, a.dev_mp, a.deq_mp, P) : 1.0;
  const double size = P.subloading_form == SubloadingForm::apex ? R * (pc + s.ps) : R * pc + s.ps;
  return eta_bar_pow(a.eta, 1.0, P) + (u - std::log(size)) / c.ln_rc;
}

double max_abs_residual(const Linearised& E) {
  double m = 0.0;
  for (double r : E.r) m = std::max(m, std::isfinite(r) ? std::abs(r) : INFINITY);
  return m;
}

}  // namespace

bool small_surface_return(Step& s, StepResult& out) {
  Ctx& c = s.c;
  if (c.si || !c.lc) return false;  // the SI mechanism is not part of this solve
  const double P_tr = s.el_p + s.ps;
  if (!(P_tr > 0.0) || !std::isfinite(P_tr)) return false;
  int evals = 0;
  AtPressure a;
  // Bracket: F_R > 0 just below the trial pressure (where dev_mp -> 0+), F_R -> -inf as P -> 0
  // (ln P falls without bound while the surface keeps its size).
  const double u_tr = std::log(P_tr);
  double u_hi = u_tr - 1e-9, f_hi = consistency(s, u_hi, a, evals);
  if (!(f_hi > 0.0)) return false;
  double step = 1e-3, u_lo = u_hi, f_lo = f_hi;
  for (int k = 0; k < 80 && f_lo > 0.0 && u_tr - step > -700.0; ++k) {
    u_hi = u_lo;
    f_hi = f_lo;
    u_lo = u_tr - step;
    f_lo = consistency(s, u_lo, a, evals);
    if (!std::isfinite(f_lo)) return false;
    step *= 2.0;
  }
  if (!(f_lo <= 0.0)) return false;
  auto f = [&](double u) { return consistency(s, u, a, evals); };
  const double u = brent(f, u_lo, u_hi, f_lo, f_hi, 1e-15, evals);
  consistency(s, u, a, evals);
  // The unknowns of the integrator's residual at this point; accepted only if it solves it.
  c.corner = a.corner;
  const double X[4] = {a.p / c.pref, a.corner ? 0.0 : a.eta * a.P / c.pref, a.dl, 0.0};
  Linearised E;
  linearise<4>(c, X, E);
  out.iterations += evals;
  if (!(a.dl >= 0.0) || !(E.R > 0.0) || !(max_abs_residual(E) < s.opt->tolerance)) return false;
  // the SI mechanism must stay inactive at the solution
  if (s.si1 > 0.0 && s0_value(c, E) < s.si1) return false;
  finish(s, X, E, false, Status::plastic, out);
  out.state.R = E.R;
  out.small_surface = true;
  out.step_factor = 0.7;
  return out.status != Status::failed;
}

}  // namespace casmf::detail
