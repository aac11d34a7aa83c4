// The batch entry point against the one-point call (the reference): integrate_many over blocks
// that mix elastic, LC, LC+SI, apex, sub-stepped and failing points, at shared and at differing
// temperatures and prescribed suctions, in block sizes that are not multiples of a vector width.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "helpers.hpp"

using namespace casmf;
using namespace casmf::test;

namespace {

struct Point {
  MaterialState s;
  StepInput in;
};

// Relative difference |a - b| / max(|b|, floor); a NaN in one and not the other is infinite
// (two NaN at the same place agree: the reference itself returned a NaN there).
struct Agreement {
  double worst = 0.0;
  long nan_mismatch = 0;
  void add(double a, double b, double floor) {
    if (std::isnan(a) || std::isnan(b)) {
      if (std::isnan(a) != std::isnan(b)) ++nan_mismatch;
      return;
    }
    if (a == b) return;  // also equal infinities
    worst = std::max(worst, std::abs(a - b) / std::max(std::abs(b), floor));
  }
  template <class M>
  void add(const M& a, const M& b) {
    const double scale = b.array().isFinite().select(b.cwiseAbs(), 0.0).maxCoeff();
    for (int i = 0; i < a.size(); ++i) add(a.data()[i], b.data()[i], std::max(scale, 1e-300));
  }
};

void compare(const StepResult& a, const StepResult& b, Agreement& g, long& status_mismatch) {
  if (a.status != b.status || a.iterations != b.iterations || a.substeps != b.substeps ||
      a.si_active != b.si_active)
    ++status_mismatch;
  g.add(a.state.sig, b.state.sig);
  const double state_a[] = {a.state.p0,   a.state.s0,   a.state.R,     a.state.e,
                            a.state.ev_p, a.state.eq_p, a.state.ev_sp, a.si,
                            a.Sr,         a.pc,         a.step_factor};
  const double state_b[] = {b.state.p0,   b.state.s0,   b.state.R,     b.state.e,
                            b.state.ev_p, b.state.eq_p, b.state.ev_sp, b.si,
                            b.Sr,         b.pc,         b.step_factor};
  for (int k = 0; k < 11; ++k) g.add(state_a[k], state_b[k], 1e-300);
  g.add(a.tangent, b.tangent);
  g.add(a.dsig_dsi, b.dsig_dsi);
  g.add(a.dsig_dT, b.dsig_dT);
}

// Random admissible states of one parameter set and steps of every kind: temperature-driven
// steps in runs at a shared end temperature (as an SPH block at one temperature), steps at a
// prescribed suction, tension steps (apex) and very large ones (sub-stepped or failed).
std::vector<Point> mixed_points(const CasmfModel& m, int count, unsigned seed) {
  const CasmfParams& P = m.params();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<Point> pts;
  double T_shared = 273.15 - 3.0;
  while (int(pts.size()) < count) {
    const bool by_T = U(rng) < 0.6;
    if (by_T && U(rng) < 0.15) T_shared = 273.15 - 0.1 - 9.0 * U(rng);  // a new run
    const double T1 = U(rng) < 0.8 ? T_shared : 273.15 - 10.0 * U(rng);
    const double T0 = T1 + (U(rng) < 0.5 ? 0.0 : 0.5 * U(rng));  // cooling into T1 or not
    const double si = by_T ? m.suction(T0) : (U(rng) < 0.2 ? 0.0 : std::pow(10.0, 4 + 3 * U(rng)));
    const double p0 = std::pow(10.0, 4.5 + 2.0 * U(rng));
    const double s0 = si * (1.0 + 0.2 * U(rng)) + 1e3 * U(rng);
    const double pc = m.pc(p0, si), ps = P.kt * si;
    const double Pt = (pc + ps) * std::pow(10.0, -2.0 * U(rng));
    const double ebmax = std::pow(std::max(-std::log(Pt / (pc + ps)) / P.ln_rc(), 0.0), 1.0 / P.nc);
    Vec6 dev = deviator(Vec6::Random());
    dev *= 0.99 * U(rng) * ebmax * P.M * Pt / std::max(std::sqrt(1.5 * ddot(dev, dev)), 1e-300);
    Point x;
    try {
      x.s = m.initial_state(-(Pt - ps) * identity6() + dev, p0, s0, 0.6 + U(rng), si);
    } catch (const ParameterError&) {
      continue;
    }
    const double kind = U(rng);
    x.in.deps = Vec6::Random() * std::pow(10.0, -5.5 + 3.0 * U(rng));
    if (kind < 0.08) x.in.deps = Vec6::Constant(0.01 + 0.02 * U(rng));  // tension: the apex
    if (kind > 0.95) x.in.deps = Vec6::Random() * 0.05;                 // huge: sub-steps, fails
    if (by_T) {
      x.in.T_n = T0;
      x.in.T_np1 = T1;
    } else {
      x.in = at_suction(x.in.deps, si, std::max(0.0, si * (1.0 + 0.5 * (2 * U(rng) - 1))));
      if (U(rng) < 0.5 && !pts.empty() && pts.back().in.prescribed_suction)
        x.in.si_np1 = pts.back().in.si_np1;  // runs at a shared prescribed suction too
    }
    pts.push_back(x);
  }
  return pts;
}

struct Outcome {
  Agreement g;
  long status_mismatch = 0;
  long by_status[5] = {0, 0, 0, 0, 0};
  long lc = 0, lc_si = 0;
};

Outcome batch_against_one_point(const CasmfModel& m, const std::vector<Point>& pts,
                                std::size_t block, const IntegrateOptions& opt) {
  std::vector<MaterialState> n;
  std::vector<StepInput> in;
  for (const Point& x : pts) {
    n.push_back(x.s);
    in.push_back(x.in);
  }
  std::vector<StepResult> out(pts.size());
  for (std::size_t i = 0; i < pts.size(); i += block)
    m.integrate_many(&n[i], &in[i], &out[i], std::min(block, pts.size() - i), opt);
  Outcome o;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const StepResult ref = m.integrate(n[i], in[i], opt);
    compare(out[i], ref, o.g, o.status_mismatch);
    ++o.by_status[int(ref.status)];
    if (ref.status == Status::plastic && ref.iterations > 0) ++(ref.si_active ? o.lc_si : o.lc);
  }
  return o;
}

}  // namespace

TEST(IntegrateMany, AgreesWithTheOnePointCallOnEveryKindOfStep) {
  for (const char* t : {"table1", "table2", "table5_clay"}) {
    const CasmfModel m(table(t).params);
    const std::vector<Point> pts = mixed_points(m, 3001, 15);
    IntegrateOptions with, without, hard;
    without.tangent = false;
    hard.max_iterations = 3;  // Newton and sub-stepping cut short: failing points
    hard.max_substep_level = 1;
    for (const IntegrateOptions* opt : {&with, &without, &hard}) {
      for (std::size_t block : {std::size_t(1), std::size_t(7), std::size_t(37), pts.size()}) {
        const Outcome o = batch_against_one_point(m, pts, block, *opt);
        std::printf(
            "%s block %zu tangent %d: elastic %ld, LC %ld, LC+SI %ld, plastic %ld, substepped "
            "%ld, apex %ld, failed %ld; worst relative difference %.3g\n",
            t, block, int(opt->tangent), o.by_status[0], o.lc, o.lc_si, o.by_status[1],
            o.by_status[2], o.by_status[3], o.by_status[4], o.g.worst);
        EXPECT_LE(o.g.worst, 1e-12) << t << " block " << block;
        EXPECT_EQ(o.g.nan_mismatch, 0) << t;
        EXPECT_EQ(o.status_mismatch, 0) << t;
        // every kind of step is in the mix
        EXPECT_GT(o.by_status[int(Status::elastic)], 100) << t;
        EXPECT_GT(o.lc, 100) << t;
        EXPECT_GT(o.lc_si, 10) << t;
        EXPECT_GT(o.by_status[int(Status::apex)], 10) << t;
        EXPECT_GT(o.by_status[int(Status::substepped)] + o.by_status[int(Status::failed)], 0) << t;
      }
    }
  }
}

// A block that is empty or of one point, and one where the shared temperature changes between
// neighbours only in its last bit: each point gets its own suction terms.
TEST(IntegrateMany, NeighboursOneBitApartGetTheirOwnSuction) {
  const CasmfModel m(table("table1").params);
  m.integrate_many(nullptr, nullptr, nullptr, 0);
  const double T = 273.15 - 2.0;
  const MaterialState s = m.initial_state(-2e5 * identity6(), 0.65e6, 3e6, 1.21, m.suction(T));
  StepInput a;
  a.deps = voigt(1e-4, 1e-4, -4e-4);
  a.T_n = a.T_np1 = T;
  StepInput b = a;
  b.T_np1 = std::nextafter(T, 0.0);
  const MaterialState n[2] = {s, s};
  const StepInput in[2] = {a, b};
  StepResult out[2];
  m.integrate_many(n, in, out, 2);
  EXPECT_EQ(out[0].si, m.integrate(s, a).si);
  EXPECT_EQ(out[1].si, m.integrate(s, b).si);
  EXPECT_NE(out[0].si, out[1].si);
  EXPECT_EQ(out[1].state.sig, m.integrate(s, b).state.sig);
}
