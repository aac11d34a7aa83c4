// A scene made ready to run (particles, neighbours, pair geometry, the heat kernel), its time
// step limits, and the two time integrators: explicit (eq. 65 plus the advective limit and a
// cap on the temperature change) and CVODE for rigid thermal scenes.
#pragma once
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "casmf/sph/boundary.hpp"
#include "casmf/sph/heat.hpp"
#include "casmf/sph/hydraulic.hpp"
#include "casmf/sph/implicit_heat.hpp"
#include "casmf/sph/neighbours.hpp"
#include "casmf/sph/operators.hpp"
#include "casmf/sph/reference.hpp"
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
// Limits at the current state (properties() must have been called).
StepLimits step_limits(const Model& m);
// dt shortened so that the explicit-rate estimate dt |r_i| / C_app,i of no free particle's change
// exceeds cap_K (r: the heat kernel's rate at the current state; an infinite cap leaves dt).
double cap_temperature_change(const Model& m, const std::vector<double>& r, double cap_K,
                              double dt);

struct RunOptions {
  std::string out_dir;            // empty: no files
  bool progress = true;           // progress line on stderr for long runs
  std::vector<std::string> argv;  // for provenance
  bool figures = false;           // profiles.png by sph/scripts/plot_profiles.py
  std::string restart;            // coupled scenes: continue from this checkpoint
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
  nlohmann::json coupled;  // coupled scenes: step counts, time scaling, time split
  nlohmann::json summary;
};

// Runs the scene to its end time, writing outputs when out_dir is set.
RunResult run(Model& m, const RunOptions& o);

// Total thermal energy sum_i V_i e(T_i) of the real particles (J per unit depth).
double total_enthalpy(const Model& m);

// Interpolated field at a point: the particle value when a particle sits on it, otherwise the
// Shepard-normalised kernel sum over all particles.
double interpolate(const Model& m, const std::vector<double>& f, double x, double y);

// The reference value at (x, t) for the scene's reference (degC); nan when there is none.
class Reference {
 public:
  explicit Reference(const Scene& s, double y);
  double operator()(double x, double t);
  double front(double t) const;  // neumann only
  double front_temperature_C() const;

 private:
  const Scene& s_;
  std::vector<Piece> init_;
  Neumann neumann_{};
  double cached_t_ = -1.0;
  std::vector<double> fv_;
};

}  // namespace casmf::sph
