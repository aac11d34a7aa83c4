// The pieces every time loop shares (internal to casmf_sph): landing on the next event, the
// explicit Euler heat step of the apparent-capacity form, the heat-to-water hand-off and one
// pore-water step by the scene's integrator (docs/sph-model.md, sections 10 and 11.4).
#pragma once
#include <cstdint>
#include <vector>

#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

// Shortens dt to land on the event time `next` when t + dt reaches it (or comes within a
// relative 1e-12 of it); true when it lands (the clock is then set to `next` exactly).
inline bool land_on_event(double t, double next, double& dt) {
  if (!(t + dt >= next - 1e-12 * next)) return false;
  dt = next - t;
  return true;
}

// T += dt r / C_app on the free particles, then the properties at the new temperatures.
void explicit_heat_euler(Model& m, const std::vector<double>& r, double dt);

// The saturation and frozen flags before a heat step, for the hand-off after it.
struct PhaseBefore {
  std::vector<double> Sr;
  std::vector<std::uint8_t> frozen;
  void take(const Model& m);
};
// The heat-to-water hand-off after a heat step of dt: the water's state at the new
// temperatures and the phase-change source from the saturation change.
void heat_to_water(Model& m, const PhaseBefore& before, double dt);

// One pore-water step of dt by the scene's integrator (explicit, TPI or implicit).
void water_step(Model& m, double dt);

}  // namespace casmf::sph
