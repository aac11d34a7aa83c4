// The verification scenes of data/scenes against their references, CVODE, and the validation
// of bad scenes (messages name file, key and expectation; the command exits 3).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "casmf/io/input_error.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"

using namespace casmf::sph;

namespace {

std::string scene_path(const std::string& name) {
  return std::string(CASMF_DATA_DIR) + "/scenes/" + name + ".json";
}

RunResult run_scene(const std::string& name, SceneOverrides o = {}) {
  o.vtu = false;
  auto m = build_model(load_scene(scene_path(name), o));
  RunOptions ro;
  ro.progress = false;
  return run_with_references(*m, ro);
}

double final_e_inf(const RunResult& r) {
  return r.errors.back().e_inf;
}

}  // namespace

TEST(Verification, ConductionLambda1Within05PercentAndSecondOrder) {
  const RunResult r = run_scene("conduction_lambda1");
  EXPECT_LT(final_e_inf(r), 5e-3);  // issue target at dx = 0.01 m, t = 10 s
  SceneOverrides c;
  c.dx = 0.02;
  const RunResult rc = run_scene("conduction_lambda1", c);
  const double order = std::log2(final_e_inf(rc) / final_e_inf(r));
  std::printf("conduction lambda=1: e_inf %.3e (dx 0.02), %.3e (dx 0.01), order %.2f\n",
              final_e_inf(rc), final_e_inf(r), order);
  EXPECT_GT(order, 1.5);
}

TEST(Verification, ConductionExp4TWithin05Percent) {
  const RunResult r = run_scene("conduction_exp4T");
  EXPECT_LT(final_e_inf(r), 5e-3);
}

TEST(Verification, AdvectionDiffusionLowPecletWithin1Percent) {
  for (const char* n :
       {"advection_diffusion_pe028", "advection_diffusion_pe05", "advection_diffusion_pe12"}) {
    const RunResult r = run_scene(n);
    EXPECT_LT(final_e_inf(r), 1e-2) << n;
  }
}

TEST(Verification, Peclet200StabilisedBoundedUnstabilisedOscillates) {
  const RunResult s = run_scene("advection_diffusion_pe200");
  const RunResult u = run_scene("advection_diffusion_pe200_unstabilised");
  std::printf("Pe 200 overshoot: %.3f stabilised, %.3f unstabilised\n", s.errors.back().overshoot,
              u.errors.back().overshoot);
  EXPECT_LT(s.errors.back().overshoot, 0.05);
  EXPECT_GT(u.errors.back().overshoot, 0.15);
}

TEST(Verification, NeumannFreezingFrontWithinOneSpacing) {
  const RunResult r = run_scene("neumann_freezing");
  ASSERT_EQ(r.errors.size(), 3u);
  for (const ProfileError& e : r.errors) {
    EXPECT_LT(std::abs(e.front - e.front_ref), 0.01) << "t = " << e.time;
    EXPECT_LT(e.e_inf, 0.025) << "t = " << e.time;
  }
}

TEST(Verification, CvodeMatchesTheSemiDiscreteSolution) {
  SceneOverrides o;
  o.integrator = "cvode";
  o.rtol = 1e-8;
  const RunResult c = run_scene("conduction_exp4T", o);
  const RunResult e = run_scene("conduction_exp4T");
  std::printf("exp(4T): CVODE %ld steps e_inf %.3e, explicit %ld steps e_inf %.3e\n", c.steps,
              final_e_inf(c), e.steps, final_e_inf(e));
  EXPECT_LT(final_e_inf(c), 5e-3);
  EXPECT_LT(std::abs(final_e_inf(c) - final_e_inf(e)), 0.3 * final_e_inf(e));
  EXPECT_LT(c.steps, e.steps / 10);
}

namespace {
// Writes a mutated copy of conduction_lambda1 and returns the InputError message.
std::string rejected(const std::function<void(nlohmann::json&)>& mutate) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(scene_path("conduction_lambda1")));
  mutate(j);
  const std::string p = (std::filesystem::temp_directory_path() / "casmf_bad_scene.json").string();
  std::ofstream(p) << j.dump(2);
  try {
    load_scene(p);
  } catch (const casmf::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("casmf_bad_scene.json"), std::string::npos);
    return e.what();
  }
  ADD_FAILURE() << "accepted: " << j.dump();
  return "";
}
bool has(const std::string& s, const std::string& w) {
  return s.find(w) != std::string::npos;
}
}  // namespace

TEST(BadScenes, RejectedWithFileKeyAndExpectation) {
  std::string m = rejected([](auto& j) { j.erase("dx_m"); });
  EXPECT_TRUE(has(m, "dx_m") && has(m, "(m)")) << m;
  m = rejected([](auto& j) { j["dx_m"] = -0.01; });
  EXPECT_TRUE(has(m, "dx_m") && has(m, "> 0")) << m;
  m = rejected([](auto& j) { j["time"]["endtime"] = 3; });
  EXPECT_TRUE(has(m, "endtime")) << m;
  m = rejected([](auto& j) { j["bodies"][0]["material"] = "clay"; });
  EXPECT_TRUE(has(m, "bodies[0].material") && has(m, "unknown material")) << m;
  m = rejected([](auto& j) { j["boundaries"][0]["side"] = "left"; });
  EXPECT_TRUE(has(m, "boundaries[0].side") && has(m, "x_min")) << m;
  // hydraulic physics without its object
  m = rejected([](auto& j) { j["physics"] = {"thermal", "hydraulic"}; });
  EXPECT_TRUE(has(m, "hydraulic") && has(m, "needs a hydraulic object")) << m;
  m = rejected([](auto& j) { j["physics"] = {"thermal", "mechanical"}; });
  EXPECT_TRUE(has(m, "mechanical") && has(m, "expected with")) << m;
  m = rejected([](auto& j) { j["materials"]["slab"]["rho_c_J_m3K"] = "big"; });
  EXPECT_TRUE(has(m, "materials.slab.rho_c_J_m3K") && has(m, "J/m^3/K")) << m;
  m = rejected([](auto& j) { j["time"]["output_times_s"] = {5.0, 1.0}; });
  EXPECT_TRUE(has(m, "output_times_s") && has(m, "increasing")) << m;
  m = rejected([](auto& j) { j["outputs"]["probes"][0]["follow"] = "walk"; });
  EXPECT_TRUE(has(m, "follow") && has(m, "particle")) << m;
  m = rejected([](auto& j) { j["thermal"] = {{"advection", {{"darcy_flux_m_s", {1.0}}}}}; });
  EXPECT_TRUE(has(m, "darcy_flux_m_s") && has(m, "m/s")) << m;
  m = rejected([](auto& j) {
    j["materials"]["slab"]["rho_c_adv_J_m3K"] = 10.0;
    j["thermal"] = {{"advection", {{"seepage_velocity_m_s", {1.0, 0.0}}}}};
  });
  EXPECT_TRUE(has(m, "materials.slab") && has(m, "porosity")) << m;
  m = rejected([](auto& j) { j["reference"]["type"] = "guess"; });
  EXPECT_TRUE(has(m, "reference.type") && has(m, "conduction_series")) << m;
}

TEST(BadScenes, BodyNotOnTheLatticeIsRejectedAtBuild) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(scene_path("conduction_lambda1")));
  j["bodies"][0]["rectangle_m"] = {0.0, 0.0, 1.0, 0.045};
  EXPECT_THROW(build_model(scene_from_json(j, "x.json", {})), casmf::InputError);
}

TEST(CommandLine, ExitCodes) {
  const std::string bin = std::string(CASMF_BIN_DIR) + "/casmf";
  const std::string bad =
      (std::filesystem::temp_directory_path() / "casmf_bad_scene2.json").string();
  std::ofstream(bad) << "{\"dx_m\": 0.01}";
  auto code = [](const std::string& cmd) {
    const int s = std::system((cmd + " > /dev/null 2>&1").c_str());
    return WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  };
  EXPECT_EQ(code(bin + " sph " + bad), 3);
  EXPECT_EQ(code(bin + " sph"), 2);
  EXPECT_EQ(code(bin + " sph " + scene_path("conduction_lambda1") + " --check"), 0);
}

TEST(CommandLine, CheckPrintsCountsAndLimits) {
  const std::string bin = std::string(CASMF_BIN_DIR) + "/casmf";
  const std::string out = (std::filesystem::temp_directory_path() / "casmf_check_out.txt").string();
  ASSERT_EQ(std::system((bin + " sph " + scene_path("advection_diffusion_pe12") + " --check > " +
                         out + " 2>&1")
                            .c_str()),
            0);
  std::ifstream f(out);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(has(text, "2400 real")) << text;  // 600 x 4 particles
  EXPECT_TRUE(has(text, "neighbours per particle: mean 20.00")) << text;
  EXPECT_TRUE(has(text, "binding: advection")) << text;  // 0.1 h / (10 * 0.2) < 0.1 h^2 / 0.05
  EXPECT_TRUE(has(text, "projected:")) << text;
}
