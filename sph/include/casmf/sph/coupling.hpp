// The coupled thermo-hydro-mechanical time integration (docs/sph-model.md section 11): scene keys
// of the "coupling" object and the double-scale clock. A macro step advances temperature and
// pore pressure by dt_h; inside it the mechanics takes N_m leap-frog steps of dt_m (the solid
// CFL step unless given) with the thermal field interpolated across the macro step and pl held.
// S = dt_h / (N_m dt_m) is the time scaling of the quasi-static mechanics (S <= 1: real time,
// the sub-step count grows to ceil(dt_h / dt_m)); every time a user sees is the macro clock.
#pragma once
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

namespace casmf::sph {

struct ConsolidationReferenceSpec {
  std::string type;          // terzaghi | thermoelastic_consolidation
  std::string profile;       // the profile (outputs.profiles) compared with the closed form
  double scale_pl_Pa = 1.0;  // error scales (default: the surcharge)
  double scale_u_m = 1.0;    // default: the final settlement
  double scale_T_K = 1.0;    // default: the temperature step
};

// Automatic time scaling (docs/sph-model.md section 11.2): S is halved (down to time_scaling_min)
// after a macro step whose rms particle velocity of the mechanics exceeds v_rms, and grown by
// `grow` (up to time_scaling_max) after quiet_steps macro steps below v_rms / 4.
struct AdaptiveScaling {
  double v_rms = 0.0;  // m/s (mechanics clock); 0: off (S = time_scaling_max throughout)
  double grow = 1.5;
  int quiet_steps = 20;
};

// Failure and arrest times from the displacement rate |du|/dt_h (physical clock) of a probe.
struct FailureMonitor {
  std::string probe;         // a name from outputs.probes
  double rate = 0.0;         // m/s: failure when exceeded
  double arrest_rate = 0.0;  // m/s: arrest when the rate falls below it after failure
};

// Quasi-static mechanics by dynamic relaxation: inside each macro step the solid takes damped
// steps of dt_m (every particle damped: local alpha, viscous eta) until its fastest particle is
// slower than v_tol, at least min_steps and at most max_steps. No time scaling enters: the answer
// is the equilibrium path, and a macro step that does not settle marks a loss of equilibrium.
// With ke_decay, a macro step that reaches max_steps is a loss of equilibrium only if its
// kinetic energy has not decayed over the second half of the relaxation (E_end > ke_decay
// E_half); one that decays is "converging" (a slow relaxation near the limit, or a thaw collapse
// still settling). The speed and the energy are those of the particles inside region (x, m).
struct QuasiStatic {
  double eta = 0.0;     // viscous damping factor eta_d (-), as in the gravity stage
  double alpha = 0.8;   // Cundall's local damping (-)
  double v_tol = 1e-3;  // m/s on the relaxation clock
  long min_steps = 10, max_steps = 5000;
  // split "fixed_stress" (implicit water): the water step first, with the thawed skeleton's
  // compressibility mv in its storage and no volume-change source, then the relaxation drained
  // at the new pressures (docs/thaw-mechanism.md section 15); default the undrained split
  bool fixed_stress = false;
  double ke_decay = 0.0;  // 0: every macro step that reaches max_steps is unsettled
  double region_x0 = -INFINITY, region_x1 = INFINITY;  // m
  // with a slide direction (unit vector), the decay test uses the kinetic energy of the velocity
  // component along it: a slide moves along the slope, a thaw collapse mostly normal to it
  std::array<double, 2> slide_dir = {0.0, 0.0};
};

struct CouplingSpec {
  std::optional<QuasiStatic> quasi_static;  // absent: the time-scaled dynamic solid
  double dt_h_max = INFINITY;               // s, cap on the macro step
  int mech_steps = 1;                       // N_m, mechanical steps per macro step
  double dt_m = 0.0;                        // s; 0: the solid CFL step
  double scale_max = 1.0;  // largest time scaling S (1: the mechanics runs in real time)
  double geometry_refresh_over_dx = 0.1;  // heat/water neighbours rebuilt after this motion
  double scale_min = 1.0;                 // floor of the automatic reduction
  AdaptiveScaling adaptive;
  std::optional<FailureMonitor> failure;
  double checkpoint_interval = 0.0;  // s (physical); 0: no checkpoints
  double runaway_velocity = 1e3;     // m/s: a faster particle stops the run
  std::optional<ConsolidationReferenceSpec> reference;
};

}  // namespace casmf::sph
