// The infinite thawing-slope strips (docs/thaw-mechanism.md section 15): the closed form read
// from every strip scene gives the FS it was written for, and the fast drained pair
// (data/scenes/infinite_slope_drained_{stable,unstable}_quick.json: a 1.5 m layer, 3 m
// periodic, dx 0.3, to 3 s) runs coupled with the quasi-static fixed-stress split: at FS 1.15
// every macro step settles, at FS 0.85 one does not by the time the thawed layer is one kernel
// support deep (plus two macro steps).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/infinite_slope_check.hpp"

namespace {

using namespace casmf::sph;
using namespace casmf::sph::verification;

constexpr double kAlpha = 0.4965;  // the scenes' Neumann thaw coefficient (m/s^0.5)

std::string scene_path(const std::string& name) {
  return std::string(CASMF_DATA_DIR) + "/scenes/" + name + ".json";
}

TEST(ThawInfiniteSlope, ClosedFormFromEveryStrip) {
  for (const char* tag : {"drained", "r1"})
    for (const char* kind : {"stable", "unstable"})
      for (const char* size : {"", "_quick"}) {
        const std::string name = std::string("infinite_slope_") + tag + "_" + kind + size;
        const Scene s = load_scene(scene_path(name));
        const InfiniteSlope c = infinite_slope_closed_form(s, kAlpha);
        EXPECT_NEAR(c.R(), std::string(tag) == "r1" ? 1.0 : 0.05, 1e-9) << name;
        EXPECT_NEAR(c.fs(), std::string(kind) == "stable" ? 1.15 : 0.85, 1e-9) << name;
        EXPECT_NEAR(c.gamma_buoyant / c.gamma_sat, 0.5, 1e-12) << name;
        EXPECT_NEAR(c.tan_phi, 0.87 / std::sqrt(3.0), 1e-14) << name;
        EXPECT_NEAR(c.tan_beta_fs1() * 1.0, c.tan_beta * c.fs(), 1e-12) << name;
      }
}

TEST(ThawInfiniteSlope, ResolvedLayerTime) {
  const Scene s = load_scene(scene_path("infinite_slope_drained_stable_quick"));
  const double X = 2.0 * 1.2 * 0.3;  // the kernel support at dx 0.3
  EXPECT_NEAR(resolved_layer_time(s, kAlpha), X * X / (kAlpha * kAlpha), 1e-12);
}

InfiniteSlopeCheck run_quick(const std::string& name) {
  auto m = build_model(load_scene(scene_path(name)));
  RunOptions ro;
  ro.progress = false;
  ro.out_dir = (std::filesystem::temp_directory_path() / ("casmf_" + name)).string();
  std::filesystem::remove_all(ro.out_dir);
  const RunResult r = run(*m, ro);
  EXPECT_NEAR(r.sim_time, m->scene.end_s, 1e-9);
  return check_infinite_slope(m->scene, ro.out_dir, kAlpha);
}

TEST(ThawInfiniteSlope, QuickDrainedStableStandsThroughTheThaw) {
  const InfiniteSlopeCheck c = run_quick("infinite_slope_drained_stable_quick");
  EXPECT_TRUE(c.expect_stable);
  EXPECT_EQ(c.run.unsettled, 0) << "first unsettled at " << c.run.first_unsettled_s << " s";
  EXPECT_TRUE(c.ok);
}

TEST(ThawInfiniteSlope, QuickDrainedUnstableLosesEquilibrium) {
  const InfiniteSlopeCheck c = run_quick("infinite_slope_drained_unstable_quick");
  EXPECT_FALSE(c.expect_stable);
  EXPECT_GT(c.run.unsettled, 0);
  EXPECT_LE(c.run.first_unsettled_s, c.deadline) << "resolved at " << c.t_resolved << " s";
  EXPECT_TRUE(c.ok);
}

}  // namespace
