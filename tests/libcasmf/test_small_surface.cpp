// The LC return onto a small yield surface (libcasmf/src/log_return.cpp; docs/casmf-model.md,
// "The return onto a small surface"): thawed, loosened points of the clay of Table 5 with p0* of
// 1e-7..10 Pa under compacting and shearing increments, the states on which the scaled Newton
// fails. The returned state must satisfy the model's equations one by one (on the subloading
// surface, elasticity, flow rule, hardening of p0*, R and e), the solver must reproduce the
// Newton return where that converges, and a step must agree with the same step in sub-steps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "../../libcasmf/src/step.hpp"
#include "casmf/integrate.hpp"
#include "helpers.hpp"

namespace casmf {
namespace {

constexpr double kThawedT = 275.15;  // +2 degC: no suction, Sr = 1

double mean_p(const Vec6& s) {
  return -(s[0] + s[1] + s[2]) / 3.0;
}
double q_of(const Vec6& s) {
  return deviatoric_q(s);
}

// A state inside its subloading surface R (a fraction of the way out), with a tiny p0*.
MaterialState thawed_state(const CasmfModel& m, double p0, double e, double R, double f_p,
                           double f_q) {
  const CasmfParams& P = m.params();
  MaterialState s;
  s.p0 = p0;
  s.s0 = 7e6;
  s.e = e;
  s.R = R;
  const double pc = m.pc(p0, 0.0);
  const double Pt = pc * R * f_p;
  const double eb = std::pow(std::max(0.0, -std::log(Pt / (R * pc)) / P.ln_rc()), 1.0 / P.nc);
  const double q = f_q * eb * P.M * Pt;
  s.sig = test::voigt(-Pt + 2.0 * q / 3.0, -Pt - q / 3.0, -Pt - q / 3.0);
  return s;
}

StepInput thawed_step(const Vec6& deps) {
  StepInput in;
  in.deps = deps;
  in.T_n = in.T_np1 = kThawedT;
  return in;
}

// The model's equations at the returned state, one by one; returns the number of violations.
int check_equations(const CasmfModel& m, const MaterialState& n, const StepInput& in,
                    const StepResult& r, const char* what) {
  const CasmfParams& P = m.params();
  const MaterialState& s = r.state;
  const double v = 1.0 + n.e;
  const double dev_p = s.ev_p - n.ev_p, deq_p = s.eq_p - n.eq_p;
  const double dev = -(in.deps[0] + in.deps[1] + in.deps[2]);
  int bad = 0;
  auto expect_rel = [&](double a, double b, double tol, const char* name) {
    const double err = std::abs(a - b) / std::max(std::abs(b), 1e-300);
    if (!(err <= tol)) {
      ++bad;
      ADD_FAILURE() << what << ": " << name << " " << a << " against " << b << " (rel " << err
                    << " > " << tol << ")";
    }
  };
  EXPECT_TRUE(s.sig.allFinite() && std::isfinite(s.p0) && std::isfinite(s.R)) << what;
  // on the subloading surface F_R = 0: the R through the stress is the state's R, and R <= 1
  expect_rel(m.ratio_through(s.sig, s.p0, 0.0), s.R, 1e-9, "R through the stress");
  EXPECT_LE(s.R, 1.0) << what;
  // hardening with the plastic volumetric strain of the step (Sr = 1, no SI strain)
  expect_rel(s.p0, n.p0 * std::exp(v / (P.lambda0 - P.kappa) * dev_p), 1e-12, "p0*");
  if (P.subloading)
    expect_rel(1.0 - s.R, (1.0 - n.R) * std::exp(-P.R0 * (std::abs(dev_p) + deq_p)), 1e-10,
               "1 - R");
  expect_rel(s.e, v * std::exp(-dev) - 1.0, 1e-14, "e");
  // elasticity: p* from the elastic part of the volumetric strain, to the Newton tolerance
  // scaled by the integrator's stress scale (p_min here)
  const double p_el = elastic_step(mean_p(n.sig), dev - dev_p, 1.0, v, P).p;
  if (!(std::abs(mean_p(s.sig) - p_el) <= 1e-10 * P.p_min)) {
    ++bad;
    ADD_FAILURE() << what << ": p* " << mean_p(s.sig) << " against the elastic law " << p_el;
  }
  // Rowe's flow rule: dev_p / deq_p = D(eta), or beyond D(0) in the corner (q = 0)
  const double Pt = mean_p(s.sig), q = q_of(s.sig);
  const double D = lc_flow(q, Pt, P).m_v;
  if (q > 1e-9 * Pt)
    expect_rel(dev_p, D * deq_p, 1e-8, "flow rule");
  else
    EXPECT_GE(dev_p, D * deq_p * (1.0 - 1e-9))
        << what << ": corner, q = " << q << " Pa, P = " << Pt << " Pa";
  EXPECT_GT(dev_p, 0.0) << what << ": a compacting return";
  return bad;
}

TEST(SmallSurface, ThawedCompactingStepsSatisfyTheModel) {
  const CasmfModel m(test::table("table5_clay").params);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int plastic = 0, failed = 0, bad = 0, max_it = 0;
  long its = 0;
  for (int t = 0; t < 3000; ++t) {
    const double p0 = std::pow(10.0, -7.0 + 8.0 * U(rng));
    const MaterialState n = thawed_state(m, p0, 0.7 + 4.4 * U(rng), 0.3 + 0.7 * U(rng),
                                         std::pow(2.0, -3.0 * U(rng)), U(rng));
    const double mag = std::pow(10.0, -5.0 + 4.0 * U(rng));
    // plane strain, compacting: a shortening larger than the lengthening
    const Vec6 d =
        test::voigt(-mag, mag * (2.0 * U(rng) - 1.0) * 0.9, 0.0, mag * (2.0 * U(rng) - 1.0));
    const StepInput in = thawed_step(d);
    const StepResult r = m.integrate(n, in);
    if (r.status == Status::failed) {
      ++failed;
      continue;
    }
    if (r.status != Status::plastic || r.state.ev_p <= 0.0) continue;
    ++plastic;
    its += r.iterations;
    max_it = std::max(max_it, r.iterations);
    bad += check_equations(m, n, in, r, "random thawed step");
    if (bad > 5) break;
  }
  std::printf(
      "thawed compacting steps: %d plastic checked, %d failed; iterations mean %.1f, max %d\n",
      plastic, failed, double(its) / std::max(plastic, 1), max_it);
  EXPECT_EQ(failed, 0);
  EXPECT_GT(plastic, 1500);
  EXPECT_EQ(bad, 0);
}

// Loosened particles like the issue's (e = 5.1, p0* = 5.8e-4 Pa), compressed and sheared: the
// library before the small-surface return needed 8 sub-steps and 1,094 iterations on the first
// step, and failed outright on the second (p0* = 1e-6 Pa). One step must satisfy the model and
// agree with the same strain in 64 and 256 sub-steps (a converging discretisation).
void loosened_particle_step(double p0, const Vec6& deps) {
  const CasmfModel m(test::table("table5_clay").params);
  const MaterialState n = thawed_state(m, p0, 5.1, 0.6, 0.5, 0.0);
  const StepInput in = thawed_step(deps);
  const StepResult r = m.integrate(n, in);
  ASSERT_EQ(r.status, Status::plastic);
  EXPECT_TRUE(r.small_surface);
  EXPECT_EQ(check_equations(m, n, in, r, "e = 5.1"), 0);
  // the surface stays the size of p0* (Pa), not of the trial stress (kPa)
  EXPECT_LT(mean_p(r.state.sig), 2.0 * r.state.p0);
  EXPECT_GT(mean_p(r.state.sig), 0.0);
  auto substepped = [&](int N) {
    MaterialState s = n;
    StepInput sub = in;
    sub.deps = in.deps / N;
    for (int k = 0; k < N; ++k) {
      const StepResult rk = m.integrate(s, sub);
      EXPECT_NE(rk.status, Status::failed) << N;
      s = rk.state;
    }
    return s;
  };
  const MaterialState s64 = substepped(64), s256 = substepped(256);
  std::printf(
      "e = 5.1, p0* = %g Pa: p* %.6e / %.6e / %.6e Pa, p0* %.8e / %.8e / %.8e Pa "
      "(1 / 64 / 256 steps), %d iterations\n",
      p0, mean_p(r.state.sig), mean_p(s64.sig), mean_p(s256.sig), r.state.p0, s64.p0, s256.p0,
      r.iterations);
  // One step holds v at its start value in the hardening exponent A de_v^mp, A = v/(lambda0 -
  // kappa) (docs/casmf-model.md, departures 4): ln p0* then differs from the sub-stepped one by
  // about A de_v^mp dv/v = A de_v^mp de_v, to first order.
  const CasmfParams& P = m.params();
  const double dev = -(deps[0] + deps[1] + deps[2]);
  const double bound = (1.0 + n.e) / (P.lambda0 - P.kappa) * (r.state.ev_p - n.ev_p) * dev;
  EXPECT_LT(std::abs(std::log(r.state.p0 / s256.p0)), bound);
  EXPECT_NEAR(r.state.ev_p, s256.ev_p, 1e-3 * s256.ev_p);
  EXPECT_NEAR(mean_p(r.state.sig), mean_p(s256.sig), 0.05 * mean_p(s256.sig));
  EXPECT_NEAR(mean_p(s64.sig), mean_p(s256.sig), 0.01 * mean_p(s256.sig));
}

TEST(SmallSurface, TheLoosenedParticleAndItsSubsteps) {
  loosened_particle_step(5.8e-4, test::voigt(-1e-2, 0.0, 0.0, 2e-2));
  loosened_particle_step(1e-6, test::voigt(-3e-3, 2.4e-3, 0.0, 0.0));
}

// The solver applied where the scaled Newton converges (surfaces of 10 Pa to 100 kPa) finds the
// same state: two routes to the same residual.
TEST(SmallSurface, ReproducesTheNewtonReturn) {
  const CasmfModel m(test::table("table5_clay").params);
  const CasmfParams& P = m.params();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int compared = 0;
  double worst = 0.0;
  for (int t = 0; t < 400; ++t) {
    const double p0 = std::pow(10.0, 1.0 + 4.0 * U(rng));
    const MaterialState n = thawed_state(m, p0, 0.7 + 1.5 * U(rng), 0.5 + 0.5 * U(rng),
                                         std::pow(2.0, -2.0 * U(rng)), U(rng));
    const double mag = std::pow(10.0, -5.0 + 3.0 * U(rng));
    const StepInput in =
        thawed_step(test::voigt(-mag, mag * 0.8 * (2.0 * U(rng) - 1.0), 0.0, mag * U(rng)));
    const StepResult ref = m.integrate(n, in);
    if (ref.status != Status::plastic || ref.state.ev_p <= 0.0) continue;
    IntegrateOptions opt;
    const CasmfModel::SuctionTerms st = detail::suction_terms(P, in);
    detail::Step s;
    detail::predict(P, P.ln_rc(), n, in, st, opt, s);
    s.c.lc = true;
    StepResult out;
    ASSERT_TRUE(detail::small_surface_return(s, out)) << t;
    const double scale = std::max(ref.state.sig.cwiseAbs().maxCoeff(), 1.0);
    const double err = std::max(
        {(out.state.sig - ref.state.sig).cwiseAbs().maxCoeff() / scale,
         std::abs(out.state.p0 / ref.state.p0 - 1.0), std::abs(out.state.R - ref.state.R),
         std::abs(out.state.ev_p - ref.state.ev_p) / ref.state.ev_p,
         (out.tangent - ref.tangent).cwiseAbs().maxCoeff() / ref.tangent.cwiseAbs().maxCoeff()});
    worst = std::max(worst, err);
    if (err > 1e-7)
      std::printf(
          "t=%d p0=%g err=%g sig %g %g p0 %g %g R %g %g evp %g %g it %d tan %g\n", t, p0, err,
          mean_p(out.state.sig), mean_p(ref.state.sig), out.state.p0, ref.state.p0, out.state.R,
          ref.state.R, out.state.ev_p, ref.state.ev_p, ref.iterations,
          (out.tangent - ref.tangent).cwiseAbs().maxCoeff() / ref.tangent.cwiseAbs().maxCoeff());
    ++compared;
  }
  std::printf("small-surface solver against Newton: %d states, worst relative difference %.2e\n",
              compared, worst);
  EXPECT_GT(compared, 100);
  EXPECT_LT(worst, 1e-7);
}

// A dilating step from the tiny surface ends at the apex, with the hardening laws applied.
TEST(SmallSurface, DilatingStepEndsAtTheApexWithHardening) {
  const CasmfModel m(test::table("table5_clay").params);
  const CasmfParams& P = m.params();
  const MaterialState n = thawed_state(m, 5.8e-4, 5.1, 0.6, 0.5, 0.5);
  const StepInput in = thawed_step(test::voigt(2e-3, 1e-3, 0.0, 1e-3));
  const StepResult r = m.integrate(n, in);
  ASSERT_EQ(r.status, Status::apex);
  EXPECT_EQ(r.state.sig, Vec6::Zero());  // ps = 0 when thawed
  const double dev_p = r.state.ev_p - n.ev_p;
  EXPECT_LT(dev_p, -2.9e-3);  // nearly all of the 3e-3 dilation is plastic
  EXPECT_NEAR(r.state.p0, n.p0 * std::exp(6.1 / (P.lambda0 - P.kappa) * dev_p), 1e-12 * n.p0);
  EXPECT_NEAR(1.0 - r.state.R,
              (1.0 - n.R) * std::exp(-P.R0 * (std::abs(dev_p) + r.state.eq_p - n.eq_p)), 1e-12);
  EXPECT_NEAR(r.state.e, 6.1 * std::exp(3e-3) - 1.0, 1e-13);
}

}  // namespace
}  // namespace casmf
