// The residual of the implicit return mapping (return_mapping.cpp; docs/casmf-model.md, the
// return mapping), private to the library. Two implementations of the same equations:
//   linearise  the one the integrator uses: values, the Jacobian dr/dX and, for the tangent,
//              dr/dz, by the chain rule written out over the few intermediate quantities;
//   evaluate   dual numbers through the whole residual, kept as the independent oracle that the
//              tests compare linearise against (tests/libcasmf/test_residual.cpp).
//
// Unknowns X = (p*/pref, q/pref, dlambda_m, dlambda_s); the strain and suction enter through
// z = (de_v, s_n:de, de:de, si). Residuals:
//   r0 = (p - p_el(p_n, de_v - de_v^mp - de_v^sp)) / pref            elasticity, volumetric
//   r1 = (q - (q_tr(G) - 3 G de_q^mp)) / pref                         elasticity, deviatoric
//   r2 = F_R(p, q, pc(p0*_{n+1}, si), ps, R_{n+1})      or dlambda_m   LC consistency (if active)
//   r3 = (s0_{n+1} - si) / (si + patm)                  or dlambda_s   SI consistency (if active)
#pragma once
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/model/elasticity.hpp"
#include "casmf/model/flow.hpp"
#include "casmf/model/hardening.hpp"
#include "casmf/model/yield.hpp"

namespace casmf::detail {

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

// ---- the integrator's residual: values and derivatives by the chain rule ----

// A value's gradient with respect to (X0..X3, z0..z3).
using Grad = double[8];

// The residual at X with dr/dX (N >= 4) and dr/dz (N == 8); N == 0 gives the values alone.
// p0*_{n+1} and, when the SI mechanism is inactive, s0_{n+1} are not part of the residual.
struct Linearised {
  double r[4];
  Grad gr[4];            // gradients of the residuals
  Grad gp, gq, gG, gqt;  // gradients of p, q, G and q_tr (used by the tangent)
  double p, q, G, qtr, s0, R, dev_mp, deq_mp, dev_sp, pc;
};

template <int N>
inline void zero(Grad& g) {
  for (int k = 0; k < N; ++k) g[k] = 0.0;
}
// g = a x + b y
template <int N>
inline void lin2(Grad& g, double a, const Grad& x, double b, const Grad& y) {
  for (int k = 0; k < N; ++k) g[k] = a * x[k] + b * y[k];
}
template <int N>
inline void scale(Grad& g, double a, const Grad& x) {
  for (int k = 0; k < N; ++k) g[k] = a * x[k];
}

// f and its partials in (x, y), from the model's function evaluated with two-direction duals.
struct Partials2 {
  double f, fx, fy;
};
inline Partials2 partials(const Dual<2>& d) {
  return {d.v, d.d[0], d.d[1]};
}

template <int N>
void linearise(const Ctx& c, const double* X, Linearised& e) {
  static_assert(N == 0 || N == 4 || N == 8, "values, d/dX, or d/dX and d/dz");
  using D2 = Dual<2>;
  constexpr bool dz = N == 8;
  constexpr int Z = 4;  // offset of the z directions
  const CasmfParams& P = *c.P;
  const double b = c.z[1], cc = c.z[2], si = c.z[3];
  const double Sr = c.Sr, lam = c.lam;
  const double ps = P.kt * si;
  const double p = X[0] * c.pref, q = X[1] * c.pref, dl = X[2], dls = X[3];
  const double Pt = p + ps;
  e.p = p;
  e.q = q;
  Grad& gp = e.gp;
  Grad& gq = e.gq;
  Grad gPt;
  zero<N>(gp);
  zero<N>(gq);
  zero<N>(gPt);
  if (N > 0) gp[0] = gq[1] = gPt[0] = c.pref;
  if (dz) gPt[Z + 3] = P.kt;

  // flow directions (model/flow.hpp) and their partials in (q, P)
  Partials2 mv{0, 0, 0}, mq{0, 0, 0};
  if (c.lc) {
    if (N == 0) {
      const FlowDirection<double> f = lc_flow(q, Pt, P);
      mv.f = f.m_v;
      mq.f = f.m_q;
    } else {
      const FlowDirection<D2> f = lc_flow(D2::variable(q, 0), D2::variable(Pt, 1), P);
      mv = partials(f.m_v);
      mq = partials(f.m_q);
    }
  }
  Grad gmv, gmq, gdmp, gdsp, geps;
  lin2<N>(gmv, mv.fx, gq, mv.fy, gPt);
  lin2<N>(gmq, mq.fx, gq, mq.fy, gPt);
  e.dev_mp = dl * mv.f;
  e.dev_sp = -dls;
  scale<N>(gdmp, dl, gmv);
  zero<N>(gdsp);
  if (N > 0) {
    gdmp[2] += mv.f;
    gdsp[3] = -1.0;
  }
  const double eps_e = c.z[0] - e.dev_mp - e.dev_sp;
  lin2<N>(geps, -1.0, gdmp, -1.0, gdsp);
  if (dz) geps[Z + 0] += 1.0;

  // elasticity (model/elasticity.hpp): p_el and K_sec with their partials in (eps_e, Sr)
  Partials2 pe, K;
  if (N == 0) {
    const ElasticStep<double> el = elastic_step(c.pn, eps_e, Sr, c.v, P);
    pe = {el.p, 0, 0};
    K = {el.K_sec, 0, 0};
  } else if (!dz) {  // Sr is a constant of the Newton iterations
    const ElasticStep<Dual<1>> el = elastic_step(c.pn, Dual<1>::variable(eps_e, 0), Sr, c.v, P);
    pe = {el.p.v, el.p.d[0], 0};
    K = {el.K_sec.v, el.K_sec.d[0], 0};
  } else {
    const ElasticStep<D2> el =
        elastic_step(c.pn, D2::variable(eps_e, 0), D2::variable(Sr, 1), c.v, P);
    pe = partials(el.p);
    K = partials(el.K_sec);
  }
  Grad gpe;
  scale<N>(gpe, pe.fx, geps);
  scale<N>(e.gG, c.shear * K.fx, geps);
  if (dz) {
    gpe[Z + 3] += pe.fy * c.dSr;
    e.gG[Z + 3] += c.shear * K.fy * c.dSr;
  }
  e.G = c.shear * K.f;
  const double G = e.G;

  // trial deviatoric stress with the step's secant shear modulus
  double q2 = 1.5 * (c.ss + 4.0 * G * b + 4.0 * G * G * cc);
  Grad gq2;
  scale<N>(gq2, 6.0 * (b + 2.0 * G * cc), e.gG);
  if (dz) {
    gq2[Z + 1] += 6.0 * G;
    gq2[Z + 2] += 6.0 * G * G;
  }
  if (q2 < 0.0) {
    q2 = 0.0;
    zero<N>(gq2);
  }
  e.qtr = std::sqrt(q2);
  scale<N>(e.gqt, e.qtr > 0.0 ? 0.5 / e.qtr : 0.0, gq2);

  // deviatoric plastic strain: the flow rule's, or in the corner whatever returns q to zero
  e.deq_mp = 0.0;
  Grad gdeq;
  zero<N>(gdeq);
  if (c.lc && e.qtr > 0.0) {
    if (c.corner) {
      e.deq_mp = e.qtr / (3.0 * G);
      lin2<N>(gdeq, 1.0 / (3.0 * G), e.gqt, -e.deq_mp / G, e.gG);
    } else {
      e.deq_mp = dl * mq.f;
      scale<N>(gdeq, dl, gmq);
      if (N > 0) gdeq[2] += mq.f;
    }
  }

  // r0, r1: elasticity
  const double ip = 1.0 / c.pref;
  e.r[0] = (p - pe.f) * ip;
  lin2<N>(e.gr[0], ip, gp, -ip, gpe);
  if (c.corner) {
    e.r[1] = X[1];
    zero<N>(e.gr[1]);
    if (N > 0) e.gr[1][1] = 1.0;
  } else {
    e.r[1] = (q - (e.qtr - 3.0 * G * e.deq_mp)) * ip;
    for (int k = 0; k < N; ++k)
      e.gr[1][k] = (gq[k] - e.gqt[k] + 3.0 * (e.deq_mp * e.gG[k] + G * gdeq[k])) * ip;
  }

  // pc(p0*_{n+1}) with ln(p0*_{n+1}/Pr) = ln(p0*_n/Pr) + h (model/hardening.hpp, yield.hpp)
  const double A = c.v / (P.lambda0 - P.kappa);
  const double h = A * (Sr * e.dev_sp + e.dev_mp);
  Grad gh;
  lin2<N>(gh, A * Sr, gdsp, A, gdmp);
  if (dz) gh[Z + 3] += A * c.dSr * e.dev_sp;
  const double kk = (P.lambda0 - P.kappa) / (lam - P.kappa);
  const double L = c.ln_p0n + h;
  e.pc = P.Pr * std::exp(kk * L);
  Grad gpc;
  scale<N>(gpc, e.pc * kk, gh);
  if (dz) gpc[Z + 3] += e.pc * L * (-kk / (lam - P.kappa) * c.dlam);

  // R_{n+1} (model/hardening.hpp, evolve_R)
  Grad gR;
  zero<N>(gR);
  e.R = 1.0;
  if (P.subloading) {
    const double E1 = (1.0 - c.Rn) * std::exp(-P.R0 * (std::abs(e.dev_mp) + e.deq_mp));
    e.R = 1.0 - E1;
    lin2<N>(gR, E1 * P.R0 * (e.dev_mp < 0.0 ? -1.0 : 1.0), gdmp, E1 * P.R0, gdeq);
  }

  // r2: LC consistency, the subloading yield function (model/yield.hpp)
  if (c.lc) {
    Partials2 eb;
    if (N == 0) {
      eb = {eta_bar_pow(q, Pt, P), 0, 0};
    } else {
      eb = partials(eta_bar_pow(D2::variable(q, 0), D2::variable(Pt, 1), P));
    }
    const bool apex = P.subloading_form == SubloadingForm::apex;
    const double size = apex ? e.R * (e.pc + ps) : e.R * e.pc + ps;
    Grad gsize;
    lin2<N>(gsize, apex ? e.pc + ps : e.pc, gR, e.R, gpc);
    if (dz) gsize[Z + 3] += (apex ? e.R : 1.0) * P.kt;
    e.r[2] = eb.f + std::log(Pt / size) / c.ln_rc;
    const double a1 = 1.0 / (Pt * c.ln_rc), a2 = -1.0 / (size * c.ln_rc);
    for (int k = 0; k < N; ++k)
      e.gr[2][k] = eb.fx * gq[k] + eb.fy * gPt[k] + a1 * gPt[k] + a2 * gsize[k];
  } else {
    e.r[2] = dl;
    zero<N>(e.gr[2]);
    if (N > 0) e.gr[2][2] = 1.0;
  }

  // r3: SI consistency, s0_{n+1} (model/hardening.hpp, harden_s0) against the suction
  if (c.si) {
    const double B = -c.v / (lam - P.kappa_s);
    const double w = e.dev_sp + Sr * e.dev_mp;
    e.s0 = (c.s0n + kAtmosphere) * std::exp(B * w) - kAtmosphere;
    Grad gw;
    lin2<N>(gw, 1.0, gdsp, Sr, gdmp);
    const double sa = e.s0 + kAtmosphere, ia = 1.0 / (si + kAtmosphere);
    e.r[3] = (e.s0 - si) * ia;
    scale<N>(e.gr[3], sa * B * ia, gw);
    if (dz) {
      const double dw = e.dev_mp * c.dSr;
      const double dB = c.v / ((lam - P.kappa_s) * (lam - P.kappa_s)) * c.dlam;
      e.gr[3][Z + 3] += sa * (B * dw + w * dB) * ia - ia - (e.s0 - si) * ia * ia;
    }
  } else {
    e.s0 = 0.0;  // not needed: s0_{n+1} comes from the hardening law after convergence
    e.r[3] = dls;
    zero<N>(e.gr[3]);
    if (N > 0) e.gr[3][3] = 1.0;
  }
}

// ---- the oracle: the same residual through dual numbers ----

template <class S>
struct Eval {
  S r[4];
  S p, q, G, qtr, s0, R, dev_mp, deq_mp, dev_sp, pc;
};

// X and z each either carry derivatives (Dual<4>) or are constants (double).
template <class S, class SX, class SZ>
void evaluate(const Ctx& c, const SX* X, const SZ* z, Eval<S>& e) {
  using std::exp;
  using std::log;
  using std::sqrt;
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
  const ElasticStep<S> el = elastic_step(c.pn, eps_e, S(Sr), c.v, P);
  e.G = c.shear * el.K_sec;
  S q2 = 1.5 * (c.ss + 4.0 * e.G * b + 4.0 * e.G * e.G * cc);
  if (value(q2) < 0.0) q2 = S(0.0);
  e.qtr = sqrt(q2);
  e.deq_mp = S(0.0);
  if (c.lc && value(e.qtr) > 0.0) e.deq_mp = c.corner ? e.qtr / (3.0 * e.G) : dl * m_q;
  e.r[0] = (e.p - el.p) / c.pref;
  e.r[1] = c.corner ? S(X[1]) : (e.q - (e.qtr - 3.0 * e.G * e.deq_mp)) / c.pref;
  const S h = c.v / (P.lambda0 - P.kappa) * (Sr * e.dev_sp + e.dev_mp);
  e.pc = P.Pr * exp((P.lambda0 - P.kappa) / (lam - P.kappa) * (c.ln_p0n + h));
  e.R = P.subloading ? evolve_R(c.Rn, e.dev_mp, e.deq_mp, P) : S(1.0);
  if (c.lc) {
    const S size = P.subloading_form == SubloadingForm::apex ? e.R * (e.pc + ps) : e.R * e.pc + ps;
    e.r[2] = eta_bar_pow(e.q, Pt, P) + log(Pt / size) / c.ln_rc;
  } else {
    e.r[2] = dl;
  }
  if (c.si) {
    e.s0 = harden_s0(c.s0n, e.dev_sp, e.dev_mp, S(Sr), S(lam), c.v, P);
    e.r[3] = (e.s0 - si) / (si + kAtmosphere);
  } else {
    e.r[3] = dls;
  }
}

}  // namespace casmf::detail
