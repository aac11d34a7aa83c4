// Cryogenic suction from the Clausius-Clapeyron equation (paper eq. 31).
#pragma once
#include <cmath>

namespace casmf {

inline constexpr double kZeroCelsius = 273.15;   // K
inline constexpr double kAtmosphere = 101325.0;  // Pa, patm of the SI hardening law

struct ClausiusClapeyron {
  double Tf = kZeroCelsius;  // freezing point, K
  double Lf = 3.34e5;        // latent heat of fusion, J/kg
  double rho_i = 917.0;      // ice density, kg/m^3

  // si(T) = -Lf rho_i ln(T/Tf) below Tf, zero above (Pa).
  double suction(double T) const { return T < Tf ? -Lf * rho_i * std::log(T / Tf) : 0.0; }
  // dsi/dT = -Lf rho_i / T below Tf (Pa/K).
  double dsuction_dT(double T) const { return T < Tf ? -Lf * rho_i / T : 0.0; }
  // Inverse: the temperature at which the suction is si (K).
  double temperature(double si) const { return si > 0.0 ? Tf * std::exp(-si / (Lf * rho_i)) : Tf; }
};

}  // namespace casmf
