// A scene made ready to run (particles, neighbours, pair geometry, the heat kernel), its time
// step limits, and the run through the scene's time loop (docs/sph-map.md: how a macro step
// flows through the stages). Plain data only: summary.json is built by the output room.
#pragma once
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "casmf/sph/boundary.hpp"
#include "casmf/sph/heat.hpp"
#include "casmf/sph/hydraulic.hpp"
#include "casmf/sph/implicit_heat.hpp"
#include "casmf/sph/neighbours.hpp"
#include "casmf/sph/operators.hpp"
#include "casmf/sph/scene.hpp"

namespace casmf::sph {

class Mechanics;

struct Model {
  Model() = default;
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;
  Scene scene;
  double h = 0.0;
  CubicSpline<2> kernel{1.0};
  BuiltParticles built;
  NeighbourList nbr;
  PairGeometry<2> geom;
  std::unique_ptr<HeatKernel<2>> heat;
  std::unique_ptr<HydraulicKernel> hydro;  // with the hydraulic physics
  // Coupled scenes: the mechanics on its own particle set (the real particles, in the same order,
  // plus walls and load particles), synchronised with this one by the coupled time loop.
  std::unique_ptr<Model> solid;
  std::unique_ptr<Mechanics> mech;
  std::size_t n_free_surface = 0;
  ImplicitHeatCounters heat_implicit;  // with time.integrator "implicit"
  Particles<2>& P() { return built.P; }
  const Particles<2>& P() const { return built.P; }
};

std::unique_ptr<Model> build_model(const Scene& s);
// The hydraulic kernel of a scene with the hydraulic physics (called by build_model).
void build_hydraulic(Model& m);
// The solid model and the mechanics of a coupled scene (called by build_model).
void build_coupled(Model& m);

struct StepLimits {
  double heat = INFINITY, advection = INFINITY, max_dT_K = INFINITY;
  double dt = INFINITY;          // C_CFL min(heat, advection)
  std::string binding = "heat";  // which limit binds
};
// The explicit heat limits at the current state (properties() must have been called); the
// step planner (step_plan.hpp) joins them with the others.
StepLimits step_limits(const Model& m);

struct RunResult;

// An observer of a run: the comparisons with reference solutions (casmf_sph_verification)
// attach here, so that the solver holds none of them. start: at t = 0 of a run that is not a
// restart; output and probes: at every output and probe time; finish: after the timed loop, to
// fill its part of the result and write its files into out_dir (empty: no files).
class RunMonitor {
 public:
  virtual ~RunMonitor() = default;
  virtual void start(const Model&) {}
  virtual void output(const Model&, double /*t*/) {}
  virtual void probes(const Model&, double /*t*/) {}
  virtual void finish(const Model&, RunResult&, const std::string& /*out_dir*/) {}
};

struct RunOptions {
  std::string out_dir;                // empty: no files
  bool progress = true;               // progress line on stderr for long runs
  std::vector<std::string> argv;      // for provenance
  std::string restart;                // coupled scenes: continue from this checkpoint
  std::vector<RunMonitor*> monitors;  // not owned
};

// What the coupled loop counts and times (summary.json's "coupled").
struct CoupledStats {
  long loading_steps = 0, mech_steps = 0, rebuilds = 0;
  double S_min = INFINITY, S_max = 0.0;
  std::vector<std::pair<double, double>> S_history;  // (t, S) at every change
  double t_heat = 0.0, t_water = 0.0, t_mech = 0.0, t_geom = 0.0, t_ckpt = 0.0;
  long qs_unsettled = 0, qs_steps_max = 0;  // quasi-static relaxation
  double qs_first_unsettled_t = NAN;
  long qs_converging = 0;  // reached max_steps with the kinetic energy decaying (ke_decay)
  double qs_first_converging_t = NAN;
  // every macro step that reached max_steps: its end, the speed and the energy ratio E_end /
  // E_half of its region, and whether it was a loss of equilibrium (not kept in checkpoints)
  struct Relaxation {
    double t, v_max, ke_ratio;
    bool lost;
  };
  std::vector<Relaxation> qs_history;
  double failure_t = NAN, arrest_t = NAN, rate_max = 0.0;  // the failure monitor
  std::string restarted_from;
};

struct ProfileError {
  std::string profile;
  double time = 0, e_inf = 0, e_2 = 0;
  double overshoot = 0, undershoot = 0;  // beyond the reference's range, over scale
  double front = NAN, front_ref = NAN;   // neumann
};

struct RunResult {
  long steps = 0;
  double wall_s = 0.0, sim_time = 0.0;
  long rhs_evals = 0;
  std::vector<ProfileError> errors;
  double max_e_inf = 0.0, max_e_2 = 0.0;
  double energy_initial = 0.0, energy_final = 0.0, energy_boundary = 0.0;  // J per m depth
  CoupledStats coupled;  // coupled scenes: step counts, time scaling, time split, monitors
  // Sections a monitor adds to summary.json: a JSON pointer ("/hydraulic/reference_errors") and
  // the section as JSON text.
  std::vector<std::pair<std::string, std::string>> summary_sections;
  std::string summary;  // summary.json as text
};

// Runs the scene to its end time, writing outputs when out_dir is set.
RunResult run(Model& m, const RunOptions& o);

// Total thermal energy sum_i V_i e(T_i) of the real particles (J per unit depth).
double total_enthalpy(const Model& m);

// Interpolated field at a point: the particle value when a particle sits on it, otherwise the
// Shepard-normalised kernel sum over all particles.
double interpolate(const Model& m, const std::vector<double>& f, double x, double y);

}  // namespace casmf::sph
