// Calibration outputs (calibrated material, ready-to-run path, fit table, report, summary,
// figures) and the synthetic-measurement generator.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>

#include "casmf/calibration/calibrate.hpp"
#include "casmf/io/input_error.hpp"
#include "casmf/io/material.hpp"
#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"

namespace casmf::calibration {

namespace fs = std::filesystem;

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// The value a free parameter has in the material file (the truth of a synthetic study).
double material_file_value(const Config& c, const FreeParameter& p) {
  if (p.initial_state) {
    const auto& m = c.material;
    if (m.contains("initial_state") && m["initial_state"].contains(p.name) &&
        m["initial_state"][p.name].is_number())
      return m["initial_state"][p.name].get<double>();
    return std::nan("");
  }
  return material_value(c.material, p.name, c.file);
}

bool run_python(const std::string& script, const std::vector<std::string>& args) {
  return run_plot(std::string(CASMF_CALIBRATION_SCRIPTS_DIR) + "/" + script, args);
}

}  // namespace

std::vector<std::string> make_synthetic(const Model& m, const std::string& dir, double noise,
                                        unsigned long long seed, int points) {
  Config c = m.config();
  std::vector<double> truth;
  for (const auto& p : c.parameters) {
    const double v = material_file_value(c, p);
    if (!std::isfinite(v))
      throw InputError(c.file, "parameters." + p.name,
                       "synthetic data need the material's own value of " + p.name);
    truth.push_back(v);
  }
  for (auto& e : c.experiments) {
    const auto& st = e.stages[static_cast<std::size_t>(e.shearing_stage)];
    if (!st.contains("axial_strain") || !st["axial_strain"].is_number())
      throw InputError(c.file, "experiments." + e.name + ".stages",
                       "synthetic data need an axial_strain in the shearing stage");
    const double emax = st["axial_strain"].get<double>();
    e.m_ea.clear();
    for (int i = 1; i <= points; ++i) e.m_ea.push_back(emax * i / points);
    e.m_q.assign(e.m_ea.size(), 1.0);
    e.m_ev.assign(e.m_ea.size(), 1.0);
  }
  const Model gen(c);
  // Box-Muller on mt19937_64 (both fully specified, so the files regenerate bit for bit)
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  auto gauss = [&] {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  };
  make_output_dir(dir);
  std::vector<std::string> written;
  for (std::size_t k = 0; k < c.experiments.size(); ++k) {
    const Experiment& e = c.experiments[k];
    const Simulation s = gen.simulate(truth, static_cast<int>(k));
    if (!s.ok)
      throw std::runtime_error("synthetic experiment '" + e.name + "' failed: " + s.message);
    std::ostringstream csv;
    csv << "# SYNTHETIC data (not measurements): casmf model of " << c.material_file
        << ", experiment '" << e.name << "', relative noise " << noise << ", seed " << seed << "\n";
    csv << e.ea.header << "," << e.q.header;
    if (e.ev.present) csv << "," << e.ev.header;
    csv << "\n";
    for (std::size_t i = 0; i < e.m_ea.size(); ++i) {
      const double zq = gauss(), zv = gauss();
      const double q = s.q_at[i] * (1.0 + noise * zq);
      const double ev = s.ev_at[i] * (1.0 + noise * zv);
      csv << fmt("%.9g", e.m_ea[i] / e.ea.to_si * (e.ea.compression_positive ? 1 : -1)) << ","
          << fmt("%.9g", q / e.q.to_si * (e.q.compression_positive ? 1 : -1));
      if (e.ev.present)
        csv << "," << fmt("%.9g", ev / e.ev.to_si * (e.ev.compression_positive ? 1 : -1));
      csv << "\n";
    }
    const std::string path = (fs::path(dir) / fs::path(e.data_file).filename()).string();
    write_file_atomic(path, csv.str());
    written.push_back(path);
  }
  return written;
}

namespace {

// calibrated.json (the material at the optimum) and calibrated_path.json (the first fitted
// experiment with it, at the fit's integration settings).
void write_calibrated(const Model& m, const FitResult& f, const std::string& dir) {
  const Config& c = m.config();
  Material mat = material_from_json(m.material_json(f.x), c.file + " (calibrated)");
  nlohmann::json mj = material_to_json(mat);
  mj["name"] = "calibrated by casmf calibrate from " + c.file;
  mj["notes"] = "fitted: " + [&] {
    std::string s;
    for (const auto& p : c.parameters) s += (s.empty() ? "" : ", ") + p.name;
    return s;
  }();
  write_file_atomic((fs::path(dir) / "calibrated.json").string(), mj.dump(2) + "\n");
  int first_fit = 0;
  for (std::size_t k = 0; k < c.experiments.size(); ++k)
    if (c.experiments[k].fit) {
      first_fit = static_cast<int>(k);
      break;
    }
  {
    const Experiment& e = c.experiments[first_fit];
    nlohmann::json p = {{"name", "calibrated: " + e.name},
                        {"description", "the first fitted experiment of " + c.file +
                                            " with the calibrated material"},
                        {"material", "calibrated.json"},
                        {"initial", e.initial},
                        {"stages", e.stages},
                        // the integration the fit used, so the path reproduces its curves
                        {"substep_tolerance", c.solver.substep_tolerance}};
    write_file_atomic((fs::path(dir) / "calibrated_path.json").string(), p.dump(2) + "\n");
  }
}

// The model at the optimum for every experiment: fit.csv and model_curves.csv; the report's
// table of errors (markdown) and the summary's experiments.
struct ExperimentErrors {
  std::string table;
  nlohmann::json json = nlohmann::json::array();
};
ExperimentErrors write_experiment_tables(const Model& m, const FitResult& f,
                                         const std::string& dir) {
  const Config& c = m.config();
  ExperimentErrors out;
  std::vector<Simulation> sims(c.experiments.size());
  parallel_for(static_cast<int>(sims.size()), m.threads(),
               [&](int k) { sims[k] = m.simulate(f.x, k); });
  std::ostringstream fitcsv, curves;
  fitcsv << "experiment,role,point,ea,q_measured,q_model,q_residual,ev_measured,ev_model,"
            "ev_residual\n";
  curves << "experiment,role,ea,q,ev\n";
  std::ostringstream rm;
  rm << "| experiment | role | points | RMSE q (kPa) | RMSE q / max q | RMSE ev (%) | RMSE ev / "
        "max ev | model |\n|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < c.experiments.size(); ++k) {
    const Experiment& e = c.experiments[k];
    const Simulation& s = sims[k];
    const char* role = e.fit ? "fit" : "predict";
    for (std::size_t i = 0; i < e.m_ea.size(); ++i)
      fitcsv << e.name << "," << role << "," << i << "," << fmt("%.9g", e.m_ea[i]) << ","
             << fmt("%.9g", e.m_q[i]) << "," << fmt("%.9g", s.q_at[i]) << ","
             << fmt("%.6g", e.m_q[i] - s.q_at[i]) << ","
             << (e.ev.present ? fmt("%.9g", e.m_ev[i]) : "") << ","
             << (e.ev.present ? fmt("%.9g", s.ev_at[i]) : "") << ","
             << (e.ev.present ? fmt("%.6g", e.m_ev[i] - s.ev_at[i]) : "") << "\n";
    for (std::size_t i = 0; i < s.ea.size(); ++i)
      curves << e.name << "," << role << "," << fmt("%.9g", s.ea[i]) << "," << fmt("%.9g", s.q[i])
             << "," << fmt("%.9g", s.ev[i]) << "\n";
    const Rmse r = rmse(m, s, static_cast<int>(k));
    rm << "| " << e.name << " | " << role << " | " << e.m_ea.size() << " | "
       << fmt("%.4g", r.q / 1e3) << " | " << fmt("%.4f", r.q_rel) << " | "
       << (e.ev.present ? fmt("%.4g", r.ev * 100) : "-") << " | "
       << (e.ev.present ? fmt("%.4f", r.ev_rel) : "-") << " | "
       << (s.ok ? "ok" : "failed: " + s.message) << " |\n";
    out.json.push_back({{"name", e.name},
                        {"role", role},
                        {"points", e.m_ea.size()},
                        {"data", e.data_file},
                        {"model_ok", s.ok},
                        {"message", s.message},
                        {"rmse_q_Pa", r.q},
                        {"rmse_q_rel", r.q_rel},
                        {"rmse_ev", r.ev},
                        {"rmse_ev_rel", r.ev_rel}});
  }
  write_file_atomic((fs::path(dir) / "fit.csv").string(), fitcsv.str());
  write_file_atomic((fs::path(dir) / "model_curves.csv").string(), curves.str());

  out.table = rm.str();
  return out;
}

// The report's table of parameters (start, fitted, standard error, file value); the summary's.
nlohmann::json report_parameters(const Config& c, const FitResult& f, int n, std::ostream& md) {
  nlohmann::json pars = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    const FreeParameter& p = c.parameters[i];
    const double truth = material_file_value(c, p);
    const double rel = f.x[i] != 0 ? f.se[i] / std::abs(f.x[i]) : INFINITY;
    md << "| " << p.name << " | " << (p.log_scale ? "log" : "linear") << " | "
       << fmt("%.6g", p.lower) << " | " << fmt("%.6g", p.upper) << " | "
       << fmt("%.6g", f.x_start[i]) << " | " << fmt("%.6g", f.x[i]) << " | " << fmt("%.3g", f.se[i])
       << " | " << fmt("%.3g", rel) << " | " << fmt("%.6g", truth) << " | "
       << fmt("%+.3e", f.x[i] / truth - 1.0) << " |\n";
    pars.push_back({{"name", p.name},
                    {"lower", p.lower},
                    {"upper", p.upper},
                    {"log_scale", p.log_scale},
                    {"start", f.x_start[i]},
                    {"config_start", p.start},
                    {"fitted", f.x[i]},
                    {"standard_error", f.se[i]},
                    {"relative_standard_error", rel},
                    {"material_file_value", truth}});
  }
  return pars;
}

// The report's standard errors note and correlation matrix; the summary's matrix.
nlohmann::json report_correlation(const Config& c, const FitResult& f, int n, std::ostream& md) {
  md << "\nStandard errors: sqrt of the diagonal of s^2 (J^T J)^-1 at the optimum, J the "
        "finite-difference Jacobian of the normalised residuals, s^2 = sum r^2 / (m - n) = "
     << fmt("%.4g", f.sigma2)
     << "; condition number of the unit-diagonal J^T J: " << fmt("%.4g", f.condition)
     << ".\n\n## Correlation matrix\n\n|   |";
  for (int i = 0; i < n; ++i) md << " " << c.parameters[i].name << " |";
  md << "\n|---|";
  for (int i = 0; i < n; ++i) md << "---|";
  md << "\n";
  nlohmann::json corr = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    md << "| " << c.parameters[i].name << " |";
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < n; ++j) {
      md << " " << fmt("%+.3f", f.correlation(i, j)) << " |";
      row.push_back(f.correlation(i, j));
    }
    corr.push_back(row);
    md << "\n";
  }
  return corr;
}

// The report's errors table and solver paragraph.
void report_solver(const Model& m, const FitResult& f, const std::string& errors,
                   std::ostream& md) {
  const Config& c = m.config();
  md << "\n## Fit and prediction errors\n\n" << errors;
  md << "\n## Solver\n\nCeres Solver (Levenberg-Marquardt, bounds, loss `" << c.solver.loss
     << "`), " << f.starts << " start(s) (best: " << f.best_start + 1 << "), " << f.iterations
     << " iterations, " << f.evaluations << " residual evaluations, " << f.simulations
     << " driver runs, " << fmt("%.2f", f.seconds) << " s wall time on " << m.threads()
     << " thread(s); final cost " << fmt("%.6e", f.cost) << "; " << f.termination << ".\n";
  if (f.starts > 1) {
    md << "\nFinal cost per start:";
    for (double v : f.start_costs) md << " " << fmt("%.4e", v);
    md << "\n";
  }
  md << "\nFigures: `fit_q_ea.png`, `fit_ev_ea.png` (markers: measured; lines: model; filled: "
        "fitted, open: predicted).\n";
}

}  // namespace

nlohmann::json write_outputs(const Model& m, const FitResult& f, const std::string& dir,
                             const std::vector<std::string>& argv, bool plots) {
  const Config& c = m.config();
  make_output_dir(dir);
  Provenance prov("calibrate", argv);
  for (const auto& in : c.inputs) prov.add_input(in, dir);
  prov.set_seed("multistart", c.solver.seed);
  prov.set_threads(m.threads());
  const int n = m.size();
  write_calibrated(m, f, dir);
  const ExperimentErrors errs = write_experiment_tables(m, f, dir);
  const nlohmann::json& exps = errs.json;
  std::ostringstream md;
  md << "# Calibration: " << c.name << "\n\n";
  md << "Config `" << c.file << "`, starting material `"
     << (c.material_file.empty() ? "(inline)" : c.material_file) << "`. Residuals: measured "
     << "minus model at the measured axial strains of the shearing stage, divided by the "
        "largest measured |q| (|ev|) of the experiment and by sqrt(points).\n\n";
  md << "## Parameters\n\n| parameter | scale | lower | upper | start | fitted | standard error | "
        "SE / value | material file value | fitted / file - 1 |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  const nlohmann::json pars = report_parameters(c, f, n, md);
  const nlohmann::json corr = report_correlation(c, f, n, md);
  report_solver(m, f, errs.table, md);
  write_file_atomic((fs::path(dir) / "report.md").string(), md.str());

  nlohmann::json sum = {{"command", "calibrate"},
                        {"config", c.file},
                        {"name", c.name},
                        {"parameters", pars},
                        {"correlation", corr},
                        {"experiments", exps},
                        {"cost", f.cost},
                        {"sigma2", f.sigma2},
                        {"condition", std::isfinite(f.condition) ? f.condition : -1.0},
                        {"iterations", f.iterations},
                        {"starts", f.starts},
                        {"best_start", f.best_start},
                        {"evaluations", f.evaluations},
                        {"simulations", f.simulations},
                        {"seconds", f.seconds},
                        {"termination", f.termination},
                        {"usable", f.usable}};
  if (plots) sum["figures"] = run_python("plot_calibration.py", {dir});
  sum["provenance"] = prov.finish();
  write_file_atomic((fs::path(dir) / "summary.json").string(), sum.dump(2) + "\n");
  return sum;
}

}  // namespace casmf::calibration
