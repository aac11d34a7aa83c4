// The heat stages of the time loop (docs/sph-model.md section 10): explicit Euler or SSP-RK3 on
// the temperature (apparent heat capacity, dT/dt = rate / C_app) or the enthalpy e (de/dt =
// rate, T = T(e); with symmetric pairs this conserves energy exactly) for thermal-only scenes,
// explicit Euler in the apparent-capacity form for the coupled ones, backward Euler
// (implicit_heat.hpp), and the hand-off to the pore water after any of them. SSP-RK3's
// stability region also covers the imaginary axis (central advection), forward Euler's not.
#include <algorithm>
#include <cmath>

#include "time/stage.hpp"
#include "time/steps.hpp"

namespace casmf::sph {

ImplicitHeatOptions implicit_heat_options(const Scene& s) {
  ImplicitHeatOptions o;
  o.newton_tol_K = s.newton_tol_K;
  o.linear_solver = s.heat_linear_solver;
  return o;
}

namespace {

// Thermal-only scenes: the state u (T or e) is carried across steps; the planner has evaluated
// the rate at the step's start (c.r).
class ExplicitHeat final : public Stage {
 public:
  explicit ExplicitHeat(Model& m)
      : m_(m),
        P_(m.P()),
        H_(*m.heat),
        n_(P_.n_real),
        enthalpy_(m.scene.enthalpy_form),
        rk3_(m.scene.scheme == HeatScheme::ssprk3),
        u_(n_),
        du_(n_) {}
  void start(LoopContext&) override {
    const auto& mats = m_.scene.materials;
    for (std::size_t i = 0; i < n_; ++i)
      u_[i] = enthalpy_ ? mats[P_.material[i]].enthalpy(P_.T[i]) : P_.T[i];
  }
  void advance(LoopContext& c) override {
    const double dt = c.dt;
    // the temperature form restarts from T (another stage may have moved it)
    if (!enthalpy_) std::copy(P_.T.begin(), P_.T.begin() + std::ptrdiff_t(n_), u_.begin());
    derivative(c.r);
    if (!rk3_) {
      axpy(u_, 0.0, u_, 1.0, dt);
      apply();
      return;
    }
    u0_ = u_;
    axpy(u_, 0.0, u0_, 1.0, dt);  // u1 = u0 + dt f(u0)
    apply();
    rate(c);
    axpy(u_, 0.75, u0_, 0.25, dt);  // u2 = 3/4 u0 + 1/4 (u1 + dt f(u1))
    apply();
    rate(c);
    axpy(u_, 1.0 / 3.0, u0_, 2.0 / 3.0, dt);  // u3 = 1/3 u0 + 2/3 (u2 + dt f(u2))
    apply();
  }

 private:
  // du/dt from the rate r at the current temperatures
  void derivative(const std::vector<double>& r) {
    const std::int64_t n = std::int64_t(n_);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::int64_t i = 0; i < n; ++i)
      du_[i] = P_.fixed_T[i] ? 0.0 : (enthalpy_ ? r[i] : r[i] / H_.C_app[i]);
  }
  void rate(LoopContext& c) {
    H_.rate(r_);
    derivative(r_);
    ++c.res.rhs_evals;
  }
  // the temperatures from the state, then the properties at them
  void apply() {
    const auto& mats = m_.scene.materials;
    const std::int64_t n = std::int64_t(n_);
#pragma omp parallel for schedule(static) if (n > parallel_threshold)
    for (std::int64_t i = 0; i < n; ++i) {
      if (P_.fixed_T[i]) continue;
      P_.T[i] = enthalpy_ ? mats[P_.material[i]].temperature_from_enthalpy(u_[i], P_.T[i]) : u_[i];
    }
    H_.properties();
  }
  // y = a x + b (y + dt du)
  void axpy(std::vector<double>& y, double a, const std::vector<double>& x, double b, double dt) {
    for (std::size_t i = 0; i < n_; ++i) y[i] = a * x[i] + b * (y[i] + dt * du_[i]);
  }
  Model& m_;
  Particles<2>& P_;
  HeatKernel<2>& H_;
  const std::size_t n_;
  const bool enthalpy_, rk3_;
  std::vector<double> u_, u0_, du_, r_;
};

// Explicit Euler in the apparent-capacity form (rigid and coupled THM scenes).
class EulerHeat final : public Stage {
 public:
  void advance(LoopContext& c) override { explicit_heat_euler(c.m, c.r, c.dt); }
};

class BackwardEulerHeat final : public Stage {
 public:
  explicit BackwardEulerHeat(const Model& m) : o_(implicit_heat_options(m.scene)) {}
  void advance(LoopContext& c) override {
    Model& m = c.m;
    implicit_heat_advance(m.P(), m.nbr, m.geom, *m.heat, c.dt, o_, m.heat_implicit, w_);
  }

 private:
  const ImplicitHeatOptions o_;
  ImplicitHeatWorkspace w_;  // the system's pattern and preconditioner, step to step
};

// The heat stage, then the water's state at the new temperatures and the phase-change source
// from the saturation change over the step.
class HeatToWater final : public Stage {
 public:
  explicit HeatToWater(StagePtr heat) : heat_(std::move(heat)) {}
  void start(LoopContext& c) override { heat_->start(c); }
  void advance(LoopContext& c) override {
    before_.take(c.m);
    heat_->advance(c);
    heat_to_water(c.m, before_, c.dt);
  }
  void finish(LoopContext& c) override { heat_->finish(c); }

 private:
  StagePtr heat_;
  PhaseBefore before_;
};

}  // namespace

StagePtr explicit_heat_stage(Model& m) {
  return std::make_unique<ExplicitHeat>(m);
}
StagePtr euler_heat_stage() {
  return std::make_unique<EulerHeat>();
}
StagePtr backward_euler_heat_stage(Model& m) {
  return std::make_unique<BackwardEulerHeat>(m);
}
StagePtr with_heat_to_water(StagePtr heat) {
  return std::make_unique<HeatToWater>(std::move(heat));
}

}  // namespace casmf::sph
