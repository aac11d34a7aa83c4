#include "casmf/sph/heat_material.hpp"

#include <algorithm>
#include <cmath>

namespace casmf::sph {

HeatState HeatMaterial::eval(double T_K) const {
  HeatState s;
  if (!mixture) {
    s.lambda = law(T_K - kZeroCelsius);
    s.C_eff = s.C_app = rho_c;
    return s;
  }
  if (has_curve) {
    const SaturationValue v = curve.from_temperature(T_K);
    s.Sr = v.Sr;
    s.dSr_dT = v.dSr;
  }
  s.lambda = props.conductivity(porosity, s.Sr);
  s.C_eff = props.heat_capacity(porosity, s.Sr);
  s.C_app = s.C_eff +
            (has_curve ? props.phase_change_density(porosity, s.Sr) * curve.cc.Lf * s.dSr_dT : 0.0);
  return s;
}

double HeatMaterial::band_K() const {
  if (!mixture || !has_curve) return std::numeric_limits<double>::infinity();
  switch (curve.type) {
    case SfccType::linear:
      return curve.cc.Tf - curve.Tm;
    case SfccType::exponential:
      return curve.W;
    case SfccType::van_genuchten:
      return 1.0;  // no band edge; a 1 K scale keeps the cap meaningful
    case SfccType::fixed:
      break;
  }
  return std::numeric_limits<double>::infinity();
}

namespace {
// Three-point Gauss-Legendre on [a, b].
template <class F>
double gauss3(F f, double a, double b) {
  const double m = 0.5 * (a + b), r = 0.5 * (b - a), s = r * std::sqrt(0.6);
  return r * (5.0 * f(m - s) + 8.0 * f(m) + 5.0 * f(m + s)) / 9.0;
}
}  // namespace

double HeatMaterial::enthalpy(double T_K) const {
  return enthalpy_change(kZeroCelsius, T_K);
}

double HeatMaterial::enthalpy_change(double T_a, double T_b) const {
  // integral of rho_c dT: rho_c is constant in the constant model
  if (!mixture) return rho_c * (T_b - T_a);
  // sensible part by composite quadrature (sub-intervals much narrower than the band), the
  // latent part in closed form: d/dSr [Lf n rl ri/(rl - ri) ln(rl Sr + ri Si)] = Lf eps.
  // The cells lie on a fixed grid from 0 degC, so that the change is continuous in both ends (a
  // Newton iteration on it would otherwise meet jumps where the cell count changes).
  const double hg = std::min(band_K(), 1.0) / 16.0;
  auto c = [&](double T) {
    const double Sr = has_curve ? curve.from_temperature(T).Sr : 1.0;
    return props.heat_capacity(porosity, Sr);
  };
  const double lo = std::min(T_a, T_b), hi = std::max(T_a, T_b);
  double e = 0.0, x = lo;
  for (double k = std::floor((lo - kZeroCelsius) / hg) + 1.0; x < hi; k += 1.0) {
    const double next = std::min(hi, kZeroCelsius + k * hg);
    if (next > x) e += gauss3(c, x, next);
    x = next;
  }
  if (T_b < T_a) e = -e;
  if (has_curve) {
    const double rl = props.rho_l, ri = props.rho_i, n_ = porosity;
    auto latent = [&](double Sr) {
      if (std::abs(rl - ri) < 1e-9 * rl) return curve.cc.Lf * n_ * rl * Sr;
      return curve.cc.Lf * n_ * rl * ri / (rl - ri) * std::log(rl * Sr + ri * (1.0 - Sr));
    };
    e += latent(curve.from_temperature(T_b).Sr) - latent(curve.from_temperature(T_a).Sr);
  }
  return e;
}

double HeatMaterial::temperature_from_enthalpy(double e, double T_guess) const {
  if (!mixture) return kZeroCelsius + e / rho_c;
  // Newton with a bisection bracket: enthalpy is increasing in T.
  double lo = T_guess - 1.0, hi = T_guess + 1.0;
  while (enthalpy(lo) > e) lo -= 2.0 * (hi - lo);
  while (enthalpy(hi) < e) hi += 2.0 * (hi - lo);
  double T = std::clamp(T_guess, lo, hi);
  for (int it = 0; it < 200; ++it) {
    const double f = enthalpy(T) - e;
    if (f > 0)
      hi = T;
    else
      lo = T;
    if (hi - lo < 1e-13 * std::abs(T)) break;
    const double C = eval(T).C_app;
    double Tn = T - f / C;
    if (!(Tn > lo && Tn < hi)) Tn = 0.5 * (lo + hi);
    if (std::abs(Tn - T) < 1e-14 * std::abs(T)) {
      T = Tn;
      break;
    }
    T = Tn;
  }
  return T;
}

}  // namespace casmf::sph
