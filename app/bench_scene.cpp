#include "bench_scene.hpp"

#include <filesystem>

#include "casmf/io/json_reader.hpp"
#include "cli.hpp"

namespace casmf::cli {
namespace {

void absolute_files(nlohmann::json& j, const std::filesystem::path& dir) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (it.key() == "file" && it->is_string()) {
        const std::filesystem::path p = it->get<std::string>();
        if (p.is_relative()) *it = (dir / p).lexically_normal().string();
      } else {
        absolute_files(*it, dir);
      }
    }
  } else if (j.is_array()) {
    for (auto& x : j) absolute_files(x, dir);
  }
}

}  // namespace

BenchScene load_bench_scene(const std::string& name) {
  BenchScene s;
  s.file = data_dir() + "/bench/" + name + ".json";
  s.j = read_json_file(s.file);
  absolute_files(s.j, std::filesystem::path(s.file).parent_path());
  return s;
}

double set_square(nlohmann::json& scene, int n) {
  const double L = n * scene.at("dx_m").get<double>();
  scene.at("bodies").at(0)["rectangle_m"] = {0.0, 0.0, L, L};
  return L;
}

}  // namespace casmf::cli
