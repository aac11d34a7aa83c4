// Explicit (forward) heat update: apparent heat capacity, C_app dT = rate dt, or the enthalpy
// form, de = rate dt with T = T(e), which conserves energy exactly with symmetric pairs.
#include <algorithm>
#include <cmath>

#include "integrators.hpp"

namespace casmf::sph {

void run_explicit(Model& m, const std::vector<double>& times, const EventFn& on_event,
                  const ProgressFn& progress, RunResult& res) {
  auto& P = m.P();
  HeatKernel<2>& H = *m.heat;
  const auto& mats = m.scene.materials;
  const std::size_t n = P.n_real;
  std::vector<double> r, e;
  const bool enthalpy = m.scene.enthalpy_form;
  if (enthalpy) {
    e.resize(n);
    for (std::size_t i = 0; i < n; ++i) e[i] = mats[P.material[i]].enthalpy(P.T[i]);
  }
  double t = 0.0;
  std::size_t k = 0;
  H.properties();
  while (k < times.size()) {
    H.rate(r);
    const StepLimits L = step_limits(m);
    double dt = L.dt;
    if (std::isfinite(L.max_dT_K)) {
      double rmax = 0.0;
      for (std::size_t i = 0; i < n; ++i) rmax = std::max(rmax, std::abs(r[i]) / H.C_app[i]);
      if (rmax > 0.0) dt = std::min(dt, L.max_dT_K / rmax);
    }
    bool land = false;
    if (t + dt >= times[k] - 1e-12 * times[k]) {
      dt = times[k] - t;
      land = true;
    }
    if (enthalpy) {
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
      for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
        if (P.fixed_T[i]) continue;
        e[i] += dt * r[i];
        P.T[i] = mats[P.material[i]].temperature_from_enthalpy(e[i], P.T[i]);
      }
    } else {
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
      for (std::int64_t i = 0; i < std::int64_t(n); ++i)
        if (!P.fixed_T[i]) P.T[i] += dt * r[i] / H.C_app[i];
    }
    t = land ? times[k] : t + dt;
    ++res.steps;
    H.properties();
    while (k < times.size() && t >= times[k] * (1.0 - 1e-14)) {
      on_event(k, times[k]);
      ++k;
    }
    progress(t, res.steps);
  }
  res.sim_time = t;
  res.rhs_evals = res.steps;
}

}  // namespace casmf::sph
