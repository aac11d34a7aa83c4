// Issue 16: the heat carried by the computed Darcy flux (docs/sph-model.md section 3.6) and the
// permeability laws of the pore water (section 5.3). The columns of data/scenes/darcy_advection_*
// between two drained faces: the flux equals k dh / L to 1e-6 and the temperature follows the van
// Genuchten-Alves solution built from it to 1 %; "none" leaves the temperature unadvected; bad
// keys are refused naming the key; each permeability law against its closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/hydraulic_permeability.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/darcy_reference.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "test_data.hpp"

using namespace casmf;
using namespace casmf::sph;
using json = nlohmann::json;

namespace {

using test::expect_error_naming;
const auto data = test::data_path;
const auto read_json = test::read_data_json;

struct ColumnRun {
  DarcyColumnError q;
  double e_inf = NAN;
  double net_inflow_m3 = NAN;  // water in through the drained faces, m^3 per m
  double through_m3 = NAN;     // q H t: the volume that crossed the column, m^3 per m
};

ColumnRun run_column(const std::string& name, double end_s = 0.0) {
  SceneOverrides o;
  o.vtu = false;
  if (end_s > 0.0) o.end_s = end_s;
  auto m = build_model(load_scene(data("scenes/" + name), o));
  RunOptions ro;
  ro.progress = false;
  const RunResult r = run_with_references(*m, ro);
  ColumnRun c;
  c.q = darcy_column_error(*m);
  if (!r.errors.empty()) c.e_inf = r.errors.back().e_inf;
  const auto& box = m->scene.bodies[0].box;
  c.net_inflow_m3 = m->hydro->inflow_volume;
  c.through_m3 = c.q.q_expected * (box[3] - box[1]) * m->scene.end_s;
  return c;
}

}  // namespace

TEST(DarcyAdvection, Peclet05FluxIsKDhOverLAndProfileWithin1Percent) {
  const ColumnRun c = run_column("darcy_advection_pe05.json");
  std::printf("Pe 0.5: q %.9g (k dh/L %.9g), max rel %.2e, T e_inf %.4f, net inflow %.2e of %.3g\n",
              c.q.q_mean, c.q.q_expected, c.q.max_rel, c.e_inf, c.net_inflow_m3, c.through_m3);
  EXPECT_LT(c.q.max_rel, 1e-6);
  EXPECT_LT(c.e_inf, 1e-2);
  // incompressible steady flow: what enters at x = 0 leaves at x = L
  EXPECT_LT(std::abs(c.net_inflow_m3), 1e-6 * c.through_m3);
}

TEST(DarcyAdvection, Peclet5FluxIsKDhOverL) {
  // the profile at Pe 5 to 1.2 s is casmf verify's row (0.86 %, 18 s; the scheme's test at 0.3 s
  // is RigidThermalHydraulic.Ssprk3AndDispersionCorrectionOnThePe5Column); here the flux after
  // 0.2 s
  const ColumnRun c = run_column("darcy_advection_pe5.json", 0.2);
  std::printf("Pe 5: q %.9g (k dh/L %.9g), max rel %.2e\n", c.q.q_mean, c.q.q_expected,
              c.q.max_rel);
  EXPECT_LT(c.q.max_rel, 1e-6);
  EXPECT_LT(std::abs(c.net_inflow_m3), 1e-6 * c.through_m3);
}

TEST(DarcyAdvection, NoneLeavesTheHeatUnadvected) {
  // the same column without advection is far from the advected reference: the check can fail
  json j = read_json("scenes/darcy_advection_pe05.json");
  j["thermal"]["advection"] = "none";
  j["thermal"].erase("dispersion_correction");  // it corrects the advection: refused without it
  j.erase("reference");
  SceneOverrides o;
  o.vtu = false;
  auto m = build_model(scene_from_json(j, data("scenes/darcy_advection_pe05.json"), o));
  EXPECT_EQ(m->scene.advection_flux, Scene::AdvectionFlux::none);
  EXPECT_FALSE(m->scene.advection);
  for (std::size_t i = 0; i < m->P().n_real; ++i) ASSERT_EQ(m->heat->w(i)[0], 0.0);
}

TEST(DarcyAdvection, BadKeysNameTheKey) {
  const std::string f = data("scenes/darcy_advection_pe05.json");
  json j = read_json("scenes/darcy_advection_pe05.json");
  j["thermal"]["advection"] = "computed";
  expect_error_naming<InputError>([&] { scene_from_json(j, f, {}); }, "advection");
  // darcy needs the water's flux
  json t = read_json("scenes/advection_diffusion_pe05.json");
  t["thermal"]["advection"] = "darcy";
  expect_error_naming<InputError>([&] { scene_from_json(t, f, {}); }, "hydraulic");
  json k = read_json("scenes/darcy_advection_pe05.json");
  k["hydraulic"]["materials"]["slab"]["Omega"] = 5.0;  // only with impedance
  expect_error_naming<InputError>([&] { scene_from_json(k, f, {}); }, "Omega");
  k["hydraulic"]["materials"]["slab"]["permeability"] = "impedance";
  k["hydraulic"]["materials"]["slab"]["k_min_ratio"] = 0.0;
  expect_error_naming<InputError>([&] { scene_from_json(k, f, {}); }, "k_min_ratio");
}

TEST(PermeabilityLaws, ConstantMaterialFileAndImpedance) {
  HydraulicMaterial c;
  c.k_unfrozen = 2e-7;
  c.k_frozen = 3e-10;
  const auto lc = make_permeability(c, 0.4);
  EXPECT_EQ(lc->evaluate(0.3, 0.6, true).k, 3e-10);
  EXPECT_EQ(lc->evaluate(0.3, 0.6, false).k, 2e-7);
  EXPECT_EQ(lc->evaluate(0.3, 0.6, false).dk_dSr, 0.0);

  HydraulicMaterial mf;
  mf.type = PermeabilityType::material_file;
  mf.relation = Permeability{};
  mf.relation->k0 = 1e-8;
  const auto lm = make_permeability(mf, 0.4);
  const PermeabilityValue direct = mf.relation->evaluate(0.7, 0.8);
  EXPECT_EQ(lm->evaluate(0.7, 0.8, true).k, direct.k);  // the libcasmf relation, untouched
  EXPECT_EQ(lm->evaluate(0.7, 0.8, false).dk_dSr, direct.dk_dSr);

  HydraulicMaterial im;
  im.type = PermeabilityType::impedance;
  im.k_unfrozen = 1e-6;
  im.Omega = 7.0;
  im.k_min_ratio = 1e-5;
  const double n = 0.4;
  const auto li = make_permeability(im, n);
  EXPECT_DOUBLE_EQ(li->evaluate(1.0, 0.0, false).k, 1e-6);  // no ice: ksat
  // Sr = 0.75: Si = 0.25, Omega n Si = 0.7
  EXPECT_NEAR(li->evaluate(0.75, 0.0, true).k, 1e-6 * std::pow(10.0, -0.7), 1e-20);
  // derivative against a central difference
  const double Sr = 0.75, d = 1e-6;
  const double fd = (li->evaluate(Sr + d, 0, true).k - li->evaluate(Sr - d, 0, true).k) / (2 * d);
  EXPECT_NEAR(li->evaluate(Sr, 0, true).dk_dSr, fd, 1e-6 * std::abs(fd));
  // all ice: 10^-2.8 > 1e-5, so no floor; with Omega 20 the floor 1e-5 holds
  EXPECT_NEAR(li->evaluate(0.0, 0.0, true).k, 1e-6 * std::pow(10.0, -2.8), 1e-20);
  im.Omega = 20.0;
  const auto lf = make_permeability(im, n);
  EXPECT_DOUBLE_EQ(lf->evaluate(0.0, 0.0, true).k, 1e-11);
  EXPECT_EQ(lf->evaluate(0.05, 0.0, true).dk_dSr, 0.0);  // on the floor
}
