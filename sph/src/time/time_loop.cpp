// The one time loop of every SPH scene but the mechanical-only ones (docs/sph-map.md, "one
// macro step"): the step planner chooses dt, the step lands on the next event, the scene's
// stages advance the state over it, the clock moves, the end-of-step stages run and the events
// reached fire. The stage list is chosen from the scene here, once.
#include <chrono>

#include "casmf/sph/step_plan.hpp"
#include "time/integrators.hpp"
#include "time/solid_link.hpp"
#include "time/stage.hpp"
#include "time/steps.hpp"
#include "time/thaw_transfer.hpp"

namespace casmf::sph {

StageList::StageList() = default;
StageList::~StageList() = default;
StageList::StageList(StageList&&) noexcept = default;

namespace {

// The heat stage of the scene (none when the heat is not solved: a coupled scene without
// thermal physics).
StagePtr heat_stage(Model& m) {
  const Scene& s = m.scene;
  if (m.mech && !s.thermal) return nullptr;
  switch (s.integrator) {
    case HeatIntegrator::cvode:
      return cvode_heat_stage();
    case HeatIntegrator::implicit:
      return backward_euler_heat_stage(m);
    case HeatIntegrator::explicit_step:
      break;
  }
  // thermal-only scenes: Euler or SSP-RK3 on T or e; rigid thermal-hydraulic ones: Euler or
  // SSP-RK3 on T; with a solid, Euler on T
  if (m.mech || (m.hydro && m.scene.scheme == HeatScheme::euler)) return euler_heat_stage();
  return explicit_heat_stage(m);
}

}  // namespace

StageList make_stages(LoopContext& c) {
  Model& m = c.m;
  StageList L;
  CoupledStats& st = c.res.coupled;
  if (m.mech) L.solid = std::make_unique<SolidLink>(m, c.res);
  SolidLink* solid = L.solid.get();
  auto add = [](std::vector<StagePtr>& to, StagePtr s, double* clock) {
    s->clock = clock;
    to.push_back(std::move(s));
  };
  if (StagePtr heat = heat_stage(m)) {
    if (m.hydro) heat = with_heat_to_water(std::move(heat));
    add(L.step, std::move(heat), solid ? &st.t_heat : nullptr);
  }
  // the fixed-stress split runs the water before the solid, which relaxes at its pressures
  const bool water_first = solid && solid->fixed_stress;
  if (solid) {
    if (solid->undrained) add(L.step, undrained_begin_stage(*solid), nullptr);
    if (solid->W && has_thaw_elastic(m.scene)) add(L.step, thaw_transfer_stage(*solid), nullptr);
    if (water_first) add(L.step, water_stage(solid), &st.t_water);
    add(L.step, m.scene.coupling->quasi_static ? relaxation_stage(*solid) : substeps_stage(*solid),
        &st.t_mech);
  }
  if (m.hydro && !water_first)
    add(L.step, water_stage(solid), solid ? &st.t_water : &m.hydro->wall_s);
  if (solid) {
    add(L.step, geometry_stage(*solid), &st.t_geom);
    add(L.after, monitors_stage(*solid), nullptr);
    add(L.after, checkpoint_stage(), &st.t_ckpt);
  }
  return L;
}

namespace {

using Clock = std::chrono::steady_clock;

void run_stage(Stage& s, LoopContext& c) {
  if (!s.clock) return s.advance(c);
  const auto c0 = Clock::now();
  s.advance(c);
  *s.clock += std::chrono::duration<double>(Clock::now() - c0).count();
}

// The loop state (from the checkpoint of a restart) and the fields at t = 0.
void initial_state(LoopContext& c, SolidLink* solid) {
  Model& m = c.m;
  if (!c.o.restart.empty()) c.ls = load_checkpoint(m, c.o.restart);
  m.heat->properties();
  if (solid) {
    solid->start(c);
  } else if (m.hydro) {
    m.hydro->update_state(m.P().T, m.heat->Sr);
    m.hydro->mass0 = m.hydro->water_mass(m.heat->Sr);
  }
}

// The macro step from the step planner (the heat rate first when a limit needs it).
double plan(LoopContext& c) {
  if (plan_needs_rate(c.m)) {
    c.m.heat->rate(c.r);
    if (c.m.scene.integrator == HeatIntegrator::explicit_step) ++c.res.rhs_evals;
  }
  const StepPlan p = plan_step(c.m, c.r, c.ls.S);
  c.dt_m = p.dt_m;
  return p.dt;
}

}  // namespace

void run_time_loop(Model& m, const std::vector<double>& times, const EventFn& on_event,
                   const ProgressFn& progress, RunResult& res, const RunOptions& o) {
  LoopContext c(m, o, res, times);
  StageList L = make_stages(c);
  initial_state(c, L.solid.get());
  for (auto* list : {&L.step, &L.after})
    for (StagePtr& s : *list) s->start(c);
  std::size_t k = 0;
  while (k < times.size() && times[k] <= c.ls.t * (1.0 + 1e-14)) ++k;  // restart: events passed
  res.steps = c.ls.steps;
  while (k < times.size()) {
    double dt = plan(c);
    const bool land = land_on_event(c.ls.t, times[k], dt);
    c.dt = dt;
    c.t_next = land ? times[k] : c.ls.t + dt;
    c.step = c.ls.steps + 1;
    for (StagePtr& s : L.step) s->begin_step(c);
    for (StagePtr& s : L.step) run_stage(*s, c);
    c.ls.t = c.t_next;
    c.ls.steps = c.step;
    res.steps = c.solver_steps >= 0 ? c.solver_steps : c.ls.steps;
    for (StagePtr& s : L.after) run_stage(*s, c);
    fire_events(c.ls.t, res.steps, times, k, on_event, progress);
  }
  for (auto* list : {&L.step, &L.after})
    for (StagePtr& s : *list) s->finish(c);
  if (L.solid) L.solid->finish(c);
  res.sim_time = c.ls.t;
}

}  // namespace casmf::sph
