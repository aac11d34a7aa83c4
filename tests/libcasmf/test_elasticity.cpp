// The elastic law over a step: closed form reproduced to round-off, first-order convergence of
// many small steps to the rate form, and the stiffness floor.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/model/elasticity.hpp"
#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

TEST(Elasticity, OneStepReproducesTheClosedForm) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double si = 0.8e6;  // frozen, below s0
  MaterialState s = m.initial_state(-4e5 * identity6(), 0.65e6, 1.2e6, 1.21, si);
  s.R = 1.0;  // unloading from a state whose subloading surface is the reference one
  StepInput in;
  in.prescribed_suction = true;
  in.si_n = in.si_np1 = si;
  in.deps = voigt(2e-3, 1.5e-3, 1e-3, 4e-4, 0, 0);  // expansion: elastic
  const StepResult r = m.integrate(s, in);
  ASSERT_EQ(r.status, Status::elastic);
  const double v = 1.0 + s.e, Sr = m.saturation(si);
  const double c = P.kappa * (1.0 - Sr) * P.Ki / v;
  const double dev = -(2e-3 + 1.5e-3 + 1e-3);
  const double p_exact = (4e5 + c) * std::exp(v * dev / P.kappa) - c;
  EXPECT_NEAR(mean_pressure(r.state.sig), p_exact, 1e-12 * p_exact);
  const double Ksec = (p_exact - 4e5) / dev;
  const double G = P.shear_factor() * Ksec;
  const Vec6 s_exact = 2.0 * G * deviator(in.deps);
  EXPECT_LT((deviator(r.state.sig) - s_exact).cwiseAbs().maxCoeff(), 1e-9 * std::abs(s_exact[3]));
  EXPECT_NEAR(r.state.e, v * std::exp(-dev) - 1.0, 1e-15);
}

TEST(Elasticity, ManySmallStepsConvergeAtFirstOrderToTheRateForm) {
  // Rate form of the isotropic elastic law with v and Sr varying along a freezing path at
  // constant strain: dp = K(p, Sr(si), v) d eps_v^e. Reference: the same ODE with RK4 at 1e5
  // steps. The step law freezes v at its start and Sr at its end: first order.
  CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double e0 = 1.21;
  const double total = -0.02;  // volumetric expansion (elastic unloading), compression +
  const double si0 = 0.1e6, si1 = 1.0e6;
  auto K = [&](double p, double si, double v) {
    return tangent_bulk_modulus(p, m.saturation(si), v, P);
  };
  double p = 5e5, v = 1 + e0;
  const int Nref = 100000;
  for (int k = 0; k < Nref; ++k) {
    const double h = total / Nref, ds = (si1 - si0) / Nref, s = si0 + k * ds;
    auto f = [&](double pp, double ss, double vv) { return K(pp, ss, vv) * h; };
    const double k1 = f(p, s, v), k2 = f(p + 0.5 * k1, s + 0.5 * ds, v * std::exp(-0.5 * h));
    const double k3 = f(p + 0.5 * k2, s + 0.5 * ds, v * std::exp(-0.5 * h));
    const double k4 = f(p + k3, s + ds, v * std::exp(-h));
    p += (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
    v *= std::exp(-h);
  }
  const double p_ref = p;
  double prev = 0;
  for (int n : {10, 20, 40, 80, 160}) {
    MaterialState s = m.initial_state(-5e5 * identity6(), 0.65e6, 1.2e6, e0, si0);
    s.R = 1.0;
    StepInput in;
    in.deps = -total / 3.0 / n * identity6();
    in.prescribed_suction = true;
    for (int k = 0; k < n; ++k) {
      in.si_n = si0 + (si1 - si0) * k / n;
      in.si_np1 = si0 + (si1 - si0) * (k + 1) / n;
      const StepResult r = m.integrate(s, in);
      ASSERT_EQ(r.status, Status::elastic);
      s = r.state;
    }
    const double err = std::abs(mean_pressure(s.sig) - p_ref) / p_ref;
    if (prev > 0) {
      const double order = std::log2(prev / err);
      EXPECT_GT(order, 0.9) << "n = " << n;
      EXPECT_LT(order, 1.1) << "n = " << n;
    }
    prev = err;
  }
}

TEST(Elasticity, StiffnessFloorBelowPmin) {
  const CasmfParams P = table("table1").params;
  // from 5 kPa into tension: the kappa term is frozen at p_min = 1 kPa
  const double v = 2.21, Sr = 1.0, pn = 5e3;
  const double eps1 = elastic_strain_to(pn, P.p_min, Sr, v, P);
  EXPECT_NEAR(elastic_step(pn, eps1, Sr, v, P).p, P.p_min, 1e-9);
  const double Kmin = v * P.p_min / P.kappa;
  const ElasticStep<double> r = elastic_step(pn, eps1 - 1e-3, Sr, v, P);
  EXPECT_NEAR(r.p, P.p_min - Kmin * 1e-3, 1e-9);  // linear below the floor
  EXPECT_NEAR(elastic_strain_to(pn, r.p, Sr, v, P), eps1 - 1e-3, 1e-15);
  // and back up: the inverse is consistent across the floor
  const ElasticStep<double> up = elastic_step(r.p, 2e-3, Sr, v, P);
  EXPECT_NEAR(elastic_strain_to(r.p, up.p, Sr, v, P), 2e-3, 1e-14);
  EXPECT_GT(r.K_sec, 0.0);
}

// IntegrateOptions::elastic_only: on a step that integrate finds elastic, the same stress,
// tangent and void ratio; on a step that would yield (compression far past p0*), still the
// elastic law, with p0*, s0 and R unchanged.
TEST(Elasticity, ElasticOnlyMatchesIntegrateOnAnElasticStepAndNeverYields) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double si = 0.8e6;
  MaterialState s = m.initial_state(-4e5 * identity6(), 0.65e6, 1.2e6, 1.21, si);
  StepInput in;
  in.prescribed_suction = true;
  in.si_n = in.si_np1 = si;
  in.deps = voigt(2e-3, 1.5e-3, 1e-3, 4e-4, 0, 0);
  IntegrateOptions eo;
  eo.elastic_only = true;
  const StepResult full = m.integrate(s, in), el = m.integrate(s, in, eo);
  ASSERT_EQ(full.status, Status::elastic);
  ASSERT_EQ(el.status, Status::elastic);
  EXPECT_LT((full.state.sig - el.state.sig).cwiseAbs().maxCoeff(), 1e-9 * 4e5);
  EXPECT_LT((full.tangent - el.tangent).cwiseAbs().maxCoeff(), 1e-9 * full.tangent.norm());
  EXPECT_DOUBLE_EQ(full.state.e, el.state.e);
  // a compression that the full law meets with plastic flow
  in.deps = voigt(-2e-2, -2e-2, -2e-2, 0, 0, 0);
  const StepResult fp = m.integrate(s, in), ep = m.integrate(s, in, eo);
  ASSERT_NE(fp.status, Status::elastic);
  ASSERT_EQ(ep.status, Status::elastic);
  EXPECT_EQ(ep.state.p0, s.p0);
  EXPECT_EQ(ep.state.R, s.R);
  EXPECT_EQ(ep.state.ev_p, 0.0);
  const double v = 1.0 + s.e, Sr = m.saturation(si);
  const double c = P.kappa * (1.0 - Sr) * P.Ki / v;
  const double p_exact = (4e5 + c) * std::exp(v * 6e-2 / P.kappa) - c;
  EXPECT_NEAR(mean_pressure(ep.state.sig), p_exact, 1e-10 * p_exact);
}
