// The permeability laws of the pore water (docs/sph-model.md section 5.3), one small class a
// law behind one interface, created from the scene's hydraulic.materials entry by its type:
//   constant:       k = k_frozen when frozen, else k_unfrozen (m/s);
//   material_file:  libcasmf's k(Sr, e), Kozeny-Carman-like ksat(e) times a relative
//                   permeability of Sr (relations/permeability.hpp);
//   impedance:      k = ksat max(10^(-Omega n Si), k_min_ratio), Si = 1 - Sr the ice saturation,
//                   n the porosity (so n Si is the volumetric ice content).
// Each law returns k and dk/dSr (m/s); the implicit water lags k, so the derivative serves the
// tests and a later Newton form.
#pragma once
#include <memory>

#include "casmf/sph/hydraulic_scene.hpp"

namespace casmf::sph {

class PermeabilityLaw {
 public:
  virtual ~PermeabilityLaw() = default;
  // Sr the liquid saturation, e the void ratio, frozen the water kernel's frozen predicate
  virtual PermeabilityValue evaluate(double Sr, double e, bool frozen) const = 0;
};

class ConstantPermeability final : public PermeabilityLaw {
 public:
  ConstantPermeability(double k_unfrozen, double k_frozen) : ku_(k_unfrozen), kf_(k_frozen) {}
  PermeabilityValue evaluate(double, double, bool frozen) const override {
    return {frozen ? kf_ : ku_, 0.0, 0.0};
  }

 private:
  double ku_, kf_;
};

class MaterialFilePermeability final : public PermeabilityLaw {
 public:
  explicit MaterialFilePermeability(const Permeability& r) : r_(r) {}
  PermeabilityValue evaluate(double Sr, double e, bool) const override {
    return r_.evaluate(Sr, e);
  }

 private:
  Permeability r_;
};

class ImpedancePermeability final : public PermeabilityLaw {
 public:
  ImpedancePermeability(double ksat, double Omega, double porosity, double k_min_ratio)
      : ksat_(ksat), Omega_(Omega), n_(porosity), kmin_(k_min_ratio) {}
  PermeabilityValue evaluate(double Sr, double, bool) const override;

 private:
  double ksat_, Omega_, n_, kmin_;
};

// The law of one material (porosity n: the impedance's ice content n Si).
std::unique_ptr<PermeabilityLaw> make_permeability(const HydraulicMaterial& m, double porosity);

}  // namespace casmf::sph
