// The infinite-slope factor of safety of a thawed layer that keeps the suction of a horizontal
// water table; equations in docs/thaw-mechanism.md, section 11.
#include "casmf/sph/verification/thaw_slope_suction.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace casmf::sph::verification {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("suction slope: " + what);
}

struct Trig {
  double s, c;
};

Trig check(const SuctionSlope& p) {
  require(p.gamma_sat > 0 && std::isfinite(p.gamma_sat), "gamma_sat must be > 0 (N/m^3)");
  require(p.gamma_w > 0 && p.gamma_w < p.gamma_sat, "gamma_w must be in (0, gamma_sat) (N/m^3)");
  require(p.tan_phi > 0 && std::isfinite(p.tan_phi), "tan_phi must be > 0");
  require(p.tan_beta > 0 && std::isfinite(p.tan_beta), "tan_beta must be > 0 and finite");
  require(p.h >= 0 && std::isfinite(p.h), "h must be >= 0 (m above the water table)");
  const double c = 1.0 / std::sqrt(1.0 + p.tan_beta * p.tan_beta);
  return {p.tan_beta * c, c};
}

}  // namespace

double SuctionSlope::fs(double z) const {
  const Trig t = check(*this);
  require(z > 0 && std::isfinite(z), "z must be > 0 (m, vertical depth below the surface)");
  const double normal = gamma_sat * z * t.c * t.c + gamma_w * (h - z);
  return tan_phi * normal / (gamma_sat * z * t.s * t.c);
}

double SuctionSlope::critical_depth() const {
  const Trig t = check(*this);
  const double den = gamma_sat * t.s * t.c - tan_phi * (gamma_sat * t.c * t.c - gamma_w);
  if (den <= 0) return std::numeric_limits<double>::infinity();
  return tan_phi * gamma_w * h / den;
}

double SuctionSlope::fs_deep() const {
  const Trig t = check(*this);
  return tan_phi * (gamma_sat * t.c * t.c - gamma_w) / (gamma_sat * t.s * t.c);
}

}  // namespace casmf::sph::verification
