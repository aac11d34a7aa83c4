#include "casmf/driver/output.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "casmf/io/output.hpp"

namespace casmf::driver {

namespace {
std::string quote(const std::string& s) {
  std::string o;
  o.reserve(s.size() + 8);
  o.push_back('\'');
  for (char c : s) {
    if (c == '\'') {
      o.append("'\\''");
    } else {
      o.push_back(c);
    }
  }
  o.push_back('\'');
  return o;
}
}  // namespace

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  static int available = -1;
  const char* py = "/usr/bin/python3";
  if (available < 0) {
    const std::string probe = std::string(py) + " -c 'import matplotlib' >/dev/null 2>&1";
    available = std::filesystem::exists(py) && std::system(probe.c_str()) == 0;
    if (!available)
      std::fprintf(stderr, "casmf: matplotlib (for %s) is not available: no figures\n", py);
  }
  if (!available) return false;
  std::string cmd = py;
  cmd += ' ';
  cmd += quote(std::string(CASMF_DRIVER_SCRIPTS_DIR) + "/" + script);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += quote(a);
  }
  cmd += " >/dev/null";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) std::fprintf(stderr, "casmf: %s exited with %d\n", script.c_str(), rc);
  return rc == 0;
}

nlohmann::json write_path_outputs(const PathSpec& spec, const PathResult& r, const std::string& dir,
                                  const std::string& command, const std::vector<std::string>& argv,
                                  bool plots) {
  namespace fs = std::filesystem;
  make_output_dir(dir);
  Provenance prov(command, argv);
  for (const auto& f : spec.inputs) prov.add_input(f, dir);
  write_file_atomic((fs::path(dir) / "path.csv").string(), rows_csv(r.rows));
  nlohmann::json s = summary_json(spec, r);
  // surfaces at the start and end of each stage, for the p*-q figure
  const CasmfParams& P = spec.material.params;
  nlohmann::json surf = nlohmann::json::array();
  for (const StageOutcome& so : r.stages) {
    if (so.end == "not_run") continue;
    for (long step : {so.first_step - 1, so.last_step}) {
      for (const Row& w : r.rows)
        if (w.step == step) {
          surf.push_back({{"stage", so.index},
                          {"step", step},
                          {"pc", w.pc},
                          {"ps", P.kt * w.si},
                          {"R", w.state.R}});
          break;
        }
    }
  }
  s["surfaces"] = surf;
  s["model"] = {{"M", P.M}, {"rc", P.rc}, {"nc", P.nc}, {"kt", P.kt}};
  bool figs = false;
  if (plots) {
    write_file_atomic((fs::path(dir) / "summary.json").string(), s.dump(2) + "\n");
    figs = run_plot_script("plot_path.py", {dir});
  }
  s["figures"] = figs;
  s["provenance"] = prov.finish();
  write_file_atomic((fs::path(dir) / "summary.json").string(), s.dump(2) + "\n");
  return s;
}

}  // namespace casmf::driver
