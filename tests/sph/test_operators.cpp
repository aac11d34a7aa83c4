// Neighbour lists, the corrected gradient, the (d+2) second-derivative operator and the
// diffusion operator with harmonic pair conductivities.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "casmf/sph/operators.hpp"
#include "lattice.hpp"

using namespace casmf::sph;
using test::lattice;

TEST(Neighbours, EqualBruteForce) {
  const Particles<2> P = lattice(30, 0.01, 0.3);
  const double R = 2.0 * 1.2 * 0.01;
  const NeighbourList L = build_neighbours(P, P.size(), R);
  std::size_t total = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::vector<int> brute, fast;
    for (std::size_t j = 0; j < P.size(); ++j)
      if (j != i && std::hypot(P.x[0][i] - P.x[0][j], P.x[1][i] - P.x[1][j]) < R)
        brute.push_back(int(j));
    for (auto k = L.offset[i]; k < L.offset[i + 1]; ++k) fast.push_back(L.index[k]);
    std::sort(fast.begin(), fast.end());
    ASSERT_EQ(fast, brute) << "particle " << i;
    total += brute.size();
  }
  EXPECT_EQ(L.pairs(), total);
  EXPECT_GT(L.mean(), 15.0);
}

namespace {
struct Patch {
  Particles<2> P;
  NeighbourList L;
  PairGeometry<2> G;
  CubicSpline<2> K{1.0};
  Patch(Particles<2> p, double dx, bool corrected = true) : P(std::move(p)), K(1.2 * dx) {
    L = build_neighbours(P, P.size(), K.support());
    GeometryOptions o;
    o.corrected = corrected;
    G = build_geometry(P, L, K, o);
  }
  std::vector<double> field(double (*f)(double, double)) const {
    std::vector<double> v(P.size());
    for (std::size_t i = 0; i < P.size(); ++i) v[i] = f(P.x[0][i], P.x[1][i]);
    return v;
  }
  // interior: at least 2h from every edge of the (unperturbed) box [0, n dx]^2
  bool interior(std::size_t i, double Lbox) const {
    const double m = K.support() + 1e-9;
    return P.x[0][i] > m && P.x[0][i] < Lbox - m && P.x[1][i] > m && P.x[1][i] < Lbox - m;
  }
};
}  // namespace

TEST(Gradient, CorrectedIsExactForLinearFieldsOnAnyLattice) {
  const double dx = 0.02;
  // a strongly perturbed lattice with free edges: every particle with a well-conditioned L
  Patch s(lattice(20, dx, 0.35), dx);
  const auto f = s.field([](double x, double y) { return 3.0 - 2.0 * x + 5.0 * y; });
  std::size_t checked = 0;
  for (std::size_t i = 0; i < s.P.size(); ++i) {
    if (s.G.fallback[i]) continue;
    const auto g = gradient<2>(s.L, s.G, f, i);
    EXPECT_NEAR(g[0], -2.0, 1e-10);
    EXPECT_NEAR(g[1], 5.0, 1e-10);
    ++checked;
  }
  EXPECT_EQ(checked, s.P.size());  // edges and corners of a square keep a usable L
}

TEST(Gradient, IllConditionedLFallsBackToUncorrected) {
  // one row of particles: L is singular across the row
  Particles<2> P;
  for (int i = 0; i < 20; ++i) P.add({(i + 0.5) * 0.01, 0.005}, 1e-4, Kind::real, -1, 0);
  P.n_real = P.size();
  Patch s(std::move(P), 0.01);
  EXPECT_EQ(s.G.n_fallback, s.P.size());
  const auto f = s.field([](double x, double) { return x; });
  const auto g = gradient<2>(s.L, s.G, f, 10);  // uncorrected, finite
  EXPECT_TRUE(std::isfinite(g[0]) && std::isfinite(g[1]));
  EXPECT_NEAR(g[1], 0.0, 1e-12);
}

TEST(SecondDerivative, ExactForQuadraticsOnInteriorOfRegularLattice) {
  const int n = 24;
  const double dx = 0.01, Lbox = n * dx;
  Patch s(lattice(n, dx), dx);
  const std::vector<double> k1(s.P.size(), 1.0);
  struct Q {
    double (*f)(double, double);
    double lap, hxx, hyy, hxy;
  };
  const Q qs[] = {
      {[](double x, double) { return x * x; }, 2.0, 2.0, 0.0, 0.0},
      {[](double, double y) { return y * y; }, 2.0, 0.0, 2.0, 0.0},
      {[](double x, double y) { return x * y; }, 0.0, 0.0, 0.0, 1.0},
      {[](double x, double y) { return 1 + x + x * x + 3 * y * y; }, 8.0, 2.0, 6.0, 0.0}};
  std::size_t checked = 0;
  for (const Q& q : qs) {
    const auto f = s.field(q.f);
    for (std::size_t i = 0; i < s.P.size(); ++i) {
      if (!s.interior(i, Lbox)) continue;
      EXPECT_NEAR(diffusion<2>(s.L, s.G, f, k1, i, true), q.lap, 1e-8);
      const auto H = hessian<2>(s.P, s.L, s.G, f, i);
      EXPECT_NEAR(H.trace(), q.lap, 1e-8);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100u);
}

TEST(SecondDerivative, RenormalisedLaplacianOnJitteredLattice) {
  // The renormalised weights satisfy the second-moment condition exactly; what remains for a
  // quadratic is the corrected gradient's own error times sum_j lw_ij r_ji, which dominates on
  // a 30 % random jitter (measured: 6.2 % renormalised, 7.2 % plain). The renormalisation pays
  // on smooth distortions (second order, test above), not on random ones.
  const int n = 24;
  const double dx = 0.01, Lbox = n * dx;
  auto worst = [&](bool renormalise) {
    Particles<2> P = lattice(n, dx, 0.3, 5);
    const CubicSpline<2> K(1.2 * dx);
    const NeighbourList L = build_neighbours(P, P.size(), K.support());
    GeometryOptions o;
    o.laplacian_correction = renormalise;
    const PairGeometry<2> G = build_geometry(P, L, K, o);
    std::vector<double> f(P.size()), k1(P.size(), 2.0);
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double x = P.x[0][i], y = P.x[1][i];
      f[i] = 1 + x - y + 3 * x * x - x * y + 2 * y * y;
    }
    double e = 0.0;
    const double m = K.support() + 1e-9;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const double x = P.x[0][i], y = P.x[1][i];
      if (x < m || x > Lbox - m || y < m || y > Lbox - m) continue;
      e = std::max(e, std::abs(diffusion<2>(L, G, f, k1, i, true) - 20.0) / 20.0);
    }
    return e;
  };
  const double with = worst(true), without = worst(false);
  std::printf("jittered quadratic: relative Laplacian error %.3e renormalised, %.3e plain\n", with,
              without);
  EXPECT_LT(with, without);
  EXPECT_LT(with, 0.07);
}

namespace {
double smooth_f(double x, double y) {
  return std::sin(2 * M_PI * x) * std::cos(M_PI * y);
}
double smooth_lap(double x, double y) {
  return -5.0 * M_PI * M_PI * smooth_f(x, y);
}

// max |lap_SPH - lap| / max|lap| over the interior of [0,1]^2 with n^2 particles
double laplacian_error(int n, double jitter, double smooth) {
  const double dx = 1.0 / n;
  Patch s(lattice(n, dx, jitter, 11, smooth), dx);
  const auto f = s.field(smooth_f);
  const std::vector<double> k1(s.P.size(), 1.0);
  double e = 0.0;
  for (std::size_t i = 0; i < s.P.size(); ++i) {
    if (!s.interior(i, 1.0)) continue;
    const double l = diffusion<2>(s.L, s.G, f, k1, i, true);
    e = std::max(e, std::abs(l - smooth_lap(s.P.x[0][i], s.P.x[1][i])));
  }
  return e / (5.0 * M_PI * M_PI);
}
}  // namespace

TEST(SecondDerivative, ComponentsOfEq53AreNotExactOnASquareLattice) {
  // Eq. 53's D^mn needs isotropic fourth moments; a square lattice at h = 1.2 dx has not, so
  // the mixed derivative of xy comes out 0.803 instead of 1 (the trace stays exact). Recorded
  // here so that a change of this known property is noticed.
  const int n = 24;
  const double dx = 0.01;
  Patch s(lattice(n, dx), dx);
  const auto f = s.field([](double x, double y) { return x * y; });
  const std::size_t i = (n / 2) * n + n / 2;
  const auto H = hessian<2>(s.P, s.L, s.G, f, i);
  EXPECT_NEAR(H(0, 1), 0.803, 1e-3);
  EXPECT_NEAR(H.trace(), 0.0, 1e-10);
}

TEST(SecondDerivative, SecondOrderOnRegularAndSmoothlyPerturbedLattices) {
  const double e1 = laplacian_error(40, 0.0, 0.0), e2 = laplacian_error(80, 0.0, 0.0);
  EXPECT_GT(std::log2(e1 / e2), 1.8) << e1 << " " << e2;
  // a smooth (mesh-free, not axis-aligned) distortion of amplitude 0.02
  const double p1 = laplacian_error(40, 0.0, 0.02), p2 = laplacian_error(80, 0.0, 0.02);
  RecordProperty("perturbed_order", std::to_string(std::log2(p1 / p2)));
  EXPECT_GT(std::log2(p1 / p2), 1.8) << p1 << " " << p2;
  EXPECT_LT(p2, 0.01);
}

TEST(SecondDerivative, RandomJitterErrorIsReported) {
  // With a random jitter of fixed relative size the Laplacian error does not vanish with dx
  // (a known property of SPH second derivatives); it must stay bounded and small.
  const double a = laplacian_error(40, 0.1, 0.0), b = laplacian_error(80, 0.1, 0.0);
  std::printf("random 10%% jitter: Laplacian error %.3e (n=40), %.3e (n=80)\n", a, b);
  EXPECT_LT(a, 0.15);
  EXPECT_LT(b, 0.15);
}

TEST(Diffusion, HarmonicPairConductivityKeepsTheFluxAcrossAJump) {
  // k = 1 for x < L/2, 9 for x > L/2; the exact steady field of div(k grad T) = 0 with a unit
  // flux is piecewise linear with slopes 1 and 1/9. The harmonic pair form gives zero residual
  // at the particles next to the interface (on a regular lattice, interior rows).
  const int n = 24;
  const double dx = 0.01, Lbox = n * dx, xm = 0.5 * Lbox;
  Patch s(lattice(n, dx), dx, false);
  std::vector<double> k(s.P.size()), T(s.P.size());
  for (std::size_t i = 0; i < s.P.size(); ++i) {
    const double x = s.P.x[0][i];
    k[i] = x < xm ? 1.0 : 9.0;
    T[i] = x < xm ? x - xm : (x - xm) / 9.0;
  }
  double worst = 0.0, arith = 0.0;
  std::vector<double> ka(k);
  for (std::size_t i = 0; i < s.P.size(); ++i) {
    if (!s.interior(i, Lbox) || std::abs(s.P.x[0][i] - xm) > 0.6 * dx) continue;
    worst = std::max(worst, std::abs(diffusion<2>(s.L, s.G, T, k, i, false)));
    // arithmetic pair mean for comparison
    double r = 0.0;
    for (auto q = s.L.offset[i]; q < s.L.offset[i + 1]; ++q) {
      const auto j = s.L.index[q];
      r += 2.0 * 0.5 * (k[i] + k[j]) * (T[j] - T[i]) * s.G.vf[q];
    }
    arith = std::max(arith, std::abs(r));
  }
  // flux scale: k dT/dx / dx = 1/dx
  EXPECT_LT(worst * dx, 0.2 * arith * dx);
  EXPECT_GT(arith * dx, 0.1);
}
