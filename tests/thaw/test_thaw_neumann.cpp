// The Neumann thaw front X = alpha sqrt(t) (docs/thaw-mechanism.md, section 2): tabulated
// one-phase values, bisection against Newton, the project's Neumann freezing solution with the
// temperatures mirrored, the Stefan limit, the temperature field against the Stefan condition,
// and an independent 1D enthalpy finite-volume run converging to alpha.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <vector>

#include "casmf/sph/verification/reference.hpp"
#include "casmf/sph/verification/thaw_closed_forms.hpp"

using namespace casmf::sph::verification;

namespace {

// A column like the slope scenes' clay (docs/thaw-mechanism.md, table of section 6), unscaled.
ThawColumn clay_like() {
  ThawColumn c;
  c.Ts = 5.0;
  c.Ti = -5.0;
  c.Tf = 0.0;
  c.lambda_thawed = 2.09;
  c.C_thawed = 3.01e6;
  c.lambda_frozen = 3.49;
  c.C_frozen = 2.12e6;
  c.L_v = 1.2e8;
  return c;
}

// One-phase column (Ti = Tf) with Stefan number St = C_t (Ts - Tf) / L_v and unit diffusivity.
ThawColumn one_phase(double St) {
  ThawColumn c;
  c.Ts = 1.0;
  c.Ti = 0.0;
  c.Tf = 0.0;
  c.lambda_thawed = 1.0;
  c.C_thawed = 1.0;
  c.lambda_frozen = 1.0;
  c.C_frozen = 1.0;
  c.L_v = 1.0 / St;
  return c;
}

// Explicit enthalpy finite volumes on [0, L]: cells of width h, the surface face held at Ts
// (half a cell from the first centre), zero flux at x = L. Enthalpy per cell H (J/m^3) from the
// frozen state at Tf: H < 0 frozen, 0..L_v melting at Tf, > L_v thawed. Returns the thawed
// thickness h * sum(melt fraction) at t/4 and t.
std::pair<double, double> enthalpy_front(const ThawColumn& c, double L, int cells, double t) {
  const double h = L / cells;
  auto temperature = [&](double H) {
    if (H < 0.0) return c.Tf + H / c.C_frozen;
    if (H > c.L_v) return c.Tf + (H - c.L_v) / c.C_thawed;
    return c.Tf;
  };
  auto conductivity = [&](double H) {
    const double f = std::clamp(H / c.L_v, 0.0, 1.0);
    return f * c.lambda_thawed + (1.0 - f) * c.lambda_frozen;
  };
  std::vector<double> H(cells, c.C_frozen * (c.Ti - c.Tf)), flux(cells + 1, 0.0);
  const double kmax = std::max(c.lambda_thawed, c.lambda_frozen);
  const double cmin = std::min(c.C_thawed, c.C_frozen);
  const double dt_max = 0.25 * h * h * cmin / kmax;
  const int steps = 4 * int(std::ceil(0.25 * t / dt_max));
  const double dt = t / steps;
  double X_quarter = 0.0;
  std::vector<double> T(cells), k(cells);
  for (int n = 0; n < steps; ++n) {
    for (int i = 0; i < cells; ++i) {
      T[i] = temperature(H[i]);
      k[i] = conductivity(H[i]);
    }
    flux[0] = k[0] * (c.Ts - T[0]) / (0.5 * h);  // into cell 0 from the surface
    for (int i = 1; i < cells; ++i)
      flux[i] = 2.0 * k[i - 1] * k[i] / (k[i - 1] + k[i]) * (T[i - 1] - T[i]) / h;
    flux[cells] = 0.0;
    for (int i = 0; i < cells; ++i) H[i] += dt * (flux[i] - flux[i + 1]) / h;
    if (n + 1 == steps / 4)
      for (double Hi : H) X_quarter += h * std::clamp(Hi / c.L_v, 0.0, 1.0);
  }
  double X = 0.0;
  for (double Hi : H) X += h * std::clamp(Hi / c.L_v, 0.0, 1.0);
  return {X_quarter, X};
}

}  // namespace

TEST(ThawNeumann, OnePhaseTabulatedValues) {
  // lambda e^{lambda^2} erf(lambda) = St / sqrt(pi), X = 2 lambda sqrt(kappa t); kappa = 1.
  // Values solved independently (Brent, scipy): St = 0.1 -> 0.22001627, St = 1 -> 0.62006263.
  EXPECT_NEAR(neumann_thaw_alpha(one_phase(0.1)) / 2.0, 0.2200162727, 1e-9);
  EXPECT_NEAR(neumann_thaw_alpha(one_phase(1.0)) / 2.0, 0.6200626333, 1e-9);
}

TEST(ThawNeumann, BisectionAgreesWithNewton) {
  for (double St : {0.01, 0.1, 1.0, 3.0}) {
    const ThawColumn c = one_phase(St);
    EXPECT_NEAR(neumann_thaw_alpha(c), neumann_thaw_alpha_newton(c), 1e-12 * neumann_thaw_alpha(c));
  }
  ThawColumn c = clay_like();
  for (double Ti : {-0.5, -5.0, -20.0}) {
    c.Ti = Ti;
    const double a = neumann_thaw_alpha(c);
    EXPECT_NEAR(neumann_thaw_alpha_newton(c), a, 1e-12 * a) << "Ti = " << Ti;
    EXPECT_NEAR(neumann_thaw_residual(c, a), 0.0, 1e-9 * 0.5 * c.L_v * a);
  }
}

TEST(ThawNeumann, AgreesWithTheProjectFreezingSolutionMirrored) {
  // Freezing and thawing are the same problem with T -> -T: the project's Neumann (surface
  // phase "f", deep phase "u") with Ts' = -Ts, T0' = -Ti, Tf' = -Tf, the thawed soil as the
  // surface phase. Its front is 2 mu sqrt(kappa_surface t), so alpha = 2 mu sqrt(kappa_t).
  for (double Ti : {-1.0, -5.0, -15.0}) {
    ThawColumn c = clay_like();
    c.Ti = Ti;
    casmf::sph::Neumann ref{-c.Ts,      -c.Ti,           -c.Tf,      c.lambda_thawed,
                            c.C_thawed, c.lambda_frozen, c.C_frozen, c.L_v};
    ref.solve();
    const double alpha_ref = 2.0 * ref.mu * std::sqrt(c.lambda_thawed / c.C_thawed);
    const double alpha = neumann_thaw_alpha(c);
    EXPECT_NEAR(alpha, alpha_ref, 1e-10 * alpha) << "Ti = " << Ti;
    // and the temperature fields agree, mirrored, on both sides of the front
    const double t = 3.6e5, X = alpha * std::sqrt(t);
    for (double x : {0.3 * X, 0.9 * X, 1.1 * X, 3.0 * X})
      EXPECT_NEAR(neumann_thaw_temperature(c, alpha, x, t), -ref.T(x, t), 1e-8) << x;
  }
}

TEST(ThawNeumann, StefanLimitAndColdContent) {
  // Small Stefan number: alpha -> sqrt(2 lambda dT / L_v), with a relative deficit of St/6.
  const ThawColumn small = one_phase(1e-4);
  const double r = neumann_thaw_alpha(small) / stefan_thaw_alpha(small);
  EXPECT_NEAR(r, 1.0 - 1e-4 / 6.0, 1e-8);
  // Colder ground (more sensible heat to bring to Tf) thaws more slowly.
  ThawColumn c = clay_like();
  c.Ti = c.Tf;
  const double a0 = neumann_thaw_alpha(c);
  c.Ti = -5.0;
  const double a5 = neumann_thaw_alpha(c);
  c.Ti = -20.0;
  const double a20 = neumann_thaw_alpha(c);
  EXPECT_LT(a5, a0);
  EXPECT_LT(a20, a5);
  EXPECT_LT(a0, stefan_thaw_alpha(c));
}

TEST(ThawNeumann, TemperatureFieldSatisfiesTheStefanCondition) {
  const ThawColumn c = clay_like();
  const double a = neumann_thaw_alpha(c), t = 7.2e5, X = a * std::sqrt(t), d = 1e-6 * X;
  EXPECT_NEAR(neumann_thaw_temperature(c, a, 0.0, t), c.Ts, 1e-12);
  EXPECT_NEAR(neumann_thaw_temperature(c, a, X * (1 - 1e-12), t), c.Tf, 1e-9);
  EXPECT_NEAR(neumann_thaw_temperature(c, a, X, t), c.Tf, 1e-9);
  EXPECT_NEAR(neumann_thaw_temperature(c, a, 1e3 * X, t), c.Ti, 1e-9);
  // L_v dX/dt = -lambda_t dT/dx (above) + lambda_f dT/dx (below), one-sided differences
  const double gt =
      (neumann_thaw_temperature(c, a, X - d, t) - neumann_thaw_temperature(c, a, X - 2 * d, t)) / d;
  const double gf =
      (neumann_thaw_temperature(c, a, X + 2 * d, t) - neumann_thaw_temperature(c, a, X + d, t)) / d;
  const double lhs = c.L_v * a / (2.0 * std::sqrt(t));
  const double rhs = -c.lambda_thawed * gt + c.lambda_frozen * gf;
  EXPECT_NEAR(lhs, rhs, 1e-4 * lhs);
}

TEST(ThawNeumann, EnthalpyFiniteVolumesConvergeToAlpha) {
  // Order-one Stefan numbers so that the sensible heat of both zones matters.
  ThawColumn c;
  c.Ts = 5.0;
  c.Ti = -5.0;
  c.Tf = 0.0;
  c.lambda_thawed = 1.0;
  c.C_thawed = 1.0;
  c.lambda_frozen = 2.0;
  c.C_frozen = 0.8;
  c.L_v = 10.0;
  const double alpha = neumann_thaw_alpha(c);
  const double t = 1.0 / (alpha * alpha);  // the front at 1 m
  const double L = 1.0 + 10.0 * std::sqrt(c.lambda_frozen / c.C_frozen * t);
  // The front's speed between t/4 and t, (X(t) - X(t/4)) / (sqrt(t) - sqrt(t/4)), leaves out
  // the offset the first cell puts on X; X(t)/sqrt(t) keeps it.
  std::vector<double> err, err_raw;
  for (int per_metre : {10, 20, 40}) {
    const auto [Xq, X] = enthalpy_front(c, L, int(L * per_metre), t);
    const double a_fd = (X - Xq) / (0.5 * std::sqrt(t));
    err.push_back(std::abs(a_fd - alpha) / alpha);
    err_raw.push_back(std::abs(X / std::sqrt(t) - alpha) / alpha);
    std::printf("enthalpy FV, %d cells/m: alpha %.6f (speed), %.6f (X/sqrt t), closed form %.6f\n",
                per_metre, a_fd, X / std::sqrt(t), alpha);
  }
  EXPECT_LT(err[1], 0.6 * err[0]);
  EXPECT_LT(err[2], 0.6 * err[1]);
  EXPECT_LT(err[2], 2e-3);
  EXPECT_LT(err_raw[2], 0.7 * err_raw[1]);
  EXPECT_LT(err_raw[2], 5e-3);
}

TEST(ThawNeumann, BadInputIsRefused) {
  ThawColumn c = clay_like();
  c.Ts = -1.0;
  EXPECT_THROW(neumann_thaw_alpha(c), std::invalid_argument);
  c = clay_like();
  c.Ti = 1.0;
  EXPECT_THROW(neumann_thaw_alpha(c), std::invalid_argument);
  c = clay_like();
  c.L_v = 0.0;
  EXPECT_THROW(neumann_thaw_alpha(c), std::invalid_argument);
  c = clay_like();
  c.lambda_frozen = std::nan("");
  EXPECT_THROW(neumann_thaw_alpha(c), std::invalid_argument);
}
