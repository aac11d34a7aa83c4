// The implicit return mapping: quadratic Newton convergence, consistency after plastic steps,
// reductions to CASM and Original Cam-clay, objectivity, and agreement with the explicit
// reference integrator as the steps shrink.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

#include "casmf/explicit_reference.hpp"
#include "casmf/model/yield.hpp"
#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

namespace {
MaterialState frozen_start(const CasmfModel& m, double si, double p = 2e5) {
  return m.initial_state(-p * identity6(), 0.65e6, 1.2e6, 1.21, si);
}
double F_R_after(const CasmfModel& m, const StepResult& r) {
  const CasmfParams& P = m.params();
  const double ps = P.kt * r.si;
  return yield_function(mean_pressure(r.state.sig), deviatoric_q(r.state.sig),
                        m.pc(r.state.p0, r.si), ps, P.subloading ? r.state.R : 1.0, P);
}
}  // namespace

TEST(ReturnMapping, NewtonConvergesQuadratically) {
  const CasmfModel m(table("table1").params);
  const MaterialState s = frozen_start(m, 0.6e6);
  double trace[64];
  int n = 0;
  IntegrateOptions o;
  o.trace = trace;
  o.trace_count = &n;
  const StepResult r = m.integrate(s, at_suction(voigt(5e-3, 5e-3, -2e-2), 0.6e6), o);
  ASSERT_EQ(r.status, Status::plastic);
  ASSERT_GE(n, 4);
  std::printf("residual sequence:");
  for (int k = 0; k < n; ++k) std::printf(" %.3e", trace[k]);
  std::printf("\n");
  // Once in the asymptotic range, each residual is at most C times the square of the previous.
  int quadratic = 0;
  for (int k = 1; k < n; ++k)
    if (trace[k - 1] < 1e-2 && trace[k] > 1e-15)
      if (trace[k] <= 10.0 * trace[k - 1] * trace[k - 1]) ++quadratic;
  EXPECT_GE(quadratic, 1);
  EXPECT_LT(trace[n - 1], 1e-10);
}

TEST(ReturnMapping, PlasticStepsEndOnTheSubloadingSurface) {
  for (bool sub : {true, false}) {
    CasmfParams P = table("table1").params;
    P.subloading = sub;
    const CasmfModel m(P);
    MaterialState s = m.initial_state(-0.6e6 * identity6(), 0.62e6, 1.2e6, 1.21, 0.3e6);
    int plastic = 0;
    for (int k = 0; k < 200; ++k) {
      const StepResult r = m.integrate(s, at_suction(voigt(1e-4, 1e-4, -6e-4, 5e-5), 0.3e6));
      ASSERT_NE(r.status, Status::failed);
      if (r.status == Status::plastic) {
        ++plastic;
        EXPECT_LT(std::abs(F_R_after(m, r)), 1e-10) << "step " << k;
        EXPECT_LE(r.state.R, 1.0);
      }
      s = r.state;
    }
    EXPECT_GT(plastic, 150);
  }
}

// Without the tangent, Newton evaluates its last iterate in values only: the state, status and
// iteration count are those of the call with the tangent, to round-off.
TEST(ReturnMapping, StateWithoutTheTangentIsTheSame) {
  for (const char* t : {"table1", "table2", "table3", "table1 associated"}) {
    const std::string name(t);
    CasmfParams P = table(name.substr(0, 6)).params;
    if (name.size() > 6) P.flow_rule = FlowRule::associated;
    const CasmfModel m(P);
    const double si = 0.3e6;
    MaterialState s = m.initial_state(-0.6e6 * identity6(), 0.62e6, 0.35e6, 1.21, si);
    IntegrateOptions off;
    off.tangent = false;
    int plastic = 0, with_si = 0;
    for (int k = 0; k < 150; ++k) {
      // loading, and every third step cooling past s0 (LC and SI together)
      const double si1 = k % 3 == 2 ? std::max(si, s.s0) * 1.02 : si;
      const StepInput in = at_suction(voigt(1e-4, 1e-4, -6e-4, 5e-5 * (k % 7)), si, si1);
      const StepResult a = m.integrate(s, in);
      const StepResult b = m.integrate(s, in, off);
      ASSERT_NE(a.status, Status::failed) << t << " step " << k;
      EXPECT_EQ(a.status, b.status) << t << " step " << k;
      EXPECT_EQ(a.iterations, b.iterations) << t << " step " << k;
      const double scale = a.state.sig.cwiseAbs().maxCoeff() + m.pc(a.state.p0, si1);
      EXPECT_LT((a.state.sig - b.state.sig).cwiseAbs().maxCoeff(), 1e-12 * scale) << t << " " << k;
      EXPECT_NEAR(a.state.p0, b.state.p0, 1e-12 * a.state.p0);
      EXPECT_NEAR(a.state.s0, b.state.s0, 1e-12 * (a.state.s0 + kAtmosphere));
      EXPECT_NEAR(a.state.R, b.state.R, 1e-12);
      EXPECT_TRUE(b.tangent.isZero(0.0));
      if (a.status == Status::plastic) ++plastic;
      if (a.si_active && a.iterations > 0) ++with_si;
      s = a.state;
    }
    EXPECT_GT(plastic, 100) << t;
    EXPECT_GT(with_si, 10) << t;
  }
}

TEST(ReturnMapping, UnfrozenModelIsCasmWithSubloading) {
  // At si = 0 the frozen-soil parameters (Ki, kt, r, beta, kappa_s) have no effect.
  CasmfParams A = table("table1").params;
  CasmfParams B = A;
  B.Ki = 0.0;
  B.kt = 0.0;
  B.r = 0.95;
  B.beta = 1e-5;
  const CasmfModel ma(A), mb(B);
  EXPECT_DOUBLE_EQ(ma.pc(0.65e6, 0.0), 0.65e6);  // pc = p0* unfrozen
  MaterialState sa = frozen_start(ma, 0.0), sb = frozen_start(mb, 0.0);
  for (int k = 0; k < 100; ++k) {
    const StepInput in = at_suction(voigt(2e-4, 2e-4, -1e-3, 1e-4), 0.0);
    sa = ma.integrate(sa, in).state;
    sb = mb.integrate(sb, in).state;
  }
  EXPECT_LT((sa.sig - sb.sig).cwiseAbs().maxCoeff(), 1e-8 * sa.sig.cwiseAbs().maxCoeff());
  // and the surface is CASM's: (q/(M p))^n + ln(p/pc)/ln(rc)
  const double p = mean_pressure(sa.sig), q = deviatoric_q(sa.sig);
  const double casm = std::pow(q / (A.M * p), A.nc) + std::log(p / (sa.R * sa.p0)) / std::log(A.rc);
  EXPECT_NEAR(casm, 0.0, 1e-10);
}

namespace {
CasmfParams occ() {
  CasmfParams P = table("table1").params;
  P.nc = 1.0;
  P.rc = std::exp(1.0);
  P.flow_rule = FlowRule::associated;
  P.subloading = false;
  P.Ki = 0.0;
  P.p_min = 1.0;
  return P;
}
}  // namespace

TEST(ReturnMapping, OriginalCamClayIsotropicCompressionFollowsTheNcl) {
  // On the NCL of OCC, p_{n+1} = p_n exp(v d_eps_v / lambda) for any step size.
  const CasmfParams P = occ();
  const CasmfModel m(P);
  // yield surface: q/(M p) + ln(p/pc) exactly
  const double F = yield_function(3e5, 1e5, 5e5, 0.0, 1.0, P);
  EXPECT_NEAR(F, 1e5 / (P.M * 3e5) + std::log(3e5 / 5e5), 1e-15);
  MaterialState s = m.initial_state(-3e5 * identity6(), 3e5, 1e6, 1.2, 0.0);
  for (double dev : {1e-3, 1e-2, 5e-2}) {
    const double v = 1.0 + s.e, pn = mean_pressure(s.sig);
    const StepResult r = m.integrate(s, at_suction(-dev / 3.0 * identity6(), 0.0));
    ASSERT_EQ(r.status, Status::plastic);
    EXPECT_NEAR(mean_pressure(r.state.sig), pn * std::exp(v * dev / P.lambda0), 1e-9 * pn);
    EXPECT_NEAR(r.state.p0, mean_pressure(r.state.sig), 1e-9 * pn);
    s = r.state;
  }
}

TEST(ReturnMapping, OriginalCamClayUndrainedPathIsTheClosedForm) {
  // Undrained from a normally consolidated state: q = -M p lambda/(lambda-kappa) ln(p/p_n),
  // ending at p_cs = p_n exp(-(lambda-kappa)/lambda). Exact for any step under our step laws.
  const CasmfParams P = occ();
  const CasmfModel m(P);
  const double p_n = 4e5;
  MaterialState s = m.initial_state(-p_n * identity6(), p_n, 1e6, 1.2, 0.0);
  const double L = P.lambda0, k = P.kappa;
  double max_err = 0;
  for (int step = 0; step < 400; ++step) {
    const StepResult r = m.integrate(s, at_suction(voigt(5e-4, 5e-4, -1e-3), 0.0));
    ASSERT_NE(r.status, Status::failed);
    s = r.state;
    const double p = mean_pressure(s.sig), q = deviatoric_q(s.sig);
    const double q_cf = -P.M * p * L / (L - k) * std::log(p / p_n);
    max_err = std::max(max_err, std::abs(q - q_cf) / p_n);
  }
  EXPECT_LT(max_err, 1e-9);
  EXPECT_NEAR(mean_pressure(s.sig), p_n * std::exp(-(L - k) / L), 1e-3 * p_n);
  EXPECT_NEAR(deviatoric_q(s.sig) / mean_pressure(s.sig), P.M, 1e-3);
}

TEST(ReturnMapping, ObjectivityOfStressAndTangent) {
  const CasmfModel m(table("table1").params);
  MaterialState s = frozen_start(m, 0.5e6);
  s = m.integrate(s, at_suction(voigt(3e-4, 1e-4, -9e-4, 2e-4, -1e-4, 5e-5), 0.5e6)).state;
  const StepInput in = at_suction(voigt(2e-4, -1e-4, -8e-4, 1e-4, 3e-5, -6e-5), 0.5e6);
  const Eigen::Matrix3d Q =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  auto rot = [&](const Vec6& a) { return from_matrix(Q * to_matrix(a) * Q.transpose()); };
  MaterialState sr = s;
  sr.sig = rot(s.sig);
  StepInput inr = in;
  inr.deps = rot(in.deps);
  const StepResult a = m.integrate(s, in), b = m.integrate(sr, inr);
  ASSERT_EQ(a.status, Status::plastic);
  EXPECT_LT((rot(a.state.sig) - b.state.sig).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(a.state.p0, b.state.p0, 1e-8 * a.state.p0);
  // tangent: C' (Q d Q^T) = Q (C d) Q^T for any perturbation d
  for (int k = 0; k < 3; ++k) {
    const Vec6 d = Vec6::Random();
    // tensor-component Voigt: a perturbation's shear entries enter C once per component
    const Vec6 lhs = b.tangent * rot(d), rhs = rot(a.tangent * d);
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-7 * rhs.cwiseAbs().maxCoeff());
  }
}

TEST(ReturnMapping, ConvergesToTheExplicitReference) {
  // Drained-like strain path at -1 degC: implicit with n steps against the explicit reference
  // at tolerance 1e-10; the error falls at least in proportion to the step size.
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double T = 273.15 - 1.0, si = m.suction(T);
  const MaterialState s0 = frozen_start(m, si, 1e5);
  const Vec6 total = voigt(0.01, 0.01, -0.05, 0.002);
  StepInput all;
  all.deps = total;
  all.T_n = all.T_np1 = T;
  ExplicitOptions eo;
  eo.tolerance = 1e-10;
  const ExplicitResult ref = integrate_explicit(P, s0, all, eo);
  ASSERT_TRUE(ref.ok);
  double prev = 0;
  for (int n : {25, 50, 100, 200, 400}) {
    const MaterialState s = run(m, s0, total / n, n, T);
    const double err =
        (s.sig - ref.state.sig).cwiseAbs().maxCoeff() / ref.state.sig.cwiseAbs().maxCoeff();
    std::printf("n = %4d  relative stress error %.3e\n", n, err);
    if (prev > 0) {
      EXPECT_GT(prev / err, 1.8) << "n = " << n;
    }
    prev = err;
  }
  EXPECT_LT(prev, 2e-3);
}

TEST(ReturnMapping, InitialStatesAreChecked) {
  const CasmfModel m(table("table1").params);
  // outside the reference surface
  EXPECT_THROW(m.initial_state(-2e6 * identity6(), 0.65e6, 1.2e6, 1.21, 0.0), ParameterError);
  // tension beyond ps
  EXPECT_THROW(m.initial_state(1e5 * identity6(), 0.65e6, 1.2e6, 1.21, 0.5e6), ParameterError);
  // suction above the SI threshold: s0 is the largest suction seen
  try {
    m.initial_state(-1e5 * identity6(), 0.65e6, 1.2e6, 1.21, 3.4e6);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_EQ(e.key(), "initial.s0");
  }
}
