#include "casmf/sph/step_plan.hpp"

#include <algorithm>
#include <cmath>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {

// The step at which the explicit-rate estimate dt |r_i| / C_app,i of the fastest free particle
// reaches cap_K (infinite when the cap is, or when nothing changes).
double rate_cap(const Model& m, const std::vector<double>& r, double cap_K) {
  if (!std::isfinite(cap_K)) return INFINITY;
  const auto& P = m.P();
  double rmax = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!P.fixed_T[i]) rmax = std::max(rmax, std::abs(r[i]) / m.heat->C_app[i]);
  return rmax > 0.0 ? cap_K / rmax : INFINITY;
}

bool heat_solved(const Model& m) {
  return !m.mech || m.scene.thermal;  // rigid scenes always advance the heat equation
}

}  // namespace

bool plan_needs_rate(const Model& m) {
  const Scene& s = m.scene;
  if (!heat_solved(m) || s.integrator == HeatIntegrator::cvode) return false;
  return s.integrator == HeatIntegrator::explicit_step || s.max_dT_K > 0.0;
}

StepPlan plan_step(const Model& m, const std::vector<double>& r, double S) {
  const Scene& s = m.scene;
  StepPlan p;
  auto add = [&p](const char* name, double dt) {
    p.limits.push_back({name, dt});
    if (dt < p.dt) p.dt = dt, p.binding = name;
  };
  if (m.mech) {
    const CouplingSpec& cs = *s.coupling;
    p.dt_m = cs.dt_m > 0.0 ? cs.dt_m : m.mech->stable_dt();
    add("coupling.dt_h_max", cs.dt_h_max);
    if (!cs.quasi_static) add("time scaling S N_m dt_m", S * cs.mech_steps * p.dt_m);
  }
  if (heat_solved(m) && s.integrator == HeatIntegrator::implicit) {
    if (!m.mech) add("time.dt_s", s.dt_s);
    if (s.max_dT_K > 0.0) add("time.max_dT_K", rate_cap(m, r, s.max_dT_K));
  } else if (heat_solved(m) && s.integrator == HeatIntegrator::explicit_step) {
    const StepLimits L = step_limits(m);
    // SSP-RK3 takes a multiple of the CFL step (rigid scenes: the coupled ones are Euler)
    const bool rk3 = !m.mech && s.scheme == HeatScheme::ssprk3;
    const double f = rk3 ? s.rk3_factor : 1.0;
    add("heat", L.heat * f);
    if (s.advection) add("advection", L.advection * f);
    add("|dT| cap", rate_cap(m, r, L.max_dT_K));
  }
  if (m.hydro) {
    if (s.hydraulic->integrator == WaterIntegrator::explicit_step)
      add("water", m.hydro->explicit_limit(m.h));
    if (s.hydraulic->dt_max > 0.0) add("hydraulic.dt_max", s.hydraulic->dt_max);
  }
  return p;
}

MechSubsteps mech_substeps(const Model& m, double dt_m, double dt) {
  const CouplingSpec& cs = *m.scene.coupling;
  MechSubsteps k;
  if (cs.quasi_static) return k;
  k.count = cs.mech_steps;
  k.dt = dt_m;
  if (dt <= k.count * dt_m) {
    k.count = std::max(1, int(std::ceil(dt / dt_m - 1e-9)));
    k.dt = dt / k.count;
  }
  k.scaling = dt / (k.count * k.dt);
  return k;
}

}  // namespace casmf::sph
