// The solid's particle set beyond the body particles (driven rings, walls, load layers) and
// the initial fields of every solid particle (docs/sph-model.md sections 7 and 8.3); called by
// the Mechanics constructor.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "casmf/sph/mechanics.hpp"
#include "mechanics/materials/solid_material.hpp"
#include "mechanics/solid_setup.hpp"

namespace casmf::sph {

namespace {

// Appends boundary particles to the solid's set, each once (a corner shared by two walls).
struct SolidAdder {
  Particles<2>& P;
  MechFields& F;
  std::vector<int>& body;
  const std::size_t n_body;
  const double dx, vol;
  bool exists(double x, double y) const {
    for (std::size_t j = n_body; j < P.size(); ++j)
      if (std::abs(P.x[0][j] - x) < 1e-9 * dx && std::abs(P.x[1][j] - y) < 1e-9 * dx) return true;
    return false;
  }
  void add(double x, double y, int mat, MechMode mode, std::array<double, 2> n, int b) {
    if (exists(x, y)) return;
    P.add({x, y}, vol, Kind::dummy, -1, mat);
    F.mode.push_back(mode);
    F.partner.push_back(-1);
    F.normal.push_back(n);
    body.push_back(b);
  }
};

// driven rings (or whole bodies)
void add_driven(SolidAdder& A, const Scene& s, const MechanicalSpec& spec) {
  const double dx = A.dx;
  for (const DrivenSpec& d : spec.driven) {
    const auto& bx = s.bodies[d.body].box;
    const int mat = s.bodies[d.body].material;
    if (d.whole_body) {
      for (std::size_t i = 0; i < A.n_body; ++i)
        if (A.body[i] == d.body) A.F.mode[i] = MechMode::driven;
      continue;
    }
    const long nx = std::lround((bx[2] - bx[0]) / dx), ny = std::lround((bx[3] - bx[1]) / dx);
    for (long iy = -d.layers; iy < ny + d.layers; ++iy)
      for (long ix = -d.layers; ix < nx + d.layers; ++ix) {
        if (ix >= 0 && ix < nx && iy >= 0 && iy < ny) continue;
        A.add(bx[0] + (ix + 0.5) * dx, bx[1] + (iy + 0.5) * dx, mat, MechMode::driven, {0, 0},
              d.body);
      }
  }
}

// A polygon body's wall runs along the part of its bounding-box side that the polygon touches
// (its particles within dx of the side): the first cell's start a0 and the cell count n.
void polygon_wall_span(const SolidAdder& A, const Scene& s, const WallSpec& w, bool along_x,
                       double& a0, long& n) {
  const auto& bx = s.bodies[w.body].box;
  const double dx = A.dx;
  const int ax = along_x ? 1 : 0;  // the axis normal to the side
  const double plane = w.side == Side::x_min   ? bx[0]
                       : w.side == Side::x_max ? bx[2]
                       : w.side == Side::y_min ? bx[1]
                                               : bx[3];
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < A.n_body; ++i)
    if (A.body[i] == w.body && std::abs(A.P.x[ax][i] - plane) < dx) {
      lo = std::min(lo, A.P.x[1 - ax][i]);
      hi = std::max(hi, A.P.x[1 - ax][i]);
    }
  if (!(hi >= lo))
    throw std::runtime_error(s.file + ": mechanical.walls: body \"" + s.bodies[w.body].name +
                             "\" has no particle within dx of its side");
  a0 = lo - 0.5 * dx;
  n = std::lround((hi - lo) / dx) + 1;
}

// walls: along the side and past its corners
void add_walls(SolidAdder& A, const Scene& s, const MechanicalSpec& spec) {
  const double dx = A.dx;
  for (const WallSpec& w : spec.walls) {
    const auto& bx = s.bodies[w.body].box;
    const int mat = s.bodies[w.body].material;
    const MechMode mode =
        w.type == WallSpec::Type::no_slip ? MechMode::no_slip : MechMode::free_slip;
    const bool along_x = w.side == Side::y_min || w.side == Side::y_max;
    double a0 = along_x ? bx[0] : bx[1];
    long n = std::lround((along_x ? bx[2] - bx[0] : bx[3] - bx[1]) / dx);
    if (s.bodies[w.body].polygon) polygon_wall_span(A, s, w, along_x, a0, n);
    for (int k = 0; k < w.layers; ++k)
      for (long t = -w.layers; t < n + w.layers; ++t) {
        const double a = a0 + (t + 0.5) * dx;
        double x = 0, y = 0;
        std::array<double, 2> nrm{};
        switch (w.side) {
          case Side::y_min:
            x = a, y = bx[1] - (k + 0.5) * dx, nrm = {0, -1};
            break;
          case Side::y_max:
            x = a, y = bx[3] + (k + 0.5) * dx, nrm = {0, 1};
            break;
          case Side::x_min:
            x = bx[0] - (k + 0.5) * dx, y = a, nrm = {-1, 0};
            break;
          case Side::x_max:
            x = bx[2] + (k + 0.5) * dx, y = a, nrm = {1, 0};
            break;
        }
        A.add(x, y, mat, mode, nrm, w.body);
      }
  }
}

// load layers above the top, within the body's width
void add_load_layers(SolidAdder& A, const Scene& s, const MechanicalSpec& spec) {
  if (spec.surcharge == 0.0) return;
  const double dx = A.dx;
  const auto& bx = s.bodies[spec.surcharge_body].box;
  const long n = std::lround((bx[2] - bx[0]) / dx);
  for (int k = 0; k < 3; ++k)
    for (long t = 0; t < n; ++t)
      A.add(bx[0] + (t + 0.5) * dx, bx[3] + (k + 0.5) * dx, s.bodies[spec.surcharge_body].material,
            MechMode::load, {0, 1}, spec.surcharge_body);
}

// The loaded flags and the wall and load partners (the nearest body particle).
void loaded_and_partners(const SolidAdder& A, const Scene& s, const MechanicalSpec& spec) {
  const Particles<2>& P = A.P;
  MechFields& F = A.F;
  const std::size_t N = P.size(), n_body = A.n_body;
  // the load prescription also holds for wall particles above the loaded top (the corners):
  // copying the corner particle's vertical stress there feeds it back onto the particle and
  // grows an instability at the corners (measured)
  F.loaded.assign(N, 0);
  if (spec.surcharge != 0.0) {
    const auto& bx = s.bodies[spec.surcharge_body].box;
    for (std::size_t i = n_body; i < N; ++i)
      if (F.mode[i] == MechMode::load || P.x[1][i] > bx[3]) F.loaded[i] = 1;
  }
  for (std::size_t i = n_body; i < N; ++i) {
    if (F.mode[i] != MechMode::no_slip && F.mode[i] != MechMode::free_slip &&
        F.mode[i] != MechMode::load)
      continue;
    double best = INFINITY;
    for (std::size_t j = 0; j < n_body; ++j) {
      const double d = std::hypot(P.x[0][j] - P.x[0][i], P.x[1][j] - P.x[1][i]);
      if (d < best - 1e-12 * A.dx) best = d, F.partner[i] = std::int32_t(j);
    }
  }
}

}  // namespace

void add_solid_particles(Particles<2>& P, MechFields& F, std::vector<int>& body, const Scene& s,
                         const MechanicalSpec& spec) {
  const std::size_t n_body = P.size();
  F.mode.assign(n_body, MechMode::free);
  F.partner.assign(n_body, -1);
  F.normal.assign(n_body, {0.0, 0.0});
  SolidAdder A{P, F, body, n_body, s.dx, s.dx * s.dx};
  add_driven(A, s, spec);
  add_walls(A, s, spec);
  add_load_layers(A, s, spec);
  loaded_and_partners(A, s, spec);
}

void initial_solid_fields(const Particles<2>& P, MechFields& F, const std::vector<int>& body,
                          const Scene& s, const MechanicalSpec& spec,
                          const std::vector<std::unique_ptr<SolidMaterial>>& laws) {
  const std::size_t N = P.size();
  // fields
  for (int c = 0; c < 2; ++c) {
    F.v[c].assign(N, 0.0);
    F.a[c].assign(N, 0.0);
    F.u[c].assign(N, 0.0);
  }
  F.m.resize(N);
  F.rho.resize(N);
  F.state.resize(N);
  F.si.assign(N, 0.0);
  F.div_v.assign(N, 0.0);
  F.pl.assign(N, 0.0);
  F.ev_acc.assign(N, 0.0);
  F.Sr.assign(N, 1.0);
  F.status.assign(N, 0);
  for (std::size_t i = 0; i < N; ++i) {
    const MechMaterialSpec& mm = spec.materials[P.material[i]];
    const SolidMaterial& law = *laws[P.material[i]];
    const MechInitialSpec& I = spec.initial[body[i]];
    F.rho[i] = mm.rho;
    F.m[i] = mm.rho * P.V[i];
    F.v[0][i] = I.v[0];
    F.v[1][i] = I.v[1];
    // thermal scenes: the suction follows the temperature (the library's relation)
    const bool si_of_T = s.thermal && P.thermal() && i < P.n_real && law.suction_follows_T();
    F.si[i] = si_of_T ? law.suction(P.T[i]) : I.si;
    Vec6 sig = Vec6::Zero();
    sig.head<3>().setConstant(-I.p_star);
    if (!law.initial_state(F.state[i], sig, I, F.si[i]))
      throw std::runtime_error(s.file +
                               ": mechanical.initial: give p0_Pa, s0_Pa and e0 (the "
                               "material file has no initial_state for them)");
    F.Sr[i] = law.saturation(F.si[i]);
  }
  for (const DrivenSpec& d : spec.driven) {
    for (std::size_t i = 0; i < N; ++i) {
      if (body[i] != d.body) continue;
      if (F.mode[i] != MechMode::driven && !(d.initialise_body && F.mode[i] == MechMode::free))
        continue;
      const double rx = P.x[0][i] - d.origin[0], ry = P.x[1][i] - d.origin[1];
      F.v[0][i] = d.v0[0] + d.G[0] * rx + d.G[1] * ry;
      F.v[1][i] = d.v0[1] + d.G[2] * rx + d.G[3] * ry;
    }
  }
}

}  // namespace casmf::sph
