// The bench scenes of data/bench (app/bench_scene.hpp): found through data_dir(), their material
// files made absolute, sized by set_square, and each builds an SPH model of n x n particles.
#include <gtest/gtest.h>

#include <filesystem>

#include "bench_scene.hpp"
#include "casmf/sph/scene_json.hpp"
#include "casmf/sph/simulation.hpp"

namespace {

using casmf::cli::load_bench_scene;
using casmf::cli::set_square;

TEST(BenchScenes, HeatSquareBuildsNByN) {
  casmf::cli::BenchScene s = load_bench_scene("heat_square");
  EXPECT_DOUBLE_EQ(set_square(s.j, 12), 12 * 0.01);
  auto m = casmf::sph::build_model(casmf::sph::scene_from_json(s.j, s.file, {}));
  EXPECT_EQ(m->P().n_real, 144u);
}

TEST(BenchScenes, HeatFreezingImplicitBuildsTheColumn) {
  // casmf bench sph's implicit heat figure: 30 x 180 particles, backward Euler by default ILU(0)
  casmf::cli::BenchScene s = load_bench_scene("heat_freezing_implicit");
  auto m = casmf::sph::build_model(casmf::sph::scene_from_json(s.j, s.file, {}));
  EXPECT_EQ(m->P().n_real, 5400u);
  EXPECT_EQ(m->scene.integrator, casmf::sph::HeatIntegrator::implicit);
  EXPECT_EQ(m->scene.heat_linear_solver, casmf::sph::LinearSolver::bicgstab_ilu0);
  EXPECT_DOUBLE_EQ(m->scene.dt_s, 600.0);
}

TEST(BenchScenes, ShearSquareMaterialIsAbsoluteAndBuilds) {
  casmf::cli::BenchScene s = load_bench_scene("shear_square");
  const std::string mat = s.j.at("mechanical").at("materials").at("m").at("file");
  EXPECT_TRUE(std::filesystem::path(mat).is_absolute()) << mat;  // the data dir is absolute
  EXPECT_TRUE(std::filesystem::exists(mat)) << mat;
  EXPECT_EQ(std::filesystem::path(mat).filename(), "table3.json");
  set_square(s.j, 10);
  auto m = casmf::sph::build_model(casmf::sph::scene_from_json(s.j, s.file, {}));
  EXPECT_EQ(m->P().n_real, 100u);
}

TEST(BenchScenes, ThmBlockSizesAndBuilds) {
  casmf::cli::BenchScene s = load_bench_scene("thm_block");
  for (const auto* key : {"materials", "mechanical"}) {
    const nlohmann::json& mats =
        std::string(key) == "materials" ? s.j.at(key) : s.j.at(key).at("materials");
    const std::string f = mats.at("clay").at("file");
    EXPECT_TRUE(std::filesystem::exists(f)) << f;
  }
  const double L = set_square(s.j, 8);
  EXPECT_DOUBLE_EQ(L, 0.8);
  s.j.at("hydraulic").at("initial")["water_table_m"] = L;
  auto m = casmf::sph::build_model(casmf::sph::scene_from_json(s.j, s.file, {}));
  EXPECT_EQ(m->P().n_real, 64u);
}

TEST(BenchScenes, MissingSceneNamesTheFile) {
  try {
    load_bench_scene("no_such_bench_scene");
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_bench_scene.json"), std::string::npos)
        << e.what();
  }
}

}  // namespace
