// Explicit heat update. The state is T (apparent heat capacity, dT/dt = rate / C_app) or the
// enthalpy e (de/dt = rate, T = T(e); with symmetric pairs this conserves energy exactly).
// Schemes: forward Euler, or SSP-RK3, whose stability region also covers the imaginary axis
// (central advection), which forward Euler's does not.
#include <algorithm>
#include <cmath>

#include "casmf/sph/step_plan.hpp"
#include "time/integrators.hpp"
#include "time/steps.hpp"

namespace casmf::sph {

void run_explicit(Model& m, const std::vector<double>& times, const EventFn& on_event,
                  const ProgressFn& progress, RunResult& res) {
  auto& P = m.P();
  HeatKernel<2>& H = *m.heat;
  const auto& mats = m.scene.materials;
  const std::size_t n = P.n_real;
  const bool enthalpy = m.scene.enthalpy_form;
  const bool rk3 = m.scene.scheme == HeatScheme::ssprk3;
  std::vector<double> r, u(n), u0, du(n);
  // state from temperatures, and back
  for (std::size_t i = 0; i < n; ++i)
    u[i] = enthalpy ? mats[P.material[i]].enthalpy(P.T[i]) : P.T[i];
  auto apply = [&](const std::vector<double>& v) {
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      if (P.fixed_T[i]) continue;
      P.T[i] = enthalpy ? mats[P.material[i]].temperature_from_enthalpy(v[i], P.T[i]) : v[i];
    }
    H.properties();
  };
  // du/dt at the current temperatures (properties() already evaluated)
  auto deriv = [&]() {
    H.rate(r);
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i)
      du[i] = P.fixed_T[i] ? 0.0 : (enthalpy ? r[i] : r[i] / H.C_app[i]);
    ++res.rhs_evals;
  };
  auto axpy = [&](std::vector<double>& y, double a, const std::vector<double>& x, double b,
                  double dt) {  // y = a x + b (y + dt du)
    for (std::size_t i = 0; i < n; ++i) y[i] = a * x[i] + b * (y[i] + dt * du[i]);
  };
  double t = 0.0;
  std::size_t k = 0;
  H.properties();
  while (k < times.size()) {
    deriv();
    double dt = plan_step(m, r, 1.0).dt;  // SSP-RK3: rk3_factor times the CFL step
    const bool land = land_on_event(t, times[k], dt);
    if (!rk3) {
      axpy(u, 0.0, u, 1.0, dt);
      apply(u);
    } else {
      u0 = u;
      axpy(u, 0.0, u0, 1.0, dt);  // u1 = u0 + dt f(u0)
      apply(u);
      deriv();
      axpy(u, 0.75, u0, 0.25, dt);  // u2 = 3/4 u0 + 1/4 (u1 + dt f(u1))
      apply(u);
      deriv();
      axpy(u, 1.0 / 3.0, u0, 2.0 / 3.0, dt);  // u3 = 1/3 u0 + 2/3 (u2 + dt f(u2))
      apply(u);
    }
    t = land ? times[k] : t + dt;
    ++res.steps;
    fire_events(t, res.steps, times, k, on_event, progress);
  }
  res.sim_time = t;
}

}  // namespace casmf::sph
