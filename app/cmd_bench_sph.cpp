// `casmf bench sph` (work-precision of the heat scenes, heat-kernel speed) and
// `casmf bench sph-mechanics` (particle-steps per second of the CASM-F mechanical step).
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_scene.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

using Clock = std::chrono::steady_clock;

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

// One run of a heat scene of data/scenes against its reference, at spacing dx (> 0) and, for
// CVODE, relative tolerance tol; printed as it ends.
WPRow work_precision_run(const std::string& name, const std::string& method, double dx,
                         double tol) {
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
  return w;
}

// The work-precision runs: explicit at several dx, CVODE at several tolerances.
std::vector<WPRow> work_precision(bool quick, bool full) {
  std::vector<WPRow> rows;
  const std::vector<double> dxs =
      quick ? std::vector<double>{0.04, 0.02} : std::vector<double>{0.04, 0.02, 0.01, 0.005};
  for (const char* n : {"conduction_lambda1", "conduction_exp4T"})
    for (double dx : dxs) rows.push_back(work_precision_run(n, "explicit", dx, 0.0));
  for (const char* n : {"conduction_lambda1", "conduction_exp4T"})
    for (double tol : {1e-4, 1e-6, 1e-8}) rows.push_back(work_precision_run(n, "cvode", 0.01, tol));
  for (const char* n :
       {"advection_diffusion_pe028", "advection_diffusion_pe05", "advection_diffusion_pe12"})
    for (double dx : dxs) {
      if (dx < 0.01 && !full) continue;  // 86,400 particles: --full only
      rows.push_back(work_precision_run(n, "explicit", dx, 0.0));
    }
  return rows;
}

std::string work_precision_csv(const std::vector<WPRow>& rows) {
  std::ostringstream csv;
  csv.precision(8);
  csv << "scene,method,dx_m,tolerance,particles,steps,wall_s,e_2,e_inf\n";
  for (const WPRow& w : rows)
    csv << w.scene << "," << w.method << "," << w.dx << "," << w.tol << "," << w.particles << ","
        << w.steps << "," << w.wall << "," << w.e2 << "," << w.einf << "\n";
  return csv.str();
}

// The heat kernel alone on the square of data/bench/heat_square.json at 1e4 and 1e5 particles,
// 1 and 2 threads: heat_kernel_rates.csv in `out`.
void heat_kernel_rates(const std::string& out, double secs) {
  std::ostringstream rates;
  rates << "particles,threads,neighbours_mean,bytes_per_particle,rate_particle_steps_per_s,"
           "step_particle_steps_per_s\n";
  const int max_threads = omp_get_max_threads();
  BenchScene sc = load_bench_scene("heat_square");
  for (int n : {100, 316}) {
    set_square(sc.j, n);
    auto m = sph::build_model(sph::scene_from_json(sc.j, sc.file, {}));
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
}

// The backward-Euler heat step on the freezing column of data/bench/heat_freezing_implicit.json
// (5,400 particles, phase change) with each linear solver, at dt 100 s and 600 s, against the
// explicit step (properties + rate) on the same particles: implicit_heat.csv in `out`.
void implicit_heat_cost(const std::string& out) {
  std::ostringstream csv;
  csv.precision(6);
  csv << "particles,dt_s,linear_solver,steps,ms_per_step,newton_per_step,linear_per_newton,"
         "explicit_ms_per_step,explicit_steps_per_step\n";
  BenchScene sc = load_bench_scene("heat_freezing_implicit");
  double explicit_ms = 0.0;
  {
    auto m = sph::build_model(sph::scene_from_json(sc.j, sc.file, {}));
    std::vector<double> r;
    m->heat->properties();
    m->heat->rate(r);
    long reps = 0;
    const auto t0 = Clock::now();
    double el = 0.0;
    for (; el < 0.5; ++reps) {
      m->heat->properties();
      m->heat->rate(r);
      el = std::chrono::duration<double>(Clock::now() - t0).count();
    }
    explicit_ms = 1e3 * el / double(reps);
  }
  for (double dt : {100.0, 600.0})
    for (const char* solver : {"bicgstab_diagonal", "bicgstab_ilu0"}) {
      nlohmann::json j = sc.j;
      j["time"]["dt_s"] = dt;
      j["time"]["end_s"] = 60.0 * dt;
      j["time"]["output_times_s"] = {60.0 * dt};
      j["time"]["linear_solver"] = solver;
      sph::SceneOverrides o;
      o.vtu = false;
      auto m = sph::build_model(sph::scene_from_json(j, sc.file, o));
      sph::RunOptions ro;
      ro.progress = false;
      const sph::RunResult r = sph::run(*m, ro);
      const auto& c = m->heat_implicit;
      const double ms = 1e3 * r.wall_s / double(r.steps);
      const double newton = double(c.newton_iterations) / double(c.steps);
      const double lin = double(c.linear.iterations) / double(c.newton_iterations);
      std::printf(
          "implicit heat: %zu particles, dt %g s, %-17s %.2f ms a step (%.2f Newton its, %.1f "
          "linear its each) = %.1f explicit steps (%.3f ms)\n",
          m->P().n_real, dt, solver, ms, newton, lin, ms / explicit_ms, explicit_ms);
      std::fflush(stdout);
      csv << m->P().n_real << "," << dt << "," << solver << "," << r.steps << "," << ms << ","
          << newton << "," << lin << "," << explicit_ms << "," << ms / explicit_ms << "\n";
    }
  write_file_atomic((std::filesystem::path(out) / "implicit_heat.csv").string(), csv.str());
}

int bench_sph(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "seconds", "threads"}, {"full", "quick"});
  apply_threads(a);
  const std::string out = a.option("out", "out/bench/sph");
  const double secs = a.number("seconds", 1.0);
  make_output_dir(out);
  const std::vector<WPRow> rows = work_precision(a.flag("quick"), a.flag("full"));
  const std::string path = (std::filesystem::path(out) / "work_precision.csv").string();
  write_file_atomic(path, work_precision_csv(rows));
  std::printf("written %s\n", path.c_str());
  heat_kernel_rates(out, secs);
  implicit_heat_cost(out);
  // the figure: a script beside the code that wrote the data
  run_plot(std::string(CASMF_SPH_SCRIPTS_DIR) + "/plot_work_precision.py",
           {path, (std::filesystem::path(out) / "work_precision.png").string()});
  return 0;
}

const BenchRegistrar sph_bench({"sph", "bench sph [--out DIR] [--quick] [--full] [--seconds S]",
                                "work-precision of the heat scenes and heat-kernel speed",
                                bench_sph});

// ---- casmf bench sph-mechanics ----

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
  // an n x n CASM-F element inside 3 driven layers, sheared at 10 1/s
  BenchScene sc = load_bench_scene("shear_square");
  for (int n : sizes)
    for (double skin : {0.3, -1.0})
      for (int t : {1, 2}) {
        if (skin < 0 && n > 100) continue;
        omp_set_num_threads(t);
        set_square(sc.j, n);
        sc.j.at("mechanical")["neighbour_skin_over_dx"] = skin;
        auto m = sph::build_model(sph::scene_from_json(sc.j, sc.file, {}));
        sph::Mechanics mech(*m);
        const long steps = a.integer("steps", n > 100 ? 10 : 40);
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

}  // namespace
}  // namespace casmf::cli
