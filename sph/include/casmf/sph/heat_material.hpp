// Thermal behaviour of one scene material: either a constant-capacity material with a given
// conductivity law in degC (the verification problems) or a soil-water-ice mixture built from
// libcasmf's ThermalProperties, a porosity and a FreezingCurve (latent heat included).
#pragma once
#include <limits>
#include <string>

#include "casmf/relations/sfcc.hpp"
#include "casmf/relations/thermal.hpp"

namespace casmf::sph {

// lambda(T_C) = a (constant) or a exp(b T_C).
struct ConductivityLaw {
  enum class Type { constant, exp } type = Type::constant;
  double a = 1.0, b = 0.0;
  double operator()(double T_C) const { return type == Type::constant ? a : a * std::exp(b * T_C); }
};

struct HeatState {
  double lambda = 0.0;  // W/m/K
  double C_eff = 0.0;   // (rho c)_eff, J/m^3/K
  double C_app = 0.0;   // C_eff + eps Lf dSr/dT, J/m^3/K
  double Sr = 1.0, dSr_dT = 0.0;
};

struct HeatMaterial {
  std::string name;
  std::string file;  // the material file it came from, if any (provenance)
  bool mixture = false;
  // constant model
  double rho_c = 0.0;  // J/m^3/K
  ConductivityLaw law;
  // mixture model
  ThermalProperties props;
  double porosity = 0.0;
  bool has_curve = false;
  FreezingCurve curve;
  // advection: (rho c) of the moving water, J/m^3/K
  double rho_c_adv = 0.0;

  HeatState eval(double T_K) const;
  // Width of the freezing band (K), for the cap on the temperature change per step.
  double band_K() const;
  // Enthalpy per unit volume relative to 0 degC (J/m^3): its T-derivative is C_app.
  double enthalpy(double T_K) const;
  // enthalpy(T_b) - enthalpy(T_a), integrated over [T_a, T_b] only (cheap for small changes).
  double enthalpy_change(double T_a, double T_b) const;
  // Inverse of enthalpy(), started from a guess (K).
  double temperature_from_enthalpy(double e, double T_guess) const;
};

}  // namespace casmf::sph
