// Thermal properties of a soil-water-ice mixture (paper eq. 30 and the design page), with
// derivatives with respect to the liquid saturation. Ice saturation is Si = 1 - Sr.
#pragma once
#include <cmath>

namespace casmf {

enum class ConductivityMixing { geometric, arithmetic };

struct ThermalProperties {
  double lambda_s = 2.0, lambda_l = 0.6, lambda_i = 2.22;  // W/m/K
  double c_s = 837.0, c_l = 4190.0, c_i = 2095.0;          // J/kg/K
  double rho_s = 2650.0, rho_l = 1000.0, rho_i = 917.0;    // kg/m^3
  ConductivityMixing mixing = ConductivityMixing::geometric;

  // Effective conductivity at porosity n and liquid saturation Sr; dlambda/dSr in dl.
  double conductivity(double n, double Sr, double* dl = nullptr) const {
    const double Si = 1.0 - Sr;
    if (mixing == ConductivityMixing::geometric) {
      const double lam =
          std::pow(lambda_s, 1.0 - n) * std::pow(lambda_l, n * Sr) * std::pow(lambda_i, n * Si);
      if (dl) *dl = lam * n * (std::log(lambda_l) - std::log(lambda_i));
      return lam;
    }
    if (dl) *dl = n * (lambda_l - lambda_i);
    return (1.0 - n) * lambda_s + n * Sr * lambda_l + n * Si * lambda_i;
  }
  // Volumetric heat capacity (rho c)_eff, J/m^3/K; d/dSr in dc.
  double heat_capacity(double n, double Sr, double* dc = nullptr) const {
    if (dc) *dc = n * (c_l * rho_l - c_i * rho_i);
    return c_s * (1.0 - n) * rho_s + c_l * n * Sr * rho_l + c_i * n * (1.0 - Sr) * rho_i;
  }
  // Mass of water per unit volume per unit change of Sr that changes phase (the design page's
  // eps = n rho_l rho_i / (rho_l Sr + rho_i Si), kg/m^3).
  double phase_change_density(double n, double Sr) const {
    return n * rho_l * rho_i / (rho_l * Sr + rho_i * (1.0 - Sr));
  }
  // Apparent heat capacity C_app = (rho c)_eff + eps Lf dSr/dT (J/m^3/K).
  double apparent_heat_capacity(double n, double Sr, double dSr_dT, double Lf) const {
    return heat_capacity(n, Sr) + phase_change_density(n, Sr) * Lf * dSr_dT;
  }
};

}  // namespace casmf
