// The stages of coupled thermo-hydro-mechanical scenes (coupling.hpp; docs/sph-model.md section
// 11.4 gives the order): the undrained split's start, the mechanics (a relaxation to
// equilibrium or N_m sub-steps), the heat/water geometry following the solid, the monitors and
// the checkpoint; and the link between the solid and the heat/water set (solid_link.hpp). The
// heat and pore-water kernels run on the model's particles (real particles plus their mirrors);
// the mechanics on its own set (the same real particles in the same order, plus walls and load
// particles), whose positions and volumes are copied across after every macro step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "casmf/sph/checkpoint.hpp"
#include "casmf/sph/step_plan.hpp"
#include "time/integrators.hpp"
#include "time/solid_link.hpp"

namespace casmf::sph {

SolidLink::SolidLink(Model& model, RunResult& res)
    : m(model),
      s(model.scene),
      cs(*model.scene.coupling),
      mech(*model.mech),
      F(mech.fields()),
      W(model.hydro.get()),
      st(res.coupled),
      fixed_stress(W && s.hydraulic->integrator == WaterIntegrator::implicit && cs.quasi_static &&
                   cs.quasi_static->fixed_stress),
      undrained(W && s.hydraulic->integrator == WaterIntegrator::implicit && !fixed_stress),
      mirrors(mirror_map(model.P(), s.dx)),
      T_old(model.P().n_real),
      div(model.P().n_real, 0.0) {
  if (undrained) mech.set_undrained(&und);  // the undrained split (UndrainedBegin)
}

SolidLink::~SolidLink() {
  mech.set_undrained(nullptr);
}

void SolidLink::pl_to_solid() {
  for (std::size_t i = 0; i < m.P().n_real; ++i) F.pl[i] = W->pl[i];
  mech.copy_partner_stress();
}

void SolidLink::start(LoopContext& c) {
  if (W) {
    W->update_state(m.P().T, m.heat->Sr);
    W->div_vs = div.data();
    pl_to_solid();
  }
  if (c.o.restart.empty()) initial_state(c);
  if (s.thermal) {
    // particles beyond the real ones (walls, load and driven particles) keep T0
    F.T_n.assign(F.mode.size(), kZeroCelsius + s.T0_C);
    F.T_np1 = F.T_n;
  }
  // implicit water: the solid feels its undrained pore stiffness from t = 0 (not in the gravity
  // stage, which holds pl)
  if (undrained) mech.set_pore_modulus(pore_modulus_bound(s));
  fprobe = cs.failure ? probe_particle(m, cs.failure->probe) : 0;
  if (c.o.restart.empty() && cs.failure)
    c.ls.u_prev[0] = F.u[0][fprobe], c.ls.u_prev[1] = F.u[1][fprobe];
  st.restarted_from = c.o.restart;
  st.S_history.emplace_back(c.ls.t, c.ls.S);
}

// The stage before t = 0 carries the initial pore pressure; the heat/water set then follows
// the settled positions.
void SolidLink::initial_state(LoopContext& c) {
  HeatKernel<2>& H = *m.heat;
  st.loading_steps = prepare_coupled_initial_state(m);
  // the stage's compaction is not a source of the pore water at t = 0
  std::fill(F.ev_acc.begin(), F.ev_acc.end(), 0.0);
  if (st.loading_steps > 0) {
    sync_positions(m, mirrors);
    rebuild_geometry(m);
    H.properties();
    if (W) W->update_state(m.P().T, H.Sr);
  }
  if (W) W->mass0 = W->water_mass(H.Sr);
  c.ls.x_geom = m.P().x;
  c.ls.V_geom = m.P().V;
  c.ls.S = cs.scale_max;
  c.ls.next_checkpoint = cs.checkpoint_interval > 0.0 ? cs.checkpoint_interval : INFINITY;
}

void SolidLink::finish(const LoopContext& c) {
  const LoopState& ls = c.ls;
  if (W) W->wall_s += st.t_water;
  st.mech_steps = ls.mech_steps;
  st.rebuilds = ls.rebuilds;
  st.qs_unsettled = ls.qs_unsettled, st.qs_steps_max = ls.qs_steps_max;
  st.qs_first_unsettled_t = ls.qs_first_unsettled_t;
  st.qs_converging = ls.qs_converging, st.qs_first_converging_t = ls.qs_first_converging_t;
  st.failure_t = ls.failure_t, st.arrest_t = ls.arrest_t, st.rate_max = ls.rate_max;
}

namespace {

// Implicit water starts the undrained split: the solid feels pl change with its volume.
class UndrainedBegin final : public Stage {
 public:
  explicit UndrainedBegin(SolidLink& l) : l_(l) {}
  void advance(LoopContext&) override {
    l_.W->begin_undrained(l_.und);
    l_.pl_to_solid();  // ponding may have changed pl
  }

 private:
  SolidLink& l_;
};

// The mechanics keeps the temperatures of the step's start (the heat stage runs first).
class SolidStage : public Stage {
 public:
  explicit SolidStage(SolidLink& l) : l_(l) {}
  void begin_step(LoopContext& c) override {
    const Particles<2>& P = c.m.P();
    for (std::size_t i = 0; i < P.n_real; ++i) l_.T_old[i] = P.T[i];
  }

 protected:
  // without water, the solid's volume change is a source of nothing
  void end_step() {
    if (!l_.W) std::fill(l_.F.ev_acc.begin(), l_.F.ev_acc.end(), 0.0);
  }
  SolidLink& l_;
};

// Quasi-static: relax to equilibrium at the macro step's end temperatures, the whole
// temperature change in the first relaxation step and none after it. A relaxation that reaches
// max_steps is a loss of equilibrium, or with ke_decay only if the kinetic energy of the region
// has not decayed over its second half (docs/slope-scenes.md, "Loss of equilibrium").
class Relaxation final : public SolidStage {
 public:
  using SolidStage::SolidStage;
  void advance(LoopContext& c) override {
    const QuasiStatic& qs = *l_.cs.quasi_static;
    const Particles<2>& P = c.m.P();
    const std::size_t n = P.n_real;
    const bool thermal = l_.s.thermal;
    MechFields& F = l_.F;
    LoopState& ls = c.ls;
    l_.mech.begin_relaxation(qs.eta, qs.alpha);
    long j = 0;
    bool settled = false;
    double ke_half = NAN;
    if (thermal)
      for (std::size_t i = 0; i < n; ++i) F.T_n[i] = l_.T_old[i], F.T_np1[i] = P.T[i];
    for (; j < qs.max_steps; ++j) {
      l_.mech.step(c.dt_m);
      if (thermal && j == 0) std::copy(P.T.begin(), P.T.begin() + std::int64_t(n), F.T_n.begin());
      if (j + 1 == qs.max_steps / 2) ke_half = region(P).ke;
      if (j + 1 >= qs.min_steps && region(P).v_max < qs.v_tol) {
        settled = true;
        ++j;
        break;
      }
    }
    l_.mech.end_relaxation();
    ls.mech_steps += j;
    ls.qs_steps_max = std::max(ls.qs_steps_max, j);
    if (!settled) verdict(ls, c.dt, ke_half, region(P));
    end_step();
  }

 private:
  struct Measure {
    double v_max = 0.0, ke = 0.0;  // ke: along the slide direction if the scene gives one
  };
  // the fastest free real particle inside the region and the region's kinetic energy
  Measure region(const Particles<2>& P) const {
    const QuasiStatic& qs = *l_.cs.quasi_static;
    const MechFields& F = l_.F;
    Measure r;
    double v2 = 0.0;
    const auto& d = qs.slide_dir;
    const bool along = d[0] != 0.0 || d[1] != 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      if (F.mode[i] != MechMode::free || P.x[0][i] < qs.region_x0 || P.x[0][i] > qs.region_x1)
        continue;
      const double w2 = F.v[0][i] * F.v[0][i] + F.v[1][i] * F.v[1][i];
      v2 = std::max(v2, w2);
      const double vd = F.v[0][i] * d[0] + F.v[1][i] * d[1];
      r.ke += 0.5 * F.m[i] * (along ? vd * vd : w2);
    }
    r.v_max = std::sqrt(v2);
    return r;
  }
  void verdict(LoopState& ls, double dt, double ke_half, const Measure& end) {
    const QuasiStatic& qs = *l_.cs.quasi_static;
    const double ratio = ke_half > 0.0 ? end.ke / ke_half : NAN;
    // a NaN ratio (no energy at half) is no evidence of decay: counted as a loss
    const bool lost = !(qs.ke_decay > 0.0) || !(ratio <= qs.ke_decay);
    l_.st.qs_history.push_back({ls.t + dt, end.v_max, ratio, lost});
    if (lost) {
      ++ls.qs_unsettled;
      if (std::isnan(ls.qs_first_unsettled_t)) ls.qs_first_unsettled_t = ls.t + dt;
    } else {
      ++ls.qs_converging;
      if (std::isnan(ls.qs_first_converging_t)) ls.qs_first_converging_t = ls.t + dt;
    }
  }
};

// The time-scaled dynamic solid: sub-steps with the temperature interpolated across the macro
// step and pl held.
class Substeps final : public SolidStage {
 public:
  using SolidStage::SolidStage;
  void advance(LoopContext& c) override {
    const Particles<2>& P = c.m.P();
    MechFields& F = l_.F;
    const std::vector<double>& T0 = l_.T_old;
    const MechSubsteps k = mech_substeps(c.m, c.dt_m, c.dt);
    l_.st.S_min = std::min(l_.st.S_min, k.scaling);
    l_.st.S_max = std::max(l_.st.S_max, k.scaling);
    for (int j = 0; j < k.count; ++j) {
      if (l_.s.thermal) {
        const double f0 = double(j) / k.count, f1 = double(j + 1) / k.count;
        for (std::size_t i = 0; i < P.n_real; ++i) {
          F.T_n[i] = T0[i] + f0 * (P.T[i] - T0[i]);
          F.T_np1[i] = T0[i] + f1 * (P.T[i] - T0[i]);
        }
      }
      l_.mech.step(k.dt);
    }
    c.ls.mech_steps += k.count;
    end_step();
  }
};

// The heat/water set follows the solid; its neighbours and pair geometry are rebuilt once a
// particle has moved geometry_refresh_over_dx dx since the last rebuild.
class Geometry final : public Stage {
 public:
  explicit Geometry(SolidLink& l) : l_(l) {}
  void advance(LoopContext& c) override {
    const Particles<2>& P = c.m.P();
    LoopState& ls = c.ls;
    sync_positions(c.m, l_.mirrors);
    double moved2 = 0.0;
    for (std::size_t i = 0; i < P.n_real; ++i) {
      const double ex = P.wrap_dx(P.x[0][i] - ls.x_geom[0][i]), ey = P.x[1][i] - ls.x_geom[1][i];
      moved2 = std::max(moved2, ex * ex + ey * ey);
    }
    if (moved2 > std::pow(l_.cs.geometry_refresh_over_dx * l_.s.dx, 2)) {
      rebuild_geometry(c.m);
      ls.x_geom = P.x;
      ls.V_geom = P.V;
      ++ls.rebuilds;
    }
  }

 private:
  SolidLink& l_;
};

// The state check, the time scaling from the kinetic energy of the mechanics, and failure and
// arrest from the probe's displacement rate on the physical clock.
class Monitors final : public Stage {
 public:
  explicit Monitors(SolidLink& l) : l_(l) {}
  void advance(LoopContext& c) override {
    check_state(c.m, c.ls.t, l_.cs.runaway_velocity);
    if (!l_.cs.quasi_static && l_.cs.adaptive.v_rms > 0.0) time_scaling(c.ls);
    if (l_.cs.failure) failure(c.ls, c.dt);
  }

 private:
  void time_scaling(LoopState& ls) {
    const MechFields& F = l_.F;
    const AdaptiveScaling& a = l_.cs.adaptive;
    double e2 = 0.0, mass = 0.0;
    for (std::size_t i = 0; i < l_.m.P().n_real; ++i) {
      e2 += F.m[i] * (F.v[0][i] * F.v[0][i] + F.v[1][i] * F.v[1][i]);
      mass += F.m[i];
    }
    const double v_rms = std::sqrt(e2 / mass);
    const double S_old = ls.S;
    if (v_rms > a.v_rms) {
      ls.S = std::max(l_.cs.scale_min, 0.5 * ls.S);
      ls.quiet = 0;
    } else if (v_rms < 0.25 * a.v_rms && ++ls.quiet >= a.quiet_steps) {
      ls.S = std::min(l_.cs.scale_max, a.grow * ls.S);
      ls.quiet = 0;
    }
    if (ls.S != S_old) l_.st.S_history.emplace_back(ls.t, ls.S);
  }
  void failure(LoopState& ls, double dt) {
    const MechFields& F = l_.F;
    const FailureMonitor& fm = *l_.cs.failure;
    const std::size_t p = l_.fprobe;
    const double rate = std::hypot(F.u[0][p] - ls.u_prev[0], F.u[1][p] - ls.u_prev[1]) / dt;
    ls.u_prev[0] = F.u[0][p], ls.u_prev[1] = F.u[1][p];
    ls.rate_max = std::max(ls.rate_max, rate);
    if (std::isnan(ls.failure_t) && rate > fm.rate) ls.failure_t = ls.t;
    if (!std::isnan(ls.failure_t) && std::isnan(ls.arrest_t) && rate < fm.arrest_rate)
      ls.arrest_t = ls.t;
  }
  SolidLink& l_;
};

// A checkpoint at its interval (coupling.checkpoint_interval_s).
class Checkpoint final : public Stage {
 public:
  void advance(LoopContext& c) override {
    LoopState& ls = c.ls;
    if (c.o.out_dir.empty() || ls.t < ls.next_checkpoint * (1.0 - 1e-12)) return;
    const std::filesystem::path dir = std::filesystem::path(c.o.out_dir) / "checkpoints";
    std::filesystem::create_directories(dir);
    const double interval = c.m.scene.coupling->checkpoint_interval;
    while (ls.next_checkpoint <= ls.t * (1.0 + 1e-12)) ls.next_checkpoint += interval;
    save_checkpoint(c.m, ls, (dir / checkpoint_name(ls.t)).string());
  }
};

}  // namespace

StagePtr undrained_begin_stage(SolidLink& l) {
  return std::make_unique<UndrainedBegin>(l);
}
StagePtr relaxation_stage(SolidLink& l) {
  return std::make_unique<Relaxation>(l);
}
StagePtr substeps_stage(SolidLink& l) {
  return std::make_unique<Substeps>(l);
}
StagePtr geometry_stage(SolidLink& l) {
  return std::make_unique<Geometry>(l);
}
StagePtr monitors_stage(SolidLink& l) {
  return std::make_unique<Monitors>(l);
}
StagePtr checkpoint_stage() {
  return std::make_unique<Checkpoint>();
}

}  // namespace casmf::sph
