// The consistent tangent against central finite differences of the integrator (relative 1e-6).
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

namespace {

struct Case {
  const char* name;
  CasmfParams P;
  MaterialState s;
  StepInput in;
  Status expect;
  bool si_active;
};

void check(const Case& c) {
  const CasmfModel m(c.P);
  IntegrateOptions o;
  o.tolerance = 1e-12;
  const StepResult r = m.integrate(c.s, c.in, o);
  ASSERT_EQ(r.status, c.expect) << c.name;
  EXPECT_EQ(r.si_active, c.si_active) << c.name;
  const Mat6 fd = fd_tangent(m, c.s, c.in);
  EXPECT_LT(rel_err(r.tangent, fd), 1e-6) << c.name << "\nanalytic\n"
                                          << r.tangent << "\nfd\n"
                                          << fd;
  // (at si = 0 the suction derivative is one-sided and not checked)
  if (c.in.prescribed_suction && c.in.si_np1 > 0.0) {
    const Vec6 d = fd_dsi(m, c.s, c.in, 1e-6 * c.in.si_np1);
    const double scale = std::max(d.cwiseAbs().maxCoeff(), 1e-3);
    EXPECT_LT((r.dsig_dsi - d).cwiseAbs().maxCoeff() / scale, 1e-6)
        << c.name << "\n"
        << r.dsig_dsi.transpose() << "\n"
        << d.transpose();
  }
}

// A state on the subloading surface after some frozen shearing at suction si.
MaterialState sheared(const CasmfModel& m, double si, double p = 2e5) {
  MaterialState s = m.initial_state(-p * identity6(), 0.65e6, 1.2e6, 1.21, si);
  StepInput in;
  in.prescribed_suction = true;
  in.si_n = in.si_np1 = si;
  in.deps = voigt(2e-4, 1.5e-4, -8e-4, 1e-4, 0.5e-4, -0.3e-4);
  for (int k = 0; k < 20; ++k) s = m.integrate(s, in).state;
  return s;
}

}  // namespace

TEST(Tangent, ElasticStep) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const MaterialState s = sheared(m, 0.5e6);
  check({"elastic", P, s, at_suction(voigt(-1e-4, -2e-4, 3e-4, -1e-4, 0, 2e-5), 0.5e6, 0.5e6),
         Status::elastic, false});
}

TEST(Tangent, LcPlasticStepWithSubloading) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const MaterialState s = sheared(m, 0.5e6);
  check({"lc", P, s, at_suction(voigt(4e-4, 2e-4, -1.5e-3, 2e-4, 1e-4, 0), 0.5e6, 0.5e6),
         Status::plastic, false});
}

TEST(Tangent, LcPlasticStepOnTheReferenceSurface) {
  CasmfParams P = table("table1").params;
  P.subloading = false;
  const CasmfModel m(P);
  // start on the reference surface: isotropic state at p0 (normally consolidated)
  MaterialState s = m.initial_state(-0.6e6 * identity6(), 0.6e6, 1.2e6, 1.21, 0.0);
  s = run(m, s, voigt(-1e-4, -1e-4, -1e-4), 5);
  check({"reference", P, s, at_suction(voigt(3e-4, 3e-4, -2e-3, 1e-4, 0, 0), 0.0, 0.0),
         Status::plastic, false});
}

TEST(Tangent, SiActiveAndLcTogether) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const MaterialState s = sheared(m, 1.1e6);
  check({"lc+si", P, s, at_suction(voigt(2e-4, 2e-4, -1e-3, 1e-4, 0, 0), 1.1e6, 1.5e6),
         Status::plastic, true});
}

TEST(Tangent, SiActiveWhileUnloading) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const MaterialState s = sheared(m, 1.1e6);
  // strong unloading: the LC mechanism is elastic while segregation goes on
  StepInput in = at_suction(voigt(1e-3, 1e-3, 1e-3, 0, 0, 0), 1.1e6, 1.3e6);
  const CasmfModel mm(P);
  const StepResult r = mm.integrate(s, in);
  ASSERT_TRUE(r.si_active);
  check({"si", P, s, in, r.status, true});
}

TEST(Tangent, NearApex) {
  const CasmfParams P = table("table1").params;
  const CasmfModel m(P);
  const double si = 2e6, ps = P.kt * si;
  // a state close to the tension apex: P = p* + ps = 2 % of ps
  MaterialState s = m.initial_state(voigt(0.98 * ps, 0.98 * ps, 0.98 * ps - 600, 0, 0, 0), 0.65e6,
                                    2.5e6, 1.21, si);
  check(
      {"near apex", P, s, at_suction(voigt(0, 0, -2e-6, 0, 0, 0), si, si), Status::plastic, false});
}

TEST(Tangent, TemperatureSensitivity) {
  const CasmfParams P = table("table1").params;
  CasmfParams Q = P;
  Q.alpha_T = 3e-5;
  const CasmfModel m(Q);
  MaterialState s = sheared(m, m.suction(273.15 - 1.0));
  StepInput in;
  in.deps = voigt(2e-4, 2e-4, -1e-3);
  in.T_n = 273.15 - 1.0;
  in.T_np1 = 273.15 - 0.5;
  IntegrateOptions o;
  o.tolerance = 1e-12;
  const StepResult r = m.integrate(s, in, o);
  ASSERT_EQ(r.status, Status::plastic);
  const double h = 1e-6;
  StepInput a = in, b = in;
  a.T_np1 += h;
  b.T_np1 -= h;
  o.tangent = false;
  const Vec6 d = (m.integrate(s, a, o).state.sig - m.integrate(s, b, o).state.sig) / (2 * h);
  EXPECT_LT((r.dsig_dT - d).cwiseAbs().maxCoeff() / d.cwiseAbs().maxCoeff(), 1e-6);
}
