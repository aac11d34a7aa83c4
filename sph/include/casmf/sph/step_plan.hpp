// The step planner: every limit on the next time step of a scene at its current state, and
// the one that binds. The time loop takes its step from it and `casmf sph --check` prints it,
// so the two cannot disagree (docs/sph-map.md, "the step").
#pragma once
#include <cmath>
#include <string>
#include <vector>

namespace casmf::sph {

struct Model;

// One limit on the next step (s) and its name as --check prints it.
struct StepLimit {
  std::string name;
  double dt = INFINITY;
};

struct StepPlan {
  std::vector<StepLimit> limits;  // those that apply to the scene, in a fixed order
  double dt = INFINITY;           // the smallest (before landing on the next event)
  std::string binding;            // its name; empty when no limit applies (CVODE)
  double dt_m = INFINITY;         // coupled scenes: the mechanical step (CFL or coupling.dt_m)
};

// True when the plan needs the heat rate at the current state (the cap on the explicit-rate
// estimate of the temperature change).
bool plan_needs_rate(const Model& m);

// The limits at the current state (HeatKernel::properties() evaluated). r: the heat rate at the
// current state when plan_needs_rate, otherwise unused; S: the coupled loop's time scaling.
StepPlan plan_step(const Model& m, const std::vector<double>& r, double S);

// The mechanical sub-steps of a coupled macro step of length dt: N_m steps of dt_m (time
// scaling S = dt / (N_m dt_m) >= 1), or, when dt is shorter than N_m dt_m, the fewest steps
// of at most dt_m that fill it (real time). Quasi-static scenes: none (the relaxation stage).
struct MechSubsteps {
  int count = 0;
  double dt = 0.0;
  double scaling = 1.0;  // S of this macro step
};
MechSubsteps mech_substeps(const Model& m, double dt_m, double dt);

}  // namespace casmf::sph
