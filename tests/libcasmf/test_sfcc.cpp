// Freezing curves against central finite differences of themselves.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/relations/sfcc.hpp"

using namespace casmf;

namespace {
double fd_si(const FreezingCurve& c, double si) {
  const double h = 1e-5 * si;
  return (c.from_suction(si + h).Sr - c.from_suction(si - h).Sr) / (2 * h);
}
double fd_T(const FreezingCurve& c, double T) {
  const double h = 1e-5;
  return (c.from_temperature(T + h).Sr - c.from_temperature(T - h).Sr) / (2 * h);
}
FreezingCurve vg(double ga, double gn, double gc, double Simax) {
  FreezingCurve c;
  c.type = SfccType::van_genuchten;
  c.ga = ga;
  c.gn = gn;
  c.gc = gc;
  c.Simax = Simax;
  return c;
}
}  // namespace

TEST(Sfcc, VanGenuchtenDerivativesMatchFiniteDifferences) {
  for (const FreezingCurve& c : {vg(3.33e-6, 1.25, 0.85, 1.0), vg(3.33e-6, 0.75, 0.85, 1.0),
                                 vg(1.2e-5, 2.15, 0.5348, 0.985), vg(1e-7, 2.5, 8.0, 1.0)}) {
    for (double si : {1e3, 1e5, 1.2e6, 5e6, 2e7}) {
      const double d = c.from_suction(si).dSr;
      // FD round-off is about 1e-16 / h, h = 1e-5 si
      EXPECT_NEAR(d, fd_si(c, si), 1e-6 * std::abs(d) + 1e-15 / (1e-5 * si)) << "si " << si;
    }
    for (double TC : {-0.05, -1.0, -3.0, -10.0}) {
      const double T = 273.15 + TC;
      const double d = c.from_temperature(T).dSr;
      EXPECT_NEAR(d, fd_T(c, T), 1e-5 * std::abs(d) + 1e-10) << "T " << TC;
    }
  }
}

TEST(Sfcc, VanGenuchtenLimits) {
  const FreezingCurve c = vg(1.2e-5, 2.15, 0.5348, 0.985);
  EXPECT_DOUBLE_EQ(c.from_suction(0.0).Sr, 1.0);
  EXPECT_NEAR(c.from_suction(1e12).Sr, 1.0 - 0.985, 1e-6);  // ice saturation tends to Simax
  EXPECT_DOUBLE_EQ(c.from_temperature(274.0).Sr, 1.0);
  EXPECT_DOUBLE_EQ(c.from_temperature(274.0).dSr, 0.0);
}

TEST(Sfcc, SmallExponentHasFiniteSlopeAtZeroSuction) {
  const FreezingCurve c = vg(3.33e-6, 0.75, 0.85, 1.0);  // Table 2: gn < 1
  for (double si : {0.0, 1e-6, 0.5}) EXPECT_TRUE(std::isfinite(c.from_suction(si).dSr));
  EXPECT_TRUE(std::isfinite(c.from_temperature(273.15 - 1e-9).dSr));
}

TEST(Sfcc, TemperatureCurvesAndTheirSuctionForm) {
  FreezingCurve e;
  e.type = SfccType::exponential;
  e.W = 0.5;
  e.Sres = 0.1;
  FreezingCurve l;
  l.type = SfccType::linear;
  l.Tm = 273.15 - 2.0;
  l.Sres = 0.05;
  for (const FreezingCurve& c : {e, l}) {
    for (double TC : {-0.3, -0.9, -1.7}) {
      const double T = 273.15 + TC;
      EXPECT_NEAR(c.from_temperature(T).dSr, fd_T(c, T), 1e-6);
      const double si = c.cc.suction(T);
      EXPECT_NEAR(c.from_suction(si).Sr, c.from_temperature(T).Sr, 1e-12);
      EXPECT_NEAR(c.from_suction(si).dSr, fd_si(c, si), 1e-6 * std::abs(c.from_suction(si).dSr));
    }
  }
  EXPECT_DOUBLE_EQ(l.from_temperature(273.15 - 5).Sr, 0.05);
  EXPECT_DOUBLE_EQ(l.from_temperature(273.15 + 1).Sr, 1.0);
}

TEST(Sfcc, FixedCurve) {
  FreezingCurve c;
  c.type = SfccType::fixed;
  c.Sr_fixed = 0.55;
  EXPECT_DOUBLE_EQ(c.from_suction(2.4e6).Sr, 0.55);
  EXPECT_DOUBLE_EQ(c.from_suction(2.4e6).dSr, 0.0);
}
