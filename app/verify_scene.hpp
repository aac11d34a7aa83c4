// One run of a shipped scene for a `casmf verify` case (the thaw columns, the infinite-slope
// strips): data/scenes/NAME.json into OUT/NAME, without a progress line. A run that stops fails
// its own scene, not the case's other scenes.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "casmf/sph/simulation.hpp"
#include "cli.hpp"

namespace casmf::cli {

struct VerifySceneRun {
  std::unique_ptr<sph::Model> model;
  sph::RunResult result;
  std::string out_dir;  // OUT/NAME, where the run wrote its outputs
};

// Runs the scene; if the run stops, adds a failing "sph: NAME the run stopped" row (the reason
// in its note) to rows and returns false.
bool run_verify_scene(const std::string& name, const std::string& out_dir,
                      std::vector<CaseRow>& rows, VerifySceneRun& run);

}  // namespace casmf::cli
