// The quick thaw-consolidation column (data/scenes/thaw_consolidation_r1_quick.json: 1.2 m,
// dx 0.2, R = 1, to X = 1 m), run coupled (heat, pore water, mechanics with thaw-elastic), and
// the rows of docs/thaw-mechanism.md section 13.4 at its output times.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "casmf/sph/simulation.hpp"
#include "casmf/sph/verification/thaw_column_check.hpp"

namespace {

using namespace casmf::sph;
using namespace casmf::sph::verification;

TEST(ThawColumnQuick, RowsOfSection13_4) {
  const std::string scene =
      std::string(CASMF_DATA_DIR) + "/scenes/thaw_consolidation_r1_quick.json";
  auto m = build_model(load_scene(scene));
  RunOptions ro;
  ro.progress = false;
  ro.out_dir = (std::filesystem::temp_directory_path() / "casmf_thaw_column_quick").string();
  std::filesystem::remove_all(ro.out_dir);
  const RunResult r = run(*m, ro);
  EXPECT_GT(r.steps, 0);
  const ThawColumnCheck c = check_thaw_column(m->scene, ro.out_dir, 0.4965);
  ASSERT_EQ(c.snapshots.size(), 3u);
  EXPECT_NEAR(thaw_column_closed_form(m->scene, 0.4965).R(), 1.0, 1e-3);
  for (const ThawSnapshotResult& s : c.snapshots) {
    SCOPED_TRACE("t = " + std::to_string(s.t) + " s");
    EXPECT_TRUE(s.front_ok) << "front " << s.front << " m against " << s.front_ref << " m";
    EXPECT_TRUE(s.u_ok) << "u(X) " << s.u_front << " Pa against " << s.u_front_ref << " Pa";
    EXPECT_TRUE(s.profile_ok) << "profile error " << s.profile_error;
    EXPECT_TRUE(s.settlement_ok) << "settlement " << s.settlement << " m against "
                                 << s.settlement_ref << " m";
  }
  EXPECT_GT(c.transfers, 0);
  EXPECT_TRUE(c.transfer_ok) << "transferred " << c.transfer << " N/m against " << c.transfer_ref
                             << " +- " << c.transfer_tol;
}

}  // namespace
