// The closed-form consolidation references (Terzaghi with storage, the thermo-elastic column)
// against the classic degree of consolidation, quadrature of their own pressure, and
// independent Crank-Nicolson finite differences of the same equations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "casmf/sph/verification/consolidation_reference.hpp"

using namespace casmf::sph;

namespace {

constexpr double kPi = std::numbers::pi;

// Nodes y_i = i h, i = 0..N, of du/dt = D u'' + source: u'(0) = 0 by a mirror node, u_N held.
class ColumnFD {
 public:
  ColumnFD(double L, int N, double D, double u_inside, double u_top)
      : N_(N), h_(L / N), D_(D), u_(N + 1, u_inside) {
    u_[N] = u_top;
  }
  // One theta-scheme step (th = 0.5 Crank-Nicolson, 1 backward Euler); `added` is the source
  // integrated over the step, per node.
  void step(double dt, double th, const std::vector<double>* added = nullptr) {
    const int n = N_;
    const double r = D_ * dt / (h_ * h_);
    std::vector<double> a(n, -th * r), b(n, 1.0 + 2.0 * th * r), c(n, -th * r), d(n);
    c[0] = -2.0 * th * r;  // mirror node u_{-1} = u_1
    for (int i = 0; i < n; ++i) {
      const double left = i == 0 ? u_[1] : u_[i - 1];
      d[i] = u_[i] + (1.0 - th) * r * (left - 2.0 * u_[i] + u_[i + 1]);
      if (added) d[i] += (*added)[i];
    }
    d[n - 1] += th * r * u_[n];  // held top value at the new level
    for (int i = 1; i < n; ++i) {
      const double m = a[i] / b[i - 1];
      b[i] -= m * c[i - 1];
      d[i] -= m * d[i - 1];
    }
    u_[n - 1] = d[n - 1] / b[n - 1];
    for (int i = n - 2; i >= 0; --i) u_[i] = (d[i] - c[i] * u_[i + 1]) / b[i];
  }
  const std::vector<double>& u() const { return u_; }
  double y(int i) const { return i * h_; }

 private:
  int N_;
  double h_, D_;
  std::vector<double> u_;
};

// Rannacher start: the first two steps as four backward-Euler half steps damp the
// discontinuity at the top, Crank-Nicolson after.
template <class Step>
void march(int steps, double dt, int& done, Step step) {
  for (; done < steps; ++done) {
    if (done < 2) {
      step(0.5 * dt, 1.0);
      step(0.5 * dt, 1.0);
    } else {
      step(dt, 0.5);
    }
  }
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2e", v);
  return b;
}

double simpson(const std::function<double(double)>& f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

TerzaghiSpec compressible() {
  TerzaghiSpec s;
  s.L = 2.0;
  s.q = 1e4;
  s.E = 1e7;
  s.nu = 0.3;
  s.k = 1e-8;
  s.n = 0.4;
  s.Kl = 1e7;  // soft water, so that the storage matters
  return s;
}

}  // namespace

TEST(ConsolidationUnitColumn, SeriesAndImagesAgree) {
  double worst = 0.0;
  for (double T : {1e-3, 5e-3, 1e-2, 5e-2})
    for (double z : {0.0, 0.01, 0.3, 0.7, 1.0}) {
      const UnitColumn s = unit_column_series(z, T), i = unit_column_images(z, T);
      worst = std::max({worst, std::abs(s.f - i.f), std::abs(s.F - i.F)});
    }
  EXPECT_LT(worst, 1e-12);
  RecordProperty("series_minus_images", sci(worst));
}

TEST(ConsolidationTerzaghi, DegreeMatchesClassicValues) {
  // 30-digit sums of the same series (mpmath) and the short- and long-time asymptotes.
  EXPECT_NEAR(terzaghi_degree(0.1), 0.356823400452454, 1e-13);
  EXPECT_NEAR(terzaghi_degree(0.5), 0.763950330743849, 1e-13);
  EXPECT_NEAR(1.0 - unit_column_series(0.0, 1e-3).F, std::sqrt(4e-3 / kPi), 1e-6);
  const double Tv = 2.0;
  EXPECT_NEAR(terzaghi_degree(Tv), 1.0 - 8.0 / (kPi * kPi) * std::exp(-kPi * kPi * Tv / 4.0), 1e-9);
}

TEST(ConsolidationTerzaghi, StartAndDrainedTop) {
  for (double Kl : {0.0, 1e7}) {
    TerzaghiSpec s = compressible();
    s.Kl = Kl;
    const Terzaghi tz(s);
    const double p0 = tz.B() * s.q;
    EXPECT_NEAR(tz.pl(0.5 * s.L, 0.0), p0, 1e-12 * s.q);
    EXPECT_NEAR(tz.pl(0.5 * s.L, tz.time_for_Tv(1e-6)), p0, 1e-12 * s.q);
    EXPECT_NEAR(tz.pl(0.0, tz.time_for_Tv(1e-3)), p0, 1e-12 * s.q);
    for (double Tv : {1e-4, 0.05, 1.0})
      EXPECT_NEAR(tz.pl(s.L, tz.time_for_Tv(Tv)), 0.0, 1e-12 * s.q);
    // instantaneous settlement: the skeleton carries q - p0 at once
    EXPECT_NEAR(tz.uy(s.L, 0.0), -(s.q - p0) * s.L / tz.M(), 1e-12 * s.q * s.L / tz.M());
  }
  const Terzaghi rigid(TerzaghiSpec{}), soft(compressible());
  EXPECT_DOUBLE_EQ(rigid.B(), 1.0);
  EXPECT_LT(soft.B(), 0.7);
  TerzaghiSpec stiff = compressible();
  stiff.Kl = 0.0;
  EXPECT_LT(soft.c_v(), 0.7 * Terzaghi(stiff).c_v());
}

TEST(ConsolidationTerzaghi, SettlementIsTheIntegralOfStrain) {
  const TerzaghiSpec s = compressible();
  const Terzaghi tz(s);
  const double scale = s.q * s.L / tz.M();
  for (double Tv : {0.05, 0.5}) {
    const double t = tz.time_for_Tv(Tv);
    auto eps = [&](double y) { return -(s.q - tz.pl(y, t)) / tz.M(); };
    for (double y : {0.3 * s.L, s.L})
      EXPECT_NEAR(tz.uy(y, t), simpson(eps, 0.0, y, 2000), 1e-10 * scale) << Tv << " " << y;
    // the top settles by the instantaneous part plus U of the consolidation part
    EXPECT_NEAR(tz.uy(s.L, t), -scale * (1.0 - tz.B() * (1.0 - tz.degree(t))), 1e-12 * scale);
  }
}

TEST(ConsolidationTerzaghi, CompressibleWaterAgainstCrankNicolson) {
  const TerzaghiSpec s = compressible();
  const Terzaghi tz(s);
  const int N = 400;
  const double dTv = 1e-4, dt = tz.time_for_Tv(dTv);
  ColumnFD fd(s.L, N, tz.c_v(), tz.B() * s.q, 0.0);
  int done = 0;
  for (double Tv : {0.05, 0.2, 1.0}) {
    march(int(std::lround(Tv / dTv)), dt, done, [&](double h, double th) { fd.step(h, th); });
    double e = 0.0;
    for (int i = 0; i <= N; ++i)
      e = std::max(e, std::abs(fd.u()[i] - tz.pl(fd.y(i), tz.time_for_Tv(Tv))));
    EXPECT_LT(e / s.q, 1e-4) << "Tv = " << Tv;
    RecordProperty("pl_error_over_q_Tv" + std::to_string(Tv), sci(e / s.q));
  }
}

namespace {

// Heat and pore pressure by Crank-Nicolson, the pressure forced by -K beta dtheta / (M S) over
// each step (storage S = 1/M + n/Kl written here from the spec, not taken from the class);
// uy by the trapezoid rule on the strain.
double storage_of(const ThermoelasticSpec& s, double M) {
  return 1.0 / M + (s.Kl > 0.0 ? s.n / s.Kl : 0.0);
}

struct CoupledFD {
  const Thermoelastic& te;
  int N;
  double S;
  ColumnFD heat, water;
  CoupledFD(const Thermoelastic& m, int cells)
      : te(m),
        N(cells),
        S(storage_of(m.spec(), m.M())),
        heat(m.spec().L, cells, m.kappa(), 0.0, m.spec().dT0),
        water(m.spec().L, cells, m.spec().k / (m.spec().gamma_w * S), m.spec().q / (m.M() * S),
              0.0) {}
  void step(double dt, double th) {
    const std::vector<double> before = heat.u();
    heat.step(dt, th);
    std::vector<double> src(N);
    for (int i = 0; i < N; ++i)
      src[i] = -te.K() * te.spec().beta * (heat.u()[i] - before[i]) / (te.M() * S);
    water.step(dt, th, &src);
  }
  std::vector<double> uy() const {
    std::vector<double> u(N + 1, 0.0);
    auto eps = [&](int i) {
      return (water.u()[i] - te.spec().q + te.K() * te.spec().beta * heat.u()[i]) / te.M();
    };
    for (int i = 1; i <= N; ++i) u[i] = u[i - 1] + 0.5 * (eps(i - 1) + eps(i)) * te.spec().L / N;
    return u;
  }
};

}  // namespace

TEST(ConsolidationThermoelastic, AgainstCoupledCrankNicolson) {
  // incompressible water, and the storage of a compressible one (Kl = n M: B = 1/2)
  for (const double Kl_over_nM : {0.0, 1.0}) {
    ThermoelasticSpec s;
    s.Kl = Kl_over_nM * s.n * Thermoelastic(s).M();
    const Thermoelastic te(s);
    const int N = 400;
    const double dTv = 1e-4, dt = te.time_for_Tv(dTv);
    CoupledFD fd(te, N);
    int done = 0;
    for (double Tv : {0.1, 1.0, 5.0}) {
      march(int(std::lround(Tv / dTv)), dt, done, [&](double h, double th) { fd.step(h, th); });
      const double t = te.time_for_Tv(Tv);
      const std::vector<double> u = fd.uy();
      double eT = 0.0, ep = 0.0, eu = 0.0, umax = 0.0;
      for (int i = 0; i <= N; ++i) {
        const double y = fd.heat.y(i);
        eT = std::max(eT, std::abs(fd.heat.u()[i] - te.theta(y, t)));
        ep = std::max(ep, std::abs(fd.water.u()[i] - te.pl(y, t)));
        eu = std::max(eu, std::abs(u[i] - te.uy(y, t)));
        umax = std::max(umax, std::abs(te.uy(y, t)));
      }
      EXPECT_LT(eT / s.dT0, 1e-4) << "Tv = " << Tv << ", Kl = " << s.Kl;
      EXPECT_LT(ep / s.q, 1e-4) << "Tv = " << Tv << ", Kl = " << s.Kl;
      EXPECT_LT(eu / umax, 1e-3) << "Tv = " << Tv << ", Kl = " << s.Kl;
      const std::string at = "_Tv" + std::to_string(Tv) + (s.Kl > 0.0 ? "_storage" : "");
      RecordProperty("theta_error_over_dT0" + at, sci(eT / s.dT0));
      RecordProperty("pl_error_over_q" + at, sci(ep / s.q));
      RecordProperty("uy_error_over_max_uy" + at, sci(eu / umax));
    }
  }
}

TEST(ConsolidationThermoelastic, EqualDiffusivitiesAreContinuous) {
  // C = 1 makes kappa == c_v bit for bit, so the limit branch x e^{-x} is taken.
  ThermoelasticSpec s;
  s.C = 1.0;
  s.lambda = Thermoelastic(s).c_v();
  const Thermoelastic eq(s);
  ASSERT_EQ(eq.kappa(), eq.c_v());
  ThermoelasticSpec lo = s, hi = s;
  lo.lambda *= 1.0 - 1e-6;
  hi.lambda *= 1.0 + 1e-6;
  const Thermoelastic a(lo), b(hi);
  const double umax = (s.q + a.K() * s.beta * s.dT0) * s.L / a.M();
  for (double Tv : {0.01, 0.1, 1.0})
    for (double y : {0.0, 0.5 * s.L, 0.9 * s.L}) {
      const double t = eq.time_for_Tv(Tv);
      // both sides within O(1e-6); their mean within O(1e-12)
      EXPECT_NEAR(eq.pl(y, t), a.pl(y, t), 1e-5 * s.q);
      EXPECT_NEAR(eq.pl(y, t), b.pl(y, t), 1e-5 * s.q);
      EXPECT_NEAR(eq.pl(y, t), 0.5 * (a.pl(y, t) + b.pl(y, t)), 1e-9 * s.q);
      EXPECT_NEAR(eq.uy(y, t), 0.5 * (a.uy(y, t) + b.uy(y, t)), 1e-9 * umax);
    }
}

TEST(ConsolidationThermoelastic, StartAndLongTimeLimits) {
  const ThermoelasticSpec s;
  const Thermoelastic te(s);
  EXPECT_DOUBLE_EQ(te.pl(0.5 * s.L, 0.0), s.q);
  EXPECT_DOUBLE_EQ(te.uy(s.L, 0.0), 0.0);
  const double t0 = te.time_for_Tv(1e-6);
  EXPECT_NEAR(te.pl(0.5 * s.L, t0), s.q, 1e-12 * s.q);
  EXPECT_NEAR(te.pl(s.L, te.time_for_Tv(0.3)), 0.0, 1e-12 * s.q);
  const double t = te.time_for_Tv(500.0);  // kappa t / L^2 ~ 49
  const double u_end = (-s.q + te.K() * s.beta * s.dT0) * s.L / te.M();
  for (double y : {0.0, 0.5 * s.L}) {
    EXPECT_NEAR(te.pl(y, t), 0.0, 1e-12 * s.q);
    EXPECT_NEAR(te.theta(y, t), s.dT0, 1e-12 * s.dT0);
  }
  EXPECT_NEAR(te.uy(s.L, t), u_end, 1e-12 * std::abs(u_end));
  EXPECT_NEAR(te.uy(0.5 * s.L, t), 0.5 * u_end, 1e-12 * std::abs(u_end));
}
