// The thaw-slope scene pieces (docs/slope-scenes.md) on the tiny slope (dx = 1.2 m, two polygon
// bodies: an active CASM-F layer over an elastic CASM-F rock layer): the elastic gravity stage
// and the p0* reset after it, the vertical stress at the crest against rho g depth, walls on
// polygon bodies, damping restricted to the rock, surface particles held at 5 degC and ponded at
// pl = 0 after a few macro steps, no NaN; and the validation of the new keys.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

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

const auto data = test::data_path;

json tiny() {
  return test::read_data_json("scenes/slope_tiny.json");
}

std::unique_ptr<Model> build(const json& j, SceneOverrides o = {}) {
  return build_model(scene_from_json(j, data("scenes/slope_tiny.json"), o));
}

void expect_rejected(const json& j, const std::string& key) {
  test::expect_error_naming([&] { build(j); }, key);
}

// material indices by name (the scene reader orders materials by name)
int material(const Model& m, const std::string& name) {
  for (std::size_t k = 0; k < m.scene.materials.size(); ++k)
    if (m.scene.materials[k].name == name) return int(k);
  return -1;
}

}  // namespace

TEST(Slope, GravityStageGivesGeostaticStressAndResetsP0) {
  auto m = build(tiny());
  const int kSoil = material(*m, "soil");
  ASSERT_GE(kSoil, 0);
  Mechanics& mech = *m->mech;
  const MechFields& F = mech.fields();
  const Particles<2>& Q = m->solid->P();
  const std::size_t n = Q.n_real;
  // two bodies, both kinds of wall; walls only where the polygons touch their box sides
  std::size_t n_soil = 0, n_rock = 0, n_slip = 0, n_fixed = 0;
  for (std::size_t i = 0; i < n; ++i) (Q.material[i] == kSoil ? n_soil : n_rock) += 1;
  for (std::size_t i = n; i < F.mode.size(); ++i) {
    if (F.mode[i] == MechMode::free_slip) ++n_slip;
    if (F.mode[i] == MechMode::no_slip) ++n_fixed;
    // no wall particle beside the slope face or above the toe (x_max wall of the active layer
    // ends three layers above its top at y = 8.4)
    EXPECT_FALSE(Q.x[0][i] > 60.0 && Q.x[1][i] > 8.4 + 3 * 1.2 + 1e-9)
        << "wall particle at " << Q.x[0][i] << ", " << Q.x[1][i];
  }
  EXPECT_GT(n_soil, 250u);
  EXPECT_GT(n_rock, 250u);
  EXPECT_GT(n_slip, 0u);
  EXPECT_EQ(n_fixed, std::size_t(3 * (55 + 6)));  // three rows under 66 m, past both corners

  const long steps = mech.gravity_loading();
  EXPECT_GT(steps, 100);
  EXPECT_EQ(mech.p0_reset_count(), n_soil);
  const MechanicalSpec& ms = *m->scene.mechanical;
  for (std::size_t i = 0; i < n; ++i) {
    const MaterialState& st = F.state[i];
    ASSERT_TRUE(st.sig.allFinite()) << i;
    EXPECT_EQ(F.u[0][i], 0.0);
    if (Q.material[i] == kSoil) {
      const double p = mean_pressure(st.sig);
      EXPECT_NEAR(st.p0, ms.loading_OCR * std::max(p, ms.loading_p0_min), 1e-9 * st.p0) << i;
    } else {
      EXPECT_EQ(st.eq_p, 0.0);  // elastic: no plastic strain, p0* untouched (2.1 kPa)
      EXPECT_EQ(st.ev_p, 0.0);
      EXPECT_NEAR(st.p0, 2100.0, 1e-9);
    }
  }
  // total vertical stress sigma*_yy - Sr pl at the crest (x < 10 m), kernel-averaged over the
  // real particles (the particle values carry a row-to-row oscillation of about 15 % near the
  // surface at this coarse spacing, measured), against -rho g depth with the depth from the
  // surface at 20.4 m, below the first two rows
  const double rho = ms.materials[kSoil].rho, g = 9.81;
  const CubicSpline<2>& K = m->kernel;
  int checked = 0;
  double worst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = Q.x[0][i], depth = 20.4 - Q.x[1][i];
    if (x > 10.0 || depth < 2.5) continue;
    double sw = 0.0, ss = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double r = std::hypot(Q.x[0][j] - x, Q.x[1][j] - Q.x[1][i]);
      if (r >= K.support()) continue;
      const double w = K.W(r) * Q.V[j];
      sw += w;
      ss += w * (F.state[j].sig[1] - F.Sr[j] * F.pl[j]);
    }
    const double d_avg = depth;  // the average of a linear field is exact on the lattice
    worst = std::max(worst, std::abs(ss / sw + rho * g * d_avg) / (rho * g * d_avg));
    ++checked;
  }
  EXPECT_GT(checked, 50);
  EXPECT_LT(worst, 0.08) << "largest relative error of sigma_yy against rho g depth";
}

TEST(Slope, MacroStepsHoldTheSurfaceAtFiveDegreesAndPondIt) {
  SceneOverrides o;
  o.end_s = 6.0;
  auto m = build(tiny(), o);
  const int kRock = material(*m, "rock");
  ASSERT_GE(kRock, 0);
  ASSERT_GT(m->n_free_surface, 30u);
  RunOptions ro;
  ro.progress = false;
  const RunResult r = run_with_references(*m, ro);
  EXPECT_GT(json::parse(r.summary).at("coupled").at("gravity_loading_steps").get<long>(), 100);
  EXPECT_GE(r.steps, 3);
  const Particles<2>& P = m->P();
  const MechFields& F = m->mech->fields();
  std::size_t surface = 0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    ASSERT_TRUE(std::isfinite(P.T[i]) && std::isfinite(m->hydro->pl[i]) &&
                std::isfinite(F.u[0][i]) && std::isfinite(F.u[1][i]) && F.state[i].sig.allFinite())
        << "particle " << i;
    if (P.fixed_T[i]) {
      ++surface;
      EXPECT_NEAR(P.T[i] - 273.15, 5.0, 1e-12);
      EXPECT_NEAR(m->hydro->pl[i], 0.0, 1e-9);  // thawed surface: ponded at head 0
    } else {
      EXPECT_LT(P.T[i] - 273.15, 5.0 + 1e-9);
    }
    if (P.material[i] == kRock) {
      EXPECT_EQ(F.status[i], std::uint8_t(Status::elastic));
      EXPECT_EQ(F.state[i].eq_p, 0.0);
    }
  }
  EXPECT_EQ(surface, m->n_free_surface);
  // the heat reaches below the surface in 6 s at the accelerated conductivity
  double T_max_inner = -INFINITY;
  for (std::size_t i = 0; i < P.n_real; ++i)
    if (!P.fixed_T[i]) T_max_inner = std::max(T_max_inner, P.T[i] - 273.15);
  EXPECT_GT(T_max_inner, -5.0 + 1e-3);
  // displacements stay small in a few macro steps after the stage
  double umax = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i)
    umax = std::max(umax, std::hypot(F.u[0][i], F.u[1][i]));
  EXPECT_LT(umax, 0.1);
}

TEST(Slope, BadKeysNameFileKeyAndExpectation) {
  json j = tiny();
  j["mechanical"]["damping"]["materials"] = {"granite"};
  expect_rejected(j, "mechanical.damping.materials");
  j = tiny();
  j["mechanical"]["gravity_loading"]["p0_reset"] = {{"OCR", 0.5}};
  expect_rejected(j, "mechanical.gravity_loading.p0_reset.OCR");
  j = tiny();
  j["mechanical"]["gravity_loading"]["p0_reset"] = {{"p0_min_Pa", 1e4}};
  expect_rejected(j, "mechanical.gravity_loading.p0_reset.OCR");
  j = tiny();
  j["mechanical"]["materials"]["rock"] = {
      {"model", "elastic"}, {"E_Pa", 1e8}, {"nu", 0.3}, {"plastic", false}};
  expect_rejected(j, "mechanical.materials.rock.plastic");
  j = tiny();
  j["hydraulic"]["ponding"] = {{"surface", true}, {"boundary", "left"}};
  expect_rejected(j, "hydraulic.ponding.boundary");
  j = tiny();
  j.erase("thermal");
  expect_rejected(j, "hydraulic.ponding.surface");
  j = tiny();
  j["materials"]["soil"]["conductivity_factor"] = 0.0;
  expect_rejected(j, "materials.soil.conductivity_factor");
}

TEST(Slope, ImplicitWaterInTheUndrainedSplitMatchesExplicitWithPhaseChange) {
  // The same 20 s of the tiny slope (surface thaw: phase change, ponding, the impermeable thaw
  // front, Cs_u where pl < 0) with one mechanical step per macro step and a common 0.25 s step:
  // explicit water with the -f div v_s source against implicit water in the undrained split.
  // They differ by forward against backward Euler in the flow only.
  auto run_with = [](const char* integ) {
    json j = tiny();
    j["hydraulic"]["integrator"] = integ;
    j["hydraulic"]["dt_max_s"] = 0.25;
    j["coupling"]["mechanical_steps"] = 1;
    j["coupling"].erase("checkpoint_interval_s");
    auto m = build(j);
    RunOptions ro;
    ro.progress = false;
    run_with_references(*m, ro);
    return m;
  };
  const auto e = run_with("explicit"), i = run_with("implicit");
  const std::size_t n = e->P().n_real;
  ASSERT_EQ(n, i->P().n_real);
  double d_pl = 0.0, range = 0.0, d_u = 0.0, u_max = 0.0;
  const MechFields &Fe = e->mech->fields(), &Fi = i->mech->fields();
  for (std::size_t k = 0; k < n; ++k) {
    d_pl = std::max(d_pl, std::abs(e->hydro->pl[k] - i->hydro->pl[k]));
    range = std::max(range, std::abs(e->hydro->pl[k]));
    const double ue = std::hypot(Fe.u[0][k], Fe.u[1][k]);
    d_u = std::max(d_u, std::hypot(Fe.u[0][k] - Fi.u[0][k], Fe.u[1][k] - Fi.u[1][k]));
    u_max = std::max(u_max, ue);
  }
  std::printf(
      "explicit vs implicit split: max |d pl| = %.3g Pa of %.3g, max |d u| = %.3g m of %.3g\n",
      d_pl, range, d_u, u_max);
  RecordProperty("pl_difference_over_range", d_pl / range);
  RecordProperty("u_difference_over_max", d_u / u_max);
  EXPECT_GT(u_max, 0.0);
  EXPECT_LT(d_pl / range, 1e-4);  // measured 2.7e-6
  EXPECT_LT(d_u / u_max, 0.05);   // measured 0.016 (the solid steps differ: Kw)
}

TEST(Slope, QuasiStaticRelaxationSettlesFrozenAndFindsNoEquilibriumOnceTheSurfaceThaws) {
  // coupling.quasi_static: each macro step relaxes the solid (Cundall local damping) until its
  // fastest particle is below v_tol. Kept frozen (surface at -5 degC) the slope is at equilibrium
  // after the gravity stage and every macro step settles in min_steps; with the surface at 5 degC
  // the thawed surface rows have no equilibrium from the first macro step on (docs/slope-scenes.md)
  auto run_with = [](double surface_C) {
    json j = tiny();
    for (const char* k : {"adaptive_scaling", "checkpoint_interval_s", "time_scaling_max",
                          "time_scaling_min", "mechanical_steps"})
      j["coupling"].erase(k);
    j["coupling"]["quasi_static"] = {{"alpha", 0.8}, {"v_tol_m_s", 1e-3}, {"max_steps", 1500}};
    j["thermal"]["free_surface"]["T_C"] = surface_C;
    j["time"]["end_s"] = 4.0;
    j["time"]["output_times_s"] = json::array({4.0});
    auto m = build(j);
    RunOptions ro;
    ro.progress = false;
    return run_with_references(*m, ro);
  };
  const RunResult cold = run_with(-5.0), thaw = run_with(5.0);
  const json qc = json::parse(cold.summary).at("coupled").at("quasi_static");
  const json qt = json::parse(thaw.summary).at("coupled").at("quasi_static");
  std::printf("quasi-static: frozen %s\n  thawing %s\n", qc.dump().c_str(), qt.dump().c_str());
  EXPECT_EQ(qc.at("unsettled_macro_steps").get<long>(), 0);
  EXPECT_LE(qc.at("relaxation_steps_max").get<long>(), 20);
  EXPECT_GT(qt.at("unsettled_macro_steps").get<long>(), 0);
  EXPECT_LE(qt.at("first_unsettled_s").get<double>(), 2.0 + 1e-9);  // the first macro step
  // the keys of the time scaling are refused beside it, and it needs its macro step
  json j = tiny();
  j["coupling"]["quasi_static"] = json::object();
  expect_rejected(j, "adaptive_scaling");
  j["coupling"].erase("adaptive_scaling");
  expect_rejected(j, "time_scaling_max");
  for (const char* k : {"adaptive_scaling", "time_scaling_max", "time_scaling_min",
                        "mechanical_steps", "dt_h_max_s"})
    j["coupling"].erase(k);
  expect_rejected(j, "dt_h_max_s");
}

// coupling.quasi_static with ke_decay: a relaxation that reaches max_steps is a loss of
// equilibrium only if its kinetic energy has not halved over its second half. On the tiny slope
// (30.5 deg, the thawed surface ponded: seepage parallel to the face) the closed form's factor
// of safety of the thawed surface is FS = (gamma' / gamma_sat) tan phi' / tan beta with
// tan phi' = M / sqrt 3 (docs/thaw-mechanism.md 11.1): 1.27 with M = 3 x 0.87 and 0.106 with
// M = 0.87 / 4. The first must never be counted as lost, the second from its first macro step.
TEST(Slope, QuasiStaticEnergyDecaySeparatesAStableFromAnUnstableThawedSlope) {
  auto run_with = [](double M, double end_s, bool along_slope) {
    json mat = test::read_data_json("params/table5_clay.json");
    mat["M"] = M;
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("casmf_test_slope_M" + std::to_string(M) + ".json"))
                                 .string();
    std::ofstream(file) << mat.dump();
    json j = tiny();
    for (const char* k : {"adaptive_scaling", "checkpoint_interval_s", "time_scaling_max",
                          "time_scaling_min", "mechanical_steps"})
      j["coupling"].erase(k);
    j["coupling"]["quasi_static"] = {
        {"alpha", 0.8}, {"eta", 0.1}, {"v_tol_m_s", 1e-3}, {"max_steps", 800}, {"ke_decay", 0.5}};
    // the tiny slope's face: 12 m over 20.4 m, downwards to +x
    if (along_slope) j["coupling"]["quasi_static"]["slide_direction"] = {20.4, -12.0};
    j["mechanical"]["materials"]["soil"]["file"] = file;
    j["time"]["end_s"] = end_s;
    j["time"]["output_times_s"] = json::array({end_s});
    auto m = build(j);
    RunOptions ro;
    ro.progress = false;
    const RunResult r = run_with_references(*m, ro);
    std::filesystem::remove(file);
    return json::parse(r.summary).at("coupled").at("quasi_static");
  };
  const json strong = run_with(3 * 0.87, 4.0, false), weak = run_with(0.87 / 4, 2.0, false);
  // measured along the slope only, the weak slope's loss is still a loss
  const json weak_along = run_with(0.87 / 4, 2.0, true);
  EXPECT_EQ(weak_along.at("unsettled_macro_steps").get<long>(), 1);
  std::printf("FS 1.27: %s\nFS 0.106: %s\n", strong.dump().c_str(), weak.dump().c_str());
  EXPECT_EQ(strong.at("unsettled_macro_steps").get<long>(), 0);
  EXPECT_EQ(weak.at("unsettled_macro_steps").get<long>(), 1);
  EXPECT_DOUBLE_EQ(weak.at("first_unsettled_s").get<double>(), 2.0);
  const json& h = weak.at("history").at(0);
  EXPECT_TRUE(h.at("lost").get<bool>());
  EXPECT_GT(h.at("ke_end_over_half").get<double>(), 0.5);
  // the decay test needs viscous damping; the region is an interval
  json j = tiny();
  for (const char* k :
       {"adaptive_scaling", "time_scaling_max", "time_scaling_min", "mechanical_steps"})
    j["coupling"].erase(k);
  j["coupling"]["quasi_static"] = {{"ke_decay", 0.5}};
  expect_rejected(j, "ke_decay");
  j["coupling"]["quasi_static"] = {{"eta", 0.1}, {"region_x_m", {5.0, 1.0}}};
  expect_rejected(j, "region_x_m");
  // the slide direction: a non-zero vector, and only for the decay test
  j["coupling"]["quasi_static"] = {{"eta", 0.1}, {"slide_direction", {0.86, -0.51}}};
  expect_rejected(j, "slide_direction");
  j["coupling"]["quasi_static"] = {
      {"eta", 0.1}, {"ke_decay", 0.5}, {"slide_direction", {0.0, 0.0}}};
  expect_rejected(j, "slide_direction");
}

// The clock-matched scenes (docs/slope-scenes.md, "The thermal clock") build, at dx 1.2 to keep it
// quick: the detected surface exchanges heat with 5 degC through Robin faces (none held), with
// h = 820 W/m^2/K, and the stated scene next to it still holds its surface.
TEST(Slope, ClockScenesExchangeThroughTheSurfaceInsteadOfHoldingIt) {
  for (const char* name : {"scenes/slope_clay_clock.json", "scenes/slope_sand_clock.json"}) {
    SceneOverrides o;
    o.dx = 1.2;
    const auto m = build_model(load_scene(data(name), o));
    ASSERT_GT(m->n_free_surface, std::size_t(50)) << name;
    std::size_t held = 0, robin = 0;
    for (std::size_t i = 0; i < m->P().n_real; ++i) held += m->P().fixed_T[i];
    for (const HeatSource& b : m->heat->sources())
      if (b.robin && b.h_c == 820.0 && std::abs(b.T_env - 278.15) < 1e-9) ++robin;
    EXPECT_EQ(held, std::size_t(0)) << name;
    EXPECT_EQ(robin, m->n_free_surface) << name;
  }
  SceneOverrides o;
  o.dx = 1.2;
  const auto stated = build_model(load_scene(data("scenes/slope_clay.json"), o));
  std::size_t held = 0;
  for (std::size_t i = 0; i < stated->P().n_real; ++i) held += stated->P().fixed_T[i];
  EXPECT_EQ(held, stated->n_free_surface);
}
