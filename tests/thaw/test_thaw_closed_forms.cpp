// Morgenstern-Nixon thaw consolidation, the infinite thawing slope and phi' from M
// (docs/thaw-mechanism.md, sections 3-5): limits, hand values, consistency between the
// functions, an independent front-fixing finite-difference solution of the moving-boundary
// consolidation problem, and brute-force searches over stress states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "casmf/sph/verification/thaw_closed_forms.hpp"
#include "casmf/sph/verification/tridiagonal.hpp"

using namespace casmf::sph::verification;

namespace {

constexpr double kPi = std::numbers::pi;

ThawConsolidation column_at(double R, double sigma0 = 0.0) {
  ThawConsolidation s;
  s.cv = 2e-6;
  s.alpha = 2.0 * R * std::sqrt(s.cv);
  s.mv = 5e-7;
  s.gamma_buoyant = 9.7e3;
  s.sigma0 = sigma0;
  return s;
}

// The moving-boundary problem of docs/thaw-mechanism.md section 3.1 on the fixed interval
// xi = x / X(t) in [0, 1], time s = ln t, u = gamma' X v + sigma0 w (superposed):
//   dv/ds = xi v'/2 + v''/(4R^2) - v/2,  v(0) = 0,  v'(1) = 2R^2 (1 - v(1));
//   dw/ds = xi w'/2 + w''/(4R^2),        w(0) = 0,  w'(1) = -2R^2 (1 + w(1)).
// Backward Euler in s from zero (a freshly thawed, undisturbed layer) until steady; nodes
// xi_j = j/N, central differences, a ghost node for the front condition.
std::vector<double> front_fixing(double R, int N, bool residual_part) {
  const double h = 1.0 / N, ds = 0.5, D = 1.0 / (4.0 * R * R), g = 2.0 * R * R;
  const double decay = residual_part ? 0.0 : 0.5, load = residual_part ? -1.0 : 1.0;
  std::vector<double> v(N + 1, 0.0);
  for (int step = 0; step < 200000; ++step) {
    // unknowns v_1..v_N
    std::vector<double> a(N, 0.0), b(N, 0.0), c(N, 0.0), d(N, 0.0);
    for (int j = 1; j <= N; ++j) {
      const double xi = j * h, adv = 0.5 * xi / (2.0 * h), dif = D / (h * h);
      const int r = j - 1;
      b[r] = 1.0 / ds + 2.0 * dif + decay;
      d[r] = v[j] / ds;
      if (j < N) {
        a[r] = -(dif - adv);
        c[r] = -(dif + adv);
      } else {
        // ghost v_{N+1} = v_{N-1} + 2h g (load - sign * v_N): sign +1 for v, +1 for w
        // v: v' = g (1 - v) ; w: v' = -g (1 + w) = g (-1 - w)
        const double ghost_const = 2.0 * h * g * load, ghost_lin = -2.0 * h * g;
        a[r] = -(dif - adv) - (dif + adv);
        b[r] -= (dif + adv) * ghost_lin;
        d[r] += (dif + adv) * ghost_const;
      }
    }
    casmf::sph::solve_tridiagonal(a, b, c, d);
    double change = 0.0;
    for (int j = 1; j <= N; ++j) change = std::max(change, std::abs(d[j - 1] - v[j]));
    for (int j = 1; j <= N; ++j) v[j] = d[j - 1];
    if (change < 1e-14) break;
  }
  return v;
}

}  // namespace

TEST(ThawConsolidation, FrontPressureLimitsAndHandValues) {
  EXPECT_NEAR(column_at(1.0).normalised_front_pressure(), 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(column_at(0.5).normalised_front_pressure(), 1.0 / 3.0, 1e-15);
  // R -> 0: u(X)/(gamma' X) ~ 2 R^2 (drained); R -> inf: ~ 1 - 1/(2R^2) (undrained)
  EXPECT_NEAR(column_at(1e-3).normalised_front_pressure() / 2e-6, 1.0, 1e-5);
  EXPECT_NEAR((1.0 - column_at(100.0).normalised_front_pressure()) * 2e4, 1.0, 1e-4);
  // the profile is linear: u(x) / x the same at every depth and time
  const ThawConsolidation s = column_at(1.0);
  const double t = 3.6e4, X = s.front(t);
  EXPECT_NEAR(s.excess_pore_pressure(0.25 * X, t), 0.25 * s.front_pore_pressure(t), 1e-9);
  EXPECT_NEAR(s.front_pore_pressure(4 * t) / s.front(4 * t), s.front_pore_pressure(t) / X, 1e-9);
  EXPECT_EQ(s.excess_pore_pressure(1.01 * X, t), 0.0);
  // hand value: gamma' 9.7 kN/m^3, R 1, X = alpha sqrt(t): u(X) = 2/3 gamma' X
  EXPECT_NEAR(s.front_pore_pressure(t), 2.0 / 3.0 * 9.7e3 * X, 1e-9 * 9.7e3 * X);
}

TEST(ThawConsolidation, RatioAndCoefficient) {
  // cv = k / (mv gamma_w): 1e-8 m/s, 1e-6 1/Pa, 9810 N/m^3 -> 1.0194e-6 m^2/s
  EXPECT_NEAR(consolidation_coefficient(1e-8, 1e-6, 9810.0), 1e-8 / (1e-6 * 9810.0), 1e-20);
  EXPECT_NEAR(consolidation_coefficient(1e-8, 1e-6, 9810.0, 1e-6), 0.5e-8 / (1e-6 * 9810.0), 1e-20);
  EXPECT_NEAR(thaw_consolidation_ratio(2e-3, 1e-6), 1.0, 1e-15);
  EXPECT_THROW(consolidation_coefficient(-1.0, 1e-6, 9810.0), std::invalid_argument);
  EXPECT_THROW(thaw_consolidation_ratio(1e-3, 0.0), std::invalid_argument);
}

TEST(ThawConsolidation, FrontFixingFiniteDifferencesReproduceTheProfile) {
  for (double R : {0.3, 1.0, 3.0}) {
    // the self-weight part: linear, which central differences hold exactly
    const std::vector<double> v = front_fixing(R, 40, false);
    const double a = column_at(R).normalised_front_pressure();
    for (int j = 0; j <= 40; j += 8) EXPECT_NEAR(v[j], a * j / 40.0, 1e-10) << "R " << R;
    // the residual-stress part: -erf(R xi) / D(R), second order in h
    const double D = std::erf(R) + std::exp(-R * R) / (std::sqrt(kPi) * R);
    double e20 = 0.0, e40 = 0.0;
    const std::vector<double> w20 = front_fixing(R, 20, true), w40 = front_fixing(R, 40, true);
    for (int j = 0; j <= 20; ++j) {
      const double exact = -std::erf(R * j / 20.0) / D;
      e20 = std::max(e20, std::abs(w20[j] - exact));
      e40 = std::max(e40, std::abs(w40[2 * j] - exact));
    }
    EXPECT_LT(e40, 1e-3) << "R " << R;
    EXPECT_GT(e20 / e40, 3.5) << "R " << R;  // second order: 4
    // and the closed form with sigma0 = gamma' X at some time uses the same function
    const ThawConsolidation s = column_at(R, 2e3);
    const double t = 1e4, X = s.front(t);
    const double u_half = s.excess_pore_pressure(0.5 * X, t);
    EXPECT_NEAR(u_half, s.gamma_buoyant * 0.5 * X * a - 2e3 * std::erf(0.5 * R) / D, 1e-9);
  }
}

TEST(ThawConsolidation, SettlementIsTheIntegralOfTheCompression) {
  for (double R : {0.3, 1.0, 3.0}) {
    for (double sigma0 : {0.0, 500.0}) {
      const ThawConsolidation s = column_at(R, sigma0);
      const double t = 8e4, X = s.front(t);
      // Simpson on int_0^X mv (sigma' - sigma0) dx
      const int n = 2000;
      double sum = 0.0;
      for (int i = 0; i <= n; ++i) {
        const double x = X * i / n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * s.mv * (s.effective_stress(x, t) - sigma0);
      }
      const double quad = sum * X / (3.0 * n);
      EXPECT_NEAR(s.settlement(t), quad, 1e-9 * std::abs(quad) + 1e-15) << R << " " << sigma0;
      // rate: d/dt of the settlement, and the water leaving the surface, mv cv du/dx(0)
      const double dt = 1e-3 * t;
      const double fd = (s.settlement(t + dt) - s.settlement(t - dt)) / (2 * dt);
      EXPECT_NEAR(s.settlement_rate(t), fd, 1e-6 * std::abs(fd));
      const double dx = 1e-6 * X;
      const double flux = s.mv * s.cv * s.excess_pore_pressure(dx, t) / dx;
      EXPECT_NEAR(s.settlement_rate(t), flux, 1e-5 * std::abs(flux));
    }
  }
}

TEST(ThawConsolidation, DegreeOfConsolidation) {
  for (double R : {0.1, 0.3, 1.0, 3.0, 10.0})
    EXPECT_NEAR(column_at(R).degree_of_consolidation(5e4), 1.0 / (1.0 + 2.0 * R * R), 1e-13);
  // drained limit and the settlement rate constant in time for sigma0 = 0
  EXPECT_NEAR(column_at(1e-4).degree_of_consolidation(5e4), 1.0, 1e-7);
  const ThawConsolidation s = column_at(1.0);
  EXPECT_NEAR(s.settlement_rate(1e3), s.settlement_rate(1e6), 1e-15);
  // a layer thinner than 2 sigma0 / gamma' has no positive drained settlement
  EXPECT_THROW(column_at(1.0, 1e6).degree_of_consolidation(1.0), std::domain_error);
}

TEST(ThawingSlope, HandValuesAndLimits) {
  // gamma'/gamma_sat 0.5, tan phi 0.5, tan beta 0.25, R 0.5: 0.5 * 2 / 1.5
  EXPECT_NEAR(fs_thawing_slope(1e4, 2e4, 0.5, 0.25, 0.5), 2.0 / 3.0, 1e-15);
  EXPECT_EQ(fs_thawing_slope(1e4, 2e4, 0.5, 0.25, 0.0), fs_drained_seepage(1e4, 2e4, 0.5, 0.25));
  EXPECT_NEAR(fs_drained_seepage(1e4, 2e4, 0.5, 0.25), 0.5 * fs_dry(0.5, 0.25), 1e-15);
  EXPECT_NEAR(fs_dry(0.5, 0.25), 2.0, 1e-15);
  EXPECT_LT(fs_thawing_slope(1e4, 2e4, 0.5, 0.25, 1e3), 1e-6);  // R -> inf
  double previous = 1e300;
  for (double R : {0.0, 0.3, 1.0, 3.0}) {
    const double fs = fs_thawing_slope(9.7e3, 19.5e3, 0.41, 0.2, R);
    EXPECT_LT(fs, previous);
    previous = fs;
  }
  EXPECT_THROW(fs_thawing_slope(2e4, 1e4, 0.5, 0.25, 0.5), std::invalid_argument);
  EXPECT_THROW(fs_thawing_slope(1e4, 2e4, 0.5, 0.25, -1.0), std::invalid_argument);
}

TEST(ThawingSlope, TransitionAngleGivesTheTargetFactorOfSafety) {
  for (double R : {0.0, 0.3, 1.0, 3.0}) {
    for (double target : {1.0, 1.15, 0.85}) {
      const double tb = transition_tan_beta(9.72e3, 19.52e3, 0.4108, R, target);
      EXPECT_NEAR(fs_thawing_slope(9.72e3, 19.52e3, 0.4108, tb, R), target, 1e-14);
    }
  }
  // by bisection on FS(beta) = 1, as the SPH study will do it
  double lo = 1e-3, hi = 1.5;
  for (int i = 0; i < 100; ++i) {
    const double m = 0.5 * (lo + hi);
    (fs_thawing_slope(9.72e3, 19.52e3, 0.4108, std::tan(m), 1.0) > 1.0 ? lo : hi) = m;
  }
  EXPECT_NEAR(std::tan(lo), transition_tan_beta(9.72e3, 19.52e3, 0.4108, 1.0), 1e-12);
}

TEST(FrictionFromM, StressStatesReproduceM) {
  const double M = 0.87;
  // triaxial compression sigma1 > sigma2 = sigma3 at sin phi: q/p = M
  const double sc = sin_phi_triaxial_compression(M);
  EXPECT_NEAR(sc, 2.61 / 6.87, 1e-15);
  const double s3 = 1.0, s1 = (1 + sc) / (1 - sc);
  EXPECT_NEAR(stress_ratio_q_over_p(s1, s3, s3), M, 1e-12);
  const double se = sin_phi_triaxial_extension(M), e1 = (1 + se) / (1 - se);
  EXPECT_NEAR(stress_ratio_q_over_p(e1, e1, 1.0), M, 1e-12);
  // plane strain with s2 = 0
  const double sp = sin_phi_plane_strain(M), p1 = (1 + sp) / (1 - sp);
  EXPECT_NEAR(stress_ratio_q_over_p(p1, 0.5 * (p1 + 1.0), 1.0), M, 1e-12);
  // for the circular cone: TC < PS < TE (the extension state is the most oblique of the three)
  EXPECT_GT(sp, sc);
  EXPECT_GT(se, sp);
  // simple shear with only tau: principal sigma_n +- tau, sigma_2 = sigma_n
  const double t = tan_phi_simple_shear(M);
  EXPECT_NEAR(stress_ratio_q_over_p(1.0 + t, 1.0, 1.0 - t), M, 1e-12);
  EXPECT_NEAR(t, sp, 1e-15);  // tan phi_slope = sin phi_ps
  EXPECT_NEAR(tan_from_sin(0.6), 0.75, 1e-15);
}

TEST(FrictionFromM, LowerBoundByBruteForce) {
  // Plane with sigma_n = 1 and shear tau; the slope-parallel normal stress 1 + a and the
  // out-of-plane 1 + b free: the largest tau with q/p <= M over a grid of (a, b).
  for (double M : {0.6, 0.87, 1.2}) {
    double best = 0.0;
    for (int i = 0; i <= 300; ++i) {
      for (int j = 0; j <= 300; ++j) {
        const double a = -0.5 + 3.0 * i / 300, b = -0.5 + 3.0 * j / 300;
        // largest tau for this (a, b): q/p increasing in tau, bisection
        double lo = 0.0, hi = 3.0;
        auto ratio = [&](double tau) {
          const double c = 1.0 + 0.5 * a, r = std::hypot(0.5 * a, tau);
          return stress_ratio_q_over_p(c + r, 1.0 + b, c - r);
        };
        if (ratio(0.0) > M) continue;
        for (int k = 0; k < 50; ++k) {
          const double m = 0.5 * (lo + hi);
          (ratio(m) > M ? hi : lo) = m;
        }
        best = std::max(best, lo);
      }
    }
    EXPECT_NEAR(best, tan_phi_lower_bound(M), 2e-3 * best) << "M " << M;
    EXPECT_GT(tan_phi_lower_bound(M), tan_phi_simple_shear(M));
  }
}
