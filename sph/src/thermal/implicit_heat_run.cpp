// Thermal-only scenes with the backward-Euler heat step (implicit_heat.hpp): steps of dt_s,
// shortened to land on the event times and, with time.max_dT_K > 0, to keep the explicit-rate
// estimate of the change below that cap (the surface's first steps after a sudden change).
#include <algorithm>
#include <cmath>

#include "casmf/sph/implicit_heat.hpp"
#include "casmf/sph/step_plan.hpp"
#include "time/integrators.hpp"
#include "time/steps.hpp"

namespace casmf::sph {

ImplicitHeatOptions implicit_heat_options(const Scene& s) {
  ImplicitHeatOptions o;
  o.newton_tol_K = s.newton_tol_K;
  return o;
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
    if (plan_needs_rate(m)) m.heat->rate(r);  // the time.max_dT_K cap
    double dt = plan_step(m, r, 1.0).dt;
    const bool land = land_on_event(t, times[k], dt);
    implicit_heat_advance(P, m.nbr, m.geom, *m.heat, dt, o, m.heat_implicit);
    t = land ? times[k] : t + dt;
    ++res.steps;
    fire_events(t, res.steps, times, k, on_event, progress);
  }
  res.sim_time = t;
}

}  // namespace casmf::sph
