// The permeability laws of the pore water and their factory (docs/sph-model.md section 5.3).
#include <algorithm>
#include <cmath>

#include "casmf/sph/hydraulic_permeability.hpp"

namespace casmf::sph {

PermeabilityValue ImpedancePermeability::evaluate(double Sr, double, bool) const {
  const double Si = std::clamp(1.0 - Sr, 0.0, 1.0);
  const double f = std::pow(10.0, -Omega_ * n_ * Si);
  PermeabilityValue v;
  if (f >= kmin_) {
    v.k = ksat_ * f;
    // dSi/dSr = -1 inside [0, 1]
    v.dk_dSr = Sr > 0.0 && Sr < 1.0 ? ksat_ * std::log(10.0) * Omega_ * n_ * f : 0.0;
  } else {
    v.k = ksat_ * kmin_;  // the floor: no dependence on Sr
  }
  return v;
}

std::unique_ptr<PermeabilityLaw> make_permeability(const HydraulicMaterial& m, double porosity) {
  switch (m.type) {
    case PermeabilityType::constant:
      return std::make_unique<ConstantPermeability>(m.k_unfrozen, m.k_frozen);
    case PermeabilityType::material_file:
      return std::make_unique<MaterialFilePermeability>(*m.relation);
    case PermeabilityType::impedance:
      return std::make_unique<ImpedancePermeability>(m.k_unfrozen, m.Omega, porosity,
                                                     m.k_min_ratio);
  }
  return nullptr;
}

}  // namespace casmf::sph
