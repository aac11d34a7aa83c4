// The figures of an SPH run, drawn after it by the scripts beside the SPH code (the solver
// itself never starts python): profiles.png for scenes with profiles, consolidation.png when
// the run compared a column with its closed form, field snapshots and monitoring series for
// coupled runs.
#pragma once
#include <filesystem>
#include <string>

#include "casmf/io/plot.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::cli {

inline void sph_figures(const sph::Model& m, const std::string& dir) {
  const std::string scripts = CASMF_SPH_SCRIPTS_DIR;
  if (!m.scene.profiles.empty()) run_plot(scripts + "/plot_profiles.py", {dir});
  if (std::filesystem::exists(std::filesystem::path(dir) / "consolidation_reference.csv"))
    run_plot(scripts + "/plot_consolidation.py", {dir});
  if (!m.mech) return;
  run_plot(scripts + "/plot_fields.py", {dir});
  run_plot(scripts + "/plot_probes.py", {dir});
}

}  // namespace casmf::cli
