#include "casmf/sph/verification/darcy_reference.hpp"

#include <cmath>
#include <stdexcept>

#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {
// the drained pressure on the face `side` of body 0
double drained_pl(const Scene& s, Side side) {
  for (const HydraulicBoundary& hb : s.hydraulic->boundaries) {
    if (hb.type != HydraulicBoundary::Type::drained) continue;
    for (const BoundarySpec& b : s.boundaries)
      if (b.name == hb.boundary && b.body == 0 && b.side == side) return hb.pl;
  }
  throw std::invalid_argument("darcy column: body 0 needs drained faces at x_min and x_max");
}
}  // namespace

DarcyColumnError darcy_column_error(const Model& m) {
  const Scene& s = m.scene;
  if (!s.hydraulic || !m.hydro) throw std::invalid_argument("darcy column: no hydraulic physics");
  const HydraulicSpec& hs = *s.hydraulic;
  if (hs.elevation_head)
    throw std::invalid_argument("darcy column: needs hydraulic.elevation_head false");
  if (s.materials.size() != 1 || hs.materials[0].type != PermeabilityType::constant)
    throw std::invalid_argument("darcy column: needs one constant-permeability material");
  const auto& box = s.bodies.at(0).box;
  const double L = box[2] - box[0];
  DarcyColumnError e;
  e.q_expected = hs.materials[0].k_unfrozen *
                 (drained_pl(s, Side::x_min) - drained_pl(s, Side::x_max)) / (hs.gamma_w() * L);
  const auto& q = m.hydro->q_darcy;
  const std::size_t n = q.size() / 2;
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += q[2 * i];
    const double d = std::hypot(q[2 * i] - e.q_expected, q[2 * i + 1]) / std::abs(e.q_expected);
    e.max_rel = std::isnan(d) ? INFINITY : std::max(e.max_rel, d);
  }
  e.q_mean = sum / double(n);
  return e;
}

}  // namespace casmf::sph
