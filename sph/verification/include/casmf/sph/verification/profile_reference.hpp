// The reference temperature of a thermal verification scene at a point of one of its profiles
// (scene.reference: conduction_series | fv_1d | advection_vga | neumann), and the monitors that
// compare a run with the references its scene asks for.
#pragma once
#include <memory>
#include <vector>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/reference.hpp"

namespace casmf::sph {

// The reference value at (x, t) for the scene's reference (degC); nan when there is none.
class Reference {
 public:
  explicit Reference(const Scene& s, double y);
  double operator()(double x, double t);
  double front(double t) const;  // neumann only
  double front_temperature_C() const;
  // advection_vga with thermal.advection "darcy": the computed flux qx (m/s) the solution uses
  void set_darcy_flux(double qx) { darcy_qx_ = qx; }

 private:
  const Scene& s_;
  double darcy_qx_ = NAN;
  std::vector<Piece> init_;
  Neumann neumann_{};
  double cached_t_ = -1.0;
  std::vector<double> fv_;
};

// The comparisons a scene asks for: its profiles against scene.reference (RunResult::errors,
// summary "reference", reference.csv), a rigid thermal-hydraulic column against its 1D
// finite-volume solution (summary "hydraulic.reference_errors"), and a coupled column against
// its closed form (summary "consolidation_reference", consolidation_reference.csv).
class ReferenceMonitors {
 public:
  explicit ReferenceMonitors(const Model& m);
  ~ReferenceMonitors();
  // Adds the monitors to the run's options.
  void attach(RunOptions& o) const;

 private:
  std::vector<std::unique_ptr<RunMonitor>> list_;
};

// sph::run with the scene's reference monitors attached.
RunResult run_with_references(Model& m, RunOptions o);

}  // namespace casmf::sph
