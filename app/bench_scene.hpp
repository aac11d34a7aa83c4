// The scenes of the SPH benches (data/bench/NAME.json), found like every data file of the app
// through data_dir() (CASMF_DATA or the source tree's data/). A bench loads its scene and sets
// the sizes it varies on the loaded JSON.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

namespace casmf::cli {

struct BenchScene {
  std::string file;  // data_dir()/bench/NAME.json, for messages and relative paths
  nlohmann::json j;  // its material "file" entries made absolute, so that a copy runs anywhere
};
BenchScene load_bench_scene(const std::string& name);

// Sets bodies[0].rectangle_m to the square [0, 0, L, L] of n x n particles, L = n dx_m; returns L.
double set_square(nlohmann::json& scene, int n);

}  // namespace casmf::cli
