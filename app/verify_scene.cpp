#include "verify_scene.hpp"

#include <cmath>
#include <exception>
#include <filesystem>

namespace casmf::cli {

bool run_verify_scene(const std::string& name, const std::string& out_dir,
                      std::vector<CaseRow>& rows, VerifySceneRun& run) {
  run.model = sph::build_model(sph::load_scene(data_dir() + "/scenes/" + name + ".json"));
  sph::RunOptions ro;
  ro.progress = false;
  ro.out_dir = run.out_dir = (std::filesystem::path(out_dir) / name).string();
  try {
    run.result = sph::run(*run.model, ro);
  } catch (const std::exception& e) {
    rows.push_back(check_row("sph: " + name + " the run stopped", NAN, NAN, 0.0, false, e.what()));
    return false;
  }
  return true;
}

}  // namespace casmf::cli
