// The element driver: controls held, critical state, OCC undrained closed form, elastic
// retracing, stage split invariance, and bad path files.
#include <gtest/gtest.h>

#include <cmath>

#include "casmf/driver/path.hpp"
#include "casmf/io/input_error.hpp"

using namespace casmf;
using namespace casmf::driver;
using nlohmann::json;

namespace {

const std::string kData = CASMF_DATA_DIR;
const std::string kFile = kData + "/paths/test_inline.json";  // origin for messages only

json base(const std::string& table = "table1") {
  json j;
  j["material"] = kData + "/params/" + table + ".json";
  j["initial"] = {{"p", 2e5}, {"temperature_C", 0.0}, {"p0", 2e5}, {"s0", 1.2e6}, {"e0", 1.21}};
  return j;
}

PathResult run(const json& j) {
  return run_path(path_from_json(j, kFile));
}

double rel(double a, double b) {
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}

}  // namespace

TEST(Driver, DrainedHoldsRadialNetStressFrozen) {
  json j = base();
  j["initial"]["p0"] = 0.65e6;
  j["initial"]["p"] = 1e5;
  j["stages"] =
      json::array({{{"type", "temperature"}, {"to_C", -2.0}, {"increments", 100}},
                   {{"type", "triaxial_drained"}, {"axial_strain", 0.1}, {"increments", 300}}});
  const PathResult r = run(j);
  ASSERT_FALSE(r.failed) << r.failure_reason;
  const Row& start = r.rows[100];
  const Vec6 n0 = net_from_star(start.state.sig, start.Sr, start.si);
  for (size_t i = 101; i < r.rows.size(); ++i) {
    const Row& w = r.rows[i];
    const Vec6 n = net_from_star(w.state.sig, w.Sr, w.si);
    EXPECT_LT(rel(n[0], n0[0]), 1e-10);
    EXPECT_LT(rel(n[1], n0[1]), 1e-10);
    EXPECT_LT(std::abs(n[3]) + std::abs(n[4]) + std::abs(n[5]), 1e-10 * std::abs(n0[0]));
  }
  EXPECT_NEAR(r.rows.back().ea_stage, 0.1, 1e-12);
  EXPECT_GT(r.rows.back().q(), 1e5);
}

TEST(Driver, UndrainedKeepsVolumeAndOedometerLateralStrains) {
  json j = base();
  j["stages"] =
      json::array({{{"type", "triaxial_undrained"}, {"axial_strain", 0.05}, {"increments", 100}},
                   {{"type", "oedometric"}, {"axial_stress", 6e5}, {"increments", 100}}});
  const PathResult r = run(j);
  ASSERT_FALSE(r.failed) << r.failure_reason;
  for (int i = 1; i <= 100; ++i) {
    EXPECT_LT(std::abs(r.rows[i].ev()), 1e-15);
    EXPECT_TRUE(r.rows[i].has_u);
  }
  const Vec6 e100 = r.rows[100].eps;
  for (int i = 101; i <= 200; ++i) {
    EXPECT_EQ(r.rows[i].eps[0], e100[0]);
    EXPECT_EQ(r.rows[i].eps[1], e100[1]);
    EXPECT_FALSE(r.rows[i].has_u);
  }
  const Row& w = r.rows[200];
  EXPECT_LT(rel(-net_from_star(w.state.sig, w.Sr, w.si)[2], 6e5), 1e-10);
  // u_exc = dq/3 - dp* in the undrained stage; positive for a contractive NC sample
  EXPECT_GT(r.rows[100].u_exc, 0.0);
}

TEST(Driver, DrainedTriaxialEndsOnCriticalState) {
  json j = base();
  j["stages"] =
      json::array({{{"type", "triaxial_drained"}, {"axial_strain", 3.0}, {"increments", 6000}}});
  const PathResult r = run(j);
  ASSERT_FALSE(r.failed) << r.failure_reason;
  const Row& w = r.rows.back();
  const double M = 0.75, s3 = 2e5;
  EXPECT_LT(std::abs(w.q() / w.p_star() - M) / M, 1e-3) << w.q() / w.p_star();
  EXPECT_LT(rel(w.p_star(), 3.0 * s3 / (3.0 - M)), 1e-3) << w.p_star();
}

TEST(Driver, OriginalCamClayUndrainedClosedForm) {
  json j = base();
  j["material_overrides"] = {
      {"nc", 1.0}, {"rc", std::exp(1.0)}, {"flow_rule", "associated"}, {"subloading", false}};
  j["stages"] =
      json::array({{{"type", "triaxial_undrained"}, {"axial_strain", 0.3}, {"increments", 600}}});
  const PathResult r = run(j);
  ASSERT_FALSE(r.failed) << r.failure_reason;
  const double M = 0.75, Lam = (0.25 - 0.05) / 0.25, p_i = 2e5;
  double worst = 0.0;
  for (size_t i = 1; i < r.rows.size(); ++i) {
    const Row& w = r.rows[i];
    const double eta = w.q() / w.p_star();
    worst = std::max(worst, rel(w.p_star() / p_i, std::exp(-Lam * eta / M)));
  }
  EXPECT_LT(worst, 1e-3);
  // and it reaches the critical state: p*/p_i -> exp(-Lambda)
  EXPECT_LT(rel(r.rows.back().p_star() / p_i, std::exp(-Lam)), 1e-2);
}

// The elastic law is integrated with v held at its start-of-step value (spec section 4), which
// is not exactly reversible: a load-unload cycle retraces to first order in the increment size.
TEST(Driver, ElasticUnloadingRetraces) {
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const int n = k == 0 ? 100 : 1000;
    json j = base();
    j["material_overrides"] = {{"subloading", false}};
    j["initial"]["p0"] = 1.5e6;
    j["stages"] = json::array({{{"type", "pq"}, {"p", 4e5}, {"q", 2e5}, {"increments", n}},
                               {{"type", "pq"}, {"p", 2e5}, {"q", 0.0}, {"increments", n / 2}}});
    const PathResult r = run(j);
    ASSERT_FALSE(r.failed) << r.failure_reason;
    for (const Row& w : r.rows) EXPECT_EQ(w.status, "elastic");
    err[k] = r.rows.back().eps.cwiseAbs().maxCoeff();
    EXPECT_LT(std::abs(r.rows.back().state.e - 1.21), 2.21 * 3.0 * err[k] + 1e-14);
  }
  EXPECT_LT(err[0], 1e-5);  // against strains of order 1e-2 in the cycle
  EXPECT_GT(err[0] / err[1], 8.0) << err[0] << " " << err[1];
}

TEST(Driver, StageSplitGivesTheSameEndState) {
  json one = base(), two = base();
  one["initial"]["p0"] = 3e5;
  two["initial"]["p0"] = 3e5;
  one["stages"] =
      json::array({{{"type", "triaxial_drained"}, {"axial_strain", 0.1}, {"increments", 200}},
                   {{"type", "temperature"}, {"to_C", -1.0}, {"increments", 100}}});
  two["stages"] =
      json::array({{{"type", "triaxial_drained"}, {"axial_strain", 0.04}, {"increments", 80}},
                   {{"type", "triaxial_drained"}, {"axial_strain", 0.06}, {"increments", 120}},
                   {{"type", "temperature"}, {"to_C", -0.5}, {"increments", 50}},
                   {{"type", "temperature"}, {"to_C", -1.0}, {"increments", 50}}});
  {  // with the default sub-increments: they follow each stage, so the two runs agree to the
     // error of the integration (substep_tolerance 1e-3 per stage)
    const Row a = run(one).rows.back(), b = run(two).rows.back();
    EXPECT_LT((a.state.sig - b.state.sig).cwiseAbs().maxCoeff(), 1e-6 * a.state.sig.norm());
    EXPECT_LT((a.eps - b.eps).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_LT(rel(a.state.p0, b.state.p0), 1e-4);
  }
  // one step per increment (the same increments in both): the same steps, to round-off
  one["substep_tolerance"] = 0.0;
  two["substep_tolerance"] = 0.0;
  const Row a = run(one).rows.back(), b = run(two).rows.back();
  EXPECT_LT((a.state.sig - b.state.sig).cwiseAbs().maxCoeff(), 1e-8 * a.state.sig.norm());
  EXPECT_LT((a.eps - b.eps).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(rel(a.state.p0, b.state.p0), 1e-10);
}

TEST(Driver, PaperPathBFailsOnThawing) {
  const PathSpec s = load_path(kData + "/paths/fig6_path_b.json");
  const PathResult r = run_path(s);
  ASSERT_TRUE(r.failed);
  EXPECT_FALSE(r.failure_is_error);
  EXPECT_EQ(r.failure_stage, 5);
  EXPECT_GT(r.failure_si, 0.05e6);
  EXPECT_LT(r.failure_si, 0.3e6);
  EXPECT_EQ(r.rows.back().status, "failed");
}

// Bad path files: one test per error, each naming the file, the stage and the key.
namespace {
std::string error_of(const json& j) {
  try {
    (void)path_from_json(j, kFile);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
json two_stages() {
  json j = base();
  j["stages"] = json::array({{{"type", "isotropic"}, {"p", 3e5}, {"increments", 10}},
                             {{"type", "isotropic"}, {"p", 4e5}, {"increments", 10}}});
  return j;
}
void expect_msg(const std::string& m, const std::string& key) {
  EXPECT_NE(m.find(kFile), std::string::npos) << m;
  EXPECT_NE(m.find(key), std::string::npos) << m;
}
}  // namespace

TEST(DriverBadInput, UnknownStageType) {
  json j = two_stages();
  j["stages"][1]["type"] = "triaxial_draned";
  expect_msg(error_of(j), "stages[1].type");
}
TEST(DriverBadInput, UnknownKey) {
  json j = two_stages();
  j["stages"][1]["presure"] = 1.0;
  expect_msg(error_of(j), "stages[1]");
  EXPECT_NE(error_of(j).find("presure"), std::string::npos) << error_of(j);
}
TEST(DriverBadInput, ComponentBothStressAndStrainControlled) {
  json j = two_stages();
  json c;
  for (const char* k : {"xx", "yy", "zz", "xy", "yz", "zx"}) c[k] = {{"e", 0.0}};
  c["zz"] = {{"e", -0.01}, {"s", -3e5}};
  j["stages"][1] = {{"type", "mixed"}, {"control", c}, {"increments", 10}};
  const std::string m = error_of(j);
  expect_msg(m, "stages[1].control.zz");
  EXPECT_NE(m.find("both"), std::string::npos) << m;
}
TEST(DriverBadInput, MissingIncrements) {
  json j = two_stages();
  j["stages"][1].erase("increments");
  expect_msg(error_of(j), "stages[1].increments");
}
TEST(DriverBadInput, MaterialFailsValidation) {
  json j = two_stages();
  j["material_overrides"] = {{"kappa", 0.5}};  // kappa > lambda0
  expect_msg(error_of(j), "material");
}
TEST(DriverBadInput, MissingTarget) {
  json j = two_stages();
  j["stages"][0].erase("p");
  expect_msg(error_of(j), "stages[0].p");
}
TEST(DriverBadInput, InitialOutsideReferenceSurface) {
  json j = two_stages();
  j["initial"]["p"] = 5e5;  // p0 = 2e5
  expect_msg(error_of(j), "initial");
}
