// The thaw-column comparison (thaw_profile_compare.hpp) on synthetic profiles built from the
// closed form: it must pass the exact solution and fail a shifted front, a wrong pore pressure,
// a drained column and a wrong settlement (docs/thaw-mechanism.md, section 12).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "casmf/sph/verification/thaw_profile_compare.hpp"

using namespace casmf::sph::verification;

namespace {

constexpr double kTop = 4.0, kDx = 0.1;

ThawConsolidation column(double R) {
  ThawConsolidation c;
  c.alpha = 0.4965;
  c.cv = std::pow(c.alpha / (2 * R), 2);
  c.mv = 1e-6;
  c.gamma_buoyant = 9810;
  return c;
}

// Particle-centred points at depth (i + 1/2) dx; T linear through the front (2 degC per 0.1 m
// above, clipped at -0.05 degC 2.5 spacings below it), pl and uy from the closed form;
// front_shift moves the temperature front, u_scale the pore pressure, s_scale the settlement.
ProfileSnapshot synthetic(const ThawConsolidation& c, double t, double front_shift = 0,
                          double u_scale = 1, double s_scale = 1) {
  ProfileSnapshot s{t, {}};
  const double X = c.front(t) + front_shift;
  for (int i = 0; (i + 0.5) * kDx < kTop; ++i) {
    const double x = (i + 0.5) * kDx;
    ProfilePoint p;
    p.x = 0.3;
    p.y = kTop - x;
    p.T_C = std::max(-0.05, (X - x) * 0.02 / kDx);
    p.pl_Pa =
        u_scale * c.excess_pore_pressure(std::min(x, c.front(t)), t) * (x < c.front(t) ? 1.0 : 0.0);
    p.uy_m = -s_scale * settlement_below(c, t, x);
    s.points.push_back(p);
  }
  return s;
}

const ThawColumnGeometry kGeom{kTop, 0.0, kDx};

}  // namespace

TEST(ThawProfileCompare, ExactSolutionPasses) {
  for (double R : {0.3, 1.0, 3.0}) {
    const ThawConsolidation c = column(R);
    for (double X : {1.0, 2.0, 3.0}) {
      const double t = std::pow(X / c.alpha, 2);
      const ThawSnapshotResult r = compare_thaw_snapshot(synthetic(c, t), c, kGeom);
      EXPECT_NEAR(r.front, X, 1e-9) << R;
      EXPECT_NEAR(r.u_front, c.front_pore_pressure(t), 1e-6 * c.front_pore_pressure(t)) << R;
      EXPECT_LT(r.profile_error, 1e-12) << R;
      EXPECT_NEAR(r.settlement_error, 0.0, 1e-12) << R;
      EXPECT_EQ(r.thawed_points, static_cast<int>(std::ceil(X / kDx - 0.5))) << R;
      EXPECT_TRUE(r.ok()) << R << " " << X;
      EXPECT_NEAR(r.u_last, r.u_last_ref, 1e-9);
    }
  }
}

TEST(ThawProfileCompare, WrongRunsFail) {
  const ThawConsolidation c = column(1.0);
  const double t = std::pow(2.0 / c.alpha, 2);
  // front 1.5 spacings deep, then 0.8 (inside the tolerance)
  ThawSnapshotResult r = compare_thaw_snapshot(synthetic(c, t, 1.5 * kDx), c, kGeom);
  EXPECT_NEAR(r.front_error_dx, 1.5, 1e-9);
  EXPECT_FALSE(r.front_ok);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(compare_thaw_snapshot(synthetic(c, t, -0.8 * kDx), c, kGeom).front_ok);
  // pore pressure 8 % high: the front value fails (8 %) and so does the profile (8 % of 2/3)
  r = compare_thaw_snapshot(synthetic(c, t, 0, 1.08), c, kGeom);
  EXPECT_NEAR(r.u_front_error, 0.08, 1e-9);
  EXPECT_FALSE(r.u_ok);
  EXPECT_NEAR(r.profile_error, 0.08 * 2.0 / 3.0 * (19.5 * kDx) / 2.0, 1e-9);
  EXPECT_FALSE(r.profile_ok);
  // 4 % high: both pass
  EXPECT_TRUE(compare_thaw_snapshot(synthetic(c, t, 0, 1.04), c, kGeom).u_ok);
  // a drained column (no excess pore pressure) fails everything but the front and settlement
  r = compare_thaw_snapshot(synthetic(c, t, 0, 0.0), c, kGeom);
  EXPECT_FALSE(r.u_ok);
  EXPECT_FALSE(r.profile_ok);
  EXPECT_TRUE(r.front_ok);
  // settlement 10 % low fails, 3 % passes
  EXPECT_FALSE(compare_thaw_snapshot(synthetic(c, t, 0, 1, 0.9), c, kGeom).settlement_ok);
  EXPECT_TRUE(compare_thaw_snapshot(synthetic(c, t, 0, 1, 0.97), c, kGeom).settlement_ok);
  // a NaN never passes; a column that never thawed has no front
  ProfileSnapshot s = synthetic(c, t);
  s.points[3].pl_Pa = std::nan("");
  EXPECT_FALSE(compare_thaw_snapshot(s, c, kGeom).profile_ok);
  for (auto& p : s.points) p.T_C = -1;
  r = compare_thaw_snapshot(s, c, kGeom);
  EXPECT_TRUE(std::isnan(r.front));
  EXPECT_FALSE(r.ok());
}

TEST(ThawProfileCompare, ReadsProfilesCsv) {
  const ThawConsolidation c = column(0.3);
  const double t1 = std::pow(1.0 / c.alpha, 2), t2 = std::pow(2.0 / c.alpha, 2);
  const auto dir = std::filesystem::temp_directory_path() / "casmf_thaw_profile_compare";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "profiles.csv");
    f.precision(17);
    f << "profile,time,x,y,T_C,Sr,pl_Pa,ux_m,uy_m\n";
    for (double t : {0.0, t1, t2}) {
      const ProfileSnapshot s = synthetic(c, t > 0 ? t : t1);
      for (const auto& p : s.points) {
        f << "centre," << t << "," << p.x << "," << p.y << "," << p.T_C << ",1," << p.pl_Pa << ",0,"
          << p.uy_m << "\n";
        f << "\"side, left\"," << t << ",0,0,99,1,0,0,0\n";
      }
    }
  }
  const auto snaps = read_profiles_csv(dir.string(), "centre");
  ASSERT_EQ(snaps.size(), 3u);
  EXPECT_EQ(snaps[1].points.size(), 40u);
  EXPECT_EQ(read_profiles_csv(dir.string(), "side, left")[0].points[0].T_C, 99.0);
  const auto res = compare_thaw_run(dir.string(), "centre", c, kGeom);
  ASSERT_EQ(res.size(), 2u);
  EXPECT_TRUE(res[0].ok() && res[1].ok());
  EXPECT_NEAR(res[1].front, 2.0, 1e-9);
  EXPECT_THROW(read_profiles_csv(dir.string(), "none"), std::runtime_error);
  {
    std::ofstream f(dir / "profiles.csv");
    f << "profile,time,x,y,T_C\ncentre,0,0,0,1\n";
  }
  try {
    read_profiles_csv(dir.string(), "centre");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pl_Pa"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("profiles.csv"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_NEAR(observed_order(0.04, 0.1, 0.01, 0.05), 2.0, 1e-12);
}
