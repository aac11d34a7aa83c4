// Mechanics: an elastic column at rest under gravity (sigma_yy = rho g depth), objectivity of
// sigma* under a rigid rotation (Jaumann), thread independence, the coarse simple shear against
// the element response of libcasmf on the same strain path, and bad mechanical keys.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <numbers>

#include "casmf/io/input_error.hpp"
#include "casmf/io/material.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "test_data.hpp"

using namespace casmf;
using namespace casmf::sph;
using json = nlohmann::json;

namespace {

const auto data = test::data_path;

Scene scene_of(const json& j) {
  return scene_from_json(j, data("scenes/test_mechanics.json"), {});
}

json column(double eta, double dx = 0.05) {
  return {{"dx_m", dx},
          {"physics", {"mechanical"}},
          {"bodies", {{{"name", "col"}, {"rectangle_m", {0.0, 0.0, 0.2, 1.0}}, {"material", "e"}}}},
          {"mechanical",
           {{"materials", {{"e", {{"model", "elastic"}, {"E_Pa", 1e6}, {"nu", 0.3}}}}},
            {"gravity_m_s2", {0.0, -10.0}},
            {"damping", {{"eta", eta}}},
            {"walls",
             {{{"body", "col"}, {"side", "y_min"}, {"type", "no_slip"}},
              {{"body", "col"}, {"side", "x_min"}, {"type", "free_slip"}},
              {{"body", "col"}, {"side", "x_max"}, {"type", "free_slip"}}}}}},
          {"time", {{"end_s", 1.0}}}};
}

}  // namespace

namespace {

struct ColumnError {
  double max = 0.0, mean = 0.0, v_max = 0.0;
};

// Damped to rest, then sigma_yy against rho g depth (depth from the initial position: the weight
// above a particle does not change as the column settles), over rho g H.
ColumnError column_error(double dx) {
  auto m = build_model(scene_of(column(0.1, dx)));
  Mechanics mech(*m);
  double t = 0.0;
  while (t < 1.5) {
    const double dt = mech.stable_dt();
    mech.step(dt);
    t += dt;
  }
  const auto& P = m->P();
  const auto& F = mech.fields();
  const double rho = 2000.0, g = 10.0, H = 1.0, scale = rho * g * H;
  ColumnError e;
  long n = 0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double y = P.x[1][i] - F.u[1][i];
    e.v_max = std::max(e.v_max, std::hypot(F.v[0][i], F.v[1][i]));
    const double d = std::abs(F.state[i].sig[1] + rho * g * (H - y)) / scale;
    e.max = std::max(e.max, d);
    e.mean += d;
    ++n;
  }
  e.mean /= double(n);
  return e;
}

}  // namespace

TEST(Mechanics, ElasticColumnAtRestCarriesItsWeight) {
  const ColumnError a = column_error(0.05), b = column_error(0.025);
  for (const auto& [dx, e] : {std::pair{0.05, a}, std::pair{0.025, b}})
    std::printf(
        "elastic column dx %.3f: |sigma_yy - rho g depth| / (rho g H): max %.3e, mean "
        "%.3e; max |v| %.2e m/s\n",
        dx, e.max, e.mean, e.v_max);
  EXPECT_LT(a.v_max, 1e-4);
  EXPECT_LT(b.v_max, 1e-4);
  // the discrete free surface and a static odd-even mode of the collocated stress give errors
  // of order dx that shrink with the spacing
  EXPECT_LT(b.mean, 0.01);
  EXPECT_LT(b.max, 0.04);
  EXPECT_LT(b.mean, 0.5 * a.mean);
}

TEST(Mechanics, GravityLoadingStageThenTheColumnStaysAtRest) {
  json j = column(0.0, 0.05);
  j["mechanical"]["gravity_loading"] = {{"eta", 0.1}, {"ke_tolerance", 1e-8}};
  auto m = build_model(scene_of(j));
  Mechanics mech(*m);
  const long n = mech.gravity_loading();
  const auto& F = mech.fields();
  double u0 = 0.0, e_max = 0.0;
  for (std::size_t i = 0; i < m->P().n_real; ++i) u0 = std::max(u0, std::abs(F.u[1][i]));
  EXPECT_EQ(u0, 0.0);
  // undamped afterwards: 0.2 s (about 1.3 periods of the column's first mode)
  double t = 0.0, v_max = 0.0, u_max = 0.0;
  while (t < 0.2) {
    const double dt = mech.stable_dt();
    mech.step(dt);
    t += dt;
    for (std::size_t i = 0; i < m->P().n_real; ++i) {
      v_max = std::max(v_max, std::hypot(F.v[0][i], F.v[1][i]));
      u_max = std::max(u_max, std::abs(F.u[1][i]));
    }
  }
  for (std::size_t i = 0; i < m->P().n_real; ++i) {
    const double y = m->P().x[1][i] - F.u[1][i];
    e_max = std::max(e_max, std::abs(F.state[i].sig[1] + 2e4 * (1.0 - y)) / 2e4);
  }
  // the settlement under gravity is rho g H^2 / (2 M) = 7.4 mm
  std::printf(
      "gravity loading: %ld steps; then undamped 0.2 s: max |v| %.2e m/s, max |uy| %.2e m, "
      "max sigma_yy error %.3e of rho g H\n",
      n, v_max, u_max, e_max);
  EXPECT_LT(v_max, 1e-4);
  EXPECT_LT(u_max, 1e-5);
  EXPECT_LT(e_max, 0.06);
}

TEST(Mechanics, StrainRateDivergenceIsExposedForTheHydraulicKernel) {
  json j = {{"dx_m", 0.02},
            {"physics", {"mechanical"}},
            {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, 0.2, 0.2}}, {"material", "m"}}}},
            {"mechanical",
             {{"materials", {{"m", {{"model", "elastic"}, {"E_Pa", 1e7}, {"nu", 0.3}}}}},
              {"driven",
               {{{"body", "b"}, {"whole_body", true}, {"gradient_1_s", {0.1, 0.0, 0.0, 0.3}}}}}}},
            {"time", {{"end_s", 1.0}}}};
  auto m = build_model(scene_of(j));
  Mechanics mech(*m);
  const double dt = 1e-4;
  for (int k = 0; k < 3; ++k) mech.step(dt);
  for (std::size_t i = 0; i < m->P().n_real; ++i) {
    EXPECT_NEAR(mech.fields().div_v[i], 0.4, 1e-10);
    EXPECT_NEAR(mech.fields().ev_acc[i], 3 * 0.4 * dt, 1e-13);
  }
}

TEST(Mechanics, RigidRotationLeavesSigmaStarObjective) {
  for (const char* model : {"elastic", "casm-f"}) {
    for (bool jaumann : {true, false}) {
      json mat = std::string(model) == "elastic"
                     ? json{{"model", "elastic"}, {"E_Pa", 1e7}, {"nu", 0.3}}
                     : json{{"model", "casm-f"}, {"file", "../params/table3.json"}};
      const double w = 2.0;  // rad/s
      json j = {
          {"dx_m", 0.02},
          {"physics", {"mechanical"}},
          {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, 0.2, 0.2}}, {"material", "m"}}}},
          {"mechanical",
           {{"materials", {{"m", mat}}},
            {"jaumann", jaumann},
            {"initial", {{"b", {{"p_star_Pa", 1.5e5}, {"si_Pa", 1.2e6}}}}},
            {"driven",
             {{{"body", "b"}, {"whole_body", true}, {"gradient_1_s", {0.0, -w, w, 0.0}}}}}}},
          {"time", {{"end_s", 1.0}}}};
      auto m = build_model(scene_of(j));
      Mechanics mech(*m);
      Vec6 s0 = Vec6::Zero();
      s0 << -1.45e5, -1.55e5, -1.5e5, 4e3, 0.0, 0.0;
      const auto& mm = m->scene.mechanical->materials[0];
      for (auto& st : mech.fields().state) {
        if (mm.model)
          st = mm.model->initial_state(s0, st.p0, st.s0, st.e, 1.2e6);
        else
          st.sig = s0;
      }
      const double phi = 0.5 * std::numbers::pi, dt = 2e-4;
      const long n = std::lround(phi / w / dt);
      for (long k = 0; k < n; ++k) mech.step(dt);
      // expected: R sigma0 R^T, R the rotation by w t
      const double c = std::cos(w * n * dt), s = std::sin(w * n * dt);
      const double exx = c * c * s0[0] - 2 * c * s * s0[3] + s * s * s0[1];
      const double eyy = s * s * s0[0] + 2 * c * s * s0[3] + c * c * s0[1];
      const double exy = (c * c - s * s) * s0[3] + c * s * (s0[0] - s0[1]);
      double err = 0.0;
      for (std::size_t i = 0; i < m->P().n_real; ++i) {
        const Vec6& sg = mech.fields().state[i].sig;
        err = std::max({err, std::abs(sg[0] - exx), std::abs(sg[1] - eyy), std::abs(sg[3] - exy),
                        std::abs(sg[2] - s0[2])});
      }
      err /= 1.5e5;
      std::printf("%s, jaumann %d: max |sigma* - R sigma0 R^T| / p* = %.3e after %ld steps\n",
                  model, int(jaumann), err, n);
      if (jaumann)
        EXPECT_LT(err, 1e-8) << model;
      else
        EXPECT_GT(err, 1e-2) << model;  // without the rotation sigma* is not objective
    }
  }
}

namespace {

// The element response on the same strain path (all strains held but the shear, constant
// volume): the libcasmf calls of `casmf path` for a fully strain-controlled stage.
struct ShearReference {
  std::vector<double> gamma, p, q;
  ShearReference(const std::string& mat_file, double Sr, double si, int n, double gamma_end) {
    json mj = read_json_file(mat_file);
    mj.merge_patch(json{{"sfcc", {{"type", "fixed"}, {"Sr", Sr}}}});
    const Material mat = material_from_json(mj, mat_file);
    const CasmfModel model(mat.params);
    Vec6 sig = Vec6::Zero();
    sig.head<3>().setConstant(-1.5e5);
    MaterialState st = model.initial_state(sig, *mat.initial.p0, std::max(*mat.initial.s0, si),
                                           *mat.initial.e0, si);
    gamma.push_back(0.0);
    p.push_back(mean_pressure(st.sig));
    q.push_back(deviatoric_q(st.sig));
    for (int k = 1; k <= n; ++k) {
      StepInput in;
      in.deps[5] = 0.5 * gamma_end / n;
      in.prescribed_suction = true;
      in.si_n = in.si_np1 = si;
      st = model.integrate(st, in).state;
      gamma.push_back(gamma_end * k / n);
      p.push_back(mean_pressure(st.sig));
      q.push_back(deviatoric_q(st.sig));
    }
  }
  double at(const std::vector<double>& f, double g) const {
    const double h = gamma[1] - gamma[0];
    const std::size_t k = std::min(gamma.size() - 2, std::size_t(std::max(0.0, g / h)));
    const double t = (g - gamma[k]) / h;
    return (1 - t) * f[k] + t * f[k + 1];
  }
};

// Runs the coarse simple shear; returns the largest errors of p* and q at the centre along the
// path, relative to the largest reference value; fills the final centre stress.
std::array<double, 2> coarse_shear(const std::string& name, double Sr, double si, Vec6* last,
                                   double end = 0.02) {
  SceneOverrides o;
  o.dx = 0.02;
  o.vtu = false;
  auto m = build_model(load_scene(data("scenes/" + name + ".json"), o));
  Mechanics mech(*m);
  const auto& P = m->P();
  std::size_t c = 0;
  double best = INFINITY;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double d = std::hypot(P.x[0][i] - 0.13, P.x[1][i] - 0.13);
    if (d < best) best = d, c = i;
  }
  const ShearReference ref(data("params/table3.json"), Sr, si, 2000, 0.2);
  double pmax = 0, qmax = 0;
  for (std::size_t k = 0; k < ref.p.size(); ++k)
    pmax = std::max(pmax, ref.p[k]), qmax = std::max(qmax, ref.q[k]);
  const double gdot = 10.0;
  double t = 0.0, ep = 0.0, eq = 0.0;
  while (t < end * (1 - 1e-12)) {
    const double dt = std::min(mech.stable_dt(), end - t);
    mech.step(dt);
    t += dt;
    ep = std::max(ep, std::abs(mech.p_star(c) - ref.at(ref.p, gdot * t)) / pmax);
    eq = std::max(eq, std::abs(mech.q(c) - ref.at(ref.q, gdot * t)) / qmax);
  }
  if (last) *last = mech.fields().state[c].sig;
  return {ep, eq};
}

}  // namespace

TEST(Mechanics, CoarseSimpleShearMatchesTheElementResponse) {
  const auto e = coarse_shear("simple_shear_s1", 0.75, 1.2e6, nullptr);
  std::printf("coarse simple shear S1: max error p* %.3e, q %.3e (of the largest values)\n", e[0],
              e[1]);
  EXPECT_LT(e[0], 0.01);
  EXPECT_LT(e[1], 0.01);
}

TEST(Mechanics, ThreadsDoNotChangeResults) {
  const auto saved = parallel_threshold;
  parallel_threshold = 0;
  Vec6 a, b;
  omp_set_num_threads(1);
  coarse_shear("simple_shear_s2", 0.55, 2.4e6, &a, 0.004);
  omp_set_num_threads(2);
  coarse_shear("simple_shear_s2", 0.55, 2.4e6, &b, 0.004);
  parallel_threshold = saved;
  for (int k = 0; k < 6; ++k) EXPECT_EQ(a[k], b[k]) << k;
}

TEST(Mechanics, BadKeysAreRejected) {
  auto expect_error = [](json j, const std::string& part) {
    try {
      (void)scene_of(j);
      ADD_FAILURE() << "accepted; expected an error containing: " << part;
    } catch (const casmf::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  json j = column(0.1);
  j["mechanical"]["materials"]["e"]["nu"] = 0.6;
  expect_error(j, "nu");
  j = column(0.1);
  j["mechanical"]["walls"][0]["type"] = "sticky";
  expect_error(j, "no_slip");
  j = column(0.1);
  j["mechanical"]["damping"]["eta"] = -1.0;
  expect_error(j, "eta");
  j = column(0.1);
  j["mechanical"]["dampnig"] = json::object();
  expect_error(j, "dampnig");
  j = column(0.1);
  j["mechanical"]["walls"][0]["body"] = "nobody";
  expect_error(j, "nobody");
  j = column(0.1);
  j["mechanical"]["materials"]["e"] = {{"model", "casm-f"}, {"file", "../params/table3.json"}};
  expect_error(j, "p_star_Pa");
  j = column(0.1);
  j.erase("mechanical");
  expect_error(j, "mechanical");
  j = column(0.1);
  j["physics"] = {"thermal", "mechanical"};  // coupled: the heat materials are top-level
  expect_error(j, "materials: missing");
  j = column(0.1);
  j["mechanical"]["materials"]["e"].erase("E_Pa");
  expect_error(j, "E_Pa");
  j = column(0.1);
  j["mechanical"]["gravity_loading"] = {{"ke_tolerance", 2.0}};
  expect_error(j, "ke_tolerance");
}
