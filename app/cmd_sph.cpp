// The SPH room on the command line: `casmf sph SCENE.json [--out DIR] [--check]`, the bench
// `casmf bench sph`, and the SPH verification cases of `casmf verify` and `casmf reproduce`.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "casmf/driver/path.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/step_plan.hpp"
#include "casmf/sph/verification/driver_comparison.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "cli.hpp"
#include "sph_figures.hpp"

namespace casmf::cli {
namespace {

using Clock = std::chrono::steady_clock;

sph::SceneOverrides overrides(const Args& a) {
  sph::SceneOverrides o;
  if (a.options.count("dx")) o.dx = std::stod(a.options.at("dx"));
  if (a.options.count("end")) o.end_s = std::stod(a.options.at("end"));
  if (a.options.count("integrator")) o.integrator = a.options.at("integrator");
  if (a.options.count("rtol")) o.rtol = std::stod(a.options.at("rtol"));
  return o;
}

void set_threads(const Args& a) {
  if (!a.options.count("threads")) return;
  const int n = std::stoi(a.options.at("threads"));
  if (n < 1) throw UsageError("--threads: expected a positive integer");
  omp_set_num_threads(n);
}

// Every limit of the step planner at t = 0 and the binding one, as the run will take them.
sph::StepPlan print_plan(sph::Model& m, double S) {
  std::vector<double> r;
  if (sph::plan_needs_rate(m)) m.heat->rate(r);
  const sph::StepPlan p = sph::plan_step(m, r, S);
  std::printf("time-step limits (s):");
  for (std::size_t k = 0; k < p.limits.size(); ++k)
    std::printf("%s %s %.4g", k ? "," : "", p.limits[k].name.c_str(), p.limits[k].dt);
  std::printf("%s\n", p.limits.empty() ? " none (CVODE chooses its own steps)" : "");
  if (!p.binding.empty()) std::printf("binding: %s, dt = %.4g s\n", p.binding.c_str(), p.dt);
  return p;
}

// Prints counts, every time-step limit, the binding one and the projected cost.
int check_scene(sph::Model& m) {
  const auto& P = m.P();
  std::vector<double> r;
  const int reps = 5;
  const auto t0 = Clock::now();
  for (int k = 0; k < reps; ++k) {
    m.heat->properties();
    m.heat->rate(r);
  }
  const double per_step = std::chrono::duration<double>(Clock::now() - t0).count() / reps;
  std::printf("scene %s (%s)\n", m.scene.name.c_str(), m.scene.file.c_str());
  std::printf("particles: %zu real, %zu mirror, %zu dummy; %zu on a detected free surface\n",
              P.n_real, m.built.n_mirror, m.built.n_dummy, m.n_free_surface);
  std::printf("neighbours per particle: mean %.2f, max %zu; L fallbacks: %zu\n", m.nbr.mean(),
              m.nbr.max(), m.geom.n_fallback);
  std::printf("integrator: %s\n", sph::name(m.scene.integrator));
  const sph::StepPlan p = print_plan(m, 1.0);
  if (m.scene.integrator == sph::HeatIntegrator::cvode) {
    std::printf("CVODE BDF + GMRES, rtol %g, atol %g K; explicit limit would be %.4g s\n",
                m.scene.rtol, m.scene.atol_K, sph::step_limits(m).dt);
    return 0;
  }
  const double steps = std::ceil(m.scene.end_s / p.dt);
  std::printf("projected: %.0f steps, %.3g s wall time (%.3g s per rate evaluation measured)\n",
              steps, steps * per_step, per_step);
  return 0;
}

// A coupled scene: counts, every limit of the macro step, the binding one and the projected cost.
int check_coupled(sph::Model& m) {
  const sph::Scene& s = m.scene;
  const sph::CouplingSpec& c = *s.coupling;
  sph::Mechanics& mech = *m.mech;
  std::size_t count[5] = {0, 0, 0, 0, 0};
  for (auto md : mech.fields().mode) ++count[int(md)];
  std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf(
      "particles: %zu real (%zu mirror, %zu dummy for heat and water); solid: %zu free, "
      "%zu driven, %zu no-slip, %zu free-slip, %zu load\n",
      m.P().n_real, m.built.n_mirror, m.built.n_dummy, count[0], count[1], count[2], count[3],
      count[4]);
  std::printf("integrators: heat %s, water %s, solid %s; solid step dt_m %.4g s\n",
              s.thermal ? sph::name(s.integrator) : "none",
              m.hydro ? sph::name(s.hydraulic->integrator) : "none",
              c.quasi_static ? "quasi-static relaxation" : "time-scaled leap-frog",
              c.dt_m > 0.0 ? c.dt_m : mech.stable_dt());
  const sph::StepPlan p = print_plan(m, c.scale_max);
  const sph::MechSubsteps k = sph::mech_substeps(m, p.dt_m, p.dt);
  const auto t0 = Clock::now();
  for (int j = 0; j < 3; ++j) mech.step(p.dt_m);
  const double per_mech = std::chrono::duration<double>(Clock::now() - t0).count() / 3.0;
  const double macro = std::ceil(s.end_s / p.dt);
  if (c.quasi_static)
    std::printf(
        "macro step %.4g s with %ld to %ld relaxation steps; projected %.0f macro steps, "
        "%.3g to %.3g s wall (mechanics %.3g s per step measured)\n",
        p.dt, c.quasi_static->min_steps, c.quasi_static->max_steps, macro,
        macro * c.quasi_static->min_steps * per_mech, macro * c.quasi_static->max_steps * per_mech,
        per_mech);
  else
    std::printf(
        "macro step %.4g s with %d mechanical steps (time scaling %.3g); projected %.0f "
        "macro steps, %.3g s wall (mechanics %.3g s per step measured)\n",
        p.dt, k.count, k.scaling, macro, macro * k.count * per_mech, per_mech);
  return 0;
}

// A mechanical scene: leap-frog to the end time; probes, VTU and summary.json in --out.
int run_mechanical_scene(sph::Model& m, const Args& a, const std::string& file) {
  if (a.flag("check")) {
    sph::Mechanics mech(m);
    std::size_t count[5] = {0, 0, 0, 0, 0};
    for (auto md : mech.fields().mode) ++count[int(md)];
    const auto t0 = Clock::now();
    const double dt = mech.stable_dt();
    for (int k = 0; k < 3; ++k) mech.step(dt);
    const double per_step = std::chrono::duration<double>(Clock::now() - t0).count() / 3.0;
    std::printf("scene %s (%s)\n", m.scene.name.c_str(), m.scene.file.c_str());
    std::printf("particles: %zu free, %zu driven, %zu no-slip wall, %zu free-slip wall\n", count[0],
                count[1], count[2], count[3]);
    std::printf("time-step limits (s): solid %.4g (CFL %.3g), water n/a, heat n/a\n", dt,
                m.scene.mechanical->cfl);
    const double steps = std::ceil(m.scene.end_s / dt);
    std::printf("projected: %.0f steps, %.3g s per step, %.3g s wall\n", steps, per_step,
                steps * per_step);
    return 0;
  }
  const std::string out = a.option("out", default_out("sph", file));
  const sph::MechRunResult r = sph::run_mechanical(m, out, !a.flag("quiet"));
  const double n = double(r.particles);
  std::printf("%s: %zu particles, %ld steps, %.3g s wall, %.3g particle-steps/s\n",
              m.scene.name.c_str(), r.particles, r.steps, r.wall_s,
              r.wall_s > 0 ? r.steps * n / r.wall_s : 0.0);
  std::printf(
      "  time (s): neighbours %.3g (%ld builds), gradient %.3g, constitutive %.3g, "
      "momentum %.3g, update %.3g\n",
      r.timers.neighbours, r.timers.rebuilds, r.timers.gradient, r.timers.constitutive,
      r.timers.momentum, r.timers.update);
  std::printf("written %s\n", out.c_str());
  return 0;
}

int run_sph(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "dx", "end", "integrator", "rtol", "threads", "restart"},
                       {"check", "quiet"});
  if (a.positional.size() != 1)
    throw UsageError("usage: casmf sph SCENE.json [--out DIR] [--check]");
  set_threads(a);
  const std::string file = a.positional[0];
  const sph::Scene s = sph::load_scene(file, overrides(a));
  auto m = sph::build_model(s);
  if (a.flag("check") && m->mech) return check_coupled(*m);
  if (a.flag("check") && !s.mechanical) return check_scene(*m);
  if (s.mechanical && !m->mech) return run_mechanical_scene(*m, a, file);
  sph::RunOptions o;
  o.out_dir = a.option("out", default_out("sph", file));
  o.progress = !a.flag("quiet");
  o.argv = argv_strings(argv);
  o.restart = a.option("restart", "");
  if (!o.restart.empty() && !m->mech)
    throw UsageError("--restart: only coupled scenes write and read checkpoints");
  if (!o.restart.empty() && std::filesystem::absolute(o.out_dir) ==
                                std::filesystem::absolute(o.restart).parent_path().parent_path())
    throw UsageError("--restart: give a new --out folder (the checkpoint's run is kept)");
  const sph::RunResult r = sph::run_with_references(*m, o);
  sph_figures(*m, o.out_dir);
  std::printf("%s: %ld steps, %.3g s wall, %.3g particle-steps/s\n", s.name.c_str(), r.steps,
              r.wall_s, r.wall_s > 0 ? r.steps * double(m->P().n_real) / r.wall_s : 0.0);
  for (const auto& e : r.errors)
    std::printf("  %s t = %g s: e_inf = %.3e, e_2 = %.3e, overshoot %.3e, undershoot %.3e%s\n",
                e.profile.c_str(), e.time, e.e_inf, e.e_2, e.overshoot, e.undershoot,
                std::isnan(e.front_ref) ? ""
                                        : (", front " + std::to_string(e.front) + " m (ref " +
                                           std::to_string(e.front_ref) + " m)")
                                              .c_str());
  std::printf("written %s\n", o.out_dir.c_str());
  return 0;
}

const CommandRegistrar sph_reg({"sph",
                                "sph SCENE.json [--out DIR] [--check] [--dx M] [--end S] "
                                "[--integrator explicit|cvode|implicit] [--rtol R] [--threads N] "
                                "[--restart CKPT]",
                                "run an SPH scene (thermal or mechanical physics)", run_sph});

// ---- verification cases ----

sph::RunResult run_case(const std::string& name, const std::string& out_dir,
                        sph::SceneOverrides o = {}) {
  auto m = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json", o));
  sph::RunOptions ro;
  ro.progress = false;
  ro.out_dir = (std::filesystem::path(out_dir) / name).string();
  return sph::run_with_references(*m, ro);
}

std::vector<CaseRow> sph_verification(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  auto add = [&](const std::string& name, double err, double tol, double secs,
                 const std::string& note) {
    CaseRow r;
    r.name = "sph: " + name;
    r.error = err;
    r.tolerance = tol;
    r.seconds = secs;
    r.pass = err < tol;
    r.note = note;
    rows.push_back(r);
  };
  for (const char* n : {"conduction_lambda1", "conduction_exp4T"}) {
    const auto r = run_case(n, out_dir);
    add(n, r.errors.back().e_inf, 5e-3, r.wall_s, "e_inf at t = 10 s, dx = 0.01 m");
  }
  for (const char* n :
       {"advection_diffusion_pe028", "advection_diffusion_pe05", "advection_diffusion_pe12"}) {
    const auto r = run_case(n, out_dir);
    add(n, r.errors.back().e_inf, 1e-2, r.wall_s, "e_inf at t = 1.2 s");
  }
  {
    const auto r = run_case("advection_diffusion_pe200", out_dir);
    add("advection_diffusion_pe200", r.errors.back().overshoot, 0.05, r.wall_s,
        "overshoot at t = 0.005 s");
  }
  if (!quick) {
    const auto r = run_case("advection_diffusion_pe200_unstabilised", out_dir);
    // the unstabilised case must oscillate: pass when the overshoot exceeds 15 %
    CaseRow c;
    c.name = "sph: advection_diffusion_pe200_unstabilised";
    c.error = r.errors.back().overshoot;
    c.tolerance = 0.15;
    c.seconds = r.wall_s;
    c.pass = c.error > c.tolerance;
    c.note = "overshoot must exceed the tolerance (oscillating)";
    rows.push_back(c);
  }
  {
    const auto r = run_case("neumann_freezing", out_dir);
    double worst = 0.0;
    for (const auto& e : r.errors) worst = std::max(worst, std::abs(e.front - e.front_ref));
    add("neumann_freezing front", worst, 0.01, r.wall_s, "front position error (m), all times");
    add("neumann_freezing profile", r.max_e_inf, 0.025, 0.0, "e_inf over 12 K, all times");
  }
  {
    // paper 5.3 against the 1D finite-volume reference (quick: the first 40 h)
    sph::SceneOverrides o;
    if (quick) o.end_s = 144000.0;
    const auto r = run_case("freezing_column", out_dir, o);
    const nlohmann::json summary = nlohmann::json::parse(r.summary);
    const auto& h = summary["hydraulic"];
    double eT = 0.0, eS = 0.0, eP = 0.0;
    for (const auto& e : h["reference_errors"]) {
      eT = std::max(eT, e["T_max_abs_K"].get<double>());
      eS = std::max(eS, e["Si_max_abs"].get<double>());
      eP = std::max(eP, e["pl_max_abs_Pa"].get<double>());
    }
    const double dM = h["water_mass_final_kg_per_m"].get<double>() -
                      h["water_mass_initial_kg_per_m"].get<double>();
    add("freezing_column T", eT, 0.1, r.wall_s, "max |T - T_FV| (K), all output times");
    add("freezing_column Si", eS, 0.05, 0.0, "max |Si - Si_FV|, all output times");
    add("freezing_column pl", eP, 1500.0, 0.0, "max |pl - pl_FV| (Pa), all output times");
    add("freezing_column mass", std::abs(h["mass_balance_error_kg_per_m"].get<double>() / dM), 0.1,
        0.0, "|water mass change - drained inflow| / |change| (TPI)");
  }
  return rows;
}

// Simple shear S1-S3 (paper 5.1, Fig. 9): the SPH element's centre probe against `casmf path`
// on the same path (data/paths/fig9_simple_shear_sK.json; the driver shears zx, SPH xy). Errors
// are the largest differences along the path over the largest driver value of p*, q and the
// shear stress; comparison.csv in each case's directory holds both curves.
std::vector<CaseRow> sph_mechanics_verification(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  for (int k = 1; k <= 3; ++k) {
    const std::string name = "simple_shear_s" + std::to_string(k);
    sph::SceneOverrides o;
    if (quick) o.dx = 0.02;
    const sph::Scene sc = sph::load_scene(data_dir() + "/scenes/" + name + ".json", o);
    auto m = sph::build_model(sc);
    const std::string dir = (std::filesystem::path(out_dir) / name).string();
    const sph::MechRunResult r = sph::run_mechanical(*m, dir, false);
    const driver::PathSpec ps =
        driver::load_path(data_dir() + "/paths/fig9_simple_shear_s" + std::to_string(k) + ".json");
    const driver::PathResult d = driver::run_path(ps);
    const double gdot = sc.mechanical->driven.at(0).G[1];
    const sph::DriverComparison c = sph::compare_with_driver(r.probe_rows, d.rows, gdot);
    const double ep = c.e_p, eq = c.e_q, et = c.e_tau;
    write_file_atomic((std::filesystem::path(dir) / "comparison.csv").string(), c.csv);
    const std::string note = "vs casmf path, to gamma = 0.2, dx = " + std::to_string(sc.dx) + " m";
    for (const auto& [what, e] : {std::pair{"p*", ep}, std::pair{"q", eq}, std::pair{"tau", et}}) {
      CaseRow c;
      c.name = "sph: " + name + " " + what;
      c.error = e;
      c.tolerance = 0.02;
      c.seconds = what == std::string("p*") ? r.wall_s : 0.0;
      c.pass = e < c.tolerance;
      c.note = note;
      rows.push_back(c);
    }
  }
  return rows;
}

const VerifyRegistrar sph_ver({"sph_heat", 50, sph_verification});
const VerifyRegistrar sph_mech_ver({"sph_mechanics", 51, sph_mechanics_verification});
const ReproduceRegistrar sph_mech_rep({"sph_mechanics", 51, sph_mechanics_verification});
const ReproduceRegistrar sph_rep({"sph_heat", 50, sph_verification});

}  // namespace
}  // namespace casmf::cli
