#include "output/summary.hpp"

#include <cmath>

#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"

namespace casmf::sph {

using nlohmann::json;

json linear_summary(const LinearCounters& c, LinearSolver method) {
  return {{"method", name(method)},
          {"solves", c.solves},
          {"iterations_mean", c.solves > 0 ? double(c.iterations) / double(c.solves) : 0.0},
          {"incomplete_lu_solves", c.ilu_solves},
          {"direct_fallbacks", c.direct_fallbacks},
          {"relative_residual_max", c.residual_max}};
}

namespace {

json num(double x) {
  return std::isnan(x) ? json() : json(x);
}

json heat_section(const Model& m, const RunResult& res, json& j) {
  const Scene& s = m.scene;
  j["integrator"] = name(s.integrator);
  if (s.integrator == HeatIntegrator::cvode)
    j["cvode"] = {{"rtol", s.rtol}, {"atol_K", s.atol_K}, {"rhs_evaluations", res.rhs_evals}};
  if (s.integrator == HeatIntegrator::implicit) {
    const ImplicitHeatCounters& c = m.heat_implicit;
    j["implicit_heat"] = {
        {"dt_s", m.mech ? json("the macro step") : json(s.dt_s)},
        {"newton_tol_K", s.newton_tol_K},
        {"steps", c.steps},
        {"newton_iterations_mean", c.steps > 0 ? double(c.newton_iterations) / c.steps : 0.0},
        {"newton_iterations_max", c.newton_max},
        {"line_search_cuts", c.line_search_cuts},
        {"step_splits", c.splits},
        {"linear_solver", linear_summary(c.linear, s.heat_linear_solver)}};
  }
  return j;
}

json hydraulic_section(const Model& m) {
  const Scene& s = m.scene;
  const HydraulicKernel& W = *m.hydro;
  const double M1 = W.water_mass(m.heat->Sr), Min = W.inflow_volume * s.materials[0].props.rho_l;
  json h = {{"integrator", name(s.hydraulic->integrator)},
            {"sweeps", W.sweeps_done},
            {"kernel_wall_s", W.wall_s},
            {"particle_sweeps_per_second",
             W.wall_s > 0 ? double(W.sweeps_done) * m.P().n_real / W.wall_s : 0.0},
            {"water_mass_initial_kg_per_m", W.mass0},
            {"water_mass_final_kg_per_m", M1},
            {"inflow_kg_per_m", Min},
            {"mass_balance_error_kg_per_m", M1 - W.mass0 - Min}};
  if (s.hydraulic->integrator == WaterIntegrator::implicit)
    h["linear_solver"] = linear_summary(W.linear, s.hydraulic->linear_solver);
  return h;
}

// The macro steps whose relaxation reached max_steps (coupling.quasi_static).
json relaxation_history(const CoupledStats& c) {
  json h = json::array();
  for (const auto& r : c.qs_history)
    h.push_back({{"t_s", r.t},
                 {"v_max_m_s", r.v_max},
                 {"ke_end_over_half", num(r.ke_ratio)},
                 {"lost", r.lost}});
  return h;
}

json coupled_section(const Model& m, const RunResult& res) {
  const CoupledStats& c = res.coupled;
  const CouplingSpec& cs = *m.scene.coupling;
  const MechTimers& mt = m.mech->timers();
  json hist = json::array();
  for (const auto& [t, S] : c.S_history) hist.push_back({{"t_s", t}, {"S", S}});
  json j = {{"macro_steps", res.steps},
            {"gravity_loading_steps", c.loading_steps},
            {"restarted_from", c.restarted_from},
            {"mechanical_steps", c.mech_steps},
            {"time_scaling", {{"min", c.S_min}, {"max", c.S_max}, {"history", hist}}},
            {"dt_m_cfl_s", m.mech->stable_dt()},
            {"casmf_apex_returns", m.mech->apex_returns()},
            {"casmf_small_surface_returns", m.mech->small_surface_returns()},
            {"max_void_ratio", m.mech->max_void_ratio()},
            {"max_strain_increment", m.mech->max_strain_increment()},
            {"geometry_rebuilds", c.rebuilds},
            {"particles", {{"real", m.P().n_real}, {"solid_total", m.mech->fields().mode.size()}}},
            {"time_s",
             {{"heat", c.t_heat},
              {"water", c.t_water},
              {"mechanics", c.t_mech},
              {"geometry", c.t_geom},
              {"checkpoints", c.t_ckpt},
              {"mechanics_split",
               {{"neighbours", mt.neighbours},
                {"velocity_gradient", mt.gradient},
                {"constitutive", mt.constitutive},
                {"momentum", mt.momentum},
                {"update", mt.update}}}}}};
  if (const auto& qs = cs.quasi_static)
    j["quasi_static"] = {
        {"eta", qs->eta},
        {"alpha", qs->alpha},
        {"v_tol_m_s", qs->v_tol},
        {"max_steps", qs->max_steps},
        {"relaxation_steps_mean", res.steps > 0 ? double(c.mech_steps) / double(res.steps) : 0.0},
        {"relaxation_steps_max", c.qs_steps_max},
        {"unsettled_macro_steps", c.qs_unsettled},
        {"first_unsettled_s", num(c.qs_first_unsettled_t)},
        {"ke_decay", qs->ke_decay},
        {"converging_macro_steps", c.qs_converging},
        {"first_converging_s", num(c.qs_first_converging_t)},
        {"history", relaxation_history(c)}};
  if (cs.failure)
    j["failure"] = {{"probe", cs.failure->probe},
                    {"rate_m_s", cs.failure->rate},
                    {"arrest_rate_m_s", cs.failure->arrest_rate},
                    {"failure_time_s", num(c.failure_t)},
                    {"arrest_time_s", num(c.arrest_t)},
                    {"max_rate_m_s", c.rate_max}};
  return j;
}

}  // namespace

std::string summary_json(const Model& m, const RunResult& res, const json& provenance) {
  const Scene& s = m.scene;
  json j;
  j["scene"] = s.name;
  j["particles"] = {{"real", m.P().n_real},
                    {"mirror", m.built.n_mirror},
                    {"dummy", m.built.n_dummy},
                    {"free_surface_fixed", m.n_free_surface},
                    {"L_fallback", m.geom.n_fallback},
                    {"bytes_per_particle", m.P().bytes_per_particle()}};
  j["neighbours_per_particle"] = {{"mean", m.nbr.mean()}, {"max", m.nbr.max()}};
  j["dx_m"] = s.dx;
  j["h_m"] = m.h;
  heat_section(m, res, j);
  j["steps"] = res.steps;
  j["simulated_time_s"] = res.sim_time;
  j["wall_time_s"] = res.wall_s;
  j["time_per_step_s"] = res.steps ? res.wall_s / res.steps : 0.0;
  j["particle_steps_per_second"] =
      res.wall_s > 0 ? double(res.steps) * m.P().n_real / res.wall_s : 0.0;
  const double dE = res.energy_final - res.energy_initial;
  j["energy"] = {{"initial_J_per_m", res.energy_initial},
                 {"final_J_per_m", res.energy_final},
                 {"change_J_per_m", dE}};
  // relative to the initial energy; null where that is zero (no scale to divide by)
  j["energy"]["relative_change"] =
      res.energy_initial != 0.0 ? json(dE / std::abs(res.energy_initial)) : json(nullptr);
  if (m.hydro) j["hydraulic"] = hydraulic_section(m);
  if (m.mech) j["coupled"] = coupled_section(m, res);
  for (const auto& [pointer, text] : res.summary_sections)
    j[json::json_pointer(pointer)] = json::parse(text);
  j["provenance"] = provenance;
  return j.dump(2) + "\n";
}

}  // namespace casmf::sph
