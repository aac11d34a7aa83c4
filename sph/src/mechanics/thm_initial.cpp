// The initial state of a coupled scene before t = 0: the mechanical gravity-loading stage (with
// the pore pressure and temperature fields of t = 0 held), when the scene asks for it.
//
// Particles held at a prescribed surface temperature (thermal.free_surface, T-b) go through the
// stage at the scene's initial temperature field: the paper loads the slope at a uniform -5 degC
// and only then sets the surface to 5 degC (section 5.5.1). Their suction and saturation are those
// of initial.T_C during the stage and of the surface temperature afterwards; the first
// mechanical step then takes the surface temperature at both ends of the step.
#include <cstdio>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/boundary.hpp"
#include "casmf/sph/mechanics.hpp"
#include "mechanics/materials/solid_material.hpp"
#include "time/integrators.hpp"

namespace casmf::sph {

long prepare_coupled_initial_state(Model& m) {
  const MechanicalSpec& ms = *m.scene.mechanical;
  if (!ms.gravity_loading) return 0;
  Mechanics& mech = *m.mech;
  MechFields& F = mech.fields();
  const Particles<2>& P = m.P();
  const Particles<2>& Q = m.solid->P();
  std::vector<std::size_t> surface;
  if (m.scene.thermal && m.scene.free_surface)
    for (std::size_t i = 0; i < P.n_real; ++i) {
      if (!P.fixed_T[i]) continue;
      const SolidMaterial& law = mech.law(Q.material[i]);
      if (!law.suction_follows_T()) continue;
      surface.push_back(i);
      F.si[i] = law.suction(kZeroCelsius + initial_T_C(m.scene, P.x[0][i], P.x[1][i]));
      F.Sr[i] = law.saturation(F.si[i]);
    }
  if (!surface.empty()) mech.copy_partner_stress();
  const long steps = mech.gravity_loading();
  for (std::size_t i : surface) {
    const SolidMaterial& law = mech.law(Q.material[i]);
    F.si[i] = law.suction(P.T[i]);
    F.Sr[i] = law.saturation(F.si[i]);
  }
  if (!surface.empty()) mech.copy_partner_stress();
  if (ms.loading_p0_reset)
    std::fprintf(stderr,
                 "gravity loading: %ld steps; p0* = OCR max(p*, p0_min) on %zu particles (%zu "
                 "outside the reference surface, R set to 1)\n",
                 steps, mech.p0_reset_count(), mech.p0_reset_outside());
  return steps;
}

}  // namespace casmf::sph
