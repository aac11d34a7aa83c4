// `casmf bench coupling-study SCENE.json`: how the failure time, the arrest time and the
// displacement history of a coupled scene change with the double-scale controls (issue: pick
// dt_h_max and N_m by accuracy). Runs the scene at its own settings, at dt_h_max / 2 and / 4
// (N_m kept) and at 2 N_m and 4 N_m (dt_h_max kept); study.csv, study.png and each run's folder.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "casmf/io/json_reader.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"
#include "casmf/sph/coupling.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

using json = nlohmann::json;

int bench_coupling_study(const std::vector<std::string>& argv) {
  const Args a = parse(argv, {"out", "end"}, {"quick"});
  if (a.positional.size() != 1)
    throw UsageError("usage: casmf bench coupling-study SCENE.json [--out DIR] [--end S]");
  const std::string file = a.positional[0];
  const std::string out = a.option("out", default_out("bench", file) + "_coupling_study");
  const json base = read_json_file(file);
  const sph::Scene s0 = sph::scene_from_json(base, file, {});
  if (!s0.coupling)
    throw InputError(file, "physics", "a coupled scene (mechanical with thermal/hydraulic)");
  const sph::CouplingSpec& c0 = *s0.coupling;
  if (!std::isfinite(c0.dt_h_max))
    throw InputError(file, "coupling.dt_h_max_s", "a finite macro-step cap (s) to refine");
  struct Variant {
    std::string label;
    double dt_h_max;
    int n_m;
  };
  std::vector<Variant> vs = {{"base", c0.dt_h_max, c0.mech_steps},
                             {"dt_h/2", 0.5 * c0.dt_h_max, c0.mech_steps},
                             {"dt_h/4", 0.25 * c0.dt_h_max, c0.mech_steps},
                             {"2 N_m", c0.dt_h_max, 2 * c0.mech_steps},
                             {"4 N_m", c0.dt_h_max, 4 * c0.mech_steps}};
  if (a.flag("quick")) vs.resize(3);
  make_output_dir(out);
  std::ostringstream csv;
  csv.precision(10);
  csv << "variant,dt_h_max_s,mechanical_steps,macro_steps,mech_steps,wall_s,failure_time_s,"
         "arrest_time_s,max_rate_m_s,dir\n";
  for (std::size_t k = 0; k < vs.size(); ++k) {
    json j = base;
    j["coupling"]["dt_h_max_s"] = vs[k].dt_h_max;
    j["coupling"]["mechanical_steps"] = vs[k].n_m;
    sph::SceneOverrides o;
    if (a.options.count("end")) o.end_s = a.number("end", 0.0);
    auto m = sph::build_model(sph::scene_from_json(j, file, o));
    sph::RunOptions ro;
    ro.progress = true;
    ro.out_dir = (std::filesystem::path(out) / ("run" + std::to_string(k))).string();
    ro.argv = argv_strings(argv);
    std::fprintf(stderr, "coupling-study %zu/%zu: %s (dt_h_max %g s, N_m %d)\n", k + 1, vs.size(),
                 vs[k].label.c_str(), vs[k].dt_h_max, vs[k].n_m);
    const sph::RunResult r = sph::run(*m, ro);
    const json summary = json::parse(r.summary);
    const json& cp = summary.at("coupled");
    auto num = [](const json& x) { return x.is_null() ? std::string("nan") : x.dump(); };
    const json fail = cp.contains("failure") ? cp.at("failure") : json::object();
    csv << vs[k].label << "," << vs[k].dt_h_max << "," << vs[k].n_m << "," << cp.at("macro_steps")
        << "," << cp.at("mechanical_steps") << "," << r.wall_s << ","
        << (fail.empty() ? "nan" : num(fail.at("failure_time_s"))) << ","
        << (fail.empty() ? "nan" : num(fail.at("arrest_time_s"))) << ","
        << (fail.empty() ? "nan" : num(fail.at("max_rate_m_s"))) << ",run" << k << "\n";
    write_file_atomic((std::filesystem::path(out) / "study.csv").string(), csv.str());
  }
  run_plot(std::string(CASMF_SPH_SCRIPTS_DIR) + "/plot_coupling_study.py", {out});
  std::printf("%s", csv.str().c_str());
  std::printf("written %s\n", out.c_str());
  return 0;
}

const BenchRegistrar study_bench(
    {"coupling-study", "bench coupling-study SCENE.json [--out DIR] [--end S] [--quick]",
     "failure time and displacements against the double-scale controls (dt_h_max, N_m)",
     bench_coupling_study});

}  // namespace
}  // namespace casmf::cli
