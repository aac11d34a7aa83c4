#include "casmf/relations/sfcc.hpp"

#include <algorithm>
#include <cmath>

namespace casmf {

namespace {

SaturationValue van_genuchten(const FreezingCurve& c, double si) {
  const double Sres = 1.0 - c.Simax;
  SaturationValue out;
  const double s = std::max(si, FreezingCurve::kSuctionFloor);
  const double xs = std::pow(c.ga * s, c.gn);
  const double ys = std::pow(1.0 + xs, -c.gc);
  // d/dsi [1 + x]^(-gc) = -gc [1 + x]^(-gc-1) * gn x / si
  out.dSr = -(1.0 - Sres) * c.gc * ys / (1.0 + xs) * c.gn * xs / s;
  if (si >= FreezingCurve::kSuctionFloor) {
    out.Sr = Sres + (1.0 - Sres) * ys;
  } else if (si > 0.0) {
    out.Sr = Sres + (1.0 - Sres) * std::pow(1.0 + std::pow(c.ga * si, c.gn), -c.gc);
  }
  return out;
}

SaturationValue exponential_T(const FreezingCurve& c, double T) {
  SaturationValue out;
  if (T < c.cc.Tf) {
    const double z = (T - c.cc.Tf) / c.W;
    const double g = std::exp(-z * z);
    out.Sr = c.Sres + (1.0 - c.Sres) * g;
    out.dSr = (1.0 - c.Sres) * g * (-2.0 * z / c.W);
  }
  return out;
}

SaturationValue linear_T(const FreezingCurve& c, double T) {
  SaturationValue out;
  if (T >= c.cc.Tf) return out;
  if (T <= c.Tm) {
    out.Sr = c.Sres;
    return out;
  }
  const double slope = (1.0 - c.Sres) / (c.cc.Tf - c.Tm);
  out.Sr = c.Sres + slope * (T - c.Tm);
  out.dSr = slope;
  return out;
}

}  // namespace

SaturationValue FreezingCurve::from_suction(double si) const {
  switch (type) {
    case SfccType::van_genuchten:
      return van_genuchten(*this, si);
    case SfccType::fixed:
      return {Sr_fixed, 0.0};
    case SfccType::exponential:
    case SfccType::linear: {
      const double T = cc.temperature(si);
      const SaturationValue v = from_temperature(T);
      // dT/dsi = -T/(Lf rho_i)
      return {v.Sr, v.dSr * (-T / (cc.Lf * cc.rho_i))};
    }
  }
  return {};
}

SaturationValue FreezingCurve::from_temperature(double T) const {
  switch (type) {
    case SfccType::exponential:
      return exponential_T(*this, T);
    case SfccType::linear:
      return linear_T(*this, T);
    case SfccType::fixed:
      return {Sr_fixed, 0.0};
    case SfccType::van_genuchten: {
      const SaturationValue v = van_genuchten(*this, cc.suction(T));
      return {v.Sr, v.dSr * cc.dsuction_dT(T)};
    }
  }
  return {};
}

const char* FreezingCurve::name(SfccType t) {
  switch (t) {
    case SfccType::van_genuchten:
      return "van_genuchten";
    case SfccType::fixed:
      return "fixed";
    case SfccType::exponential:
      return "exponential";
    case SfccType::linear:
      return "linear";
  }
  return "?";
}

bool FreezingCurve::parse(const std::string& s, SfccType& t) {
  for (SfccType c :
       {SfccType::van_genuchten, SfccType::fixed, SfccType::exponential, SfccType::linear}) {
    if (s == name(c)) {
      t = c;
      return true;
    }
  }
  return false;
}

}  // namespace casmf
