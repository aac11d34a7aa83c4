// The "coupling" object of a coupled scene (docs/sph-scenes.md, "Coupled scenes").
#include <cmath>

#include "casmf/sph/coupling.hpp"
#include "scene_io/readers.hpp"
#include "scene_io/scene_reader.hpp"

namespace casmf::sph {

namespace {

// coupling.quasi_static (r: the coupling object, whose time-scaling keys it excludes).
QuasiStatic read_quasi_static(const JsonReader& r) {
  const JsonReader q = r.object("quasi_static");
  q.only({"eta", "alpha", "v_tol_m_s", "min_steps", "max_steps", "split", "ke_decay", "region_x_m",
          "slide_direction"});
  QuasiStatic qs;
  qs.eta = q.number("eta", "the relaxation's viscous damping factor eta_d (-)", qs.eta);
  if (!(qs.eta >= 0.0 && qs.eta <= 1.0)) q.fail("eta", "expected 0 <= eta_d <= 1 (-)");
  qs.alpha = q.number("alpha", "the relaxation's local damping (-)", qs.alpha);
  if (!(qs.alpha >= 0.0 && qs.alpha < 1.0)) q.fail("alpha", "expected 0 <= alpha < 1 (-)");
  if (qs.eta == 0.0 && qs.alpha == 0.0) q.fail("alpha", "expected some damping (alpha or eta)");
  qs.v_tol = q.number("v_tol_m_s", "the speed below which the solid has settled (m/s)", qs.v_tol);
  if (!(qs.v_tol > 0.0)) q.fail("v_tol_m_s", "expected > 0 (m/s)");
  qs.min_steps = q.integer("min_steps", "the fewest relaxation steps per macro step", 10);
  qs.max_steps = q.integer("max_steps", "the most relaxation steps per macro step", 5000);
  if (!(qs.min_steps >= 1 && qs.max_steps >= qs.min_steps))
    q.fail("max_steps", "expected 1 <= min_steps <= max_steps");
  const std::string split = q.string("split", "\"undrained\" or \"fixed_stress\"", "undrained");
  if (split != "undrained" && split != "fixed_stress")
    q.fail("split", "expected \"undrained\" or \"fixed_stress\", got \"" + split + "\"");
  qs.fixed_stress = split == "fixed_stress";
  qs.ke_decay = q.number("ke_decay", "the kinetic-energy ratio (end / half) of a loss (-)", 0.0);
  if (!(qs.ke_decay >= 0.0 && qs.ke_decay <= 1.0))
    q.fail("ke_decay", "expected 0 <= ke_decay <= 1");
  // with Cundall's local damping alone a plastic flow at a constant speed keeps its energy, so
  // the decay test needs the viscous part (docs/slope-scenes.md, "Loss of equilibrium")
  if (qs.ke_decay > 0.0 && !(qs.eta > 0.0))
    q.fail("ke_decay", "needs viscous damping: expected eta > 0 beside it");
  if (q.has("region_x_m")) {
    const auto x = scene_keys::point(q, "region_x_m", "[x0, x1] (m)");
    if (!(x[0] < x[1])) q.fail("region_x_m", "expected [x0, x1] with x0 < x1 (m)");
    qs.region_x0 = x[0], qs.region_x1 = x[1];
  }
  if (q.has("slide_direction")) {
    const auto d =
        scene_keys::point(q, "slide_direction", "[dx, dy], the direction of a slide (-)");
    const double len = std::hypot(d[0], d[1]);
    if (!(len > 0.0 && std::isfinite(len)))
      q.fail("slide_direction", "expected a non-zero finite vector [dx, dy]");
    if (!(qs.ke_decay > 0.0)) q.fail("slide_direction", "needs ke_decay beside it");
    qs.slide_dir = {d[0] / len, d[1] / len};
  }
  for (const char* k :
       {"adaptive_scaling", "time_scaling_max", "time_scaling_min", "mechanical_steps"})
    if (r.has(k))
      r.fail(k, "not with quasi_static (no time scaling: the relaxation sets the steps)");
  if (!r.has("dt_h_max_s"))
    r.fail("dt_h_max_s", "missing: quasi_static steps by the macro step dt_h_max_s (s)");
  return qs;
}

// coupling.failure: the probe and its failure and arrest rates.
FailureMonitor read_failure(const JsonReader& f) {
  f.only({"probe", "rate_m_s", "arrest_rate_m_s"});
  FailureMonitor fm;
  if (!f.has("probe")) f.fail("probe", "missing: expected the name of a probe");
  fm.probe = f.string("probe", "the name of a probe");
  if (!f.has("rate_m_s"))
    f.fail("rate_m_s", "missing: expected the failure displacement rate (m/s)");
  fm.rate = f.number("rate_m_s", "the failure displacement rate (m/s)");
  fm.arrest_rate = f.number("arrest_rate_m_s", "the arrest displacement rate (m/s)", fm.rate / 10);
  if (!(fm.rate > 0.0 && fm.arrest_rate > 0.0 && fm.arrest_rate <= fm.rate))
    f.fail("rate_m_s", "expected 0 < arrest_rate_m_s <= rate_m_s (m/s)");
  return fm;
}

// coupling.reference: the closed form a consolidation column is compared with.
ConsolidationReferenceSpec read_reference(const JsonReader& f) {
  f.only({"type", "profile", "scale_pl_Pa", "scale_u_m", "scale_T_K"});
  ConsolidationReferenceSpec s;
  s.type = f.string("type", "\"terzaghi\" or \"thermoelastic_consolidation\"");
  if (s.type != "terzaghi" && s.type != "thermoelastic_consolidation")
    f.fail("type",
           "expected \"terzaghi\" or \"thermoelastic_consolidation\", got \"" + s.type + "\"");
  if (!f.has("profile")) f.fail("profile", "missing: expected the name of a profile");
  s.profile = f.string("profile", "the name of a profile");
  s.scale_pl_Pa = f.number("scale_pl_Pa", "the pore-pressure error scale (Pa)", 0.0);
  s.scale_u_m = f.number("scale_u_m", "the displacement error scale (m)", 0.0);
  s.scale_T_K = f.number("scale_T_K", "the temperature error scale (K)", 0.0);
  for (const char* k : {"scale_pl_Pa", "scale_u_m", "scale_T_K"})
    if (f.has(k) && !(f.number(k, "a scale") > 0.0)) f.fail(k, "expected a scale > 0");
  return s;
}

}  // namespace

std::shared_ptr<const CouplingSpec> read_coupling(const JsonReader& scene) {
  auto c = std::make_shared<CouplingSpec>();
  if (!scene.has("coupling")) return c;
  const JsonReader r = scene.object("coupling");
  r.only({"dt_h_max_s", "mechanical_steps", "dt_m_s", "time_scaling_max", "time_scaling_min",
          "geometry_refresh_over_dx", "adaptive_scaling", "failure", "checkpoint_interval_s",
          "runaway_velocity_m_s", "reference", "quasi_static"});
  c->dt_h_max = r.number("dt_h_max_s", "the largest macro (heat and water) step (s)", INFINITY);
  if (!(c->dt_h_max > 0.0)) r.fail("dt_h_max_s", "expected a step > 0 (s)");
  c->mech_steps = r.integer("mechanical_steps", "the mechanical steps per macro step N_m", 1);
  if (c->mech_steps < 1) r.fail("mechanical_steps", "expected N_m >= 1");
  c->dt_m = r.number("dt_m_s", "the mechanical step (s; default the solid CFL step)", 0.0);
  if (!(c->dt_m >= 0.0)) r.fail("dt_m_s", "expected a step >= 0 (s)");
  c->scale_max =
      r.number("time_scaling_max", "the largest time scaling dt_h / (N_m dt_m) (-)", 1.0);
  if (!(c->scale_max >= 1.0)) r.fail("time_scaling_max", "expected >= 1 (1: real time)");
  c->geometry_refresh_over_dx = r.number(
      "geometry_refresh_over_dx", "the motion that triggers a neighbour rebuild, over dx (-)", 0.1);
  if (!(c->geometry_refresh_over_dx > 0.0)) r.fail("geometry_refresh_over_dx", "expected > 0 (-)");
  c->scale_min = r.number("time_scaling_min", "the floor of the time scaling (-)", 1.0);
  if (!(c->scale_min >= 1.0 && c->scale_min <= c->scale_max))
    r.fail("time_scaling_min", "expected 1 <= time_scaling_min <= time_scaling_max (-)");
  if (r.has("adaptive_scaling")) {
    const JsonReader a = r.object("adaptive_scaling");
    a.only({"v_rms_m_s", "grow", "quiet_steps"});
    if (!a.has("v_rms_m_s"))
      a.fail("v_rms_m_s", "missing: expected the rms velocity that halves the scaling (m/s)");
    c->adaptive.v_rms = a.number("v_rms_m_s", "the rms velocity that halves the scaling (m/s)");
    if (!(c->adaptive.v_rms > 0.0)) a.fail("v_rms_m_s", "expected > 0 (m/s)");
    c->adaptive.grow = a.number("grow", "the growth factor of a quiet spell (-)", 1.5);
    if (!(c->adaptive.grow > 1.0)) a.fail("grow", "expected > 1 (-)");
    c->adaptive.quiet_steps = a.integer("quiet_steps", "macro steps of a quiet spell", 20);
    if (c->adaptive.quiet_steps < 1) a.fail("quiet_steps", "expected >= 1");
  }
  if (r.has("quasi_static")) c->quasi_static = read_quasi_static(r);
  if (r.has("failure")) c->failure = read_failure(r.object("failure"));
  c->checkpoint_interval =
      r.number("checkpoint_interval_s", "the interval between checkpoints (s, physical)", 0.0);
  if (!(c->checkpoint_interval >= 0.0)) r.fail("checkpoint_interval_s", "expected >= 0 (s)");
  c->runaway_velocity =
      r.number("runaway_velocity_m_s", "the speed that stops a run as runaway (m/s)", 1e3);
  if (!(c->runaway_velocity > 0.0)) r.fail("runaway_velocity_m_s", "expected > 0 (m/s)");
  if (r.has("reference")) c->reference = read_reference(r.object("reference"));
  return c;
}

}  // namespace casmf::sph
