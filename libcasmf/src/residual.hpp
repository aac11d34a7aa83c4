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

// The residual at X with dr/dX (N >= 4) and dr/dz (N == 8) from linearise<N> below; p0*_{n+1}
// and, when the SI mechanism is inactive, s0_{n+1} are not part of the residual.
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

// The intermediates of one linearisation that the residuals share, with their gradients.
struct Scratch {
  double Pt;                           // P = p* + ps
  Partials2 mv{0, 0, 0}, mq{0, 0, 0};  // flow directions m_v, m_q and their partials in (q, P)
  Grad gPt, gdmp, gdsp, gpe, gdeq;     // P, de_v^mp, de_v^sp, p_el, de_q^mp
  Grad gpc, gR;                        // pc(p0*_{n+1}) and R_{n+1}
};

// The unknowns, the flow directions (model/flow.hpp) and the plastic volumetric strains.
template <int N>
inline void plastic_volumetric(const Ctx& c, const double* X, Linearised& e, Scratch& w) {
  using D2 = Dual<2>;
  constexpr int Z = 4;  // offset of the z directions
  const CasmfParams& P = *c.P;
  const double ps = P.kt * c.z[3];
  const double p = X[0] * c.pref, q = X[1] * c.pref, dl = X[2], dls = X[3];
  w.Pt = p + ps;
  e.p = p;
  e.q = q;
  zero<N>(e.gp);
  zero<N>(e.gq);
  zero<N>(w.gPt);
  if (N > 0) e.gp[0] = e.gq[1] = w.gPt[0] = c.pref;
  if (N == 8) w.gPt[Z + 3] = P.kt;
  if (c.lc) {
    if (N == 0) {
      const FlowDirection<double> f = lc_flow(q, w.Pt, P);
      w.mv.f = f.m_v;
      w.mq.f = f.m_q;
    } else {
      const FlowDirection<D2> f = lc_flow(D2::variable(q, 0), D2::variable(w.Pt, 1), P);
      w.mv = partials(f.m_v);
      w.mq = partials(f.m_q);
    }
  }
  Grad gmv;
  lin2<N>(gmv, w.mv.fx, e.gq, w.mv.fy, w.gPt);
  e.dev_mp = dl * w.mv.f;
  e.dev_sp = -dls;
  scale<N>(w.gdmp, dl, gmv);
  zero<N>(w.gdsp);
  if (N > 0) {
    w.gdmp[2] += w.mv.f;
    w.gdsp[3] = -1.0;
  }
}

// Elasticity (model/elasticity.hpp): p_el and G = (G/K) K_sec at the elastic strain, and the
// trial deviatoric stress q_tr with the step's secant shear modulus.
template <int N>
inline void elastic_trial(const Ctx& c, Linearised& e, Scratch& w) {
  using D2 = Dual<2>;
  constexpr bool dz = N == 8;
  constexpr int Z = 4;
  const CasmfParams& P = *c.P;
  const double eps_e = c.z[0] - e.dev_mp - e.dev_sp;
  Grad geps;
  lin2<N>(geps, -1.0, w.gdmp, -1.0, w.gdsp);
  if (dz) geps[Z + 0] += 1.0;
  Partials2 pe, K;  // p_el and K_sec with their partials in (eps_e, Sr)
  if (N == 0) {
    const ElasticStep<double> el = elastic_step(c.pn, eps_e, c.Sr, c.v, P);
    pe = {el.p, 0, 0};
    K = {el.K_sec, 0, 0};
  } else if (!dz) {  // Sr is a constant of the Newton iterations
    const ElasticStep<Dual<1>> el = elastic_step(c.pn, Dual<1>::variable(eps_e, 0), c.Sr, c.v, P);
    pe = {el.p.v, el.p.d[0], 0};
    K = {el.K_sec.v, el.K_sec.d[0], 0};
  } else {
    const ElasticStep<D2> el =
        elastic_step(c.pn, D2::variable(eps_e, 0), D2::variable(c.Sr, 1), c.v, P);
    pe = partials(el.p);
    K = partials(el.K_sec);
  }
  scale<N>(w.gpe, pe.fx, geps);
  scale<N>(e.gG, c.shear * K.fx, geps);
  if (dz) {
    w.gpe[Z + 3] += pe.fy * c.dSr;
    e.gG[Z + 3] += c.shear * K.fy * c.dSr;
  }
  e.G = c.shear * K.f;
  e.r[0] = pe.f;  // p_el, until the residual is formed
  const double G = e.G, b = c.z[1], cc = c.z[2];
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
}

// The deviatoric plastic strain (the flow rule's, or in the corner whatever returns q to zero)
// and the elasticity residuals r0, r1.
template <int N>
inline void elasticity_residuals(const Ctx& c, const double* X, Linearised& e, Scratch& w) {
  const double G = e.G, dl = X[2];
  e.deq_mp = 0.0;
  zero<N>(w.gdeq);
  if (c.lc && e.qtr > 0.0) {
    if (c.corner) {
      e.deq_mp = e.qtr / (3.0 * G);
      lin2<N>(w.gdeq, 1.0 / (3.0 * G), e.gqt, -e.deq_mp / G, e.gG);
    } else {
      Grad gmq;
      lin2<N>(gmq, w.mq.fx, e.gq, w.mq.fy, w.gPt);
      e.deq_mp = dl * w.mq.f;
      scale<N>(w.gdeq, dl, gmq);
      if (N > 0) w.gdeq[2] += w.mq.f;
    }
  }
  const double ip = 1.0 / c.pref;
  e.r[0] = (e.p - e.r[0]) * ip;
  lin2<N>(e.gr[0], ip, e.gp, -ip, w.gpe);
  if (c.corner) {
    e.r[1] = X[1];
    zero<N>(e.gr[1]);
    if (N > 0) e.gr[1][1] = 1.0;
  } else {
    e.r[1] = (e.q - (e.qtr - 3.0 * G * e.deq_mp)) * ip;
    for (int k = 0; k < N; ++k)
      e.gr[1][k] = (e.gq[k] - e.gqt[k] + 3.0 * (e.deq_mp * e.gG[k] + G * w.gdeq[k])) * ip;
  }
}

// pc(p0*_{n+1}) with ln(p0*_{n+1}/Pr) = ln(p0*_n/Pr) + h (model/hardening.hpp, yield.hpp), and
// R_{n+1} (model/hardening.hpp, evolve_R).
template <int N>
inline void hardening(const Ctx& c, Linearised& e, Scratch& w) {
  constexpr int Z = 4;
  const CasmfParams& P = *c.P;
  const double A = c.v / (P.lambda0 - P.kappa);
  const double h = A * (c.Sr * e.dev_sp + e.dev_mp);
  Grad gh;
  lin2<N>(gh, A * c.Sr, w.gdsp, A, w.gdmp);
  if (N == 8) gh[Z + 3] += A * c.dSr * e.dev_sp;
  const double kk = (P.lambda0 - P.kappa) / (c.lam - P.kappa);
  const double L = c.ln_p0n + h;
  e.pc = P.Pr * std::exp(kk * L);
  scale<N>(w.gpc, e.pc * kk, gh);
  if (N == 8) w.gpc[Z + 3] += e.pc * L * (-kk / (c.lam - P.kappa) * c.dlam);
  zero<N>(w.gR);
  e.R = 1.0;
  if (P.subloading) {
    const double E1 = (1.0 - c.Rn) * std::exp(-P.R0 * (std::abs(e.dev_mp) + e.deq_mp));
    e.R = 1.0 - E1;
    lin2<N>(w.gR, E1 * P.R0 * (e.dev_mp < 0.0 ? -1.0 : 1.0), w.gdmp, E1 * P.R0, w.gdeq);
  }
}

// r2: LC consistency, the subloading yield function (model/yield.hpp), or dlambda_m.
template <int N>
inline void lc_residual(const Ctx& c, const double* X, Linearised& e, const Scratch& w) {
  using D2 = Dual<2>;
  const CasmfParams& P = *c.P;
  if (!c.lc) {
    e.r[2] = X[2];
    zero<N>(e.gr[2]);
    if (N > 0) e.gr[2][2] = 1.0;
    return;
  }
  const double ps = P.kt * c.z[3], Pt = w.Pt;
  Partials2 eb;
  if (N == 0) {
    eb = {eta_bar_pow(e.q, Pt, P), 0, 0};
  } else {
    eb = partials(eta_bar_pow(D2::variable(e.q, 0), D2::variable(Pt, 1), P));
  }
  const bool apex = P.subloading_form == SubloadingForm::apex;
  const double size = apex ? e.R * (e.pc + ps) : e.R * e.pc + ps;
  Grad gsize;
  lin2<N>(gsize, apex ? e.pc + ps : e.pc, w.gR, e.R, w.gpc);
  if (N == 8) gsize[4 + 3] += (apex ? e.R : 1.0) * P.kt;
  e.r[2] = eb.f + std::log(Pt / size) / c.ln_rc;
  const double a1 = 1.0 / (Pt * c.ln_rc), a2 = -1.0 / (size * c.ln_rc);
  for (int k = 0; k < N; ++k)
    e.gr[2][k] = eb.fx * e.gq[k] + eb.fy * w.gPt[k] + a1 * w.gPt[k] + a2 * gsize[k];
}

// r3: SI consistency, s0_{n+1} (model/hardening.hpp, harden_s0) against the suction, or
// dlambda_s.
template <int N>
inline void si_residual(const Ctx& c, const double* X, Linearised& e, const Scratch& w) {
  const CasmfParams& P = *c.P;
  if (!c.si) {
    e.s0 = 0.0;  // not needed: s0_{n+1} comes from the hardening law after convergence
    e.r[3] = X[3];
    zero<N>(e.gr[3]);
    if (N > 0) e.gr[3][3] = 1.0;
    return;
  }
  const double si = c.z[3], lam = c.lam;
  const double B = -c.v / (lam - P.kappa_s);
  const double wv = e.dev_sp + c.Sr * e.dev_mp;
  e.s0 = (c.s0n + kAtmosphere) * std::exp(B * wv) - kAtmosphere;
  Grad gw;
  lin2<N>(gw, 1.0, w.gdsp, c.Sr, w.gdmp);
  const double sa = e.s0 + kAtmosphere, ia = 1.0 / (si + kAtmosphere);
  e.r[3] = (e.s0 - si) * ia;
  scale<N>(e.gr[3], sa * B * ia, gw);
  if (N == 8) {
    const double dw = e.dev_mp * c.dSr;
    const double dB = c.v / ((lam - P.kappa_s) * (lam - P.kappa_s)) * c.dlam;
    e.gr[3][4 + 3] += sa * (B * dw + wv * dB) * ia - ia - (e.s0 - si) * ia * ia;
  }
}

// The residual at X with dr/dX (N >= 4) and dr/dz (N == 8); N == 0 gives the values alone.
template <int N>
void linearise(const Ctx& c, const double* X, Linearised& e) {
  static_assert(N == 0 || N == 4 || N == 8, "values, d/dX, or d/dX and d/dz");
  Scratch w;
  plastic_volumetric<N>(c, X, e, w);
  elastic_trial<N>(c, e, w);
  elasticity_residuals<N>(c, X, e, w);
  hardening<N>(c, e, w);
  lc_residual<N>(c, X, e, w);
  si_residual<N>(c, X, e, w);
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
