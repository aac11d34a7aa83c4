#include "time/steps.hpp"

namespace casmf::sph {

void explicit_heat_euler(Model& m, const std::vector<double>& r, double dt) {
  Particles<2>& P = m.P();
  HeatKernel<2>& H = *m.heat;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!P.fixed_T[i]) P.T[i] += dt * r[i] / H.C_app[i];
  H.properties();
}

void PhaseBefore::take(const Model& m) {
  Sr = m.heat->Sr;
  if (m.hydro) frozen = m.hydro->frozen;
}

void heat_to_water(Model& m, const PhaseBefore& before, double dt) {
  HydraulicKernel& W = *m.hydro;
  W.update_state(m.P().T, m.heat->Sr);
  W.set_phase_change(before.Sr, m.heat->Sr, before.frozen, dt);
}

void water_step(Model& m, double dt) {
  HydraulicKernel& W = *m.hydro;
  switch (m.scene.hydraulic->integrator) {
    case WaterIntegrator::tpi:
      W.tpi_step(dt);
      break;
    case WaterIntegrator::implicit:
      W.implicit_step(dt);
      break;
    case WaterIntegrator::explicit_step:
      W.explicit_step(dt);
      break;
  }
}

}  // namespace casmf::sph
