#include "casmf/parameters.hpp"

#include "casmf/model/yield.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace casmf {

namespace {
void require(bool ok, const char* key, const std::string& expected) {
  if (!ok) throw ParameterError(key, "expected " + expected);
}
std::string num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}
}  // namespace

double CasmfParams::ln_rc() const {
  return std::log(rc);
}

double CasmfParams::lambda_of(double si) const {
  return lambda_si(si, *this);
}

void CasmfParams::validate() const {
  auto finite = [](double x) { return std::isfinite(x); };
  require(finite(lambda0) && lambda0 > 0, "lambda0", "a positive compression index (-)");
  require(finite(kappa) && kappa > 0, "kappa", "a positive swelling index (-)");
  require(finite(kappa_s) && kappa_s > 0, "kappa_s", "a positive SI swelling index (-)");
  require(lambda0 > kappa, "lambda0",
          "lambda0 > kappa (got lambda0 = " + num(lambda0) + ", kappa = " + num(kappa) + ")");
  require(finite(Ki) && Ki >= 0, "Ki", "a non-negative ice bring-up stiffness (Pa)");
  require(finite(nu) && nu > -1.0 && nu < 0.5, "nu", "a Poisson ratio in (-1, 0.5)");
  require(finite(M) && M > 0, "M", "a positive critical-state stress ratio (-)");
  require(finite(kt) && kt >= 0, "kt", "a non-negative cohesion parameter (-)");
  require(finite(r) && r > 0, "r", "a positive LC stiffness coefficient (-)");
  require(r * lambda0 > std::max(kappa, kappa_s), "r",
          "r * lambda0 > max(kappa, kappa_s), otherwise pc(si) or the SI hardening blows up (got "
          "r * lambda0 = " +
              num(r * lambda0) + ")");
  require(finite(beta) && beta >= 0, "beta", "a non-negative LC stiffness coefficient (1/Pa)");
  require(finite(Pr) && Pr > 0, "Pr", "a positive reference pressure (Pa)");
  require(finite(rc) && rc > 1, "rc", "a spacing ratio rc > 1 (-)");
  require(finite(nc) && nc >= 1, "nc", "a shape exponent nc >= 1 (-)");
  require(finite(R0) && R0 > 0, "R0", "a positive subloading evolution rate (-)");
  require(finite(p_min) && p_min > 0, "p_min", "a positive stiffness floor (Pa)");
  require(finite(alpha_T), "alpha_T", "a finite volumetric thermal expansion coefficient (1/K)");
  const FreezingCurve& c = sfcc;
  require(finite(c.cc.Tf) && c.cc.Tf > 0, "Tf_C", "a freezing point above absolute zero (degC)");
  require(finite(c.cc.Lf) && c.cc.Lf > 0, "Lf", "a positive latent heat of fusion (J/kg)");
  require(finite(c.cc.rho_i) && c.cc.rho_i > 0, "rho_i", "a positive ice density (kg/m^3)");
  switch (c.type) {
    case SfccType::van_genuchten:
      require(finite(c.ga) && c.ga > 0, "sfcc.ga", "a positive van Genuchten ga (1/Pa)");
      require(finite(c.gn) && c.gn > 0, "sfcc.gn", "a positive van Genuchten gn (-)");
      require(finite(c.gc) && c.gc > 0, "sfcc.gc", "a positive exponent gc (-)");
      require(finite(c.Simax) && c.Simax > 0 && c.Simax <= 1, "sfcc.Simax",
              "a maximum ice saturation in (0, 1] (-)");
      break;
    case SfccType::fixed:
      require(finite(c.Sr_fixed) && c.Sr_fixed > 0 && c.Sr_fixed <= 1, "sfcc.Sr",
              "a liquid saturation in (0, 1] (-)");
      break;
    case SfccType::exponential:
      require(finite(c.W) && c.W > 0, "sfcc.W", "a positive band width (K)");
      require(finite(c.Sres) && c.Sres >= 0 && c.Sres < 1, "sfcc.Sres",
              "a residual saturation in [0, 1) (-)");
      break;
    case SfccType::linear:
      require(finite(c.Tm) && c.Tm < c.cc.Tf, "sfcc.Tm_C",
              "an end-of-freezing temperature below the freezing point (degC)");
      require(finite(c.Sres) && c.Sres >= 0 && c.Sres < 1, "sfcc.Sres",
              "a residual saturation in [0, 1) (-)");
      break;
  }
}

}  // namespace casmf
