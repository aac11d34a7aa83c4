#include "casmf/driver/output.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "casmf/io/output.hpp"
#include "casmf/io/plot.hpp"

namespace casmf::driver {

bool run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  return run_plot(std::string(CASMF_DRIVER_SCRIPTS_DIR) + "/" + script, args);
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
