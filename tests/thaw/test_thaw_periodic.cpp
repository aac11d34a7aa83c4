// The solver features of the infinite-slope strips (docs/thaw-mechanism.md section 15):
// neighbours periodic in x (against a brute-force nearest-image search, and the translation
// invariance of a periodic lattice), the pair geometry across the period, and the head along a
// tilted gravity (the hydrostatic field normal to the layer is the steady seepage parallel to
// it; with the vertical head it is not).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/operators.hpp"
#include "casmf/sph/simulation.hpp"

namespace {

using namespace casmf::sph;

// nx x ny particles of spacing dx on [x0, x0 + nx dx) x [0, ny dx), periodic in x, each moved
// by up to jitter dx per axis and wrapped back into the period.
Particles<2> periodic_strip(int nx, int ny, double dx, double x0, double jitter) {
  Particles<2> P;
  P.period_x = nx * dx;
  P.period_x0 = x0;
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double x = x0 + (i + 0.5) * dx + jitter * dx * u(g);
      const double y = (j + 0.5) * dx + jitter * dx * u(g);
      P.add({P.wrap_x(x), y}, dx * dx, Kind::real, -1, 0);
    }
  P.n_real = P.size();
  return P;
}

TEST(ThawPeriodic, WrapAndNearestImage) {
  Particles<2> P;
  P.period_x = 3.0;
  P.period_x0 = -1.0;
  EXPECT_DOUBLE_EQ(P.wrap_x(2.5), -0.5);
  EXPECT_DOUBLE_EQ(P.wrap_x(-1.5), 1.5);
  EXPECT_DOUBLE_EQ(P.wrap_x(0.25), 0.25);
  EXPECT_NEAR(P.wrap_dx(2.9), -0.1, 1e-15);
  EXPECT_NEAR(P.wrap_dx(-2.9), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(P.wrap_dx(1.2), 1.2);
  const double w = P.wrap_x(-1.0 - 1e-17);  // rounds to the period's end: back to its start
  EXPECT_TRUE(w >= -1.0 && w < 2.0) << w;
  Particles<2> Q;  // not periodic: both leave values unchanged
  EXPECT_EQ(Q.wrap_x(17.25), 17.25);
  EXPECT_EQ(Q.wrap_dx(-17.25), -17.25);
}

TEST(ThawPeriodic, NeighboursEqualBruteForceNearestImage) {
  const double dx = 0.1, R = 2.0 * 1.2 * dx + 0.03;  // with a skin, as the solid uses
  const Particles<2> P = periodic_strip(12, 6, dx, 0.4, 0.3);
  const NeighbourList L = build_neighbours(P, P.size(), R);
  std::size_t across = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::vector<int> brute, fast;
    for (std::size_t j = 0; j < P.size(); ++j) {
      const double d = std::hypot(P.wrap_dx(P.x[0][j] - P.x[0][i]), P.x[1][j] - P.x[1][i]);
      if (j != i && d < R) brute.push_back(int(j));
      if (j != i && d < R && std::abs(P.x[0][j] - P.x[0][i]) > 0.5 * P.period_x) ++across;
    }
    for (auto k = L.offset[i]; k < L.offset[i + 1]; ++k) fast.push_back(L.index[k]);
    std::sort(fast.begin(), fast.end());
    ASSERT_EQ(fast, brute) << "particle " << i;
  }
  EXPECT_GT(across, 50u);  // pairs that exist only through the period
}

// On a regular periodic lattice every particle of a row has the same neighbourhood: the same
// count, the same pair geometry (Shepard sum, S_i) to round-off, and the corrected gradient of
// f = y is exactly (0, 1) at the ends of the period as in its middle.
TEST(ThawPeriodic, RegularLatticeIsTranslationInvariant) {
  const double dx = 0.1;
  const int nx = 10, ny = 8;
  const Particles<2> P = periodic_strip(nx, ny, dx, 0.0, 0.0);
  const CubicSpline<2> K(1.2 * dx);
  const NeighbourList L = build_neighbours(P, P.n_real, K.support());
  const PairGeometry<2> G = build_geometry(P, L, K);
  EXPECT_EQ(G.n_fallback, 0u);
  std::vector<double> f(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) f[i] = P.x[1][i];
  for (int j = 0; j < ny; ++j) {
    const std::size_t r0 = std::size_t(j * nx);
    for (int i = 0; i < nx; ++i) {
      const std::size_t p = r0 + std::size_t(i);
      EXPECT_EQ(L.offset[p + 1] - L.offset[p], L.offset[r0 + 1] - L.offset[r0]) << p;
      EXPECT_NEAR(G.shepard[p], G.shepard[r0], 1e-12) << p;
      EXPECT_NEAR(G.S[2 * p], 0.0, 1e-9) << p;  // x is interior everywhere: no x deficiency
      EXPECT_NEAR(G.S[2 * p + 1], G.S[2 * r0 + 1], 1e-9) << p;
      const auto g = gradient<2>(L, G, f, p);
      EXPECT_NEAR(g[0], 0.0, 1e-10) << p;
      EXPECT_NEAR(g[1], 1.0, 1e-10) << p;
    }
  }
  // an interior row: as many neighbours as an interior particle of an unbounded lattice
  const std::size_t mid = std::size_t(4 * nx);
  EXPECT_EQ(L.offset[mid + 1] - L.offset[mid], 20);  // |r| < 2.4 dx on the square lattice
}

// The quick drained strip, all thawed (2 degC), so that k is the thawed one everywhere.
std::unique_ptr<Model> thawed_strip(bool head_along_gravity) {
  const std::string src =
      std::string(CASMF_DATA_DIR) + "/scenes/infinite_slope_drained_stable_quick.json";
  std::ifstream in(src);
  nlohmann::json j = nlohmann::json::parse(in);
  j["initial"]["T_C"] = 2.0;
  if (!head_along_gravity) j["hydraulic"]["elevation_head"] = true;
  const auto path =
      std::filesystem::temp_directory_path() /
      (std::string("casmf_thawed_strip_") + (head_along_gravity ? "g" : "v") + ".json");
  std::ofstream(path) << j.dump(2);
  return build_model(load_scene(path.string()));
}

struct Tilt {
  double sin_b, cos_b, gw, H, k;
};

Tilt tilt_of(const Model& m) {
  const auto& g = m.scene.mechanical->gravity;
  const double gn = std::hypot(g[0], g[1]);
  return {g[0] / gn, -g[1] / gn, m.scene.hydraulic->gamma_w(), m.scene.bodies[0].box[3],
          m.scene.hydraulic->materials[0].k_unfrozen};
}

// pl = gamma_w cos(beta) (H - y): the Darcy flux is k sin(beta) along the strip everywhere
// (the nearest image across the period included), and an implicit water step keeps the field.
TEST(ThawPeriodic, HeadAlongTiltedGravityHydrostaticIsSteadySeepage) {
  auto m = thawed_strip(true);
  const Tilt t = tilt_of(*m);
  ASSERT_GT(t.sin_b, 0.2);
  const HydraulicSpec& hs = *m->scene.hydraulic;
  EXPECT_NEAR(hs.head_gamma_x(), -t.gw * t.sin_b, 1e-9 * t.gw);
  EXPECT_NEAR(hs.head_gamma(), t.gw * t.cos_b, 1e-9 * t.gw);
  HydraulicKernel& W = *m->hydro;
  const Particles<2>& P = m->P();
  m->heat->properties();
  W.update_state(P.T, m->heat->Sr);
  for (std::size_t i = 0; i < P.n_real; ++i) {
    ASSERT_EQ(W.frozen[i], 0);
    ASSERT_NEAR(W.pl[i], t.gw * t.cos_b * (t.H - P.x[1][i]), 1e-9 * t.gw * t.H);
  }
  W.darcy_flux();
  for (std::size_t i = 0; i < P.n_real; ++i) {
    EXPECT_NEAR(W.q_darcy[2 * i], t.k * t.sin_b, 1e-9 * t.k) << "particle " << i;
    EXPECT_NEAR(W.q_darcy[2 * i + 1], 0.0, 1e-9 * t.k) << "particle " << i;
  }
  const std::vector<double> before(W.pl.begin(), W.pl.begin() + std::int64_t(P.n_real));
  W.implicit_step(1.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) worst = std::max(worst, std::abs(W.pl[i] - before[i]));
  EXPECT_LT(worst, 1e-6 * t.gw * t.H);
}

// The same field under the vertical head (elevation_head true) is not steady: the head
// gamma_w (1 - cos beta) y rises with y, the water flows down, and the step changes pl by
// far more than round-off (the negative control of the test above).
TEST(ThawPeriodic, VerticalHeadUnderTiltedGravityIsNotSteady) {
  auto m = thawed_strip(false);
  const Tilt t = tilt_of(*m);
  HydraulicKernel& W = *m->hydro;
  const Particles<2>& P = m->P();
  for (std::size_t i = 0; i < P.n_real; ++i)  // the hydrostatic field normal to the layer
    W.pl[i] = t.gw * t.cos_b * (t.H - P.x[1][i]);
  m->heat->properties();
  W.update_state(P.T, m->heat->Sr);
  const std::vector<double> before(W.pl.begin(), W.pl.begin() + std::int64_t(P.n_real));
  W.implicit_step(1.0);
  double worst = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) worst = std::max(worst, std::abs(W.pl[i] - before[i]));
  EXPECT_GT(worst, 1e-3 * t.gw * t.H);
}

}  // namespace
