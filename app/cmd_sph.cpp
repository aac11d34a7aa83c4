// The SPH room on the command line: `casmf sph SCENE.json [--out DIR] [--check]`, the bench
// `casmf bench sph`, and the SPH verification cases of `casmf verify` and `casmf reproduce`.
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "casmf/io/input_error.hpp"
#include "casmf/io/output.hpp"
#include "casmf/sph/simulation.hpp"
#include "cli.hpp"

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

// Prints counts, every time-step limit, the binding one and the projected cost.
int check_scene(sph::Model& m) {
  const auto& P = m.P();
  const sph::StepLimits L =
      m.scene.integrator == "explicit" ? sph::step_limits(m) : sph::step_limits(m);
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
  std::printf(
      "time-step limits (s): solid n/a (no mechanics), water n/a (no hydraulics), heat %.4g, "
      "advection %s\n",
      L.heat, std::isfinite(L.advection) ? std::to_string(L.advection).c_str() : "n/a");
  std::printf("cap on |dT| per step: %s\n",
              std::isfinite(L.max_dT_K) ? (std::to_string(L.max_dT_K) + " K").c_str() : "none");
  if (m.scene.integrator == "explicit") {
    const double steps = std::ceil(m.scene.end_s / L.dt);
    std::printf("binding: %s, dt = %.4g s (C_CFL = %g)\n", L.binding.c_str(), L.dt, m.scene.cfl);
    std::printf("projected: %.0f steps, %.3g s wall time (%.3g s per step measured)\n", steps,
                steps * per_step, per_step);
  } else {
    std::printf(
        "integrator: CVODE BDF + GMRES, rtol %g, atol %g K; explicit limit would be %.4g s\n",
        m.scene.rtol, m.scene.atol_K, L.dt);
  }
  return 0;
}

int run_sph(const std::vector<std::string>& argv) {
  const Args a =
      parse(argv, {"out", "dx", "end", "integrator", "rtol", "threads"}, {"check", "quiet"});
  if (a.positional.size() != 1)
    throw UsageError("usage: casmf sph SCENE.json [--out DIR] [--check]");
  set_threads(a);
  const std::string file = a.positional[0];
  const sph::Scene s = sph::load_scene(file, overrides(a));
  auto m = sph::build_model(s);
  if (a.flag("check")) return check_scene(*m);
  sph::RunOptions o;
  o.out_dir = a.option("out", default_out("sph", file));
  o.progress = !a.flag("quiet");
  o.argv = argv_strings(argv);
  const sph::RunResult r = sph::run(*m, o);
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
                                "[--integrator explicit|cvode] [--rtol R] [--threads N]",
                                "run an SPH scene (thermal physics)", run_sph});


// ---- verification cases ----

sph::RunResult run_case(const std::string& name, const std::string& out_dir, sph::SceneOverrides o = {}) {
  auto m = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json", o));
  sph::RunOptions ro;
  ro.progress = false;
  ro.out_dir = (std::filesystem::path(out_dir) / name).string();
  return sph::run(*m, ro);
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
  for (const char* n : {"advection_diffusion_pe028", "advection_diffusion_pe05",
                        "advection_diffusion_pe12"}) {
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
  return rows;
}

const VerifyRegistrar sph_ver({"sph_heat", 50, sph_verification});
const ReproduceRegistrar sph_rep({"sph_heat", 50, sph_verification});

}  // namespace
}  // namespace casmf::cli
