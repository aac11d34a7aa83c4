// The return mapping's residual by the chain rule (linearise, used by the integrator) against the
// same residual through dual numbers (evaluate, the oracle): values, dr/dX and dr/dz, over the
// branches (Rowe and associated flow, apex and literal subloading, subloading off, the Rowe
// corner, SI on and off, p below p_min).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "../../libcasmf/src/residual.hpp"
#include "casmf/integrate.hpp"

namespace casmf::detail {
namespace {

using D4 = Dual<4>;

double rel(double a, double b, double scale) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), scale});
}

struct Case {
  FlowRule flow;
  SubloadingForm form;
  bool subloading, lc, si, corner, low_p;
};

void check(const Case& k, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  CasmfParams P;
  P.flow_rule = k.flow;
  P.subloading_form = k.form;
  P.subloading = k.subloading;
  if (k.flow == FlowRule::associated) P.nc = 1.6;
  Ctx c;
  c.P = &P;
  c.pn = k.low_p ? 500.0 : 1e5 + 4e5 * u(rng);
  c.ss = 2e9 * u(rng);
  c.z[0] = 2e-4 * (u(rng) - 0.3);
  c.z[1] = 1e2 * (u(rng) - 0.5);
  c.z[2] = 1e-8 * u(rng);
  c.z[3] = 1e6 * (0.5 + u(rng));
  c.v = 2.0 + 0.2 * u(rng);
  c.p0n = 6e5;
  c.s0n = 1.1e6;
  c.Rn = 0.6 + 0.3 * u(rng);
  c.pref = 6e5;
  const SaturationValue sv = P.sfcc.from_suction(c.z[3]);
  c.Sr = sv.Sr;
  c.dSr = sv.dSr;
  const Dual<1> lam = lambda_si(Dual<1>::variable(c.z[3], 0), P);
  c.lam = lam.v;
  c.dlam = lam.d[0];
  c.ln_rc = P.ln_rc();
  c.ln_p0n = std::log(c.p0n / P.Pr);
  c.shear = P.shear_factor();
  c.lc = k.lc;
  c.si = k.si;
  c.corner = k.corner;
  const double X[4] = {(c.pn + 2e4 * (u(rng) - 0.5)) / c.pref, k.corner ? 0.0 : 0.05 + 0.2 * u(rng),
                       1e-4 * u(rng), k.si ? 1e-4 * u(rng) : 0.0};
  Linearised L;
  linearise<8>(c, X, L);
  Linearised L0;
  linearise<0>(c, X, L0);
  Linearised L4;
  linearise<4>(c, X, L4);
  D4 Xd[4], zd[4];
  for (int i = 0; i < 4; ++i) {
    Xd[i] = D4::variable(X[i], i);
    zd[i] = D4::variable(c.z[i], i);
  }
  Eval<D4> Ex, Ez;
  evaluate(c, Xd, c.z, Ex);
  evaluate(c, X, zd, Ez);
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(std::isfinite(L.r[i]));
    EXPECT_LT(rel(L.r[i], Ex.r[i].v, 1e-12), 1e-12) << "r" << i;
    EXPECT_LT(rel(L0.r[i], L.r[i], 1.0), 1e-13);  // values alone: the same to round-off
    double sx = 0.0, sz = 0.0;
    for (int j = 0; j < 4; ++j) {
      sx = std::max(sx, std::abs(Ex.r[i].d[j]));
      sz = std::max(sz, std::abs(Ez.r[i].d[j]));
    }
    for (int j = 0; j < 4; ++j) {
      ASSERT_TRUE(std::isfinite(L.gr[i][j]) && std::isfinite(L.gr[i][4 + j]));
      EXPECT_LT(rel(L.gr[i][j], Ex.r[i].d[j], 1e-300 + sx), 1e-11) << "dr" << i << "/dX" << j;
      EXPECT_LT(rel(L4.gr[i][j], L.gr[i][j], 1e-300 + sx), 1e-12);  // round-off apart
      EXPECT_LT(rel(L.gr[i][4 + j], Ez.r[i].d[j], 1e-300 + sz), 1e-11) << "dr" << i << "/dz" << j;
    }
  }
  // the intermediates the tangent uses
  const std::pair<const Grad*, const D4*> g[] = {
      {&L.gp, &Ex.p}, {&L.gq, &Ex.q}, {&L.gG, &Ex.G}, {&L.gqt, &Ex.qtr}};
  const D4* gz[] = {&Ez.p, &Ez.q, &Ez.G, &Ez.qtr};
  for (int m = 0; m < 4; ++m) {
    double s = 1e-300;
    for (int j = 0; j < 4; ++j)
      s = std::max({s, std::abs(g[m].second->d[j]), std::abs(gz[m]->d[j])});
    for (int j = 0; j < 4; ++j) {
      EXPECT_LT(rel((*g[m].first)[j], g[m].second->d[j], s), 1e-11) << "quantity " << m;
      EXPECT_LT(rel((*g[m].first)[4 + j], gz[m]->d[j], s), 1e-11) << "quantity " << m;
    }
  }
  EXPECT_LT(rel(L.pc, Ex.pc.v, 1.0), 1e-13);
  EXPECT_LT(rel(L.R, Ex.R.v, 1.0), 1e-13);
  if (k.si) {
    EXPECT_LT(rel(L.s0, Ex.s0.v, 1.0), 1e-13);
  }
}

TEST(Residual, ChainRuleMatchesDualNumbers) {
  std::mt19937 rng(7);
  int cases = 0;
  for (FlowRule flow : {FlowRule::rowe, FlowRule::associated})
    for (SubloadingForm form : {SubloadingForm::apex, SubloadingForm::literal})
      for (bool subloading : {true, false})
        for (bool lc : {true, false})
          for (bool si : {true, false})
            for (bool corner : {false, true})
              for (bool low_p : {false, true}) {
                if (corner && (!lc || flow != FlowRule::rowe)) continue;
                for (int rep = 0; rep < 5; ++rep) {
                  SCOPED_TRACE(::testing::Message()
                               << "flow " << int(flow) << " form " << int(form) << " subloading "
                               << subloading << " lc " << lc << " si " << si << " corner " << corner
                               << " low_p " << low_p);
                  check({flow, form, subloading, lc, si, corner, low_p}, rng);
                  ++cases;
                }
              }
  EXPECT_GT(cases, 300);
}

}  // namespace
}  // namespace casmf::detail

namespace casmf {
namespace {

// The batch entry point gives the one-point call's numbers, point by point, on a block that mixes
// elastic, LC and LC+SI steps.
TEST(IntegrateMany, AgreesWithOnePointCalls) {
  CasmfParams P;
  const CasmfModel m(P);
  const double T0 = 273.15 - 3.0;
  const double si0 = m.suction(T0);
  MaterialState s = m.initial_state(-2e5 * identity6(), 0.65e6, 1.2e6 + si0, 1.21, si0);
  std::vector<MaterialState> n;
  std::vector<StepInput> in;
  for (int k = 0; k < 300; ++k) {
    StepInput x;
    const double a = 2e-5 * (1.0 + 0.5 * std::sin(0.01 * k));
    x.deps << 0.3 * a, 0.3 * a, -a, 0.05 * a, 0.0, 0.0;
    if (k % 3 == 1) x.deps *= -0.3;  // unloading: elastic
    x.T_n = T0;
    x.T_np1 = k % 3 == 2 ? m.params().sfcc.cc.temperature(s.s0) - 0.002 : T0;  // SI active
    n.push_back(s);
    in.push_back(x);
    s = m.integrate(s, x).state;
  }
  std::vector<StepResult> out(n.size());
  m.integrate_many(n.data(), in.data(), out.data(), n.size());
  int plastic = 0, si = 0;
  for (size_t i = 0; i < n.size(); ++i) {
    const StepResult r = m.integrate(n[i], in[i]);
    ASSERT_EQ(int(out[i].status), int(r.status));
    ASSERT_NE(r.status, Status::failed);
    EXPECT_EQ(out[i].iterations, r.iterations);
    const double ss = r.state.sig.norm(), cs = r.tangent.norm();
    EXPECT_LE((out[i].state.sig - r.state.sig).norm(), 1e-12 * ss);
    EXPECT_LE((out[i].tangent - r.tangent).norm(), 1e-12 * cs);
    EXPECT_LE(std::abs(out[i].state.p0 - r.state.p0), 1e-12 * r.state.p0);
    EXPECT_LE(std::abs(out[i].state.s0 - r.state.s0), 1e-12 * r.state.s0);
    plastic += r.status == Status::plastic;
    si += r.si_active;
  }
  EXPECT_GT(plastic, 50);
  EXPECT_GT(si, 20);
}

}  // namespace
}  // namespace casmf
