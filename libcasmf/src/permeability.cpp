#include "casmf/relations/permeability.hpp"

#include <algorithm>
#include <cmath>

namespace casmf {

namespace {
// k_r(Se) = Se^gl [1 - (1 - Se^(1/m))^m]^2 and its derivative.
void relative(double Se, double gl, double m, double& kr, double& dkr) {
  if (Se <= 0.0) {
    kr = 0.0;
    dkr = 0.0;
    return;
  }
  const double A = std::pow(Se, 1.0 / m);
  const double B = std::max(1.0 - A, 0.0);
  const double C = 1.0 - std::pow(B, m);
  kr = std::pow(Se, gl) * C * C;
  const double Sd = std::min(Se, 1.0 - Permeability::kSeCap);
  const double Ad = std::pow(Sd, 1.0 / m);
  const double Bd = 1.0 - Ad;
  const double Cd = 1.0 - std::pow(Bd, m);
  const double dC = std::pow(Bd, m - 1.0) * Ad / Sd;  // dC/dSe
  dkr = gl * std::pow(Sd, gl - 1.0) * Cd * Cd + std::pow(Sd, gl) * 2.0 * Cd * dC;
}
}  // namespace

PermeabilityValue Permeability::evaluate(double Sr, double e) const {
  const double range = Srmax - Srmin;
  const double Se_raw = (Sr - Srmin) / range;
  const double Se = std::clamp(Se_raw, 0.0, 1.0);
  const bool inside = Se_raw > 0.0 && Se_raw < 1.0;
  double kr = 0.0, dkr = 0.0;
  relative(Se, gl, m, kr, dkr);
  const double ksat = k0 * std::exp((e - e0_k) / Ck);
  PermeabilityValue out;
  out.k = ksat * kr;
  out.dk_dSr = inside ? ksat * dkr / range : 0.0;
  out.dk_de = out.k / Ck;
  return out;
}

}  // namespace casmf
