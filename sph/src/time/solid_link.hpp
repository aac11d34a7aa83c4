// The link of a coupled scene between the mechanics and the heat/water particle set (internal
// to casmf_sph): the temperatures at the macro step's start, the undrained split's pressures,
// the solid's volume change as the water's source, the mirror map, the failure probe; the
// state before t = 0 and the summary's counts (coupling.hpp, docs/sph-model.md section 11).
#pragma once
#include <vector>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "time/stage.hpp"

namespace casmf::sph {

class SolidLink {
 public:
  SolidLink(Model& m, RunResult& res);
  // the mechanics holds a pointer to und for the run only, also when the run throws
  ~SolidLink();
  SolidLink(const SolidLink&) = delete;
  SolidLink& operator=(const SolidLink&) = delete;

  // The loop state (from the checkpoint or the gravity stage) and the fields every run needs.
  void start(LoopContext& c);
  // The loop's counts into summary.json's "coupled".
  void finish(const LoopContext& c);
  // pl of the water onto the solid.
  void pl_to_solid();

  Model& m;
  const Scene& s;
  const CouplingSpec& cs;
  Mechanics& mech;
  MechFields& F;
  HydraulicKernel* W;
  CoupledStats& st;
  const bool fixed_stress;  // quasi-static split "fixed_stress" (implicit water)
  const bool undrained;     // implicit water: the undrained split (not with fixed_stress)
  const MirrorMap mirrors;
  std::vector<double> und, T_old, div;
  std::size_t fprobe = 0;  // the failure monitor's particle

 private:
  void initial_state(LoopContext& c);
};

}  // namespace casmf::sph
