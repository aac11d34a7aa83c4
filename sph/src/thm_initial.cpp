// The initial state of a coupled scene before t = 0: the mechanical gravity-loading stage (with
// the pore pressure and temperature fields of t = 0 held), when the scene asks for it.
#include "casmf/sph/mechanics.hpp"
#include "integrators.hpp"

namespace casmf::sph {

long prepare_coupled_initial_state(Model& m) {
  if (!m.scene.mechanical->gravity_loading) return 0;
  return m.mech->gravity_loading();
}

}  // namespace casmf::sph
