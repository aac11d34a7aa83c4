// casmf bench thm [--out DIR] [--quick] [--steps N]: particle-steps per second of the full
// coupled thermo-hydro-mechanical step with CASM-F (heat by explicit Euler with latent heat,
// pore water by TPI, one CASM-F mechanical step per macro step in real time) on a square block
// of frozen clay (data/bench/thm_block.json with data/params/table5_clay.json) at 100 x 100 and
// 316 x 316 particles, dx 0.1 m, on 1 and 2 threads, with the time split among heat, water,
// mechanics (and its own split) and the heat/water geometry. The block starts at -5 degC with its
// top tenth at +5 degC and the top face held at +5 degC, so thawed and frozen particles (and the
// front between them) are both in the step. Writes thm_rates.csv and summary.json into DIR.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench_scene.hpp"
#include "casmf/integrate.hpp"
#include "casmf/io/output.hpp"
#include "casmf/relations/suction.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "cli.hpp"
#include "coupled_split.hpp"

namespace casmf::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// The n x n block of frozen clay of data/bench/thm_block.json, sized: L = n dx, the top tenth
// warm, water to the top, the run's end time.
json thm_block(const BenchScene& sc, int n, double end_s) {
  json j = sc.j;
  const double L = set_square(j, n);
  j.at("initial").at("regions").at(0)["box_m"] = {-1.0, 0.9 * L, L + 1.0, L + 1.0};
  j.at("hydraulic").at("initial")["water_table_m"] = L;
  j.at("time")["end_s"] = end_s;
  return j;
}

struct Rate : CoupledSplit {
  int n = 0, threads = 0;
  std::size_t particles = 0, solid = 0, thawed = 0;
  std::size_t plastic = 0, substepped = 0;  // CASM-F status of the last mechanical step
  long macro = 0, mech = 0;
  double loop = 0, wall = 0, rate = 0;
};

Rate measure(const BenchScene& sc, int n, int threads, long steps) {
  omp_set_num_threads(threads);
  const std::string& file = sc.file;
  sph::SceneOverrides o;
  o.vtu = false;
  // the macro step is the smaller of the solid CFL step and the heat limit: size the end time
  // from a first build so that the run takes about `steps` macro steps
  double dt = 0.0;
  {
    auto m0 = sph::build_model(sph::scene_from_json(thm_block(sc, n, 1.0), file, o));
    dt = std::min(m0->mech->stable_dt(), sph::step_limits(*m0).dt);
  }
  auto m = sph::build_model(sph::scene_from_json(thm_block(sc, n, steps * dt), file, o));
  sph::RunOptions ro;
  ro.progress = false;
  const sph::RunResult r = sph::run(*m, ro);
  const json summary = json::parse(r.summary);
  const json& c = summary.at("coupled");
  Rate w;
  w.n = n;
  w.threads = threads;
  w.particles = m->P().n_real;
  w.solid = c.at("particles").at("solid_total").get<std::size_t>();
  for (std::size_t i = 0; i < w.particles; ++i)
    if (m->P().T[i] > casmf::kZeroCelsius) ++w.thawed;
  for (std::size_t i = 0; i < w.particles; ++i) {
    const auto st = Status(m->mech->fields().status[i]);
    if (st == Status::plastic) ++w.plastic;
    if (st == Status::substepped) ++w.substepped;
  }
  w.macro = c.at("macro_steps").get<long>();
  w.mech = c.at("mechanical_steps").get<long>();
  w.read(c);
  w.loop = w.heat + w.water + w.mechanics + w.geometry;
  w.wall = r.wall_s;
  w.rate = w.loop > 0 ? double(w.macro) * double(w.particles) / w.loop : 0.0;
  return w;
}

std::string thm_rates_csv(const std::vector<Rate>& rows) {
  std::ostringstream csv;
  csv.precision(6);
  csv << "particles,solid_particles,plastic_at_end,substepped_at_end,threads,macro_steps,"
         "mechanical_steps,loop_s,wall_s,"
         "particle_steps_per_s,heat_s,water_s,mechanics_s,geometry_s,mech_neighbours_s,"
         "mech_velocity_gradient_s,mech_constitutive_s,mech_momentum_s,mech_update_s\n";
  for (const Rate& w : rows)
    csv << w.particles << "," << w.solid << "," << w.plastic << "," << w.substepped << ","
        << w.threads << "," << w.macro << "," << w.mech << "," << w.loop << "," << w.wall << ","
        << w.rate << "," << w.heat << "," << w.water << "," << w.mechanics << "," << w.geometry
        << "," << w.m_nbr << "," << w.m_grad << "," << w.m_const << "," << w.m_mom << "," << w.m_upd
        << "\n";
  return csv.str();
}

// The table of each run's rate and its time split (per cent of the loop).
void print_split(const std::vector<Rate>& rows) {
  std::printf("\n%8s %3s %6s %10s %6s %6s %6s %6s | %6s %6s %6s %6s %6s (%% of the loop)\n",
              "particles", "thr", "steps", "pst/s", "heat", "water", "mech", "geom", "nbr", "grad",
              "const", "mom", "upd");
  for (const Rate& w : rows) {
    auto pc = [&](double v) { return w.loop > 0 ? 100.0 * v / w.loop : 0.0; };
    std::printf("%8zu %3d %6ld %10.3g %6.1f %6.1f %6.1f %6.1f | %6.1f %6.1f %6.1f %6.1f %6.1f\n",
                w.particles, w.threads, w.macro, w.rate, pc(w.heat), pc(w.water), pc(w.mechanics),
                pc(w.geometry), pc(w.m_nbr), pc(w.m_grad), pc(w.m_const), pc(w.m_mom), pc(w.m_upd));
  }
}

int bench_thm(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "steps"}, {"quick"});
  const std::string out = a.option("out", "out/bench/thm");
  const bool quick = a.flag("quick");
  make_output_dir(out);
  // the 1e4 scene as a file, for `casmf sph --check` and for reading
  const BenchScene sc = load_bench_scene("thm_block");
  write_file_atomic((fs::path(out) / "bench_thm_100.json").string(),
                    thm_block(sc, 100, 0.01).dump(2) + "\n");
  Provenance prov("bench thm", argv_strings(argv));
  prov.add_input(sc.file);
  prov.add_input(data_dir() + "/params/table5_clay.json");
  const int max_threads = omp_get_max_threads();
  std::vector<int> sizes = {100};
  if (!quick) sizes.push_back(316);
  std::vector<Rate> rows;
  for (int n : sizes)
    for (int t : {1, 2}) {
      const long steps = a.integer("steps", n > 100 ? 30 : 200);
      rows.push_back(measure(sc, n, t, steps));
      const Rate& w = rows.back();
      std::printf(
          "thm: %6zu particles (%zu solid; at the end %zu thawed, %zu plastic, %zu sub-stepped), "
          "%d thread(s): %ld macro steps (%ld mechanical), %.2f s in the loop (%.2f s wall): "
          "%.3g particle-steps/s\n",
          w.particles, w.solid, w.thawed, w.plastic, w.substepped, t, w.macro, w.mech, w.loop,
          w.wall, w.rate);
      std::fflush(stdout);
    }
  omp_set_num_threads(max_threads);

  const std::string path = (fs::path(out) / "thm_rates.csv").string();
  write_file_atomic(path, thm_rates_csv(rows));
  json s;
  s["scene"] = thm_block(sc, 100, 0.0);
  s["rate"] = "macro steps x real particles / (heat + water + mechanics + geometry seconds)";
  s["provenance"] = prov.finish();
  write_file_atomic((fs::path(out) / "summary.json").string(), s.dump(2) + "\n");

  print_split(rows);
  std::printf("written %s\n", path.c_str());
  return 0;
}

const BenchRegistrar thm_bench({"thm", "bench thm [--out DIR] [--quick] [--steps N]",
                                "particle-steps per second of the coupled THM step with CASM-F",
                                bench_thm});

}  // namespace
}  // namespace casmf::cli
