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
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/io/plot.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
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

// Prints counts, every time-step limit, the binding one and the projected cost.
int check_scene(sph::Model& m) {
  const auto& P = m.P();
  const sph::StepLimits L = sph::step_limits(m);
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
  } else if (m.scene.integrator == "implicit") {
    std::printf(
        "integrator: backward Euler (enthalpy form, Newton tolerance %g K), dt = %.4g s, %.3g "
        "times the explicit limit %.4g s; %.0f steps\n",
        m.scene.newton_tol_K, m.scene.dt_s, m.scene.dt_s / L.dt, L.dt,
        std::ceil(m.scene.end_s / m.scene.dt_s));
  } else {
    std::printf(
        "integrator: CVODE BDF + GMRES, rtol %g, atol %g K; explicit limit would be %.4g s\n",
        m.scene.rtol, m.scene.atol_K, L.dt);
  }
  return 0;
}

// A coupled scene: counts, the three step limits, the macro step and the projected cost.
int check_coupled(sph::Model& m) {
  const sph::Scene& s = m.scene;
  const sph::CouplingSpec& c = *s.coupling;
  sph::Mechanics& mech = *m.mech;
  std::size_t count[5] = {0, 0, 0, 0, 0};
  for (auto md : mech.fields().mode) ++count[int(md)];
  const double dt_m = c.dt_m > 0.0 ? c.dt_m : mech.stable_dt();
  const sph::StepLimits L = sph::step_limits(m);
  const bool tpi = m.hydro && s.hydraulic->integrator == "tpi";
  const bool water_explicit = m.hydro && s.hydraulic->integrator == "explicit";
  const bool heat_implicit = s.integrator == "implicit";
  const double water = m.hydro && !tpi ? m.hydro->explicit_limit(m.h) : INFINITY;
  double dt_h = std::min(c.dt_h_max, c.scale_max * c.mech_steps * dt_m);
  if (water_explicit) dt_h = std::min(dt_h, water);
  if (s.thermal && !heat_implicit) dt_h = std::min(dt_h, L.dt);
  const double nsub = dt_h <= c.mech_steps * dt_m ? std::ceil(dt_h / dt_m - 1e-9) : c.mech_steps;
  const auto t0 = Clock::now();
  for (int k = 0; k < 3; ++k) mech.step(dt_m);
  const double per_mech = std::chrono::duration<double>(Clock::now() - t0).count() / 3.0;
  auto lim = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string("n/a"); };
  std::printf("scene %s (%s)\n", s.name.c_str(), s.file.c_str());
  std::printf(
      "particles: %zu real (%zu mirror, %zu dummy for heat and water); solid: %zu free, "
      "%zu driven, %zu no-slip, %zu free-slip, %zu load\n",
      m.P().n_real, m.built.n_mirror, m.built.n_dummy, count[0], count[1], count[2], count[3],
      count[4]);
  std::printf("time-step limits (s): solid %.4g, water %s (%s), heat %s (%s)\n", dt_m,
              lim(water).c_str(), m.hydro ? s.hydraulic->integrator.c_str() : "no hydraulics",
              s.thermal ? lim(L.dt).c_str() : "n/a", s.thermal ? s.integrator.c_str() : "no heat");
  if (water_explicit || (s.thermal && !heat_implicit))
    std::printf("explicit limits bind the macro step; implicit ones only show how far it goes\n");
  const double macro = std::ceil(s.end_s / dt_h);
  std::printf(
      "macro step %.4g s with %.0f mechanical steps (time scaling %.3g); projected %.0f "
      "macro steps, %.3g s wall (mechanics %.3g s per step measured)\n",
      dt_h, nsub, dt_h / (nsub * dt_m), macro, macro * nsub * per_mech, per_mech);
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

// ---- casmf bench sph ----

// Bytes per real particle held by the particle arrays, neighbour list, pair geometry and the
// heat kernel's work arrays.
double memory_per_particle(const sph::Model& m) {
  const auto& P = m.P();
  auto b = [](const auto& v) { return double(v.capacity() * sizeof(v[0])); };
  double t = 0.0;
  for (const auto& x : P.x) t += b(x);
  t += b(P.V) + b(P.kind) + b(P.source) + b(P.material) + b(P.T) + b(P.lambda) + b(P.fixed_T) +
       b(P.mirror_sign) + b(P.mirror_offset);
  t += b(m.nbr.offset) + b(m.nbr.index);
  t += b(m.geom.gw) + b(m.geom.vf) + b(m.geom.lw) + b(m.geom.S) + b(m.geom.shepard) +
       b(m.geom.fallback);
  t += b(m.heat->C_eff) + b(m.heat->C_app) + b(m.heat->Sr) + b(m.heat->grad);
  return t / double(P.n_real);
}

// A square of n x n particles with zero-flux mirrors, a temperature-dependent conductivity.
nlohmann::json square_scene(int n) {
  const double dx = 0.01, L = n * dx;
  return {{"dx_m", dx},
          {"physics", {"thermal"}},
          {"materials",
           {{"m",
             {{"rho_c_J_m3K", 2e6}, {"lambda_W_mK", {{"type", "exp"}, {"a", 1.0}, {"b", 0.05}}}}}}},
          {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, L, L}}, {"material", "m"}}}},
          {"boundaries",
           {{{"side", "x_min"}, {"condition", "temperature"}, {"T_C", -5.0}},
            {{"side", "x_max"}, {"condition", "zero_flux"}},
            {{"side", "y_min"}, {"condition", "zero_flux"}},
            {{"side", "y_max"}, {"condition", "zero_flux"}}}},
          {"initial", {{"T_C", 2.0}}},
          {"time", {{"end_s", 1.0}}}};
}

struct KernelRate {
  double rate_only = 0, full_step = 0;  // particle-steps per second
};

KernelRate heat_kernel_rate(sph::Model& m, double seconds) {
  auto& H = *m.heat;
  std::vector<double> r;
  const double n = double(m.P().n_real);
  KernelRate k;
  H.properties();
  H.rate(r);  // warm-up
  for (int pass = 0; pass < 2; ++pass) {
    long reps = 0;
    const auto t0 = Clock::now();
    double el = 0.0;
    while (el < seconds) {
      if (pass == 1) H.properties();
      H.rate(r);
      ++reps;
      el = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    (pass == 0 ? k.rate_only : k.full_step) = reps * n / el;
  }
  return k;
}

struct WPRow {
  std::string scene, method;
  double dx = 0, tol = 0;
  std::size_t particles = 0;
  long steps = 0;
  double wall = 0, e2 = 0, einf = 0;
};

int bench_sph(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "seconds", "threads"}, {"full", "quick"});
  set_threads(a);
  const std::string out = a.option("out", "out/bench/sph");
  const double secs = std::stod(a.option("seconds", "1.0"));
  const bool full = a.flag("full"), quick = a.flag("quick");
  make_output_dir(out);
  std::vector<WPRow> rows;
  auto one = [&](const std::string& name, const std::string& method, double dx, double tol) {
    sph::SceneOverrides o;
    o.vtu = false;
    if (dx > 0) o.dx = dx;
    if (method == "cvode") {
      o.integrator = "cvode";
      o.rtol = tol;
    }
    auto m = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json", o));
    sph::RunOptions ro;
    ro.progress = true;
    const sph::RunResult r = sph::run_with_references(*m, ro);
    WPRow w{name,
            method,
            m->scene.dx,
            tol,
            m->P().n_real,
            r.steps,
            r.wall_s,
            r.errors.back().e_2,
            r.errors.back().e_inf};
    std::printf(
        "%-28s %-8s dx %-6g tol %-6g particles %7zu steps %7ld wall %8.3f s  e_2 %.3e  e_inf "
        "%.3e\n",
        name.c_str(), method.c_str(), w.dx, tol, w.particles, w.steps, w.wall, w.e2, w.einf);
    std::fflush(stdout);
    rows.push_back(w);
  };
  const std::vector<double> dxs =
      quick ? std::vector<double>{0.04, 0.02} : std::vector<double>{0.04, 0.02, 0.01, 0.005};
  for (const char* n : {"conduction_lambda1", "conduction_exp4T"})
    for (double dx : dxs) one(n, "explicit", dx, 0.0);
  for (const char* n : {"conduction_lambda1", "conduction_exp4T"})
    for (double tol : {1e-4, 1e-6, 1e-8}) one(n, "cvode", 0.01, tol);
  for (const char* n :
       {"advection_diffusion_pe028", "advection_diffusion_pe05", "advection_diffusion_pe12"})
    for (double dx : dxs) {
      if (dx < 0.01 && !full) continue;  // 86,400 particles: --full only
      one(n, "explicit", dx, 0.0);
    }
  std::ostringstream csv;
  csv.precision(8);
  csv << "scene,method,dx_m,tolerance,particles,steps,wall_s,e_2,e_inf\n";
  for (const WPRow& w : rows)
    csv << w.scene << "," << w.method << "," << w.dx << "," << w.tol << "," << w.particles << ","
        << w.steps << "," << w.wall << "," << w.e2 << "," << w.einf << "\n";
  const std::string path = (std::filesystem::path(out) / "work_precision.csv").string();
  write_file_atomic(path, csv.str());
  std::printf("written %s\n", path.c_str());

  // heat kernel alone at 1e4 and 1e5 particles, 1 and 2 threads
  std::ostringstream rates;
  rates << "particles,threads,neighbours_mean,bytes_per_particle,rate_particle_steps_per_s,"
           "step_particle_steps_per_s\n";
  const int max_threads = omp_get_max_threads();
  for (int n : {100, 316}) {
    auto m = sph::build_model(sph::scene_from_json(square_scene(n), "bench-square", {}));
    const double mem = memory_per_particle(*m);
    for (int t : {1, 2}) {
      omp_set_num_threads(t);
      const KernelRate k = heat_kernel_rate(*m, secs);
      std::printf(
          "heat kernel: %6zu particles, %d thread(s), %.1f neighbours: %.3g particle-steps/s "
          "(rate), %.3g (properties + rate); %.0f bytes/particle\n",
          m->P().n_real, t, m->nbr.mean(), k.rate_only, k.full_step, mem);
      rates << m->P().n_real << "," << t << "," << m->nbr.mean() << "," << mem << "," << k.rate_only
            << "," << k.full_step << "\n";
    }
  }
  omp_set_num_threads(max_threads);
  write_file_atomic((std::filesystem::path(out) / "heat_kernel_rates.csv").string(), rates.str());

  // the figure: a script beside the code that wrote the data
  run_plot(std::string(CASMF_SPH_SCRIPTS_DIR) + "/plot_work_precision.py",
           {path, (std::filesystem::path(out) / "work_precision.png").string()});
  return 0;
}

const BenchRegistrar sph_bench({"sph", "bench sph [--out DIR] [--quick] [--full] [--seconds S]",
                                "work-precision of the heat scenes and heat-kernel speed",
                                bench_sph});

// ---- casmf bench sph-mechanics ----

// An n x n CASM-F element (Table 3, S1) inside 3 driven layers, sheared at 10 1/s.
nlohmann::json shear_square(int n, double skin) {
  const double dx = 0.01, L = n * dx;
  return {{"dx_m", dx},
          {"physics", {"mechanical"}},
          {"bodies", {{{"name", "b"}, {"rectangle_m", {0.0, 0.0, L, L}}, {"material", "m"}}}},
          {"mechanical",
           {{"materials",
             {{"m",
               {{"model", "casm-f"}, {"file", data_dir() + "/params/table3.json"}, {"Sr", 0.75}}}}},
            {"initial", {{"b", {{"p_star_Pa", 1.5e5}, {"si_Pa", 1.2e6}}}}},
            {"neighbour_skin_over_dx", skin},
            {"driven", {{{"body", "b"}, {"gradient_1_s", {0.0, 10.0, 0.0, 0.0}}}}}}},
          {"time", {{"end_s", 1.0}}}};
}

int bench_sph_mechanics(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "steps"}, {"quick"});
  const std::string out = a.option("out", "out/bench/sph_mechanics");
  const bool quick = a.flag("quick");
  make_output_dir(out);
  std::ostringstream csv;
  csv.precision(6);
  csv << "particles,threads,skin_over_dx,steps,rebuilds,wall_s,particle_steps_per_s,neighbours_s,"
         "gradient_s,constitutive_s,momentum_s,update_s\n";
  const int max_threads = omp_get_max_threads();
  std::vector<int> sizes = {100};
  if (!quick) sizes.push_back(316);
  for (int n : sizes)
    for (double skin : {0.3, -1.0})
      for (int t : {1, 2}) {
        if (skin < 0 && n > 100) continue;
        omp_set_num_threads(t);
        const std::string file = data_dir() + "/scenes/bench_shear.json";
        auto m = sph::build_model(sph::scene_from_json(shear_square(n, skin), file, {}));
        sph::Mechanics mech(*m);
        const long steps = std::stol(a.option("steps", n > 100 ? "10" : "40"));
        const double dt = mech.stable_dt();
        mech.step(dt);  // warm-up
        const sph::MechTimers t0 = mech.timers();
        const auto c0 = Clock::now();
        for (long k = 0; k < steps; ++k) mech.step(dt);
        const double wall = std::chrono::duration<double>(Clock::now() - c0).count();
        const sph::MechTimers& t1 = mech.timers();
        const double N = double(m->P().size()), rate = steps * N / wall;
        std::printf(
            "mechanics: %7.0f particles, %d thread(s), skin %4.1f dx: %.3g particle-steps/s; "
            "s: neighbours %.3f (%ld builds), gradient %.3f, constitutive %.3f, momentum "
            "%.3f, update %.3f\n",
            N, t, skin, rate, t1.neighbours - t0.neighbours, t1.rebuilds - t0.rebuilds,
            t1.gradient - t0.gradient, t1.constitutive - t0.constitutive, t1.momentum - t0.momentum,
            t1.update - t0.update);
        std::fflush(stdout);
        csv << N << "," << t << "," << skin << "," << steps << "," << t1.rebuilds - t0.rebuilds
            << "," << wall << "," << rate << "," << t1.neighbours - t0.neighbours << ","
            << t1.gradient - t0.gradient << "," << t1.constitutive - t0.constitutive << ","
            << t1.momentum - t0.momentum << "," << t1.update - t0.update << "\n";
      }
  omp_set_num_threads(max_threads);
  write_file_atomic((std::filesystem::path(out) / "mechanics_rates.csv").string(), csv.str());
  return 0;
}

const BenchRegistrar sph_mech_bench({"sph-mechanics",
                                     "bench sph-mechanics [--out DIR] [--quick] [--steps N]",
                                     "particle-steps per second of the CASM-F mechanical step",
                                     bench_sph_mechanics});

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
    std::vector<double> g, p, q, tau;
    double pm = 0, qm = 0, tm = 0;
    for (const driver::Row& row : d.rows) {
      g.push_back(2.0 * row.eps[5]);
      p.push_back(row.p_star());
      q.push_back(row.q());
      tau.push_back(row.state.sig[5]);
      pm = std::max(pm, std::abs(p.back()));
      qm = std::max(qm, std::abs(q.back()));
      tm = std::max(tm, std::abs(tau.back()));
    }
    auto at = [&](const std::vector<double>& f, double x) {
      const auto it = std::upper_bound(g.begin(), g.end(), x);
      const std::size_t i = std::clamp<std::size_t>(std::size_t(it - g.begin()), 1, g.size() - 1);
      const double t = (x - g[i - 1]) / (g[i] - g[i - 1]);
      return (1 - t) * f[i - 1] + t * f[i];
    };
    double ep = 0, eq = 0, et = 0;
    std::ostringstream csv;
    csv.precision(10);
    csv << "gamma,p_star_sph,p_star_driver,q_sph,q_driver,tau_sph,tau_driver\n";
    for (const auto& pr : r.probe_rows) {
      const double x = gdot * pr.t;
      const double pr_ = at(p, x), qr = at(q, x), tr = at(tau, x);
      ep = std::max(ep, std::abs(pr.p_star - pr_) / pm);
      eq = std::max(eq, std::abs(pr.q - qr) / qm);
      et = std::max(et, std::abs(pr.sxy - tr) / tm);
      csv << x << "," << pr.p_star << "," << pr_ << "," << pr.q << "," << qr << "," << pr.sxy << ","
          << tr << "\n";
    }
    write_file_atomic((std::filesystem::path(dir) / "comparison.csv").string(), csv.str());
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
