// The step planner: the limits it lists are the ones the run takes (hydraulic.dt_max binds a
// rigid thermal-hydraulic step, the quasi-static branch has no time-scaling limit), so that
// `casmf sph --check` and the run cannot disagree.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/step_plan.hpp"

using namespace casmf::sph;
using nlohmann::json;

namespace {

json scene_file(const std::string& name) {
  std::ifstream f(std::string(CASMF_DATA_DIR) + "/scenes/" + name);
  return json::parse(f);
}

StepPlan plan_at_start(Model& m, double S) {
  std::vector<double> r;
  if (plan_needs_rate(m)) m.heat->rate(r);
  return plan_step(m, r, S);
}

bool has_limit(const StepPlan& p, const std::string& name) {
  return std::any_of(p.limits.begin(), p.limits.end(),
                     [&](const StepLimit& l) { return l.name == name; });
}

}  // namespace

TEST(StepPlan, HydraulicDtMaxBindsTheRigidStepAndTheRunTakesIt) {
  json j = scene_file("freezing_column.json");
  j["hydraulic"]["dt_max_s"] = 1.0;  // below the heat limits at t = 0 (about 12 s)
  j["time"]["end_s"] = 10.0;
  j["time"]["output_times_s"] = {10.0};
  SceneOverrides o;
  o.vtu = false;
  o.dx = 0.1;
  auto m = build_model(scene_from_json(j, std::string(CASMF_DATA_DIR) + "/scenes/x.json", o));
  const StepPlan p = plan_at_start(*m, 1.0);
  EXPECT_EQ(p.binding, "hydraulic.dt_max");
  EXPECT_EQ(p.dt, 1.0);
  EXPECT_TRUE(has_limit(p, "heat"));
  for (const StepLimit& l : p.limits) EXPECT_GE(l.dt, p.dt) << l.name;
  RunOptions ro;
  ro.progress = false;
  const RunResult r = run(*m, ro);
  EXPECT_EQ(r.steps, 10);  // ten steps of the binding 1 s
  EXPECT_DOUBLE_EQ(r.sim_time, 10.0);
}

TEST(StepPlan, QuasiStaticHasNoTimeScalingLimit) {
  json j = scene_file("slope_tiny.json");
  SceneOverrides o;
  o.vtu = false;
  const std::string file = std::string(CASMF_DATA_DIR) + "/scenes/slope_tiny.json";
  {
    auto m = build_model(scene_from_json(j, file, o));
    const StepPlan p = plan_at_start(*m, m->scene.coupling->scale_max);
    EXPECT_TRUE(has_limit(p, "time scaling S N_m dt_m"));
    EXPECT_GT(p.dt_m, 0.0);
  }
  json& c = j["coupling"];
  for (const char* k :
       {"mechanical_steps", "time_scaling_max", "time_scaling_min", "adaptive_scaling"})
    c.erase(k);
  c["quasi_static"] = json::object();
  auto m = build_model(scene_from_json(j, file, o));
  const StepPlan p = plan_at_start(*m, 1.0);
  EXPECT_FALSE(has_limit(p, "time scaling S N_m dt_m"));
  EXPECT_TRUE(has_limit(p, "coupling.dt_h_max"));
  EXPECT_LE(p.dt, 2.0);
  EXPECT_EQ(mech_substeps(*m, p.dt_m, p.dt).count, 0);  // the relaxation sets the steps
}
