// Coupled thermo-hydro-mechanical scenes at the coarse resolution of the dx study (0.1 m of 0.2,
// 0.1, 0.05) against their closed forms (docs/consolidation-references.md), within 2 % of q
// (pl), of the final or largest settlement (uy) and of the temperature step (T): Terzaghi with
// explicit pore pressure and an artificial water bulk modulus, Terzaghi with TPI and
// incompressible water, the thermo-elastic consolidation of the paper's 5.4; thread
// independence of the coupled step; bad coupling keys.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/consolidation_reference.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "test_data.hpp"

using namespace casmf;
using namespace casmf::sph;
using json = nlohmann::json;

namespace {

using test::expect_error_naming;
const auto data = test::data_path;
const auto read_json = test::read_data_json;

json run_scene(const json& j, const std::string& name) {
  auto m = build_model(scene_from_json(j, data("scenes/" + name), {}));
  RunOptions o;
  o.progress = false;
  return json::parse(run_with_references(*m, o).summary);
}

const double kM = 6e6 * 0.6 / (1.4 * 0.2);  // constrained modulus of the columns, Pa
const double kCvIncompressible = 4e-3 * kM / 9810.0;

}  // namespace

TEST(CoupledTerzaghi, ExplicitWithArtificialKlWithin2Percent) {
  const double cv = kCvIncompressible / 2.0;  // n/Kl = 1/M: the storage doubles
  const json s = run_scene(
      consolidation_column(read_json("scenes/terzaghi_explicit.json"), 0.1, {0.1, 0.5}, cv),
      "terzaghi_explicit.json");
  const json& r = s.at("consolidation_reference");
  EXPECT_NEAR(r.at("c_v_m2_s").get<double>(), cv, 1e-6 * cv);
  EXPECT_LT(r.at("max_e_pl").get<double>(), 0.02);
  EXPECT_LT(r.at("max_e_uy").get<double>(), 0.02);
  // the explicit water step binds: the macro step stays at or below the solid step
  EXPECT_LE(s.at("coupled").at("time_scaling").at("max").get<double>(), 1.0 + 1e-12);
}

TEST(CoupledTerzaghi, TpiIncompressibleWithin2Percent) {
  const json s = run_scene(
      consolidation_column(read_json("scenes/terzaghi.json"), 0.1, {0.1, 0.5}, kCvIncompressible),
      "terzaghi.json");
  const json& r = s.at("consolidation_reference");
  EXPECT_LT(r.at("max_e_pl").get<double>(), 0.02);
  EXPECT_LT(r.at("max_e_uy").get<double>(), 0.02);
}

TEST(CoupledThermoelastic, PressureDisplacementAndTemperatureWithin2Percent) {
  const json s =
      run_scene(consolidation_column(read_json("scenes/thermoelastic_consolidation.json"), 0.1,
                                     {0.1, 0.5}, kCvIncompressible),
                "thermoelastic_consolidation.json");
  const json& r = s.at("consolidation_reference");
  EXPECT_LT(r.at("max_e_pl").get<double>(), 0.02);
  EXPECT_LT(r.at("max_e_uy").get<double>(), 0.02);
  EXPECT_LT(r.at("max_e_T").get<double>(), 0.02);
}

TEST(CoupledThermoelastic, ImplicitWaterInTheUndrainedSplitMatchesTheClosedFormWithStorage) {
  // Kl = n M (c_v halves), ten mechanical steps per macro step, time scaling 4: the pore
  // pressure's own undrained response is carried by the solid step by step, the solve lets it flow
  const std::string f = "scenes/thermoelastic_consolidation_implicit.json";
  const double cv = kCvIncompressible / 2.0;
  const json s = run_scene(consolidation_column(read_json(f), 0.1, {0.1, 0.5}, cv), f);
  const json& r = s.at("consolidation_reference");
  EXPECT_NEAR(r.at("c_v_m2_s").get<double>(), cv, 1e-6 * cv);
  EXPECT_LT(r.at("max_e_pl").get<double>(), 0.02);
  // uy over the largest settlement since t = 0+ (1.45e-4 m, a third of the incompressible
  // column's, the thermal heave taking back most of a consolidation that starts at B = 1/2):
  // the fixed bottom's first-order offset, the same few micrometres as in the other columns, is
  // 2.4-3.9 % of it at dx 0.1 (measured, damping 0.01 or 0.05); docs/sph-coupled-results.md
  EXPECT_LT(r.at("max_e_uy").get<double>(), 0.05);
  EXPECT_LT(r.at("max_e_T").get<double>(), 0.02);
  const json& c = s.at("coupled");
  EXPECT_GE(c.at("mechanical_steps").get<double>(), 9.0 * c.at("macro_steps").get<double>());
  const json& ls = s.at("hydraulic").at("linear_solver");
  EXPECT_EQ(ls.at("solves").get<long>(), c.at("macro_steps").get<long>());
  EXPECT_LT(ls.at("relative_residual_max").get<double>(), 1e-8);
}

TEST(CoupledThermoelastic, ImplicitIncompressibleWaterIsRefused) {
  const std::string f = "scenes/thermoelastic_consolidation_implicit.json";
  json j = consolidation_column(read_json(f), 0.2, {0.02}, kCvIncompressible);
  j["hydraulic"].erase("Kl_Pa");
  expect_error_naming<InputError>([&] { build_model(scene_from_json(j, data(f), {})); }, "Kl_Pa");
}

TEST(CoupledThreads, OneAndTwoThreadsGiveIdenticalFields) {
  json j = consolidation_column(read_json("scenes/thermoelastic_consolidation.json"), 0.2, {0.02},
                                5.243);
  const std::int64_t saved = parallel_threshold;
  parallel_threshold = 0;
  std::vector<double> pl[2], uy[2], T[2];
  for (int k = 0; k < 2; ++k) {
    omp_set_num_threads(k + 1);
    auto m = build_model(scene_from_json(j, data("scenes/thermoelastic_consolidation.json"), {}));
    RunOptions o;
    o.progress = false;
    run_with_references(*m, o);
    pl[k] = m->hydro->pl;
    uy[k] = m->mech->fields().u[1];
    T[k] = m->P().T;
  }
  parallel_threshold = saved;
  omp_set_num_threads(2);
  EXPECT_EQ(pl[0], pl[1]);
  EXPECT_EQ(uy[0], uy[1]);
  EXPECT_EQ(T[0], T[1]);
  double umax = 0.0;
  for (double u : uy[0]) umax = std::max(umax, std::abs(u));
  EXPECT_GT(umax, 0.0);  // something moved
}

TEST(CoupledScene, BadKeysAreNamed) {
  json j = read_json("scenes/terzaghi.json");
  j["coupling"]["mechanical_steps"] = 0;
  expect_error_naming<InputError>([&] { scene_from_json(j, "t.json", {}); },
                                  "coupling.mechanical_steps");
  j = read_json("scenes/terzaghi.json");
  j["mechanical"]["surcharge"].erase("pressure_Pa");
  expect_error_naming<InputError>([&] { scene_from_json(j, "t.json", {}); },
                                  "surcharge.pressure_Pa");
  j = read_json("scenes/freezing_column.json");
  j["coupling"] = json::object();
  expect_error_naming<InputError>([&] { scene_from_json(j, "t.json", {}); }, "coupling");
}

class CoupledRestart : public ::testing::TestWithParam<const char*> {};

TEST_P(CoupledRestart, ContinuesBitForBitFromACheckpoint) {
  const std::string file = std::string("scenes/") + GetParam() + ".json";
  json j = consolidation_column(read_json(file), 0.2, {0.02, 0.04}, 5.243);
  const double t_end = j["time"]["end_s"].get<double>();
  j["coupling"]["checkpoint_interval_s"] = 0.5 * t_end;
  j["coupling"]["adaptive_scaling"] = {{"v_rms_m_s", 1e-9}, {"quiet_steps", 3}};
  j["coupling"]["time_scaling_max"] = 2.0;
  // one folder per process: ctest runs and other checkouts may run this test at the same time
  const std::string base =
      ::testing::TempDir() + "casmf_restart_" + GetParam() + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(base);
  const Scene s = scene_from_json(j, data(file), {});
  auto fields = [](const Model& m) {
    std::vector<double> v = m.hydro->pl;
    for (double x : m.mech->fields().u[1]) v.push_back(x);
    for (const auto& st : m.mech->fields().state) v.push_back(st.sig[1]);
    for (double x : m.P().T) v.push_back(x);
    return v;
  };
  auto a = build_model(s);
  RunOptions o;
  o.progress = false;
  o.out_dir = base + "/a";
  const RunResult ra = run_with_references(*a, o);
  std::vector<std::filesystem::path> ckpts;
  for (const auto& e : std::filesystem::directory_iterator(base + "/a/checkpoints"))
    ckpts.push_back(e.path());
  std::sort(ckpts.begin(), ckpts.end());
  ASSERT_GE(ckpts.size(), 1u);
  auto b = build_model(s);
  o.out_dir = base + "/b";
  o.restart = ckpts.front().string();
  const RunResult rb = run_with_references(*b, o);
  EXPECT_EQ(ra.steps, rb.steps);
  const std::vector<double> fa = fields(*a), fb = fields(*b);
  ASSERT_EQ(fa.size(), fb.size());
  std::size_t differ = 0, first = fa.size();
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (fa[i] != fb[i]) ++differ, first = std::min(first, i);
  EXPECT_EQ(differ, 0u) << "first at " << first << " of " << fa.size() << ": "
                        << (first < fa.size() ? fa[first] - fb[first] : 0.0);
  if (json::parse(ra.summary)["hydraulic"].contains(
          "linear_solver")) {  // the counters carry across too
    EXPECT_EQ(json::parse(ra.summary)["hydraulic"]["linear_solver"]["solves"],
              json::parse(rb.summary)["hydraulic"]["linear_solver"]["solves"]);
  }
  // the automatic time scaling grew before the checkpoint and carries across it
  EXPECT_GT(json::parse(ra.summary)["coupled"]["time_scaling"]["max"].get<double>(), 1.0);
  // a corrupted checkpoint is refused with its name
  {
    std::fstream f(ckpts.front(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x7f');
  }
  auto c = build_model(s);
  o.out_dir = base + "/c";
  EXPECT_THROW(run_with_references(*c, o), InputError);
}

// TPI (p^{n-1} in the checkpoint) and implicit water in the undrained split (solver counters)
INSTANTIATE_TEST_SUITE_P(Water, CoupledRestart,
                         ::testing::Values("thermoelastic_consolidation",
                                           "thermoelastic_consolidation_implicit"));

// A saturated elastic column under gravity with a hydrostatic pore pressure (water table at the
// drained top, impermeable bottom): after the gravity-loading stage it stays at rest and the
// pore pressure stays hydrostatic.
TEST(CoupledColumn, HydrostaticColumnStaysAtRest) {
  const double L = 3.0, dx = 0.1, gw = 1000.0 * 9.81;
  const json j = {
      {"dx_m", dx},
      {"physics", {"hydraulic", "mechanical"}},
      {"materials", {{"soil", {{"rho_c_J_m3K", 1e6}, {"lambda_W_mK", 1.0}, {"porosity", 0.3}}}}},
      {"bodies", {{{"name", "col"}, {"rectangle_m", {0.0, 0.0, 0.6, L}}, {"material", "soil"}}}},
      {"boundaries",
       {{{"name", "top"}, {"side", "y_max"}, {"condition", "zero_flux"}},
        {{"name", "bottom"}, {"side", "y_min"}, {"condition", "zero_flux"}},
        {{"name", "left"}, {"side", "x_min"}, {"condition", "zero_flux"}},
        {{"name", "right"}, {"side", "x_max"}, {"condition", "zero_flux"}}}},
      {"hydraulic",
       {{"integrator", "explicit"},
        {"Kl_Pa", 1e8},
        {"negative_pressure_stabilisation", false},
        {"materials", {{"soil", {{"k_m_s", 1e-5}}}}},
        {"boundaries",
         {{{"boundary", "top"}, {"type", "drained"}, {"pl_Pa", 0.0}},
          {{"boundary", "bottom"}, {"type", "impermeable"}}}},
        {"initial", {{"water_table_m", L}}}}},
      {"mechanical",
       {{"materials",
         {{"soil", {{"model", "elastic"}, {"E_Pa", 2e7}, {"nu", 0.3}, {"rho_kg_m3", 2000.0}}}}},
        {"gravity_m_s2", {0.0, -9.81}},
        {"damping", {{"eta", 0.01}}},
        {"gravity_loading", {{"eta", 0.1}, {"ke_tolerance", 1e-6}}},
        {"walls",
         {{{"body", "col"}, {"side", "x_min"}, {"type", "free_slip"}},
          {{"body", "col"}, {"side", "x_max"}, {"type", "free_slip"}},
          {{"body", "col"}, {"side", "y_min"}, {"type", "no_slip"}}}}}},
      {"initial", {{"T_C", 10.0}}},
      {"time", {{"end_s", 1.0}, {"output_times_s", {1.0}}, {"vtu_interval_s", 0.0}}}};
  auto m = build_model(scene_from_json(j, data("scenes/hydrostatic_column.json"), {}));
  RunOptions o;
  o.progress = false;
  const RunResult r = run_with_references(*m, o);
  EXPECT_GT(json::parse(r.summary)["coupled"]["gravity_loading_steps"].get<long>(), 10);
  const auto& P = m->P();
  const MechFields& F = m->mech->fields();
  double v_max = 0.0, e_pl = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    v_max = std::max(v_max, std::hypot(F.v[0][i], F.v[1][i]));
    e_pl = std::max(e_pl, std::abs(m->hydro->pl[i] - gw * (L - P.x[1][i])));
  }
  EXPECT_LT(v_max, 1e-4);            // m/s, against a free-fall speed of ~3 m/s over the column
  EXPECT_LT(e_pl / (gw * L), 0.01);  // hydrostatic within 1 %
}
