// The coupled loop's state that is not in the fields, its checkpoints, the map that moves the
// heat/water particle set with the solid, and the loop's monitors (internal to casmf_sph).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

// The loop state that is not in the fields (a checkpoint holds it).
struct LoopState {
  double t = 0.0, S = 1.0, next_checkpoint = INFINITY;
  long steps = 0, mech_steps = 0, rebuilds = 0, quiet = 0;
  std::array<std::vector<double>, 2> x_geom;  // heat/water positions at the last rebuild
  std::vector<double> V_geom;                 // and volumes (the pair geometry holds V_j)
  // failure monitor
  double u_prev[2] = {0.0, 0.0};
  double failure_t = NAN, arrest_t = NAN, rate_max = 0.0;
  // quasi-static mechanics: macro steps that did not settle, the first one's end, the most
  // relaxation steps of a macro step
  long qs_unsettled = 0, qs_steps_max = 0;
  double qs_first_unsettled_t = NAN;
  long qs_converging = 0;  // reached max_steps, kinetic energy decaying (ke_decay)
  double qs_first_converging_t = NAN;
};

// A mirror's position is its source reflected across one or two axis-aligned planes, found
// from the positions at build time.
struct MirrorMap {
  std::vector<std::array<std::int8_t, 2>> flip;  // per particle beyond n_real: reflected axes
  std::vector<std::array<double, 2>> plane;
};
MirrorMap mirror_map(const Particles<2>& P, double dx);
// Real positions and volumes from the solid; mirrors follow their sources.
void sync_positions(Model& m, const MirrorMap& mm);
// The heat/water neighbour list and pair geometry at the current positions.
void rebuild_geometry(Model& m);
// The pore water's largest stiffness on the solid (Kl / n of the least porous material).
double pore_modulus_bound(const Scene& sc);
// NaN or runaway particles stop the run with the first offender's state.
void check_state(const Model& m, double t, double v_max);
// The real particle nearest to the named probe.
std::size_t probe_particle(const Model& m, const std::string& name);
void save_checkpoint(const Model& m, const LoopState& ls, const std::string& path);
// The loop state and the fields of a checkpoint; the heat/water geometry as it was last built.
LoopState load_checkpoint(Model& m, const std::string& path);

}  // namespace casmf::sph
