// casmf calibrate CONFIG.json [--out DIR] [--no-plots] [--quiet]
// casmf calibrate CONFIG.json --make-synthetic [--noise REL] [--seed N] [--points N] [--out DIR]
// Fits CASM-F parameters to triaxial curves (calibration/, Ceres Solver), or writes synthetic
// measurements of the config's experiments from its material.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "casmf/calibration/calibrate.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

namespace fs = std::filesystem;
using calibration::Config;
using calibration::FitResult;
using calibration::Model;

int run(const std::vector<std::string>& argv) {
  const Args a =
      parse(argv, {"out", "noise", "seed", "points"}, {"no-plots", "quiet", "make-synthetic"});
  if (a.positional.size() != 1) throw UsageError("calibrate needs exactly one config file");
  const std::string file = a.positional[0];
  if (a.flag("make-synthetic")) {
    const Config c = calibration::load_config(file, false);
    const std::string out =
        a.option("out", fs::path(c.experiments.front().data_file).parent_path().string());
    const double noise = a.number("noise", 0.02);
    const auto seed = static_cast<unsigned long long>(a.integer("seed", 20160101));
    const int points = static_cast<int>(a.integer("points", 40));
    if (noise < 0 || points < 2) throw UsageError("--noise >= 0 and --points >= 2 expected");
    const Model m(c);
    for (const auto& f : calibration::make_synthetic(m, out, noise, seed, points))
      std::printf("casmf calibrate --make-synthetic: wrote %s\n", f.c_str());
    return kExitOk;
  }
  const std::string out = a.option("out", default_out("calibrate", file));
  const Config c = calibration::load_config(file);  // all validation before any output
  const Model m(c);
  const FitResult f = calibration::fit(m, a.flag("quiet"));
  const nlohmann::json s =
      calibration::write_outputs(m, f, out, argv_strings(argv), !a.flag("no-plots"));
  std::printf("casmf calibrate %s: cost %.6e, %d iterations, %ld evaluations, %.2f s -> %s\n",
              file.c_str(), f.cost, f.iterations, f.evaluations, f.seconds, out.c_str());
  for (std::size_t i = 0; i < c.parameters.size(); ++i)
    std::printf("  %-8s %.6g  (se %.3g)\n", c.parameters[i].name.c_str(), f.x[i], f.se[i]);
  if (!f.usable) {
    std::printf("  the solver returned no usable solution: %s\n", f.termination.c_str());
    return kExitNumerical;
  }
  return kExitOk;
}

const CommandRegistrar reg(
    {"calibrate",
     "calibrate CONFIG.json [--out DIR] [--no-plots] [--quiet] | CONFIG.json --make-synthetic "
     "[--noise REL] [--seed N] [--points N] [--out DIR]",
     "fit CASM-F parameters to triaxial tests: calibrated.json, fit.csv, report.md, figures", run});

// casmf reproduce: the synthetic Table 2 demonstration (section 3.4.2 with synthetic data).
std::vector<CaseRow> reproduce_calibration(const std::string& out_dir, bool quick) {
  std::vector<CaseRow> rows;
  for (const char* name : {"table2_synthetic", "table2_synthetic_nosub", "table2_synthetic_m1_m5",
                           "table2_synthetic_all4"}) {
    const std::string file = data_dir() + "/calibration/" + name + ".json";
    nlohmann::json j = read_json_file(file);
    if (quick) {
      j["solver"]["increments"] = 150;
      j["solver"]["max_iterations"] = 15;
    }
    const Config c = calibration::config_from_json(j, file);
    const Model m(c);
    const FitResult f = calibration::fit(m, true);
    const nlohmann::json s =
        calibration::write_outputs(m, f, out_dir + "/" + name, {"reproduce", file}, !quick);
    CaseRow r;
    r.name = std::string("calibrate ") + name + ": fitted / Table 2 - 1, max over parameters";
    double worst = 0.0;
    std::string which;
    for (const auto& p : s["parameters"]) {
      const double e =
          std::abs(p["fitted"].get<double>() / p["material_file_value"].get<double>() - 1.0);
      if (e > worst) {
        worst = e;
        which = p["name"].get<std::string>();
      }
    }
    r.error = worst;
    // Only the fit of all four temperatures must recover Table 2 (2 % noise: within 3 %); the
    // others are informative: the -1 degC test alone does not identify every parameter.
    const bool all4 = std::string(name) == "table2_synthetic_all4";
    r.tolerance = all4 ? 0.03 : 0.0;
    r.seconds = f.seconds;
    r.pass = f.usable && (!all4 || worst < r.tolerance);
    r.note = "largest for " + which + "; " + std::to_string(f.evaluations) + " evaluations";
    rows.push_back(r);
    for (const auto& e : s["experiments"]) {
      CaseRow p;
      p.name = std::string("calibrate ") + name + ": " + e["name"].get<std::string>() + " (" +
               e["role"].get<std::string>() + ") RMSE q / max q";
      const bool ok = e["model_ok"].get<bool>();
      p.error = ok ? e["rmse_q_rel"].get<double>() : std::nan("");
      // a predicted test the model cannot run is a finding of the study, not a failure of it
      p.pass = ok || e["role"] == "predict";
      p.note = ok ? "RMSE ev / max ev " + std::to_string(e["rmse_ev_rel"].get<double>())
                  : "model failed: " + e["message"].get<std::string>().substr(0, 60);
      rows.push_back(p);
    }
  }
  return rows;
}

const ReproduceRegistrar rep({"calibration", 40, reproduce_calibration});

}  // namespace
}  // namespace casmf::cli
