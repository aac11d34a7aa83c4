// Soil freezing characteristic curves: one registry for the driver and for SPH.
// Every curve gives the liquid saturation Sr with its derivatives with respect to suction and to
// temperature. Suction-based curves (van_genuchten, fixed) are functions of si; temperature-based
// curves (exponential, linear) are functions of T and are mapped to si through Clausius-Clapeyron.
#pragma once
#include <string>

#include "casmf/relations/suction.hpp"

namespace casmf {

enum class SfccType { van_genuchten, fixed, exponential, linear };

struct SaturationValue {
  double Sr = 1.0;   // liquid saturation (-)
  double dSr = 0.0;  // derivative with respect to the argument (1/Pa or 1/K)
};

struct FreezingCurve {
  SfccType type = SfccType::van_genuchten;
  // van_genuchten: Sr = Sres + (1 - Sres) [1 + (ga si)^gn]^(-gc), Sres = 1 - Simax.
  double ga = 3.33e-6;  // 1/Pa
  double gn = 1.25;
  double gc = 0.85;
  double Simax = 1.0;
  // fixed: Sr prescribed.
  double Sr_fixed = 1.0;
  // exponential: Sr = Sres + (1 - Sres) exp(-((T - Tf)/W)^2) below Tf.
  double W = 1.0;  // K
  // linear: from 1 at Tf to Sres at Tm.
  double Tm = kZeroCelsius - 1.0;  // K
  double Sres = 0.0;               // residual saturation of the temperature-based curves
  ClausiusClapeyron cc;            // freezing point, latent heat and ice density

  // Derivatives are evaluated with the suction floored at this value, so that curves with
  // gn < 1 (unbounded slope at si -> 0) never return an infinite capacity.
  static constexpr double kSuctionFloor = 1.0;  // Pa

  bool suction_based() const { return type == SfccType::van_genuchten || type == SfccType::fixed; }
  SaturationValue from_suction(double si) const;     // Sr and dSr/dsi
  SaturationValue from_temperature(double T) const;  // Sr and dSr/dT (T in K)
  static const char* name(SfccType t);
  static bool parse(const std::string& s, SfccType& t);
};

}  // namespace casmf
