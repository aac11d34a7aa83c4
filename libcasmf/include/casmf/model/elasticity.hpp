// Elasticity of CASM-F (paper eq. 38; design page section 4):
//   K = v max(p*, p_min) / kappa + (1 - Sr) Ki,   G = 3 K (1 - 2 nu) / (2 (1 + nu)).
// Over a step the pressure-dependent law is integrated exactly with v held at its start value and
// Sr at its end value: p + c = (p_n + c) exp(v eps_e / kappa), c = kappa (1 - Sr) Ki / v, and
// linearly (constant K) below p_min. The deviator uses the secant shear modulus of the step.
#pragma once
#include <algorithm>
#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/parameters.hpp"

namespace casmf {

template <class S>
struct ElasticStep {
  S p;      // p*_{n+1}, Pa
  S K_sec;  // secant bulk modulus (p_{n+1} - p_n) / eps_e, Pa
};

// Tangent bulk modulus at pressure p (the rate form), Pa.
inline double tangent_bulk_modulus(double p, double Sr, double v, const CasmfParams& P) {
  return v * std::max(p, P.p_min) / P.kappa + (1.0 - Sr) * P.Ki;
}

// p*_{n+1} after an elastic volumetric strain eps_e (compression-positive) from p_n: the one
// elastic law of the library. The strain and the saturation may be of different types (the
// return mapping differentiates with respect to the strain with Sr constant, the tangent with
// respect to both). One transcendental call on the usual branch:
//   p = p_n + (p_n + c) expm1(a eps),  K_sec = (p_n + c) a expm1(a eps) / (a eps),  a = v/kappa.
template <class S, class SR = S>
ElasticStep<S> elastic_step(double pn, const S& eps, const SR& Sr, double v, const CasmfParams& P) {
  using std::exp;
  using std::expm1;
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
    const S em1 = expm1(x);
    const SR pnc = pn + c;
    const S p = pnc * em1 + pn;
    if (value(p) >= pm) {
      // expm1(x)/x, smooth through x = 0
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

// Inverse of elastic_step: the elastic volumetric strain that takes p_n to p_t.
inline double elastic_strain_to(double pn, double pt, double Sr, double v, const CasmfParams& P) {
  const double a = v / P.kappa;
  const double pm = P.p_min;
  const double ki = (1.0 - Sr) * P.Ki;
  const double c = ki / a;
  const double Kmin = a * pm + ki;
  auto exp_part = [&](double p1, double p2) { return std::log((p2 + c) / (p1 + c)) / a; };
  if (pn >= pm && pt >= pm) return exp_part(pn, pt);
  if (pn < pm && pt < pm) return (pt - pn) / Kmin;
  if (pn >= pm) return exp_part(pn, pm) + (pt - pm) / Kmin;
  return (pm - pn) / Kmin + exp_part(pm, pt);
}

}  // namespace casmf
