// The law thaw-elastic (docs/thaw-mechanism.md section 13.1): stiff Hooke while frozen; thawed,
// Hooke with the oedometric compressibility mv exactly, E_t = (1 + nu_t)(1 - 2 nu_t) /
// ((1 - nu_t) mv), and, with M, the cone q <= M p' with a radial return at constant p' (no
// tension: p' <= 0 gives sigma' = 0). The thaw state (solid_material.hpp) is set by the transfer
// of the overburden at thaw (time/thaw_transfer.cpp); the law returns chi as the saturation the
// momentum balance multiplies pl by: 0 frozen (the skeleton carries the total stress), 1 thawed.
#include <cmath>
#include <stdexcept>

#include "mechanics/materials/solid_material.hpp"

namespace casmf::sph {

namespace {

struct Hooke {
  Hooke(double E, double nu)
      : G(E / (2.0 * (1.0 + nu))), lam(E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu))) {}
  void apply(Vec6& sig, const Vec6& d) const {
    const double tv = d[0] + d[1] + d[2];
    for (int k = 0; k < 3; ++k) sig[k] += lam * tv + 2.0 * G * d[k];
    for (int k = 3; k < 6; ++k) sig[k] += 2.0 * G * d[k];
  }
  double G, lam;
};

class ThawElasticMaterial final : public SolidMaterial {
 public:
  explicit ThawElasticMaterial(const MechMaterialSpec& s)
      : E_t_(thawed_modulus(s)),
        frozen_(s.E_frozen, s.nu_frozen),
        thawed_(E_t_, s.nu_thawed),
        M_f_(pwave_modulus(s.E_frozen, s.nu_frozen)),
        M_t_(pwave_modulus(E_t_, s.nu_thawed)),
        M_(s.M_thawed) {
    if (!(s.E_frozen > 0.0) || !(s.nu_frozen > -1.0 && s.nu_frozen < 0.5))
      throw std::invalid_argument(
          "thaw-elastic material: expected E_frozen > 0 (Pa) and -1 < nu_frozen < 0.5");
    if (!std::isnan(M_) && !(M_ > 0.0))
      throw std::invalid_argument("thaw-elastic material: expected M > 0 (-)");
  }
  // E_t of the thawed skeleton whose oedometric compressibility is mv (Pa)
  static double thawed_modulus(const MechMaterialSpec& s) {
    if (!(s.mv_thawed > 0.0) || !(s.nu_thawed >= 0.0 && s.nu_thawed < 0.5))
      throw std::invalid_argument(
          "thaw-elastic material: expected mv_thawed > 0 (1/Pa) and 0 <= nu_thawed < 0.5");
    const double nu = s.nu_thawed;
    return (1.0 + nu) * (1.0 - 2.0 * nu) / ((1.0 - nu) * s.mv_thawed);
  }
  double initial_modulus(const MaterialState&, double) const override { return constant_modulus(); }
  double constant_modulus() const override { return std::max(M_f_, M_t_); }
  SolidStepOut integrate(MaterialState& st, const SolidStepIn& in) const override {
    SolidStepOut out;
    out.fields = true;
    out.si = in.si;
    const bool thawed = thaw_state(st) == ThawState::thawed;
    out.Sr = thawed ? 1.0 : 0.0;  // chi of sigma = sigma' + chi pl I
    if (!thawed) {
      frozen_.apply(st.sig, in.deps);
      return out;
    }
    thawed_.apply(st.sig, in.deps);
    if (!std::isnan(M_) && cone_return(st.sig)) out.status = Status::plastic;
    return out;
  }
  // The cone q <= M p' on sigma' = -sigma* (compression positive); true when it acted.
  bool cone_return(Vec6& sig) const {
    const double p = -(sig[0] + sig[1] + sig[2]) / 3.0;
    if (p <= 0.0) {
      sig = Vec6::Zero();
      return true;
    }
    Vec6 s = sig;
    for (int k = 0; k < 3; ++k) s[k] += p;  // deviator of sigma* (= minus that of sigma')
    double ss = 0.0;
    for (int k = 0; k < 3; ++k) ss += s[k] * s[k];
    for (int k = 3; k < 6; ++k) ss += 2.0 * s[k] * s[k];
    const double q = std::sqrt(1.5 * ss);
    if (q <= M_ * p) return false;
    const double f = M_ * p / q;
    for (int k = 0; k < 6; ++k) sig[k] = (k < 3 ? -p : 0.0) + f * s[k];
    return true;
  }

 private:
  const double E_t_;
  const Hooke frozen_, thawed_;
  const double M_f_, M_t_, M_;
};

}  // namespace

std::unique_ptr<SolidMaterial> make_thaw_elastic_material(const MechMaterialSpec& spec) {
  return std::make_unique<ThawElasticMaterial>(spec);
}

}  // namespace casmf::sph
