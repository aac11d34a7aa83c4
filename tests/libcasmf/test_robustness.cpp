// Randomised robustness: 100,000 random states and increments (seeded), zero NaN, every step
// converged or flagged.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

namespace {
struct Counts {
  long status[5] = {0, 0, 0, 0, 0};
  long nan = 0, total = 0, R_violations = 0;
};

// Random admissible states (inside the reference surface, si <= s0) and random increments.
// strain_decades: increments of magnitude 10^-6 .. 10^(-6 + strain_decades);
// jump: the suction at n+1 is si (1 + jump (2U - 1)), plus occasional large freezing jumps.
Counts random_steps(int per_table, double strain_decades, double jump, bool big_jumps,
                    unsigned long long seed) {
  const char* tables[] = {"table1", "table2", "table3", "table5_clay", "table5_sand"};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Counts c;
  for (const char* t : tables) {
    const CasmfModel m(table(t).params);
    const CasmfParams& P = m.params();
    for (int k = 0; k < per_table; ++k) {
      const double si = U(rng) < 0.2 ? 0.0 : std::pow(10.0, 4.0 + 3.0 * U(rng));
      const double p0 = std::pow(10.0, 4.0 + 3.0 * U(rng));
      const double s0 = si * (1.0 + U(rng));  // admissible: si <= s0
      const double pc = m.pc(p0, si), ps = P.kt * si;
      const double P_ = (pc + ps) * std::pow(10.0, -3.0 * U(rng));
      const double ebmax =
          std::pow(std::max(-std::log(P_ / (pc + ps)) / P.ln_rc(), 0.0), 1.0 / P.nc);
      const double q = 0.999 * U(rng) * ebmax * P.M * P_;
      Vec6 s = deviator(Vec6::Random());
      s *= q / std::max(std::sqrt(1.5 * ddot(s, s)), 1e-300);
      const Vec6 sig = -(P_ - ps) * identity6() + s;
      MaterialState st;
      try {
        st = m.initial_state(sig, p0, s0, 0.5 + U(rng), si);
      } catch (const ParameterError&) {
        continue;
      }
      StepInput in;
      in.deps = Vec6::Random() * std::pow(10.0, -6.0 + strain_decades * U(rng));
      in.prescribed_suction = true;
      in.si_n = si;
      in.si_np1 = std::max(0.0, si * (1.0 + jump * (2.0 * U(rng) - 1.0)) +
                                    (big_jumps && U(rng) < 0.1 ? 1e6 * U(rng) : 0.0));
      const StepResult r = m.integrate(st, in);
      ++c.total;
      ++c.status[int(r.status)];
      if (!r.state.sig.allFinite() || !std::isfinite(r.state.p0) || !std::isfinite(r.state.R) ||
          !r.tangent.allFinite())
        ++c.nan;
      if (r.status != Status::failed && !(r.state.R <= 1.0 + 1e-9 && r.state.p0 > 0.0))
        ++c.R_violations;
    }
  }
  std::printf(
      "random steps %ld: elastic %ld, plastic %ld, substepped %ld, apex %ld, failed %ld, NaN %ld\n",
      c.total, c.status[0], c.status[1], c.status[2], c.status[3], c.status[4], c.nan);
  return c;
}
}  // namespace

// Realistic steps: strain increments up to 3e-3, suction changes up to +-30 % per step.
TEST(Robustness, HundredThousandRandomSteps) {
  const Counts c = random_steps(20000, 3.5, 0.3, false, 20261213);
  EXPECT_EQ(c.nan, 0);
  EXPECT_EQ(c.R_violations, 0);
  EXPECT_GE(c.total, 95000);
  // Failures are flagged, never silent. Measured: 76 of 100,000 (0.08 %), at states within a
  // few kPa of the tension apex with the SI mechanism active, where the explicit reference
  // integrator cannot integrate the step either.
  EXPECT_LT(c.status[int(Status::failed)], c.total / 1000);
}

// Extreme steps: strain up to 3 %, suction doubling or halving, jumps of up to 1 MPa. Failures
// are allowed here but must be flagged: no NaN is ever returned.
TEST(Robustness, ExtremeRandomStepsAreNeverNaN) {
  const Counts c = random_steps(2000, 4.5, 1.0, true, 7);
  EXPECT_EQ(c.nan, 0);
  EXPECT_EQ(c.R_violations, 0);
}
