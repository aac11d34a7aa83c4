// Linear isotropic elasticity with a volumetric thermal expansion (verification problems;
// docs/sph-model.md section 8): d sigma* = lambda tr(deps) I + 2 G deps - K alpha_T dT I.
#include <stdexcept>

#include "mechanics/materials/solid_material.hpp"

namespace casmf::sph {

double pwave_modulus(double E, double nu) {
  return E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
}

namespace {

class ElasticMaterial final : public SolidMaterial {
 public:
  explicit ElasticMaterial(const MechMaterialSpec& s)
      : E_(s.E),
        nu_(s.nu),
        alpha_T_(s.alpha_T),
        rho_(s.rho),
        G_(s.E / (2.0 * (1.0 + s.nu))),
        lam_(s.E * s.nu / ((1.0 + s.nu) * (1.0 - 2.0 * s.nu))) {
    if (!(E_ > 0.0) || !(nu_ > -1.0 && nu_ < 0.5) || !(rho_ > 0.0))
      throw std::invalid_argument(
          "elastic material: expected E > 0 (Pa), -1 < nu < 0.5 and rho > 0 "
          "(kg/m^3), got E = " +
          std::to_string(E_) + ", nu = " + std::to_string(nu_) + ", rho = " + std::to_string(rho_));
  }
  double initial_modulus(const MaterialState&, double) const override {
    return pwave_modulus(E_, nu_);
  }
  double constant_modulus() const override { return pwave_modulus(E_, nu_); }
  SolidStepOut integrate(MaterialState& st, const SolidStepIn& in) const override {
    const Vec6& d = in.deps;
    const double tv = d[0] + d[1] + d[2];
    // thermal strain alpha_T dT / 3 per normal component: K alpha_T dT off each normal stress
    const double th = in.thermal ? (lam_ + 2.0 * G_ / 3.0) * alpha_T_ * (in.T_np1 - in.T_n) : 0.0;
    for (int k = 0; k < 3; ++k) st.sig[k] += lam_ * tv + 2.0 * G_ * d[k] - th;
    for (int k = 3; k < 6; ++k) st.sig[k] += 2.0 * G_ * d[k];
    return SolidStepOut{};
  }

 private:
  const double E_, nu_, alpha_T_, rho_, G_, lam_;
};

}  // namespace

std::unique_ptr<SolidMaterial> make_elastic_material(const MechMaterialSpec& spec) {
  return std::make_unique<ElasticMaterial>(spec);
}

}  // namespace casmf::sph
