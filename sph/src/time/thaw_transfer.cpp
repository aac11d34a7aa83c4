// The transfer of the overburden at thaw (docs/thaw-mechanism.md section 13.1, item 4): in the
// macro step whose heat step turns a thaw-elastic particle's predicate from frozen to thawed,
// after the heat (and the undrained split's start, whose moduli it sets to zero on frozen
// particles) and before the water and the mechanics, the pore water takes the normal stress
// the ice bond carried on the plane normal to n = e_y, and the thawed skeleton starts at its
// residual stress:
//   sigma'_nn = n . sigma' . n,  pl <- sigma'_nn - sigma'_0,  sigma' <- sigma'_0 I,  thawed.
// With chi = 0 before and 1 after (the law's saturation), the total normal stress on that plane
// is conserved. A thawed particle whose predicate turns frozen again is refrozen: it keeps its
// stress, takes the frozen stiffness and chi = 0, and is never transferred again.
#include <sstream>

#include "mechanics/materials/solid_material.hpp"
#include "time/solid_link.hpp"
#include "time/thaw_transfer.hpp"

namespace casmf::sph {

ThawTransferStats transfer_at_thaw(MechFields& F, std::vector<double>& pl,
                                   const std::vector<std::uint8_t>& frozen,
                                   const std::vector<double>& V, const std::vector<double>& sigma0,
                                   const std::vector<std::int32_t>& material, std::size_t n) {
  ThawTransferStats s;
  for (std::size_t i = 0; i < n; ++i) {
    const int mat = material[i];
    if (std::isnan(sigma0[mat])) continue;  // not a thaw-elastic material
    MaterialState& st = F.state[i];
    const ThawState t = thaw_state(st);
    if (t == ThawState::thawed && frozen[i]) {
      set_thaw_state(st, ThawState::refrozen);
      continue;
    }
    if (t != ThawState::frozen || frozen[i]) continue;
    const double s_nn = -st.sig[1];  // compression positive
    pl[i] = s_nn - sigma0[mat];
    for (int k = 0; k < 6; ++k) st.sig[k] = k < 3 ? -sigma0[mat] : 0.0;
    F.Sr[i] = 1.0;  // chi of the thawed particle, before its next constitutive call
    set_thaw_state(st, ThawState::thawed);
    ++s.count;
    s.overburden_N_m += (s_nn - sigma0[mat]) * V[i];
  }
  return s;
}

namespace {

class ThawTransfer final : public Stage {
 public:
  explicit ThawTransfer(SolidLink& l) : l_(l), sigma0_(l.s.mechanical->materials.size(), NAN) {
    const auto& mats = l.s.mechanical->materials;
    for (std::size_t k = 0; k < mats.size(); ++k)
      if (mats[k].type == MechMaterialSpec::Type::thaw_elastic) sigma0_[k] = mats[k].sigma0_thaw;
  }
  void advance(LoopContext& c) override {
    HydraulicKernel& W = *l_.W;
    const Particles<2>& P = c.m.P();
    const ThawTransferStats s =
        transfer_at_thaw(l_.F, W.pl, W.frozen, P.V, sigma0_, P.material, P.n_real);
    hold_frozen(P);
    if (l_.fixed_stress) skeleton_storage(P);
    for (std::size_t i = 0; i < P.n_real; ++i) W.pl_prev[i] = W.pl[i];
    l_.pl_to_solid();
    total_.count += s.count;
    total_.overburden_N_m += s.overburden_N_m;
  }
  // The frozen soil carries no excess pore pressure: a never-thawed particle holds pl = 0, and
  // no frozen or refrozen particle takes the undrained split's pressure (its storage, that of
  // the few percent of liquid water left in the band, would turn the frozen skeleton's small
  // elastic strains into pressures of 1e13 Pa, which the Shepard filter would carry across
  // the front).
  void hold_frozen(const Particles<2>& P) {
    HydraulicKernel& W = *l_.W;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      if (std::isnan(sigma0_[std::size_t(P.material[i])])) continue;
      const ThawState t = thaw_state(l_.F.state[i]);
      if (t == ThawState::thawed) continue;
      if (l_.undrained && i < l_.und.size()) l_.und[i] = 0.0;
      if (t == ThawState::frozen) W.pl[i] = 0.0;
    }
  }
  // The fixed-stress split: a thawed particle's water storage includes its skeleton's
  // oedometric compressibility mv (at constant total stress, d eps_v = mv d pl).
  void skeleton_storage(const Particles<2>& P) {
    HydraulicKernel& W = *l_.W;
    W.skeleton_storage.assign(P.n_real, 0.0);
    for (std::size_t i = 0; i < P.n_real; ++i) {
      const int mat = P.material[i];
      if (std::isnan(sigma0_[std::size_t(mat)])) continue;
      if (thaw_state(l_.F.state[i]) == ThawState::thawed)
        W.skeleton_storage[i] = l_.s.mechanical->materials[std::size_t(mat)].mv_thawed;
    }
  }
  void finish(LoopContext& c) override {
    std::ostringstream o;
    o.precision(17);
    o << "{\"count\": " << total_.count << ", \"overburden_N_m\": " << total_.overburden_N_m << "}";
    c.res.summary_sections.emplace_back("/coupled/thaw_transfers", o.str());
  }

 private:
  SolidLink& l_;
  std::vector<double> sigma0_;  // by material: sigma'_0 of thaw-elastic materials, else NaN
  ThawTransferStats total_;
};

}  // namespace

bool has_thaw_elastic(const Scene& s) {
  if (!s.mechanical) return false;
  for (const MechMaterialSpec& m : s.mechanical->materials)
    if (m.type == MechMaterialSpec::Type::thaw_elastic) return true;
  return false;
}

StagePtr thaw_transfer_stage(SolidLink& l) {
  return std::make_unique<ThawTransfer>(l);
}

}  // namespace casmf::sph
