// The backward-Euler heat step (implicit_heat.hpp): on the Neumann freezing column against the
// explicit integrator (first order in dt, energy balanced at any step), stable far beyond the
// explicit limit; in the coupled loop on the tiny slope against explicit heat at a common step;
// and the scene keys it brings.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "test_data.hpp"

using namespace casmf;
using namespace casmf::sph;
using json = nlohmann::json;

namespace {

std::unique_ptr<Model> run_json(const json& j, const std::string& rel) {
  SceneOverrides o;
  o.vtu = false;
  auto m = build_model(scene_from_json(j, test::data_path(rel), o));
  RunOptions ro;
  ro.progress = false;
  run_with_references(*m, ro);
  return m;
}

double max_difference(const Model& a, const Model& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.P().n_real; ++i) d = std::max(d, std::abs(a.P().T[i] - b.P().T[i]));
  return d;
}

}  // namespace

TEST(ImplicitHeat, NeumannColumnConvergesFirstOrderToTheExplicitSolution) {
  const std::string rel = "scenes/neumann_freezing.json";
  const json base = test::read_data_json(rel);
  const auto ref = run_json(base, rel);  // explicit, steps of at most 35 s (CFL) or 0.05 K
  const double explicit_limit = 35.04;
  std::vector<double> err;
  for (double dt : {400.0, 800.0, 1600.0}) {
    json j = base;
    j["time"]["integrator"] = "implicit";
    j["time"]["dt_s"] = dt;
    const auto m = run_json(j, rel);
    err.push_back(max_difference(*m, *ref));
    const ImplicitHeatCounters& c = m->heat_implicit;
    std::printf(
        "implicit dt %5.0f s (%4.0f x the explicit limit): max |T - T_explicit| = %.4f K, "
        "Newton %.2f per step (max %ld), %ld line-search cuts, %ld splits\n",
        dt, dt / explicit_limit, err.back(), double(c.newton_iterations) / c.steps, c.newton_max,
        c.line_search_cuts, c.splits);
    EXPECT_EQ(c.splits, 0);
    EXPECT_LE(c.newton_max, 12);
    EXPECT_LT(c.linear.residual_max, 1e-8);
  }
  const double o1 = std::log2(err[1] / err[0]), o2 = std::log2(err[2] / err[1]);
  std::printf("orders %.2f %.2f\n", o1, o2);
  RecordProperty("error_dt400_K", std::to_string(err[0]));
  EXPECT_LT(err[0], 0.01);  // measured 0.0049 K at 11 x the explicit limit (12 K range)
  EXPECT_GT(o1, 0.7);
  EXPECT_LT(o1, 1.3);
  EXPECT_GT(o2, 0.7);
  EXPECT_LT(o2, 1.3);
}

TEST(ImplicitHeat, HugeStepsStayWithinTheBoundaryAndInitialTemperatures) {
  // 180 times the explicit limit through the freezing band: Newton converges without splitting
  // and the answer keeps the maximum principle (no over- or undershoot of -10 and +2 degC)
  const std::string rel = "scenes/neumann_freezing.json";
  json j = test::read_data_json(rel);
  j["time"]["integrator"] = "implicit";
  j["time"]["dt_s"] = 6400.0;
  const auto m = run_json(j, rel);
  EXPECT_EQ(m->heat_implicit.splits, 0);
  for (std::size_t i = 0; i < m->P().n_real; ++i) ASSERT_TRUE(std::isfinite(m->P().T[i]));
  // bounded by the boundary and initial temperatures (a monotone step)
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < m->P().n_real; ++i) {
    lo = std::min(lo, m->P().T[i] - kZeroCelsius);
    hi = std::max(hi, m->P().T[i] - kZeroCelsius);
  }
  EXPECT_GE(lo, -10.0 - 1e-6);
  EXPECT_LE(hi, 2.0 + 1e-6);
}

TEST(ImplicitHeat, CoupledSlopeMatchesExplicitHeatAtACommonStep) {
  // the tiny slope's 20 s of surface thaw with a common 0.25 s macro step: explicit against
  // backward-Euler heat; they differ by the heat step's first-order time error only
  const std::string rel = "scenes/slope_tiny.json";
  auto run_with = [&](const char* integ) {
    json j = test::read_data_json(rel);
    j["time"]["integrator"] = integ;
    j["hydraulic"]["dt_max_s"] = 0.25;
    j["coupling"]["mechanical_steps"] = 1;
    j["coupling"].erase("checkpoint_interval_s");
    return run_json(j, rel);
  };
  const auto e = run_with("explicit"), i = run_with("implicit");
  const std::size_t n = e->P().n_real;
  double dT = 0.0, range = 0.0, d_u = 0.0, u_max = 0.0;
  const MechFields &Fe = e->mech->fields(), &Fi = i->mech->fields();
  for (std::size_t k = 0; k < n; ++k) {
    dT = std::max(dT, std::abs(e->P().T[k] - i->P().T[k]));
    range = std::max(range, std::abs(e->P().T[k] - (kZeroCelsius - 5.0)));
    d_u = std::max(d_u, std::hypot(Fe.u[0][k] - Fi.u[0][k], Fe.u[1][k] - Fi.u[1][k]));
    u_max = std::max(u_max, std::hypot(Fe.u[0][k], Fe.u[1][k]));
  }
  std::printf("explicit vs implicit heat: max |dT| = %.3g K of %.3g, max |du| = %.3g of %.3g m\n",
              dT, range, d_u, u_max);
  EXPECT_GT(range, 1.0);
  EXPECT_LT(dT / range, 1e-3);   // measured 6.0e-5
  EXPECT_LT(d_u / u_max, 1e-3);  // measured 3.2e-5
}

TEST(ImplicitHeat, LinearSolversAgreeAndIlu0TakesFewerIterations) {
  // time.linear_solver: BiCGSTAB with ILU(0) (kept over a step's Newton iterations) and with
  // the diagonal solve the same systems to 1e-10, so the steps agree far inside newton_tol_K
  const std::string rel = "scenes/neumann_freezing.json";
  std::unique_ptr<Model> m[2];
  for (int k = 0; k < 2; ++k) {
    json j = test::read_data_json(rel);
    j["time"]["integrator"] = "implicit";
    j["time"]["dt_s"] = 1600.0;
    j["time"]["end_s"] = 43200.0;
    j["time"]["output_times_s"] = {43200.0};
    j["time"]["linear_solver"] = k == 0 ? "bicgstab_diagonal" : "bicgstab_ilu0";
    m[k] = run_json(j, rel);
  }
  const ImplicitHeatCounters &d = m[0]->heat_implicit, &u = m[1]->heat_implicit;
  const double it_d = double(d.linear.iterations) / d.linear.solves;
  const double it_u = double(u.linear.iterations) / u.linear.solves;
  std::printf("max |T_diag - T_ilu0| = %.3g K; linear its per solve %.1f (diag) %.1f (ILU(0))\n",
              max_difference(*m[0], *m[1]), it_d, it_u);
  EXPECT_GE(d.steps, 27);  // 43200 s / 1600 s, and the hourly probe times cut some steps
  EXPECT_EQ(u.steps, d.steps);
  EXPECT_EQ(u.splits, 0);
  EXPECT_EQ(u.linear.ilu_solves + u.linear.direct_fallbacks, 0);  // no fall-back
  EXPECT_LT(max_difference(*m[0], *m[1]), 1e-8);
  EXPECT_LT(2.0 * it_u, it_d);
}

TEST(ImplicitHeat, BadKeysAreRefused) {
  const std::string rel = "scenes/neumann_freezing.json";
  json j = test::read_data_json(rel);
  j["time"]["integrator"] = "implicit";  // no dt_s
  test::expect_error_naming<InputError>([&] { scene_from_json(j, test::data_path(rel), {}); },
                                        "dt_s");
  j["time"]["dt_s"] = 100.0;
  j["time"]["newton_tol_K"] = -1.0;
  test::expect_error_naming<InputError>([&] { scene_from_json(j, test::data_path(rel), {}); },
                                        "newton_tol_K");
  j["time"]["newton_tol_K"] = 1e-6;
  j["time"]["linear_solver"] = "cg";
  test::expect_error_naming<InputError>([&] { scene_from_json(j, test::data_path(rel), {}); },
                                        "linear_solver");
  json c = test::read_data_json("scenes/slope_tiny.json");
  c["time"]["integrator"] = "cvode";  // not for coupled scenes
  test::expect_error_naming<InputError>(
      [&] { scene_from_json(c, test::data_path("scenes/slope_tiny.json"), {}); }, "integrator");
}
