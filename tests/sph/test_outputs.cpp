// profiles.csv and probes.csv appended over a run (sph/src/output/output_csv.cpp): every output
// time's rows present once, the interpolated values those of `interpolate` to the printed
// digits, and no temporary file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "casmf/relations/suction.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"
#include "test_data.hpp"

namespace casmf::sph {
namespace {

std::vector<std::string> lines(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

std::string g10(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  return b;
}

TEST(Outputs, ProfilesAndProbesAppendedOncePerOutputTime) {
  nlohmann::json j = test::read_data_json("scenes/conduction_lambda1.json");
  const int n_out = 40;
  std::vector<double> times;
  for (int k = 1; k <= n_out; ++k) times.push_back(0.05 * k);
  j["time"]["end_s"] = times.back();
  j["time"]["output_times_s"] = times;
  j["time"]["probe_interval_s"] = 0.1;
  const Scene s = scene_from_json(j, test::data_path("scenes/conduction_lambda1.json"), {});
  auto m = build_model(s);
  const std::filesystem::path dir =
      ::testing::TempDir() + "casmf_outputs_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  RunOptions o;
  o.progress = false;
  o.out_dir = dir.string();
  run(*m, o);
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".part"), std::string::npos) << name;
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << name;
  }
  const auto prof = lines(dir / "profiles.csv");
  ASSERT_FALSE(s.profiles.empty());
  const int points = s.profiles[0].points;
  ASSERT_EQ(prof.size(), std::size_t(1 + (n_out + 1) * points));  // t = 0 and every output time
  EXPECT_EQ(prof[0].rfind("profile,time,x,y,T_C", 0), 0u) << prof[0];
  // the last output time's rows hold interpolate() of the final state, printed as %.10g
  std::vector<double> T(m->P().T);
  for (double& x : T) x -= kZeroCelsius;
  const ProfileSpec& p = s.profiles[0];
  for (int k = 0; k < points; ++k) {
    const double f = double(k) / (p.points - 1);
    const double x = p.from[0] + f * (p.to[0] - p.from[0]);
    const double y = p.from[1] + f * (p.to[1] - p.from[1]);
    const std::string want = p.name + "," + g10(times.back()) + "," + g10(x) + "," + g10(y) + "," +
                             g10(interpolate(*m, T, x, y));
    EXPECT_EQ(prof[prof.size() - points + k], want);
  }
  // probes: a row per probe at t = 0 and every probe time (the end time is one)
  const auto prb = lines(dir / "probes.csv");
  EXPECT_EQ(prb.size(), 1 + s.probes.size() * (1 + 20));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace casmf::sph
