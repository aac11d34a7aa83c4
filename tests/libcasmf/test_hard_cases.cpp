// Hard cases: each ends converged, sub-stepped or with a failure status, never NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

namespace {
bool finite(const StepResult& r) {
  return r.state.sig.allFinite() && std::isfinite(r.state.p0) && std::isfinite(r.state.s0) &&
         std::isfinite(r.state.R) && std::isfinite(r.state.e) && r.tangent.allFinite();
}
void expect_sane(const StepResult& r, const char* what) {
  EXPECT_TRUE(finite(r)) << what;
  EXPECT_NE(r.status, Status::failed) << what;
  EXPECT_LE(r.state.R, 1.0 + 1e-12) << what;
  EXPECT_GT(r.state.R, 0.0) << what;
}
}  // namespace

TEST(HardCases, TrialInTensionBeyondPs) {
  const CasmfModel m(table("table1").params);
  const double si = 1e6;
  const MaterialState s = m.initial_state(-5e4 * identity6(), 0.65e6, 1.2e6, 1.21, si);
  const StepResult r = m.integrate(s, at_suction(voigt(0.02, 0.02, 0.02), si, si));
  expect_sane(r, "tension");
  EXPECT_EQ(r.status, Status::apex);
  EXPECT_NEAR(mean_pressure(r.state.sig), -m.params().kt * si, 1e-6);
  EXPECT_NEAR(deviatoric_q(r.state.sig), 0.0, 1e-9);
  // and the next compressive step starts from the apex without trouble
  const StepResult r2 = m.integrate(r.state, at_suction(voigt(-1e-3, -1e-3, -2e-3), si, si));
  expect_sane(r2, "after apex");
}

TEST(HardCases, SuddenThawAtHighDeviatoricStress) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double T0 = 273.15 - 10.0, T1 = 273.15 - 0.01;
  const double si0 = m.suction(T0);
  MaterialState s = m.initial_state(-0.5e6 * identity6(), 0.65e6, si0, 1.21, si0);
  StepInput in;
  in.T_n = in.T_np1 = T0;
  in.deps = voigt(5e-4, 5e-4, -1e-3);                          // isochoric shearing builds up q
  for (int k = 0; k < 100; ++k) s = m.integrate(s, in).state;  // high q while frozen
  ASSERT_GT(deviatoric_q(s.sig), 1e6);
  in.T_np1 = T1;
  in.deps.setZero();
  const StepResult r = m.integrate(s, in);
  EXPECT_TRUE(finite(r));
  // thawing by 10 degC in one step shrinks the surface below the stress: a converged return,
  // a sub-stepped one, or a failure flag, but never a NaN
  EXPECT_TRUE(r.status == Status::plastic || r.status == Status::substepped ||
              r.status == Status::apex || r.status == Status::failed);
  if (r.status != Status::failed) {
    EXPECT_LE(r.state.R, 1.0);
  }
  std::printf("sudden thaw: q = %.0f Pa, status %s after %d iterations, %d sub-steps\n",
              deviatoric_q(s.sig), status_name(r.status), r.iterations, r.substeps);
}

TEST(HardCases, LargeStrainIncrements) {
  for (double size : {0.01, 0.1}) {
    const CasmfModel m(table("table1").params);
    const double si = 0.5e6;
    const MaterialState s = m.initial_state(-1e5 * identity6(), 0.65e6, 1.2e6, 1.21, si);
    expect_sane(m.integrate(s, at_suction(voigt(0.3 * size, 0.3 * size, -size), si, si)), "shear");
    expect_sane(m.integrate(s, at_suction(-size / 3 * identity6(), si, si)), "isotropic");
  }
}

TEST(HardCases, SandWithRc108) {
  const CasmfModel m(table("table5_sand").params);
  const double si = 2e6;
  MaterialState s = m.initial_state(-5e4 * identity6(), 2.1 * 5e4, 7e6, 1.0, si);
  for (int k = 0; k < 300; ++k) {
    const StepResult r = m.integrate(s, at_suction(voigt(4e-4, 4e-4, -1e-3, 2e-4), si, si));
    expect_sane(r, "sand");
    s = r.state;
  }
}

TEST(HardCases, ShapeExponent45) {
  const CasmfModel m(table("table3").params);
  const double si = 1.2e6;
  MaterialState s = m.initial_state(-1.5e5 * identity6(), 0.15e6, 1.2e6, 1.21, si);
  for (int k = 0; k < 400; ++k) {
    const StepResult r = m.integrate(s, at_suction(voigt(0, 0, 0, 0, 0, 5e-4), si, si));
    expect_sane(r, "nc = 4.5 simple shear");
    s = r.state;
  }
  EXPECT_GT(deviatoric_q(s.sig), 1e4);
}

TEST(HardCases, RatioCloseToOneAndToZero) {
  const CasmfModel m(table("table1").params);
  const double si = 0.3e6;
  // R ~ 1: on the reference surface
  const double pc = m.pc(0.65e6, si), ps = m.params().kt * si;
  MaterialState near1 = m.initial_state(-(pc * 0.999999 + ps * (0.999999 - 1.0)) * identity6(),
                                        0.65e6, 1.2e6, 1.21, si);
  EXPECT_GT(near1.R, 0.9999);
  expect_sane(m.integrate(near1, at_suction(voigt(-1e-3, -1e-3, -1e-3), si, si)), "R ~ 1");
  // R ~ 0: a tiny stress far inside
  MaterialState near0 = m.initial_state(-10.0 * identity6(), 0.65e6, 1.2e6, 1.21, 0.0);
  EXPECT_LT(near0.R, 1e-4);
  expect_sane(m.integrate(near0, at_suction(voigt(-1e-3, -1e-3, -3e-3), 0.0, 0.0)), "R ~ 0");
}

TEST(HardCases, PressureReachesTheStiffnessFloor) {
  const CasmfModel m(table("table1").params);
  MaterialState s = m.initial_state(-2e4 * identity6(), 0.1e6, 1.2e6, 1.21, 0.0);
  bool below = false;
  for (int k = 0; k < 200 && !below; ++k) {
    const StepResult r = m.integrate(s, at_suction(voigt(2e-4, 2e-4, 2e-4), 0.0, 0.0));
    expect_sane(r, "unloading to the floor");
    s = r.state;
    below = mean_pressure(s.sig) < m.params().p_min;
  }
  EXPECT_TRUE(below);
}
