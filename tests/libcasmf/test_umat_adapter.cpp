// The UMAT adapter: round trips, and the converted tangent predicts the response to a strain
// perturbation given in Abaqus conventions.
#include <gtest/gtest.h>

#include "casmf/umat_adapter.hpp"
#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

TEST(UmatAdapter, RoundTrips) {
  const Vec6 a = voigt(1, 2, 3, 4, 5, 6);
  EXPECT_EQ(umat::stress_from_abaqus(umat::stress_to_abaqus(a)), a);
  EXPECT_EQ(umat::strain_from_abaqus(umat::strain_to_abaqus(a)), a);
  // Abaqus 13 is zx, 23 is yz; gamma = 2 eps
  const Vec6 e = umat::strain_to_abaqus(voigt(0, 0, 0, 0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(e[3], 0.2);
  EXPECT_DOUBLE_EQ(e[4], 0.6);
  EXPECT_DOUBLE_EQ(e[5], 0.4);
}

TEST(UmatAdapter, TangentPredictsAbaqusPerturbations) {
  const CasmfModel m(table("table1").params);
  MaterialState s = m.initial_state(-2e5 * identity6(), 0.65e6, 1.2e6, 1.21, 0.5e6);
  StepInput in;
  in.prescribed_suction = true;
  in.si_n = in.si_np1 = 0.5e6;
  in.deps = voigt(2e-4, 1e-4, -8e-4, 1e-4, -5e-5, 3e-5);
  const StepResult r = m.integrate(s, in);
  ASSERT_EQ(r.status, Status::plastic);
  const Mat6 D = umat::tangent_to_abaqus(r.tangent);
  const Vec6 eng = umat::strain_to_abaqus(in.deps);
  for (int b = 0; b < 6; ++b) {
    const double h = 1e-7;
    Vec6 ep = eng, em = eng;
    ep[b] += h;
    em[b] -= h;
    StepInput a = in, c = in;
    a.deps = umat::strain_from_abaqus(ep);
    c.deps = umat::strain_from_abaqus(em);
    const Vec6 fd = (umat::stress_to_abaqus(m.integrate(s, a).state.sig) -
                     umat::stress_to_abaqus(m.integrate(s, c).state.sig)) /
                    (2 * h);
    EXPECT_LT((D.col(b) - fd).cwiseAbs().maxCoeff(), 1e-5 * D.cwiseAbs().maxCoeff()) << b;
  }
}
