// The hydraulic kernel of a scene: its boundary maps (impermeable and drained faces, ponding).
#include <algorithm>
#include <cmath>

#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {
bool beyond(const BodySpec& b, Side side, double x, double y) {
  switch (side) {
    case Side::x_min:
      return x < b.box[0];
    case Side::x_max:
      return x > b.box[2];
    case Side::y_min:
      return y < b.box[1];
    case Side::y_max:
      return y > b.box[3];
  }
  return false;
}
double distance_to_face(const BodySpec& b, Side side, double x, double y) {
  switch (side) {
    case Side::x_min:
      return x - b.box[0];
    case Side::x_max:
      return b.box[2] - x;
    case Side::y_min:
      return y - b.box[1];
    case Side::y_max:
      return b.box[3] - y;
  }
  return INFINITY;
}
const BoundarySpec& boundary(const Scene& s, const std::string& name) {
  for (const BoundarySpec& b : s.boundaries)
    if (b.name == name) return b;
  return s.boundaries.front();  // names were validated by the scene reader
}
}  // namespace

void build_hydraulic(Model& m) {
  const Scene& s = m.scene;
  const HydraulicSpec& hs = *s.hydraulic;
  Particles<2>& P = m.P();
  const std::size_t N = P.size();
  std::vector<std::uint8_t> mode(N, 0), ponding(P.n_real, 0);
  std::vector<double> drained(N, 0.0);
  for (std::size_t i = P.n_real; i < N; ++i) {
    mode[i] = 1;  // impermeable: head copy
    for (const HydraulicBoundary& hb : hs.boundaries) {
      if (hb.type != HydraulicBoundary::Type::drained) continue;
      const BoundarySpec& bs = boundary(s, hb.boundary);
      if (beyond(s.bodies[bs.body], bs.side, P.x[0][i], P.x[1][i])) {
        mode[i] = 2;
        drained[i] = hb.pl;
      }
    }
  }
  if (hs.ponding && hs.ponding_surface) {
    // the free-surface particles of T-b (build_model detects them before this call)
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (m.geom.shepard[i] < s.free_surface_threshold) ponding[i] = 1;
  } else if (hs.ponding) {
    const BoundarySpec& bs = boundary(s, hs.ponding_boundary);
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (distance_to_face(s.bodies[bs.body], bs.side, P.x[0][i], P.x[1][i]) < s.dx) ponding[i] = 1;
  }
  m.hydro = std::make_unique<HydraulicKernel>(P, m.nbr, m.geom, m.kernel, s.materials,
                                              *m.scene.hydraulic, mode, drained, ponding);
  m.hydro->update_state(P.T, m.heat->Sr);
  if (s.advection_flux == Scene::AdvectionFlux::darcy) {  // the water's flux carries the heat
    m.hydro->darcy_flux();
    m.heat->set_flux_field(m.hydro->q_darcy.data());
  }
}

}  // namespace casmf::sph
