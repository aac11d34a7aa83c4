// The model of a scene: particles, neighbours, pair geometry and the kernels of the active
// physics; its explicit heat step limits; interpolation and the energy total.
#include "casmf/sph/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

namespace {

// The Robin face of detected surface particle i. The outward normal is the direction away from
// the kernel-weighted centroid of its neighbours; the particle carries one lattice column of the
// surface (one row where the surface is steeper than 45 degrees), a face of dx / max(|n_x|, |n_y|)
// over its volume dx^2, at the mean distance of such a column's top particle from the face,
// max(|n_x|, |n_y|) dx / 2 (half a spacing on a flat surface).
HeatSource surface_robin(const Model& m, std::size_t i) {
  const Particles<2>& P = m.P();
  double c[2] = {0.0, 0.0};
  for (std::int64_t k = m.nbr.offset[i]; k < m.nbr.offset[i + 1]; ++k) {
    const std::int32_t j = m.nbr.index[k];
    const double dx = P.sep(0, j, i), dy = P.x[1][j] - P.x[1][i];
    const double w = P.V[j] * m.kernel.W(std::hypot(dx, dy));
    c[0] += w * dx;
    c[1] += w * dy;
  }
  const double cn = std::hypot(c[0], c[1]);
  const double n_max = cn > 0.0 ? std::max(std::abs(c[0]), std::abs(c[1])) / cn : 1.0;
  HeatSource hs;
  hs.i = std::int32_t(i);
  hs.area_over_volume = 1.0 / (m.scene.dx * n_max);
  hs.robin = true;
  hs.h_c = m.scene.free_surface_h_W_m2K;
  hs.T_env = kZeroCelsius + m.scene.free_surface_T_C;
  hs.depth = 0.5 * m.scene.dx * n_max;
  return hs;
}

}  // namespace

std::unique_ptr<Model> build_model(const Scene& s) {
  auto m = std::make_unique<Model>();
  m->scene = s;
  m->h = s.h_ratio * s.dx;
  m->kernel = CubicSpline<2>(m->h);
  m->built = build_particles(m->scene);
  Particles<2>& P = m->P();
  m->nbr = build_neighbours(P, P.n_real, m->kernel.support());
  GeometryOptions go;
  go.corrected = s.corrected;
  go.max_condition = s.max_condition;
  m->geom = build_geometry(P, m->nbr, m->kernel, go);
  if (s.free_surface) {
    // T-b: prescribed temperature on detected surface particles, or with h_W_m2K a Robin
    // exchange q = h (T_C - T) through the face each of them carries (docs/sph-scenes.md)
    for (std::size_t i = 0; i < P.n_real; ++i)
      if (m->geom.shepard[i] < s.free_surface_threshold) {
        ++m->n_free_surface;
        if (s.free_surface_h_W_m2K > 0.0) {
          m->built.sources.push_back(surface_robin(*m, i));
          continue;
        }
        P.fixed_T[i] = 1;
        P.T[i] = kZeroCelsius + s.free_surface_T_C;
      }
  }
  HeatOptions<2> ho;
  ho.first_order_correction = s.first_order_correction;
  ho.advection = s.advection;
  ho.q = s.q;
  ho.seepage_velocity = s.seepage_velocity;
  ho.stabilise = s.stabilise;
  ho.delta0 = s.delta0;
  ho.dispersion_correction = s.dispersion_correction;
  ho.h = m->h;
  ho.dx = s.dx;
  m->heat =
      std::make_unique<HeatKernel<2>>(P, m->nbr, m->geom, m->scene.materials, ho, m->built.sources);
  m->heat->properties();
  if (s.hydraulic) build_hydraulic(*m);
  if (s.coupling) build_coupled(*m);
  return m;
}

Model::~Model() = default;

StepLimits step_limits(const Model& m) {
  StepLimits L;
  const auto& P = m.P();
  const double h2 = m.h * m.h;
  double band = INFINITY;
  for (const HeatMaterial& hm : m.scene.materials) band = std::min(band, hm.band_K());
  for (std::size_t i = 0; i < P.n_real; ++i) {
    if (P.fixed_T[i]) continue;
    const double C = m.heat->C_eff[i];
    L.heat = std::min(L.heat, h2 * C / P.lambda[i]);
    if (m.scene.advection) {
      const auto w = m.heat->w(i);
      const double wn = std::hypot(w[0], w[1]);
      if (wn > 0) L.advection = std::min(L.advection, m.h * C / wn);
    }
  }
  L.heat *= m.scene.cfl;
  L.advection *= m.scene.cfl;
  L.dt = std::min(L.heat, L.advection);
  L.binding = L.advection < L.heat ? "advection" : "heat";
  L.max_dT_K = m.scene.max_dT_K > 0.0 ? m.scene.max_dT_K : 0.25 * band;
  return L;
}

double interpolate(const Model& m, const std::vector<double>& f, double x, double y) {
  const auto& P = m.P();
  const double tol2 = 1e-12 * m.scene.dx * m.scene.dx, r2max = 4.0 * m.h * m.h;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double dx = P.x[0][i] - x, dy = P.x[1][i] - y, d2 = dx * dx + dy * dy;
    if (d2 < tol2 && P.kind[i] == Kind::real) return f[i];
    if (d2 >= r2max) continue;
    const double w = P.V[i] * m.kernel.W(std::sqrt(d2));
    num += w * f[i];
    den += w;
  }
  return den > 0 ? num / den : NAN;
}

double total_enthalpy(const Model& m) {
  const auto& P = m.P();
  double e = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    e += P.V[i] * m.scene.materials[P.material[i]].enthalpy(P.T[i]);
  return e;
}

}  // namespace casmf::sph
