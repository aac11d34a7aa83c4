// The heat kernel on small scenes: energy conservation, boundary fluxes, the free surface,
// thread-count independence, latent heat.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"

using namespace casmf::sph;
using nlohmann::json;

namespace {

// A closed 0.2 m x 0.1 m box (zero flux on all sides) with a warm and a cold half.
json box_scene(double dx, bool symmetric, bool enthalpy, bool freezing) {
  json mat = freezing ? json{{"porosity", 0.4},
                             {"Tf_C", 0.0},
                             {"thermal",
                              {{"lambda_s", 2.0},
                               {"lambda_l", 0.6},
                               {"lambda_i", 2.22},
                               {"c_s", 837.0},
                               {"c_l", 4190.0},
                               {"c_i", 2095.0},
                               {"rho_s", 2650.0},
                               {"rho_l", 1000.0}}},
                             {"sfcc", {{"type", "linear"}, {"Tf_C", 0.0}, {"Tm_C", -1.0}}}}
                      : json{{"rho_c_J_m3K", 2e6},
                             {"lambda_W_mK", {{"type", "exp"}, {"a", 1.0}, {"b", 0.1}}}};
  json s = {
      {"dx_m", dx},
      {"physics", {"thermal"}},
      {"materials", {{"m", mat}}},
      {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, 0.2, 0.1}}, {"material", "m"}}}},
      {"boundaries",
       {{{"side", "x_min"}, {"condition", "zero_flux"}},
        {{"side", "x_max"}, {"condition", "zero_flux"}},
        {{"side", "y_min"}, {"condition", "zero_flux"}},
        {{"side", "y_max"}, {"condition", "zero_flux"}}}},
      {"thermal",
       {{"gradient", symmetric ? "symmetric" : "corrected"},
        {"latent_heat", enthalpy ? "enthalpy" : "apparent"}}},
      {"initial", {{"T_C", -3.0}, {"regions", {{{"box_m", {0.1, 0.0, 0.2, 0.05}}, {"T_C", 4.0}}}}}},
      {"time", {{"end_s", 3000.0}, {"cfl", 0.1}}}};
  return s;
}

RunResult run_json(const json& j, std::unique_ptr<Model>* keep = nullptr) {
  const Scene s = scene_from_json(j, "test.json", {});
  auto m = build_model(s);
  RunOptions o;
  o.progress = false;
  RunResult r = run_with_references(*m, o);
  if (keep) *keep = std::move(m);
  return r;
}

double rel_energy(const RunResult& r) {
  return std::abs(r.energy_final - r.energy_initial) / std::abs(r.energy_initial);
}

}  // namespace

TEST(Energy, SymmetricEnthalpyFormConservesTo1e12WithFreezing) {
  const RunResult r = run_json(box_scene(0.01, true, true, true));
  EXPECT_GT(r.steps, 10);
  EXPECT_LT(rel_energy(r), 1e-12) << r.energy_initial << " -> " << r.energy_final;
}

TEST(Energy, SymmetricConstantCapacityConservesTo1e12) {
  const RunResult r = run_json(box_scene(0.01, true, false, false));
  EXPECT_LT(rel_energy(r), 1e-12);
}

TEST(Energy, CorrectedOperatorsErrorReportedAndFallsWithDx) {
  // Mirrors make a regular lattice everywhere, where corrected and symmetric pairs coincide;
  // free edges (no boundary particles: insulated in the symmetric form) are where the corrected
  // operators lose conservation.
  auto free_box = [](double dx) {
    json j = box_scene(dx, false, true, true);
    j["boundaries"] = json::array();
    return j;
  };
  const double e1 = rel_energy(run_json(free_box(0.02)));
  const double e2 = rel_energy(run_json(free_box(0.01)));
  std::printf("corrected operators, energy change: %.3e (dx 0.02), %.3e (dx 0.01)\n", e1, e2);
  RecordProperty("energy_dx002", std::to_string(e1));
  RecordProperty("energy_dx001", std::to_string(e2));
  EXPECT_GT(e1, 1e-9);      // not conservative by construction
  EXPECT_LT(e2, 0.5 * e1);  // measured 2.79e-2 -> 1.09e-2: first order in dx
  json j = free_box(0.01);
  j["time"]["cfl"] = 0.025;
  const double e3 = rel_energy(run_json(j));
  std::printf("corrected operators, energy change at dx 0.01 with C_CFL 0.025: %.3e\n", e3);
  RecordProperty("energy_dx001_cfl0025", std::to_string(e3));
}

TEST(Boundary, PrescribedFluxAddsExactlyQAT) {
  json j = box_scene(0.01, true, false, false);
  j["boundaries"][0] = {{"side", "x_min"}, {"condition", "flux"}, {"q_W_m2", 250.0}};
  const RunResult r = run_json(j);
  const double expected = 250.0 * 0.1 * 3000.0;  // q * face length * time, J per m depth
  EXPECT_NEAR(r.energy_final - r.energy_initial, expected, 1e-9 * expected);
}

TEST(Boundary, RobinFluxAtStartMatchesHTimesJump) {
  json j = box_scene(0.01, true, false, false);
  j["initial"] = {{"T_C", 5.0}};
  j["boundaries"][1] = {
      {"side", "x_max"}, {"condition", "robin"}, {"h_W_m2K", 10.0}, {"T_env_C", -5.0}};
  j["time"]["end_s"] = 1.0;
  const RunResult r = run_json(j);
  const double expected = 10.0 * (-10.0) * 0.1 * 1.0;  // into the body, 1 s
  EXPECT_NEAR(r.energy_final - r.energy_initial, expected, 1e-3 * std::abs(expected));
}

TEST(Boundary, FreeSurfaceDetectedOnTheOpenEdgesOnly) {
  json j = box_scene(0.01, false, false, false);
  j["boundaries"] = json::array({{{"side", "y_min"}, {"condition", "zero_flux"}}});
  j["thermal"]["free_surface"] = {{"T_C", 7.0}};
  j["time"]["end_s"] = 1.0;
  std::unique_ptr<Model> m;
  run_json(j, &m);
  const auto& P = m->P();
  std::size_t n = 0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double x = P.x[0][i], y = P.x[1][i];
    const bool edge = x < 0.01 || x > 0.19 || y > 0.09;  // open sides: left, right, top
    if (P.fixed_T[i]) {
      ++n;
      EXPECT_TRUE(edge) << x << " " << y;
      EXPECT_DOUBLE_EQ(P.T[i], 273.15 + 7.0);
    }
    if (edge) {
      EXPECT_TRUE(P.fixed_T[i]) << x << " " << y;
    }
  }
  EXPECT_EQ(n, std::size_t(20 + 10 + 10 - 2));
}

// thermal.free_surface with h_W_m2K: a Robin exchange through the detected surface instead of a
// held temperature, with the half spacing between particle and face conducted in series
// (h_eff = h / (1 + h dx / (2 lambda)); docs/sph-scenes.md). The flat top of a box carries one
// face of its width; explicit and implicit heat take the same energy in the first second.
TEST(Boundary, FreeSurfaceRobinExchangesHeffTimesJump) {
  for (const bool implicit : {false, true}) {
    json j = box_scene(0.01, false, false, false);
    j["materials"]["m"] = {{"rho_c_J_m3K", 2e6}, {"lambda_W_mK", 0.8}};
    j["boundaries"].erase(3);  // the top (y_max) is the free surface
    j["thermal"]["free_surface"] = {{"T_C", -5.0}, {"h_W_m2K", 100.0}};
    j["initial"] = {{"T_C", 5.0}};
    j["time"]["end_s"] = 1.0;
    if (implicit) {
      j["time"]["integrator"] = "implicit";
      j["time"]["dt_s"] = 0.25;
    }
    std::unique_ptr<Model> m;
    const RunResult r = run_json(j, &m);
    EXPECT_EQ(m->n_free_surface, std::size_t(20));
    for (std::size_t i = 0; i < m->P().n_real; ++i) EXPECT_FALSE(m->P().fixed_T[i]);
    const double h_eff = 100.0 / (1.0 + 100.0 * 0.005 / 0.8);  // 61.5 W/m^2/K
    const double expected = h_eff * (-10.0) * 0.2 * 1.0;       // into the body, 1 s
    EXPECT_NEAR(r.energy_final - r.energy_initial, expected, 2e-3 * std::abs(expected))
        << (implicit ? "implicit" : "explicit");
  }
}

TEST(Threads, OneAndTwoThreadsGiveTheSameTemperatures) {
  const std::int64_t keep = parallel_threshold;
  parallel_threshold = 0;  // parallel loops even on this small scene
  json j = box_scene(0.005, false, false, true);
  j["time"]["end_s"] = 300.0;
  std::vector<double> T[2];
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
    std::unique_ptr<Model> m;
    run_json(j, &m);
    T[t - 1] = m->P().T;
  }
  omp_set_num_threads(2);
  parallel_threshold = keep;
  ASSERT_EQ(T[0].size(), T[1].size());
  double d = 0.0;
  for (std::size_t i = 0; i < T[0].size(); ++i) d = std::max(d, std::abs(T[0][i] - T[1][i]));
  EXPECT_LE(d, 1e-12);
}

TEST(LatentHeat, ApparentFormConvergesToEnthalpyFormWithTheDTCap) {
  // the apparent heat capacity lags across the band; its gap to the enthalpy form shrinks with
  // the cap on the temperature change per step
  std::unique_ptr<Model> e;
  run_json(box_scene(0.01, false, true, true), &e);
  auto gap = [&](double cap) {
    json j = box_scene(0.01, false, false, true);
    j["time"]["max_dT_K"] = cap;
    std::unique_ptr<Model> a;
    run_json(j, &a);
    double d = 0.0;
    for (std::size_t i = 0; i < a->P().n_real; ++i)
      d = std::max(d, std::abs(a->P().T[i] - e->P().T[i]));
    return d;
  };
  const double g1 = gap(0.25), g2 = gap(0.025);
  std::printf("apparent vs enthalpy: max |dT| %.3e K (cap 0.25 K), %.3e K (cap 0.025 K)\n", g1, g2);
  EXPECT_LT(g2, 0.5 * g1);
  EXPECT_LT(g1, 0.2);  // K, against a 7 K initial jump
}
