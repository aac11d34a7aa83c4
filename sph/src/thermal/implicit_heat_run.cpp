// Thermal-only scenes with the backward-Euler heat step (implicit_heat.hpp): steps of dt_s,
// shortened to land on the event times and, with time.max_dT_K > 0, to keep the explicit-rate
// estimate of the change below that cap (the surface's first steps after a sudden change).
#include <algorithm>
#include <cmath>

#include "casmf/sph/implicit_heat.hpp"
#include "time/integrators.hpp"

namespace casmf::sph {

ImplicitHeatOptions implicit_heat_options(const Scene& s) {
  ImplicitHeatOptions o;
  o.newton_tol_K = s.newton_tol_K;
  return o;
}

double implicit_heat_cap(Model& m, std::vector<double>& r, double dt) {
  if (!(m.scene.max_dT_K > 0.0)) return dt;
  m.heat->rate(r);
  return cap_temperature_change(m, r, m.scene.max_dT_K, dt);
}

void run_implicit_heat(Model& m, const std::vector<double>& times, const EventFn& on_event,
                       const ProgressFn& progress, RunResult& res) {
  auto& P = m.P();
  const ImplicitHeatOptions o = implicit_heat_options(m.scene);
  std::vector<double> r;
  double t = 0.0;
  std::size_t k = 0;
  m.heat->properties();
  while (k < times.size()) {
    double dt = implicit_heat_cap(m, r, m.scene.dt_s);
    bool land = false;
    if (t + dt >= times[k] - 1e-12 * times[k]) {
      dt = times[k] - t;
      land = true;
    }
    implicit_heat_advance(P, m.nbr, m.geom, *m.heat, dt, o, m.heat_implicit);
    t = land ? times[k] : t + dt;
    ++res.steps;
    fire_events(t, res.steps, times, k, on_event, progress);
  }
  res.sim_time = t;
}

}  // namespace casmf::sph
