// Issue 16: the dispersion correction of the advective gradient (docs/sph-model.md section 3.7)
// and SSP-RK3 in the rigid thermal-hydraulic loop. Closed form: on a regular lattice a cubic
// field along any direction e, T = T0 + A (e . x - s0)^3, has the corrected gradient
// 3 A s^2 e + c(e) 6 A e (c the third moment of the kernel gradient along e): the plain advective
// term misses a . e c 6 A; with the correction it is exact (the Laplacian 6 A s and its gradient
// 6 A e are exact), at particles two supports from the free edges.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "test_data.hpp"

using namespace casmf;
using namespace casmf::sph;
using json = nlohmann::json;

namespace {

using test::expect_error_naming;

// A 0.3 m x 0.3 m block of free edges (dx 0.01 m), constant capacity, prescribed flux q.
json block(double qx, double qy, bool correct) {
  return {{"dx_m", 0.01},
          {"physics", {"thermal"}},
          {"materials",
           {{"m", {{"rho_c_J_m3K", 1.0}, {"lambda_W_mK", 1e-3}, {"rho_c_adv_J_m3K", 2.0}}}}},
          {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, 0.3, 0.3}}, {"material", "m"}}}},
          {"thermal",
           {{"advection", {{"darcy_flux_m_s", {qx, qy}}}}, {"dispersion_correction", correct}}},
          {"initial", {{"T_C", 0.0}}},
          {"time", {{"end_s", 1.0}}}};
}

struct CubicError {
  double plain = 0.0, corrected = 0.0, scale = 0.0;
};

// max over interior particles of |rate - closed form| for T = T0 + A s^3, s = e . x - s0
double cubic_rate_error(double qx, double qy, bool correct, double* scale = nullptr) {
  auto m = build_model(scene_from_json(block(qx, qy, correct), "block.json", {}));
  Particles<2>& P = m->P();
  const double qn = std::hypot(qx, qy), ex = qx / qn, ey = qy / qn, A = 50.0, s0 = 0.21;
  const double lam = 1e-3, a = 2.0 * qn;  // |(rho c)_adv q|
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double s = ex * P.x[0][i] + ey * P.x[1][i] - s0;
    P.T[i] = 280.0 + A * s * s * s;
  }
  m->heat->properties();
  std::vector<double> r;
  m->heat->rate(r);
  const double margin = 4.0 * 2.0 * m->h + 1e-9;  // two supports of 2h
  double e = 0.0, sc = 0.0;
  for (std::size_t i = 0; i < P.n_real; ++i) {
    const double x = P.x[0][i], y = P.x[1][i];
    if (x < margin || x > 0.3 - margin || y < margin || y > 0.3 - margin) continue;
    const double s = ex * x + ey * y - s0;
    const double exact = lam * 6.0 * A * s - a * 3.0 * A * s * s;
    e = std::max(e, std::abs(r[i] - exact));
    sc = std::max(sc, std::abs(a * 3.0 * A * s * s));
  }
  if (scale) *scale = sc;
  return e;
}

}  // namespace

TEST(DispersionCorrection, CubicFieldAdvectedExactlyAlongAnyDirection) {
  const double c_lattice = 0.2242 * 0.01 * 0.01;  // c(x) of the cubic spline, h = 1.2 dx (m^2)
  for (const auto& q : {std::array<double, 2>{1.0, 0.0}, std::array<double, 2>{0.0, -1.0},
                        std::array<double, 2>{0.8, 0.6}}) {
    double scale = 0.0;
    const double plain = cubic_rate_error(q[0], q[1], false, &scale);
    const double corrected = cubic_rate_error(q[0], q[1], true);
    std::printf("q (%.1f, %.1f): plain %.3e, corrected %.3e (advective scale %.3e)\n", q[0], q[1],
                plain, corrected, scale);
    // without the correction the truncation |a| c 6 A is there (it can fail: not zero) ...
    EXPECT_GT(plain, 0.5 * 2.0 * c_lattice * 6.0 * 50.0);
    // ... and with it the cubic is advected to round-off
    EXPECT_LT(corrected, 1e-9 * scale);
  }
}

TEST(DispersionCorrection, OnlyWithAdvectionAndExplicitHeat) {
  json j = block(1.0, 0.0, true);
  j["thermal"].erase("advection");
  expect_error_naming<InputError>([&] { scene_from_json(j, "block.json", {}); },
                                  "dispersion_correction");
  json k = block(1.0, 0.0, true);
  k["time"] = {{"end_s", 1.0}, {"integrator", "implicit"}, {"dt_s", 0.1}};
  expect_error_naming<InputError>([&] { scene_from_json(k, "block.json", {}); },
                                  "dispersion_correction");
}

TEST(RigidThermalHydraulic, Ssprk3AndDispersionCorrectionOnThePe5Column) {
  // the Pe-5 Darcy column to 0.3 s (front at 2.5 m, 8 particles wide): the shipped scheme
  // (SSP-RK3 + dispersion correction, measured 1.29 %) against explicit Euler without the
  // correction (4.65 %); docs/sph-model.md section 3.6 has the parts of the error
  auto run = [](bool fixed) {
    json j = test::read_data_json("scenes/darcy_advection_pe5.json");
    if (!fixed) {
      j["time"]["scheme"] = "euler";
      j["thermal"]["dispersion_correction"] = false;
    }
    SceneOverrides o;
    o.vtu = false;
    o.end_s = 0.3;
    auto m = build_model(scene_from_json(j, test::data_path("scenes/darcy_advection_pe5.json"), o));
    RunOptions ro;
    ro.progress = false;
    const RunResult r = run_with_references(*m, ro);
    return r.errors.empty() ? NAN : r.errors.back().e_inf;
  };
  const double fixed = run(true), euler = run(false);
  std::printf("Pe 5 at 0.3 s: e_inf %.4f (SSP-RK3 + correction), %.4f (Euler)\n", fixed, euler);
  EXPECT_LT(fixed, 1.5e-2);
  EXPECT_GT(euler, 3.0 * fixed);
}

TEST(RigidThermalHydraulic, Ssprk3RefusedWithTheMechanics) {
  json j = test::read_data_json("scenes/thermoelastic_consolidation.json");
  j["time"]["scheme"] = "ssprk3";
  expect_error_naming<InputError>(
      [&] { scene_from_json(j, test::data_path("scenes/thermoelastic_consolidation.json"), {}); },
      "scheme");
}
