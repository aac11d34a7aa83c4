// Suction, permeability, thermal properties, lambda(si), pc(si) and the yield function and its
// gradient against central finite differences of themselves.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/dual.hpp"
#include "casmf/model/flow.hpp"
#include "casmf/model/yield.hpp"
#include "casmf/relations/permeability.hpp"
#include "casmf/relations/suction.hpp"
#include "casmf/relations/thermal.hpp"
#include "helpers.hpp"

using namespace casmf;

TEST(Suction, ClausiusClapeyronAndItsDerivative) {
  ClausiusClapeyron cc;
  EXPECT_DOUBLE_EQ(cc.suction(274.0), 0.0);
  // -1 degC gives about 1.12 MPa
  EXPECT_NEAR(cc.suction(272.15), -3.34e5 * 917 * std::log(272.15 / 273.15), 1e-6);
  EXPECT_NEAR(cc.suction(272.15), 1.1233e6, 1e3);
  for (double T : {272.0, 268.15, 263.15}) {
    const double h = 1e-4;
    EXPECT_NEAR(cc.dsuction_dT(T), (cc.suction(T + h) - cc.suction(T - h)) / (2 * h),
                1e-7 * std::abs(cc.dsuction_dT(T)));
    EXPECT_NEAR(cc.temperature(cc.suction(T)), T, 1e-10);
  }
}

TEST(Permeability, DerivativesMatchFiniteDifferences) {
  Permeability k;
  k.k0 = 2.5e-8;
  k.e0_k = 0.667;
  k.Ck = 2.0;
  k.gl = 0.5;
  k.m = 0.5348;
  for (double Sr : {0.05, 0.3, 0.7, 0.95}) {
    for (double e : {0.5, 0.667, 0.9}) {
      const PermeabilityValue v = k.evaluate(Sr, e);
      const double h = 1e-6;
      const double dS = (k.evaluate(Sr + h, e).k - k.evaluate(Sr - h, e).k) / (2 * h);
      const double de = (k.evaluate(Sr, e + h).k - k.evaluate(Sr, e - h).k) / (2 * h);
      EXPECT_NEAR(v.dk_dSr, dS, 1e-6 * std::abs(dS) + 1e-22);
      EXPECT_NEAR(v.dk_de, de, 1e-6 * std::abs(de));
    }
  }
  EXPECT_NEAR(k.evaluate(1.0, k.e0_k).k, k.k0, 1e-20);  // saturated at the reference void ratio
  EXPECT_EQ(k.evaluate(0.0, 0.667).k, 0.0);
}

TEST(Thermal, ConductivityAndCapacityDerivatives) {
  ThermalProperties t;
  t.lambda_s = 4.8;
  for (ConductivityMixing mix : {ConductivityMixing::geometric, ConductivityMixing::arithmetic}) {
    t.mixing = mix;
    for (double Sr : {0.1, 0.5, 0.9}) {
      double dl = 0, dc = 0;
      const double n = 0.4, h = 1e-6;
      t.conductivity(n, Sr, &dl);
      t.heat_capacity(n, Sr, &dc);
      EXPECT_NEAR(dl, (t.conductivity(n, Sr + h) - t.conductivity(n, Sr - h)) / (2 * h),
                  1e-7 * std::abs(dl));
      EXPECT_NEAR(dc, (t.heat_capacity(n, Sr + h) - t.heat_capacity(n, Sr - h)) / (2 * h),
                  1e-6 * std::abs(dc));
    }
  }
  // geometric mean of eq. 30 at full saturation: lambda_s^(1-n) lambda_l^n
  t.mixing = ConductivityMixing::geometric;
  EXPECT_NEAR(t.conductivity(0.4, 1.0), std::pow(4.8, 0.6) * std::pow(0.6, 0.4), 1e-12);
  EXPECT_NEAR(t.phase_change_density(0.4, 1.0), 0.4 * 917.0, 1e-9);
}

TEST(Yield, LambdaPcAndYieldGradientsMatchFiniteDifferences) {
  const CasmfParams P = test::table("table1").params;
  using D = Dual<4>;
  for (double si : {0.0, 0.5e6, 2e6}) {
    const double h = 1.0;
    const D sd = D::variable(si, 0);
    const D lam = lambda_si(sd, P);
    const double fd_lam =
        (P.lambda_of(si + h) - P.lambda_of(std::max(si - h, 0.0))) / (si > 0 ? 2 * h : h);
    EXPECT_NEAR(lam.d[0], fd_lam, 1e-6 * std::abs(fd_lam) + 1e-14);
    auto pc = [&](double p0, double s) { return preconsolidation_pc(p0, P.lambda_of(s), P); };
    const D p0d = D::variable(0.65e6, 1);
    const D pcd = preconsolidation_pc(p0d, lambda_si(sd, P), P);
    EXPECT_NEAR(pcd.v, pc(0.65e6, si), 1e-9 * pcd.v);
    const double hp = 10.0;
    EXPECT_NEAR(pcd.d[1], (pc(0.65e6 + hp, si) - pc(0.65e6 - hp, si)) / (2 * hp), 1e-6 * pcd.d[1]);
    if (si > 0) {
      const double fd = (pc(0.65e6, si + h) - pc(0.65e6, si - h)) / (2 * h);
      EXPECT_NEAR(pcd.d[0], fd, 1e-5 * std::abs(fd));
      EXPECT_GT(pcd.v, 0.65e6);  // freezing enlarges the LC curve
    }
  }
  // yield function gradient
  for (double R : {1.0, 0.4}) {
    const double p = 3e5, q = 2e5, pc = 8e5, ps = 5e4;
    const D F = yield_function(D::variable(p, 0), D::variable(q, 1), D(pc), D(ps), D(R), P);
    const double h = 1.0;
    auto f = [&](double a, double b) { return yield_function(a, b, pc, ps, R, P); };
    EXPECT_NEAR(F.d[0], (f(p + h, q) - f(p - h, q)) / (2 * h), 1e-7 * std::abs(F.d[0]));
    EXPECT_NEAR(F.d[1], (f(p, q + h) - f(p, q - h)) / (2 * h), 1e-7 * std::abs(F.d[1]));
    // R from the state makes F_R vanish
    const double Rs = subloading_ratio(p, q, pc, ps, P);
    EXPECT_NEAR(yield_function(p, q, pc, ps, Rs, P), 0.0, 1e-13);
  }
}

TEST(Yield, RoweDilatancyVanishesOnTheShiftedCriticalStateLine) {
  const CasmfParams P = test::table("table1").params;
  const double ps = 1e5, p = 3e5;
  const double q = P.M * (p + ps);
  EXPECT_NEAR(lc_flow(q, p + ps, P).m_v, 0.0, 1e-14);
  EXPECT_GT(lc_flow(0.5 * q, p + ps, P).m_v, 0.0);  // contractive below the CSL
  EXPECT_LT(lc_flow(1.5 * q, p + ps, P).m_v, 0.0);  // dilative above
  // beyond the denominator's pole D stays finite (eta capped)
  EXPECT_TRUE(std::isfinite(lc_flow(1e3 * q, p + ps, P).m_v));
}
