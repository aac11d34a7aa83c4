// Hydraulic conductivity of frozen soil (paper eqs. 34-35), with its derivatives.
#pragma once

namespace casmf {

struct PermeabilityValue {
  double k = 0.0;       // hydraulic conductivity, m/s
  double dk_dSr = 0.0;  // m/s
  double dk_de = 0.0;   // m/s per unit void ratio
};

struct Permeability {
  double k0 = 1e-8;    // saturated conductivity at the reference void ratio, m/s
  double e0_k = 1.0;   // reference void ratio of k0
  double Ck = 2.0;     // void-ratio coefficient of ksat(e) = k0 exp((e - e0_k)/Ck)
  double gl = 0.5;     // pore-connectivity exponent (Mualem's 0.5 by default)
  double m = 0.5;      // van Genuchten exponent of the relative permeability (the SFCC's gc)
  double Srmin = 0.0;  // saturation at which Se = 0
  double Srmax = 1.0;  // saturation at which Se = 1

  // Relative permeability's derivative is unbounded at Se -> 1 when m < 1: it is evaluated with
  // Se capped at 1 - kSeCap.
  static constexpr double kSeCap = 1e-9;

  PermeabilityValue evaluate(double Sr, double e) const;
};

}  // namespace casmf
