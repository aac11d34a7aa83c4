// The double-scale time loop of coupled thermo-hydro-mechanical scenes (coupling.hpp;
// docs/sph-model.md section 11.4 gives the order). One macro step of dt, chosen by the step
// planner, runs the stages
//   heat (backward Euler or explicit Euler) and the heat-to-water hand-off,
//   the undrained split's start (implicit water),
//   the mechanics: a relaxation to equilibrium (quasi-static) or N_m sub-steps,
//   the pore water with the solid's volume change,
//   the heat/water geometry following the solid,
//   the monitors (state check, time scaling, failure) and the checkpoint,
// and then fires the events its end reaches. The heat and pore-water kernels run on the
// model's particles (real particles plus their mirrors); the mechanics on its own set (the same
// real particles in the same order, plus walls and load particles), whose positions and volumes
// are copied across after every macro step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "casmf/sph/checkpoint.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/step_plan.hpp"
#include "time/coupled_state.hpp"
#include "time/integrators.hpp"
#include "time/steps.hpp"

namespace casmf::sph {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

class CoupledLoop {
 public:
  CoupledLoop(Model& m, const RunOptions& o, RunResult& res)
      : m_(m),
        s_(m.scene),
        cs_(*m.scene.coupling),
        mech_(*m.mech),
        F_(mech_.fields()),
        W_(m.hydro.get()),
        o_(o),
        res_(res),
        st_(res.coupled),
        undrained_(W_ && s_.hydraulic->integrator == WaterIntegrator::implicit),
        mirrors_(mirror_map(m.P(), s_.dx)),
        T_old_(m.P().n_real),
        div_(m.P().n_real, 0.0) {
    if (undrained_) mech_.set_undrained(&und_);  // the undrained split (undrained_begin)
  }
  // the mechanics holds a pointer to und_ for the run only, also when the run throws
  ~CoupledLoop() { mech_.set_undrained(nullptr); }
  CoupledLoop(const CoupledLoop&) = delete;
  CoupledLoop& operator=(const CoupledLoop&) = delete;

  void run(const std::vector<double>& times, const EventFn& on_event, const ProgressFn& progress);

 private:
  void start();
  void initial_state();
  double plan();
  void heat(double dt);
  void undrained_begin();
  void relax(double dt);
  void substeps(double dt);
  void water(double dt);
  void geometry();
  void monitors(double dt);
  void checkpoint();
  void finish();
  void pl_to_solid();

  Model& m_;
  const Scene& s_;
  const CouplingSpec& cs_;
  Mechanics& mech_;
  MechFields& F_;
  HydraulicKernel* W_;
  const RunOptions& o_;
  RunResult& res_;
  CoupledStats& st_;
  const bool undrained_;
  const MirrorMap mirrors_;
  std::vector<double> und_, r_, T_old_, div_;
  PhaseBefore before_;
  LoopState ls_;
  double dt_m_ = 0.0;  // the mechanical step of this macro step (planner)
  std::size_t fprobe_ = 0;
};

void CoupledLoop::run(const std::vector<double>& times, const EventFn& on_event,
                      const ProgressFn& progress) {
  start();
  std::size_t k = 0;
  while (k < times.size() && times[k] <= ls_.t * (1.0 + 1e-14)) ++k;  // restart: events passed
  res_.steps = ls_.steps;
  while (k < times.size()) {
    auto c0 = Clock::now();
    double dt = plan();
    const bool land = land_on_event(ls_.t, times[k], dt);
    heat(dt);
    st_.t_heat += seconds_since(c0);
    undrained_begin();
    c0 = Clock::now();
    relax(dt);
    substeps(dt);
    st_.t_mech += seconds_since(c0);
    c0 = Clock::now();
    water(dt);
    st_.t_water += seconds_since(c0);
    c0 = Clock::now();
    geometry();
    st_.t_geom += seconds_since(c0);
    ++ls_.steps;
    res_.steps = ls_.steps;
    ls_.t = land ? times[k] : ls_.t + dt;
    monitors(dt);
    checkpoint();
    fire_events(ls_.t, res_.steps, times, k, on_event, progress);
  }
  finish();
}

void CoupledLoop::pl_to_solid() {
  for (std::size_t i = 0; i < m_.P().n_real; ++i) F_.pl[i] = W_->pl[i];
  mech_.copy_partner_stress();
}

// The loop state from the checkpoint or the initial state, then the fields every run needs.
void CoupledLoop::start() {
  if (!o_.restart.empty()) ls_ = load_checkpoint(m_, o_.restart);
  m_.heat->properties();
  if (W_) {
    W_->update_state(m_.P().T, m_.heat->Sr);
    W_->div_vs = div_.data();
    pl_to_solid();
  }
  if (o_.restart.empty()) initial_state();
  if (s_.thermal) {
    // particles beyond the real ones (walls, load and driven particles) keep T0
    F_.T_n.assign(F_.mode.size(), kZeroCelsius + s_.T0_C);
    F_.T_np1 = F_.T_n;
  }
  // implicit water: the solid feels its undrained pore stiffness from t = 0 (not in the gravity
  // stage, which holds pl)
  if (undrained_) mech_.set_pore_modulus(pore_modulus_bound(s_));
  fprobe_ = cs_.failure ? probe_particle(m_, cs_.failure->probe) : 0;
  if (o_.restart.empty() && cs_.failure)
    ls_.u_prev[0] = F_.u[0][fprobe_], ls_.u_prev[1] = F_.u[1][fprobe_];
  st_.restarted_from = o_.restart;
  st_.S_history.emplace_back(ls_.t, ls_.S);
}

// The stage before t = 0 carries the initial pore pressure; the heat/water set then follows
// the settled positions.
void CoupledLoop::initial_state() {
  HeatKernel<2>& H = *m_.heat;
  st_.loading_steps = prepare_coupled_initial_state(m_);
  // the stage's compaction is not a source of the pore water at t = 0
  std::fill(F_.ev_acc.begin(), F_.ev_acc.end(), 0.0);
  if (st_.loading_steps > 0) {
    sync_positions(m_, mirrors_);
    rebuild_geometry(m_);
    H.properties();
    if (W_) W_->update_state(m_.P().T, H.Sr);
  }
  if (W_) W_->mass0 = W_->water_mass(H.Sr);
  ls_.x_geom = m_.P().x;
  ls_.V_geom = m_.P().V;
  ls_.S = cs_.scale_max;
  ls_.next_checkpoint = cs_.checkpoint_interval > 0.0 ? cs_.checkpoint_interval : INFINITY;
}

// The macro step from the step planner (the heat rate first when a limit needs it).
double CoupledLoop::plan() {
  if (plan_needs_rate(m_)) {
    m_.heat->rate(r_);
    if (s_.integrator == HeatIntegrator::explicit_step) ++res_.rhs_evals;
  }
  const StepPlan p = plan_step(m_, r_, ls_.S);
  dt_m_ = p.dt_m;
  return p.dt;
}

// Heat: backward Euler in the enthalpy form, or explicit Euler in the apparent-capacity form;
// then the hand-off to the water.
void CoupledLoop::heat(double dt) {
  Particles<2>& P = m_.P();
  for (std::size_t i = 0; i < P.n_real; ++i) T_old_[i] = P.T[i];
  if (!s_.thermal) return;
  before_.take(m_);
  if (s_.integrator == HeatIntegrator::implicit)
    implicit_heat_advance(P, m_.nbr, m_.geom, *m_.heat, dt, implicit_heat_options(s_),
                          m_.heat_implicit);
  else
    explicit_heat_euler(m_, r_, dt);
  if (W_) heat_to_water(m_, before_, dt);
}

void CoupledLoop::undrained_begin() {
  if (!undrained_) return;
  W_->begin_undrained(und_);
  pl_to_solid();  // ponding may have changed pl
}

// Quasi-static: relax to equilibrium at the macro step's end temperatures, the whole
// temperature change in the first relaxation step and none after it.
void CoupledLoop::relax(double dt) {
  const std::optional<QuasiStatic>& qs = cs_.quasi_static;
  if (!qs) return;
  const Particles<2>& P = m_.P();
  const std::size_t n = P.n_real;
  mech_.begin_relaxation(qs->eta, qs->alpha);
  long j = 0;
  bool settled = false;
  if (s_.thermal)
    for (std::size_t i = 0; i < n; ++i) F_.T_n[i] = T_old_[i], F_.T_np1[i] = P.T[i];
  for (; j < qs->max_steps; ++j) {
    mech_.step(dt_m_);
    if (s_.thermal && j == 0) std::copy(P.T.begin(), P.T.begin() + std::int64_t(n), F_.T_n.begin());
    if (j + 1 >= qs->min_steps && mech_.max_speed() < qs->v_tol) {
      settled = true;
      ++j;
      break;
    }
  }
  mech_.end_relaxation();
  ls_.mech_steps += j;
  ls_.qs_steps_max = std::max(ls_.qs_steps_max, j);
  if (!settled) {
    ++ls_.qs_unsettled;
    if (std::isnan(ls_.qs_first_unsettled_t)) ls_.qs_first_unsettled_t = ls_.t + dt;
  }
}

// The time-scaled dynamic solid: sub-steps with the temperature interpolated across the macro
// step and pl held.
void CoupledLoop::substeps(double dt) {
  if (cs_.quasi_static) return;
  const Particles<2>& P = m_.P();
  const MechSubsteps k = mech_substeps(m_, dt_m_, dt);
  st_.S_min = std::min(st_.S_min, k.scaling);
  st_.S_max = std::max(st_.S_max, k.scaling);
  for (int j = 0; j < k.count; ++j) {
    if (s_.thermal) {
      const double f0 = double(j) / k.count, f1 = double(j + 1) / k.count;
      for (std::size_t i = 0; i < P.n_real; ++i) {
        F_.T_n[i] = T_old_[i] + f0 * (P.T[i] - T_old_[i]);
        F_.T_np1[i] = T_old_[i] + f1 * (P.T[i] - T_old_[i]);
      }
    }
    mech_.step(k.dt);
  }
  ls_.mech_steps += k.count;
}

// Pore water with the solid's volume change over the macro step (physical clock).
void CoupledLoop::water(double dt) {
  if (W_) {
    for (std::size_t i = 0; i < m_.P().n_real; ++i) div_[i] = undrained_ ? 0.0 : F_.ev_acc[i] / dt;
    if (undrained_) W_->end_undrained(F_.pl);  // the flow starts from the undrained pressures
    water_step(m_, dt);
    if (s_.hydraulic->shepard_every > 0 && (ls_.steps + 1) % s_.hydraulic->shepard_every == 0)
      W_->shepard();
    pl_to_solid();
  }
  std::fill(F_.ev_acc.begin(), F_.ev_acc.end(), 0.0);
}

// The heat/water set follows the solid; its neighbours and pair geometry are rebuilt once a
// particle has moved geometry_refresh_over_dx dx since the last rebuild.
void CoupledLoop::geometry() {
  const Particles<2>& P = m_.P();
  sync_positions(m_, mirrors_);
  double moved2 = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double ex = P.x[0][i] - ls_.x_geom[0][i], ey = P.x[1][i] - ls_.x_geom[1][i];
    moved2 = std::max(moved2, ex * ex + ey * ey);
  }
  if (moved2 > std::pow(cs_.geometry_refresh_over_dx * s_.dx, 2)) {
    rebuild_geometry(m_);
    ls_.x_geom = P.x;
    ls_.V_geom = P.V;
    ++ls_.rebuilds;
  }
}

// The state check, the time scaling from the kinetic energy of the mechanics, and failure and
// arrest from the probe's displacement rate on the physical clock.
void CoupledLoop::monitors(double dt) {
  check_state(m_, ls_.t, cs_.runaway_velocity);
  const std::size_t n = m_.P().n_real;
  if (!cs_.quasi_static && cs_.adaptive.v_rms > 0.0) {
    double e2 = 0.0, mass = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      e2 += F_.m[i] * (F_.v[0][i] * F_.v[0][i] + F_.v[1][i] * F_.v[1][i]);
      mass += F_.m[i];
    }
    const double v_rms = std::sqrt(e2 / mass);
    const double S_old = ls_.S;
    if (v_rms > cs_.adaptive.v_rms) {
      ls_.S = std::max(cs_.scale_min, 0.5 * ls_.S);
      ls_.quiet = 0;
    } else if (v_rms < 0.25 * cs_.adaptive.v_rms && ++ls_.quiet >= cs_.adaptive.quiet_steps) {
      ls_.S = std::min(cs_.scale_max, cs_.adaptive.grow * ls_.S);
      ls_.quiet = 0;
    }
    if (ls_.S != S_old) st_.S_history.emplace_back(ls_.t, ls_.S);
  }
  if (cs_.failure) {
    const double du =
        std::hypot(F_.u[0][fprobe_] - ls_.u_prev[0], F_.u[1][fprobe_] - ls_.u_prev[1]);
    const double rate = du / dt;
    ls_.u_prev[0] = F_.u[0][fprobe_], ls_.u_prev[1] = F_.u[1][fprobe_];
    ls_.rate_max = std::max(ls_.rate_max, rate);
    if (std::isnan(ls_.failure_t) && rate > cs_.failure->rate) ls_.failure_t = ls_.t;
    if (!std::isnan(ls_.failure_t) && std::isnan(ls_.arrest_t) && rate < cs_.failure->arrest_rate)
      ls_.arrest_t = ls_.t;
  }
}

void CoupledLoop::checkpoint() {
  if (o_.out_dir.empty() || ls_.t < ls_.next_checkpoint * (1.0 - 1e-12)) return;
  const auto c0 = Clock::now();
  const std::filesystem::path dir = std::filesystem::path(o_.out_dir) / "checkpoints";
  std::filesystem::create_directories(dir);
  while (ls_.next_checkpoint <= ls_.t * (1.0 + 1e-12))
    ls_.next_checkpoint += cs_.checkpoint_interval;
  save_checkpoint(m_, ls_, (dir / checkpoint_name(ls_.t)).string());
  st_.t_ckpt += seconds_since(c0);
}

void CoupledLoop::finish() {
  res_.sim_time = ls_.t;
  if (W_) W_->wall_s += st_.t_water;
  st_.mech_steps = ls_.mech_steps;
  st_.rebuilds = ls_.rebuilds;
  st_.qs_unsettled = ls_.qs_unsettled, st_.qs_steps_max = ls_.qs_steps_max;
  st_.qs_first_unsettled_t = ls_.qs_first_unsettled_t;
  st_.failure_t = ls_.failure_t, st_.arrest_t = ls_.arrest_t, st_.rate_max = ls_.rate_max;
}

}  // namespace

void run_coupled(Model& m, const std::vector<double>& times, const EventFn& on_event,
                 const ProgressFn& progress, RunResult& res, const RunOptions& o) {
  CoupledLoop loop(m, o, res);
  loop.run(times, on_event, progress);
}

}  // namespace casmf::sph
