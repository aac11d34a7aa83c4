// casmf bench consolidation [--out DIR] [--quick]: work-precision of the coupled consolidation
// scenes (data/scenes/terzaghi_explicit.json, terzaghi.json, thermoelastic_consolidation.json)
// against their closed forms, for dx 0.2, 0.1 and 0.05 m (--quick: 0.2 and 0.1) and seven
// variants: Terzaghi with explicit pore pressure, Terzaghi TPI with one and with four sweeps,
// Terzaghi TPI four sweeps with quasi-static time scaling 4, thermo-elastic TPI four sweeps in
// real time and with time scaling 4, and thermo-elastic with implicit water (Kl = n M, the
// undrained split) at ten mechanical steps per macro step and time scaling 4. Every run ends at Tv
// = 1 with outputs at Tv = 0.1, 0.5, 1. Writes work_precision.csv, summary.json and
// work_precision.png (sph/scripts/ plot_consolidation_bench.py) into DIR.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "casmf/io/json_reader.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/consolidation_reference.hpp"
#include "casmf/sph/verification/profile_reference.hpp"
#include "cli.hpp"
#include "coupled_split.hpp"

namespace casmf::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Constrained modulus of the columns (E = 6 MPa, nu = 0.4) and c_v = k M / gamma_w with
// incompressible water; terzaghi_explicit's storage n/Kl = 1/M halves it.
const double kM = 6e6 * 0.6 / (1.4 * 0.2);
const double kCv = 4e-3 * kM / 9810.0;

struct Variant {
  std::string name, scene;
  int sweeps = 0;        // 0: the scene's own (explicit water)
  double scaling = 1.0;  // time_scaling_max
  double cv = kCv;
  int n_m = 1;  // mechanical steps per macro step
};

std::vector<Variant> variants() {
  return {
      {"terzaghi_explicit", "terzaghi_explicit", 0, 1.0, 0.5 * kCv},
      {"terzaghi_tpi_s1", "terzaghi", 1, 1.0, kCv},
      {"terzaghi_tpi_s4", "terzaghi", 4, 1.0, kCv},
      {"terzaghi_tpi_s4_S4", "terzaghi", 4, 4.0, kCv},
      {"thermo_tpi_s4", "thermoelastic_consolidation", 4, 1.0, kCv},
      {"thermo_tpi_s4_S4", "thermoelastic_consolidation", 4, 4.0, kCv},
      {"thermo_implicit_N10_S4", "thermoelastic_consolidation_implicit", 0, 4.0, 0.5 * kCv, 10}};
}

struct Row : CoupledSplit {
  std::string variant;
  double dx = 0.0;
  std::size_t particles = 0;
  long macro = 0, mech = 0;
  double S_max = 0.0, wall = 0.0;
  double e_pl = 0.0, e_uy = 0.0, e_T = NAN;
  std::vector<double> pl_at, uy_at;  // per output time (Tv 0.1, 0.5, 1)
};

Row run_one(const Variant& v, double dx) {
  const std::string file = data_dir() + "/scenes/" + v.scene + ".json";
  json j = sph::consolidation_column(read_json_file(file), dx, {0.1, 0.5, 1.0}, v.cv);
  if (v.sweeps > 0) j["hydraulic"]["sweeps"] = v.sweeps;
  j["coupling"]["time_scaling_max"] = v.scaling;
  j["coupling"]["mechanical_steps"] = v.n_m;
  sph::SceneOverrides o;
  o.vtu = false;
  auto m = sph::build_model(sph::scene_from_json(j, file, o));
  sph::RunOptions ro;
  ro.progress = false;
  const sph::RunResult r = sph::run_with_references(*m, ro);
  const json summary = json::parse(r.summary);
  const json& c = summary.at("coupled");
  const json& e = summary.at("consolidation_reference");
  Row w;
  w.variant = v.name;
  w.dx = dx;
  w.particles = m->P().n_real;
  w.macro = c.at("macro_steps").get<long>();
  w.mech = c.at("mechanical_steps").get<long>();
  w.S_max = c.at("time_scaling").at("max").get<double>();
  w.wall = r.wall_s;
  w.e_pl = e.at("max_e_pl").get<double>();
  w.e_uy = e.at("max_e_uy").get<double>();
  if (e.contains("max_e_T")) w.e_T = e.at("max_e_T").get<double>();
  for (const json& x : e.at("errors")) {
    w.pl_at.push_back(x.at("e_pl").get<double>());
    w.uy_at.push_back(x.at("e_uy").get<double>());
  }
  w.read(c);
  return w;
}

std::string csv_of(const std::vector<Row>& rows) {
  std::ostringstream o;
  o.precision(8);
  o << "variant,dx_m,particles,macro_steps,mechanical_steps,time_scaling_max,wall_s,max_e_pl,"
       "max_e_uy,max_e_T,heat_s,water_s,mechanics_s,geometry_s,mech_neighbours_s,"
       "mech_velocity_gradient_s,mech_constitutive_s,mech_momentum_s,mech_update_s,"
       "e_pl_Tv0.1,e_pl_Tv0.5,e_pl_Tv1,e_uy_Tv0.1,e_uy_Tv0.5,e_uy_Tv1\n";
  for (const Row& w : rows) {
    o << w.variant << "," << w.dx << "," << w.particles << "," << w.macro << "," << w.mech << ","
      << w.S_max << "," << w.wall << "," << w.e_pl << "," << w.e_uy << ",";
    if (std::isfinite(w.e_T)) o << w.e_T;
    o << "," << w.heat << "," << w.water << "," << w.mechanics << "," << w.geometry << ","
      << w.m_nbr << "," << w.m_grad << "," << w.m_const << "," << w.m_mom << "," << w.m_upd;
    for (const auto* f : {&w.pl_at, &w.uy_at})
      for (std::size_t k = 0; k < 3; ++k) {
        o << ",";
        if (k < f->size()) o << (*f)[k];
      }
    o << "\n";
  }
  return o.str();
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.3e", v);
  return b;
}

void print_row(const Row& w) {
  std::printf("%-20s %5.3g %6zu %8ld %8ld %4.2g %9.2f %9.3e %9.3e %9s %7.1f %7.1f %7.1f %7.1f\n",
              w.variant.c_str(), w.dx, w.particles, w.macro, w.mech, w.S_max, w.wall, w.e_pl,
              w.e_uy, sci(w.e_T).c_str(), w.wall > 0 ? 100.0 * w.heat / w.wall : 0.0,
              w.wall > 0 ? 100.0 * w.water / w.wall : 0.0,
              w.wall > 0 ? 100.0 * w.mechanics / w.wall : 0.0,
              w.wall > 0 ? 100.0 * w.geometry / w.wall : 0.0);
}

int bench_consolidation(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out"}, {"quick"});
  const std::string out = a.option("out", "out/bench/consolidation");
  const bool quick = a.flag("quick");
  make_output_dir(out);
  Provenance prov("bench consolidation", argv_strings(argv));
  for (const char* s : {"terzaghi_explicit", "terzaghi", "thermoelastic_consolidation"})
    prov.add_input(data_dir() + "/scenes/" + s + ".json");
  const std::vector<double> dxs =
      quick ? std::vector<double>{0.2, 0.1} : std::vector<double>{0.2, 0.1, 0.05};
  const std::string csv_path = (fs::path(out) / "work_precision.csv").string();
  std::vector<Row> rows;
  const auto t_all = std::chrono::steady_clock::now();
  for (double dx : dxs)
    for (const Variant& v : variants()) {
      rows.push_back(run_one(v, dx));
      const Row& w = rows.back();
      std::printf(
          "[%2zu/%2zu] %-20s dx %-5g %6zu particles %8ld macro %8ld mech steps, %8.2f s wall, "
          "e_pl %.3e e_uy %.3e%s\n",
          rows.size(), dxs.size() * variants().size(), w.variant.c_str(), dx, w.particles, w.macro,
          w.mech, w.wall, w.e_pl, w.e_uy,
          std::isfinite(w.e_T) ? (" e_T " + sci(w.e_T)).c_str() : "");
      std::fflush(stdout);
      write_file_atomic(csv_path, csv_of(rows));  // partial results survive an interruption
    }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
  json s;
  s["c_v_m2_s"] = {{"incompressible", kCv}, {"terzaghi_explicit", 0.5 * kCv}};
  s["output_Tv"] = {0.1, 0.5, 1.0};
  s["dx_m"] = dxs;
  s["wall_time_s"] = total;
  s["errors"] =
      "max over the output times and profile points of |f - f_ref| / scale (scales: "
      "q, the final top settlement, the temperature step)";
  s["provenance"] = prov.finish();
  write_file_atomic((fs::path(out) / "summary.json").string(), s.dump(2) + "\n");

  std::printf("\n%-20s %5s %6s %8s %8s %4s %9s %9s %9s %9s %7s %7s %7s %7s\n", "variant", "dx",
              "parts", "macro", "mech", "S", "wall_s", "max_e_pl", "max_e_uy", "max_e_T", "heat%",
              "water%", "mech%", "geom%");
  for (const Row& w : rows) print_row(w);
  std::printf("written %s (%.0f s in all)\n", csv_path.c_str(), total);

  const std::string png = (fs::path(out) / "work_precision.png").string();
  if (run_plot(std::string(CASMF_SPH_SCRIPTS_DIR) + "/plot_consolidation_bench.py",
               {csv_path, png}))
    std::printf("written %s\n", png.c_str());
  return 0;
}

const BenchRegistrar consolidation_bench(
    {"consolidation", "bench consolidation [--out DIR] [--quick]",
     "work-precision of the coupled consolidation scenes (explicit, TPI, time scaling)",
     bench_consolidation});

}  // namespace
}  // namespace casmf::cli
