// Pore water in rigid scenes: hydrostatic rest, TPI stability (alpha 0.5 vs 0.8), the water
// mass balance and the coarse freezing column against the 1D finite-volume reference, threads,
// and the validation of hydraulic scene keys.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"
#include "casmf/io/material.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"

using namespace casmf::sph;
using nlohmann::json;

namespace {

const std::string kFile = std::string(CASMF_DATA_DIR) + "/scenes/freezing_column.json";

json column() {
  std::ifstream f(kFile);
  return json::parse(f);
}

std::unique_ptr<Model> model(const json& j, double dx) {
  SceneOverrides o;
  o.vtu = false;
  o.dx = dx;
  return build_model(scene_from_json(j, kFile, o));
}

RunResult run_quiet(Model& m) {
  RunOptions ro;
  ro.progress = false;
  return run_with_references(m, ro);
}

// Largest |pl - gamma_w (H - y)| over the real particles, relative to gamma_w H.
double hydrostatic_error(const Model& m) {
  const double gw = m.scene.hydraulic->gamma_w(), H = 2.0;
  double e = 0.0;
  for (std::size_t i = 0; i < m.P().n_real; ++i)
    e = std::max(e, std::abs(m.hydro->pl[i] - gw * (H - m.P().x[1][i])));
  return e / (gw * H);
}

json unfrozen_column() {
  json j = column();
  j["boundaries"][0]["T_C"] = 1.0;  // no freezing
  j["time"]["end_s"] = 72000.0;
  j["time"]["output_times_s"] = {72000.0};
  j["hydraulic"].erase("reference");
  return j;
}

}  // namespace

TEST(Hydraulic, HydrostaticColumnStaysHydrostaticTpiAndExplicit) {
  for (const char* integ : {"tpi", "explicit"}) {
    json j = unfrozen_column();
    j["hydraulic"]["integrator"] = integ;
    j["hydraulic"]["Kl_Pa"] = 1e5;  // explicit steps of about 1e4 s at dx = 0.04 m
    auto m = model(j, 0.04);
    run_quiet(*m);
    EXPECT_LT(hydrostatic_error(*m), 0.01) << integ;
  }
}

TEST(Hydraulic, TpiAlpha05ConvergesAlpha08Diverges) {
  // incompressible water relaxing from pl = 0 to the hydrostatic field (a diffusion problem
  // with no storage: the TPI sweep is the only dynamics)
  auto relax = [](double alpha) {
    json j = unfrozen_column();
    j["hydraulic"].erase("Kl_Pa");
    j["hydraulic"]["sweeps"] = 1;
    j["hydraulic"]["alpha"] = alpha;
    j["hydraulic"]["negative_pressure_stabilisation"] = false;
    j["hydraulic"]["initial"] = {{"pl_Pa", 0.0}};
    j["hydraulic"]["dt_max_s"] = 10.0;  // 7200 sweeps over 20 h
    auto m = model(j, 0.04);
    run_quiet(*m);
    return hydrostatic_error(*m);
  };
  const double e05 = relax(0.5), e08 = relax(0.8);
  std::printf("TPI relaxation, 7200 sweeps: alpha 0.5 error %.3g, alpha 0.8 error %.3g\n", e05,
              e08);
  EXPECT_LT(e05, 0.01);
  EXPECT_TRUE(!(e08 < 1e3)) << e08;  // diverged (or nan)
}

TEST(Hydraulic, CoarseFreezingColumnMatchesFvAndConservesWater) {
  json j = column();
  j["time"]["end_s"] = 144000.0;
  j["time"]["output_times_s"] = {72000.0, 144000.0};
  auto m = model(j, 0.02);  // the scene's dx over 40 h (dx = 0.04 m misses Si by 0.12)
  const RunResult r = run_quiet(*m);
  const json h = json::parse(r.summary)["hydraulic"];
  ASSERT_EQ(h["reference_errors"].size(), 2u);
  for (const json& e : h["reference_errors"]) {
    EXPECT_LT(e["T_max_abs_K"].get<double>(), 0.25) << e.dump();
    EXPECT_LT(e["Si_max_abs"].get<double>(), 0.08) << e.dump();
    EXPECT_LT(e["pl_max_abs_Pa"].get<double>(), 2000.0) << e.dump();
  }
  const double dM =
      h["water_mass_final_kg_per_m"].get<double>() - h["water_mass_initial_kg_per_m"].get<double>();
  const double in = h["inflow_kg_per_m"].get<double>();
  EXPECT_LT(dM, 0.0);  // ice expansion expels water through the drained bottom
  EXPECT_LT(in, 0.0);
  // TPI is not exactly conservative (pair differences p*_j - p_i^{n+1}, 20 sweeps per step):
  // 3 % measured at 40 h
  EXPECT_LT(std::abs(dM - in), 0.10 * std::abs(dM)) << dM << " " << in;
}

TEST(Hydraulic, ExplicitFreezingColumnConservesWaterExactly) {
  // explicit updates use antisymmetric pair fluxes: water + ice + stored water changes by the
  // drained inflow to round-off (soft water, Kl = 1e5 Pa, so that explicit steps are affordable)
  json j = column();
  j["hydraulic"]["integrator"] = "explicit";
  j["hydraulic"]["Kl_Pa"] = 1e5;
  j["hydraulic"].erase("reference");
  j["time"]["end_s"] = 144000.0;
  j["time"]["output_times_s"] = {144000.0};
  auto m = model(j, 0.04);
  const RunResult r = run_quiet(*m);
  const json h = json::parse(r.summary)["hydraulic"];
  const double M0 = h["water_mass_initial_kg_per_m"].get<double>();
  const double err = h["mass_balance_error_kg_per_m"].get<double>();
  EXPECT_LT(std::abs(err), 1e-12 * M0) << err;
  // the freezing did move water between ice, liquid and storage
  EXPECT_GT(m->hydro->stored_volume, 1e-5);
}

TEST(Hydraulic, ThreadsDoNotChangeResults) {
  const auto saved = parallel_threshold;
  parallel_threshold = 0;
  std::vector<std::vector<double>> pl;
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    json j = column();
    j["time"]["end_s"] = 20000.0;
    j["time"]["output_times_s"] = {20000.0};
    j["hydraulic"].erase("reference");
    auto m = model(j, 0.04);
    run_quiet(*m);
    pl.push_back(m->hydro->pl);
  }
  parallel_threshold = saved;
  EXPECT_EQ(pl[0], pl[1]);
}

TEST(Hydraulic, BadKeysRejectedWithClearMessages) {
  auto message = [](const std::function<void(json&)>& edit) {
    json j = column();
    edit(j);
    try {
      model(j, 0.04);
    } catch (const casmf::InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto has = [](const std::string& m, const std::string& s) {
    return m.find(s) != std::string::npos;
  };
  std::string m = message([](json& j) { j["hydraulic"]["alpha"] = 1.5; });
  EXPECT_TRUE(has(m, "hydraulic.alpha") && has(m, "0 <= alpha <= 1")) << m;
  m = message([](json& j) { j["hydraulic"]["materials"] = json::object(); });
  EXPECT_TRUE(has(m, "soil") && has(m, "permeability")) << m;
  m = message([](json& j) { j["hydraulic"]["boundaries"][0]["boundary"] = "nowhere"; });
  EXPECT_TRUE(has(m, "unknown boundary \"nowhere\"")) << m;
  m = message([](json& j) { j["hydraulic"]["boundaries"][0].erase("pl_Pa"); });
  EXPECT_TRUE(has(m, "pl_Pa") && has(m, "drained pore pressure")) << m;
  m = message([](json& j) {
    j["hydraulic"]["integrator"] = "explicit";
    j["hydraulic"].erase("Kl_Pa");
  });
  EXPECT_TRUE(has(m, "Kl_Pa") && has(m, "bulk modulus")) << m;
  m = message([](json& j) { j["hydraulic"]["kl"] = 1.0; });
  EXPECT_TRUE(has(m, "kl")) << m;
  m = message([](json& j) { j["hydraulic"]["linear_solver"] = "lu"; });
  EXPECT_TRUE(has(m, "hydraulic.linear_solver") && has(m, "bicgstab_ilu0")) << m;
  m = message([](json& j) { j["physics"] = {"thermal"}; });
  EXPECT_TRUE(has(m, "needs \"hydraulic\" in physics")) << m;
  m = message([](json& j) { j.erase("hydraulic"); });
  EXPECT_TRUE(has(m, "hydraulic object")) << m;
}

TEST(Hydraulic, ShepardFilterKeepsHydrostaticColumn) {
  json j = unfrozen_column();
  j["hydraulic"]["shepard_every"] = 1;
  auto m = model(j, 0.04);
  run_quiet(*m);
  EXPECT_LT(hydrostatic_error(*m), 0.01);
}

TEST(Hydraulic, PondingHeadOnThawedSurfaceOnly) {
  json j = unfrozen_column();
  j["hydraulic"]["ponding"] = {{"boundary", "top"}, {"head_m", -0.1}};
  auto m = model(j, 0.04);
  run_quiet(*m);
  const double gw = m->scene.hydraulic->gamma_w();
  int n_top = 0;
  for (std::size_t i = 0; i < m->P().n_real; ++i)
    if (m->P().x[1][i] > 2.0 - 0.04) {
      ++n_top;
      EXPECT_EQ(m->hydro->fixed[i], 1);
      EXPECT_DOUBLE_EQ(m->hydro->pl[i], -0.1 * gw);
    }
  EXPECT_EQ(n_top, 5);
  // a frozen surface does not pond
  json f = column();
  f.erase("reference");
  f["hydraulic"].erase("reference");
  f["hydraulic"]["ponding"] = {{"boundary", "top"}, {"head_m", -0.1}};
  f["time"]["end_s"] = 20000.0;
  f["time"]["output_times_s"] = {20000.0};
  auto mf = model(f, 0.04);
  run_quiet(*mf);
  for (std::size_t i = 0; i < mf->P().n_real; ++i)
    if (mf->P().x[1][i] > 2.0 - 0.04) {
      EXPECT_EQ(mf->hydro->frozen[i], 1);
      EXPECT_EQ(mf->hydro->fixed[i], 0);
    }
}

TEST(Hydraulic, ImpermeableThawFrontSealsTheFrozenZone) {
  auto inflow = [](bool sealed) {
    json j = column();
    j["hydraulic"].erase("reference");
    j["hydraulic"]["thaw_front_impermeable"] = sealed;
    j["time"]["end_s"] = 72000.0;
    j["time"]["output_times_s"] = {72000.0};
    auto m = model(j, 0.04);
    const RunResult r = run_quiet(*m);
    return json::parse(r.summary)["hydraulic"]["inflow_kg_per_m"].get<double>();
  };
  const double open = inflow(false), sealed = inflow(true);
  EXPECT_LT(open, -0.1);  // kg/m expelled through the drained bottom
  EXPECT_LT(std::abs(sealed), 1e-3 * std::abs(open)) << sealed << " " << open;
}

TEST(Hydraulic, PermeabilityFromTheMaterialFile) {
  json j = unfrozen_column();
  j["materials"]["soil"] = {{"file", "../params/table5_clay.json"}, {"porosity", 0.4}};
  j["hydraulic"]["materials"]["soil"] = {{"permeability", "material_file"}};
  auto m = model(j, 0.04);
  const casmf::Material mat =
      casmf::load_material(std::string(CASMF_DATA_DIR) + "/params/table5_clay.json");
  ASSERT_TRUE(mat.permeability.has_value());
  const double e = 0.4 / 0.6;
  for (std::size_t i = 0; i < m->P().n_real; i += 7)
    EXPECT_DOUBLE_EQ(m->hydro->k[i], mat.permeability->evaluate(m->heat->Sr[i], e).k);
  // and the combination with constant values is rejected
  j["hydraulic"]["materials"]["soil"]["k_m_s"] = 1e-8;
  EXPECT_THROW(model(j, 0.04), casmf::InputError);
}

namespace {

// The excess-pressure column of the two series tests: unfrozen, drained bottom, impermeable
// top, uniform initial excess p0 over the hydrostatic field; u = sum 4 p0 / (M pi)
// sin(M pi y / 2H) exp(-M^2 pi^2 c_v t / 4H^2), M = 2m + 1, c_v = k Kl / (gamma_w n).
struct ExcessColumn {
  double H = 2.0, p0 = 1e4, k = 1e-6, Kl = 1e5, n = 0.44, gw = 9810.0;
  double cv() const { return k * Kl / (gw * n); }
  double t() const { return 0.2 * H * H / cv(); }  // T_v = 0.2
  json scene(const char* integ) const {
    json j = unfrozen_column();
    j["hydraulic"]["integrator"] = integ;
    j["hydraulic"]["Kl_Pa"] = Kl;
    j["hydraulic"]["materials"]["soil"]["k_m_s"] = k;
    j["hydraulic"]["initial"] = {{"water_table_m", H}, {"pl_Pa", p0}};
    j["time"]["end_s"] = t();
    j["time"]["output_times_s"] = {t()};
    return j;
  }
  // max |u - u_series| / p0 over the real particles at the end
  double error(const Model& m) const {
    double e = 0.0;
    for (std::size_t i = 0; i < m.P().n_real; ++i) {
      const double y = m.P().x[1][i];
      double u = 0.0;
      for (int q = 0; q < 200; ++q) {
        const double M = (2.0 * q + 1.0) * M_PI;
        u += 4.0 * p0 / M * std::sin(M * y / (2.0 * H)) *
             std::exp(-M * M * cv() * t() / (4.0 * H * H));
      }
      e = std::max(e, std::abs(m.hydro->pl[i] - gw * (H - y) - u));
    }
    return e / p0;
  }
};

}  // namespace

TEST(Hydraulic, ExcessPressureDiffusionMatchesSeriesExplicitAndTpi) {
  // the excess-pressure column, compared at T_v = c_v t / H^2 = 0.2
  const ExcessColumn c;
  auto error = [&](const char* integ, double dt_max, const char* storage, int sweeps = 1) {
    json j = c.scene(integ);
    j["hydraulic"]["sweeps"] = sweeps;
    j["hydraulic"]["tpi_storage"] = storage;
    if (dt_max > 0) j["hydraulic"]["dt_max_s"] = dt_max;
    auto m = model(j, 0.04);
    run_quiet(*m);
    const double e = c.error(*m);
    std::printf("%s dt_max %g storage %s: max |u - u_series| / p0 = %.3g\n", integ, dt_max, storage,
                e);
    return e;
  };
  // explicit (dt = 0.1 gamma_w C h^2 / k = 10 s): the 2 % consolidation target
  EXPECT_LT(error("explicit", 0.0, "p_n"), 0.02);
  // TPI with 20 sweeps per 100 s step (diffusion number ~1): within 2 % as well (9 % at the
  // 530 s heat step)
  EXPECT_LT(error("tpi", 100.0, "p_n", 20), 0.02);
  // TPI, one sweep per step: a lagged first-order scheme (neighbours at p*), error about
  // proportional to the step; 5 % at 5 s, at least 2.5 times smaller than at 20 s
  const double e20 = error("tpi", 20.0, "p_n"), e5 = error("tpi", 5.0, "p_n");
  EXPECT_LT(e5, 0.05);
  EXPECT_GT(e20, 2.5 * e5);
  // the printed eq. 76 storage (C p*_i / dt) scales the storage by (1 - alpha): it does not
  // converge to the series as the step shrinks
  EXPECT_GT(error("tpi", 5.0, "p_star"), 0.1);
}

TEST(Hydraulic, ImplicitLinearSolversAgree) {
  // hydraulic.linear_solver: ILU(0) and the diagonal give the same pressures (tolerance 1e-10)
  const ExcessColumn c;
  std::unique_ptr<Model> m[2];
  for (int k = 0; k < 2; ++k) {
    json j = c.scene("implicit");
    j["hydraulic"]["dt_max_s"] = 400.0;
    j["hydraulic"]["linear_solver"] = k == 0 ? "bicgstab_diagonal" : "bicgstab_ilu0";
    m[k] = model(j, 0.04);
    run_quiet(*m[k]);
  }
  double d = 0.0, p = 0.0;
  for (std::size_t i = 0; i < m[0]->P().n_real; ++i) {
    d = std::max(d, std::abs(m[0]->hydro->pl[i] - m[1]->hydro->pl[i]));
    p = std::max(p, std::abs(m[0]->hydro->pl[i]));
  }
  const LinearCounters &a = m[0]->hydro->linear, &b = m[1]->hydro->linear;
  std::printf(
      "max |pl_diag - pl_ilu0| = %.3g of %.3g Pa; its per solve %.1f (diag) %.1f (ILU(0))\n", d, p,
      double(a.iterations) / a.solves, double(b.iterations) / b.solves);
  EXPECT_GT(p, 0.0);
  EXPECT_LT(d, 1e-8 * p);
  EXPECT_EQ(a.solves, b.solves);
  EXPECT_EQ(b.ilu_solves + b.direct_fallbacks, 0);
  EXPECT_LE(b.iterations, a.iterations);
}

TEST(Hydraulic, ImplicitDiffusionHasNoStepLimitAndConvergesFirstOrder) {
  // the series problem above, backward Euler with steps 10 to 40 times the explicit limit (10 s;
  // 400 s is just under the heat step of the column)
  const ExcessColumn c;
  auto error = [&](double dt_max, long* solves) {
    json j = c.scene("implicit");
    j["hydraulic"]["dt_max_s"] = dt_max;
    auto m = model(j, 0.04);
    run_quiet(*m);
    const double e = c.error(*m);
    *solves = m->hydro->linear.solves;
    EXPECT_LT(m->hydro->linear.residual_max, 1e-8);
    std::printf("implicit dt_max %g: %ld solves, %ld direct, max |u - u_series| / p0 = %.3g\n",
                dt_max, *solves, m->hydro->linear.direct_fallbacks, e);
    return e;
  };
  long s400 = 0, s200 = 0, s100 = 0;
  const double e400 = error(400.0, &s400), e200 = error(200.0, &s200), e100 = error(100.0, &s100);
  // the step really is dt_max (t / 200 s = 173 steps; explicit needs 3453 of 10 s)
  EXPECT_GE(s200, 173);
  EXPECT_LE(s200, 175);
  EXPECT_LT(e100, 0.02);
  // first order: halving the step roughly halves the error
  EXPECT_GT(e400 / e200, 1.6);
  EXPECT_LT(e400 / e200, 2.4);
  EXPECT_GT(e200 / e100, 1.6);
  EXPECT_LT(e200 / e100, 2.4);
}
