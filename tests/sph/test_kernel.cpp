// The cubic spline: normalisation in 1D, 2D, 3D, continuity, and the derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "casmf/sph/kernel.hpp"

using namespace casmf::sph;

namespace {
// Integral of W over the support by composite Simpson in r (the kernel is piecewise cubic, so
// Simpson with the break at q = 1 on a node is exact up to round-off).
template <int D>
double integral(const CubicSpline<D>& K) {
  const int n = 2000;
  const double R = K.support(), dr = R / n;
  double s = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr;
    const double w = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    double shell = 2.0;  // 1D: both sides
    if (D == 2) shell = 2.0 * std::numbers::pi * r;
    if (D == 3) shell = 4.0 * std::numbers::pi * r * r;
    s += w * shell * K.W(r);
  }
  return s * dr / 3.0;
}
}  // namespace

TEST(Kernel, NormalisedInEveryDimension) {
  EXPECT_NEAR(integral(CubicSpline<1>(0.3)), 1.0, 1e-12);
  EXPECT_NEAR(integral(CubicSpline<2>(0.012)), 1.0, 1e-12);
  EXPECT_NEAR(integral(CubicSpline<3>(2.0)), 1.0, 1e-12);
}

TEST(Kernel, LatticeSumIsOneIn2D) {
  // h = 1.2 dx: the lattice sum of W dx^2 is close to one (not exact: a quadrature)
  const double dx = 0.01;
  const CubicSpline<2> K(1.2 * dx);
  double s = 0.0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) s += dx * dx * K.W(dx * std::hypot(i, j));
  EXPECT_NEAR(s, 1.0, 5e-3);
}

TEST(Kernel, ValuesAndContinuity) {
  const double h = 1.0;
  const CubicSpline<2> K(h);
  const double a = 15.0 / (7.0 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(K.W(0.0), a * 2.0 / 3.0);
  EXPECT_NEAR(K.W(1.0 - 1e-12), a / 6.0, 1e-10);  // the corrected branch meets (2-q)^3/6
  EXPECT_NEAR(K.W(1.0 + 1e-12), a / 6.0, 1e-10);
  EXPECT_EQ(K.W(2.0), 0.0);
  EXPECT_EQ(K.W(2.5), 0.0);
  EXPECT_NEAR(K.dWdr(1.0 - 1e-12), K.dWdr(1.0 + 1e-12), 1e-10);
  EXPECT_EQ(K.dWdr(0.0), 0.0);
}

TEST(Kernel, DerivativeMatchesFiniteDifference) {
  const CubicSpline<2> K(0.05);
  for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
    const double r = q * K.h, e = 1e-7 * K.h;
    const double fd = (K.W(r + e) - K.W(r - e)) / (2 * e);
    EXPECT_NEAR(K.dWdr(r), fd, 1e-6 * std::abs(fd)) << "q = " << q;
  }
}
