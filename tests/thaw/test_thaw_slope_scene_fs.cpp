// Issue 14, part 3: the closed-form factor of safety of the thawed layer of every slope scene,
// read from the scene files themselves (geometry, densities, permeability, conductivity factor,
// water table, ponding) and their CASM-F material files (M, kappa, lambda0, nu, thermal
// constants), with R from the scene's thaw rate and cv from k and mv of the thawed soil
// (docs/thaw-mechanism.md, section 11). Prints the table the page quotes and checks its rows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "casmf/sph/verification/thaw_closed_forms.hpp"
#include "casmf/sph/verification/thaw_slope_suction.hpp"

using namespace casmf::sph::verification;
using nlohmann::json;

namespace {

constexpr double kG = 9.81, kGw = 9810.0;
// The thermal clock's measured front (docs/slope-scenes.md, "The thermal clock", dx 0.3):
// MNo3, 3.619 m normal to the face, at 0 degC at 127 h.
const double kClockAlpha = 3.619 / std::sqrt(127.0 * 3600.0);

json load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return json::parse(in);
}

struct SlopeScene {
  std::string name;
  double tan_beta = 0, x_crest = 0, y_crest = 0, x_foot = 0, y_foot = 0;
  double rho = 0, n = 0, k = 0, F = 0, Ts = 0, Ti = 0;
  bool ponded = false, robin = false;
  double table_y = 0;  // hydrostatic pl = 0 level (m)
  double x_middle = 0;
  json mat;
  double surface_y(double x) const {
    if (x <= x_crest) return y_crest;
    if (x >= x_foot) return y_foot;
    return y_crest - (x - x_crest) * tan_beta;
  }
};

SlopeScene read_scene(const std::string& name) {
  const std::string dir = std::string(CASMF_DATA_DIR) + "/scenes/";
  const json s = load(dir + name + ".json");
  SlopeScene o;
  o.name = name;
  // The top slanted edge of the active layer's polygon is the slope face.
  for (const auto& b : s.at("bodies")) {
    if (b.at("name") != "active") continue;
    const auto& p = b.at("polygon_m");
    double best = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto &a = p[i], &c = p[(i + 1) % p.size()];
      const double dx = c[0].get<double>() - a[0].get<double>();
      const double dy = c[1].get<double>() - a[1].get<double>();
      const double ym = 0.5 * (a[1].get<double>() + c[1].get<double>());
      if (std::abs(dx) < 1e-9 || std::abs(dy) < 1e-9 || ym < best) continue;
      best = ym;
      const bool a_high = a[1].get<double>() > c[1].get<double>();
      const auto &hi = a_high ? a : c, &lo = a_high ? c : a;
      o.x_crest = hi[0];
      o.y_crest = hi[1];
      o.x_foot = lo[0];
      o.y_foot = lo[1];
      o.tan_beta = std::abs(dy / dx);
    }
  }
  const auto& soil = s.at("materials").at("soil");
  o.n = soil.at("porosity");
  o.F = soil.value("conductivity_factor", 1.0);
  o.mat = load(dir + soil.at("file").get<std::string>());
  o.rho = s.at("mechanical").at("materials").at("soil").at("rho_kg_m3");
  const auto& h = s.at("hydraulic");
  o.k = h.at("materials").at("soil").at("k_m_s");
  o.ponded = h.contains("ponding") && h.at("ponding").value("surface", false);
  o.table_y = h.at("initial").value("water_table_m", 0.0);
  o.Ts = s.at("thermal").at("free_surface").at("T_C");
  o.robin = s.at("thermal").at("free_surface").contains("h_W_m2K");
  o.Ti = s.at("initial").at("T_C");
  for (const auto& p : s.at("outputs").at("probes"))
    if (p.at("name") == "Middle") o.x_middle = p.at("at_m")[0];
  return o;
}

// The two-phase Neumann column of the scene (docs/thaw-mechanism.md, section 6): geometric
// conductivity, the van Genuchten frozen saturation at Ti, the latent-heat potential.
ThawColumn column(const SlopeScene& sc) {
  const json& th = sc.mat.at("thermal");
  const json& vg = sc.mat.at("sfcc");
  const double Lf = sc.mat.at("Lf"), rho_i = sc.mat.at("rho_i"), rho_l = th.at("rho_l");
  const double si = -Lf * rho_i * std::log((sc.Ti + 273.15) / 273.15);
  const double Smax = vg.at("Simax");
  const double Sf = (1.0 - Smax) + Smax * std::pow(1.0 + std::pow(vg.at("ga").get<double>() * si,
                                                                  vg.at("gn").get<double>()),
                                                   -vg.at("gc").get<double>());
  const double n = sc.n, Si = 1.0 - Sf;
  const double ls = th.at("lambda_s"), ll = th.at("lambda_l"), li = th.at("lambda_i");
  const double rs = th.at("rho_s"), cs = th.at("c_s"), cl = th.at("c_l"), ci = th.at("c_i");
  auto phi = [&](double S) {
    return n * rho_l * rho_i / (rho_l - rho_i) * std::log(rho_l * S + rho_i * (1.0 - S));
  };
  ThawColumn c;
  c.Ts = sc.Ts;
  c.Ti = sc.Ti;
  c.Tf = sc.mat.at("Tf_C");
  c.lambda_thawed = sc.F * std::pow(ls, 1 - n) * std::pow(ll, n);
  c.lambda_frozen = sc.F * std::pow(ls, 1 - n) * std::pow(ll, n * Sf) * std::pow(li, n * Si);
  c.C_thawed = cs * (1 - n) * rs + cl * n * rho_l;
  c.C_frozen = cs * (1 - n) * rs + cl * n * Sf * rho_l + ci * n * Si * rho_i;
  c.L_v = Lf * (phi(1.0) - phi(Sf));
  return c;
}

struct Row {
  double alpha, gb, gs, tc, ss, p_mid, mv_el, mv_nc, R_el, R_nc;
};

// R of the thawed soil at the middle of the layer (2.6 m normal to the face): p' taken as the
// effective normal stress on the slope-parallel plane there; CASM-F's thawed oedometric mv
// elastic, (1 + nu) kappa / (3 (1 - nu) v p'), or on the normal-compression line lambda0 / (v p');
// storage n/Kl, plus Cs_u where pl < 0 (the suction scenes).
Row evaluate(const SlopeScene& sc) {
  Row r{};
  r.alpha = sc.robin ? kClockAlpha : neumann_thaw_alpha(column(sc));
  r.gs = sc.rho * kG;
  r.gb = r.gs - kGw;
  const double M = sc.mat.at("M");
  r.tc = tan_from_sin(sin_phi_triaxial_compression(M));
  r.ss = tan_phi_simple_shear(M);
  const double c = 1.0 / std::sqrt(1.0 + sc.tan_beta * sc.tan_beta), x = 2.6, z = x / c;
  double storage = sc.mat.at("hydraulic").at("n_over_Kl");
  if (sc.ponded) {
    r.p_mid = r.gb * z * c * c;
  } else {
    const double h = sc.surface_y(sc.x_middle) - sc.table_y;
    r.p_mid = r.gs * z * c * c + kGw * (h - z);
    if (h > z) storage += 4e-6;  // Cs_u of the scenes
  }
  const double v = 1.0 + sc.mat.at("initial_state").at("e0").get<double>();
  const double nu = sc.mat.at("nu"), kappa = sc.mat.at("kappa"), lam = sc.mat.at("lambda0");
  r.mv_el = (1 + nu) * kappa / (3 * (1 - nu) * v * r.p_mid);
  r.mv_nc = lam / (v * r.p_mid);
  r.R_el =
      thaw_consolidation_ratio(r.alpha, consolidation_coefficient(sc.k, r.mv_el, kGw, storage));
  r.R_nc =
      thaw_consolidation_ratio(r.alpha, consolidation_coefficient(sc.k, r.mv_nc, kGw, storage));
  return r;
}

const std::vector<std::string> kPonded = {
    "slope_clay",       "slope_sand",       "slope_clay_quick",        "slope_sand_quick",
    "slope_clay_clock", "slope_sand_clock", "slope_clay_gentle_quick", "slope_sand_gentle_quick"};

}  // namespace

TEST(ThawSlopeSceneFs, PondedScenesTable) {
  std::printf(
      "| scene | beta (deg) | gamma'/gamma_sat | alpha (m/s^0.5) | k (m/s) | p' mid (kPa) "
      "| mv el / NC (1/Pa) | R el / NC | FS tc: R 0 / el / NC | FS ss: R 0 / el / NC |\n");
  for (const auto& name : kPonded) {
    const SlopeScene sc = read_scene(name);
    ASSERT_TRUE(sc.ponded) << name;
    const Row r = evaluate(sc);
    const double fs_tc0 = fs_drained_seepage(r.gb, r.gs, r.tc, sc.tan_beta);
    const double fs_ss0 = fs_drained_seepage(r.gb, r.gs, r.ss, sc.tan_beta);
    std::printf(
        "| %s | %.1f | %.4f | %.5f | %.1e | %.1f | %.1e / %.1e | %.3f / %.3f | %.3f / %.3f "
        "/ %.3f | %.3f / %.3f / %.3f |\n",
        name.c_str(), std::atan(sc.tan_beta) * 180 / std::numbers::pi, r.gb / r.gs, r.alpha, sc.k,
        r.p_mid / 1e3, r.mv_el, r.mv_nc, r.R_el, r.R_nc, fs_tc0,
        fs_thawing_slope(r.gb, r.gs, r.tc, sc.tan_beta, r.R_el),
        fs_thawing_slope(r.gb, r.gs, r.tc, sc.tan_beta, r.R_nc), fs_ss0,
        fs_thawing_slope(r.gb, r.gs, r.ss, sc.tan_beta, r.R_el),
        fs_thawing_slope(r.gb, r.gs, r.ss, sc.tan_beta, r.R_nc));
    // The rows of docs/thaw-mechanism.md section 11 (and section 6): every ponded scene fails
    // drained; R < 0.5; the steep and gentle values.
    EXPECT_LT(fs_ss0, 1.0) << name;
    EXPECT_LT(r.R_nc, 0.5) << name;
    EXPECT_GT(r.R_el, 0.0) << name;
    const bool steep = std::abs(sc.tan_beta - 12.0 / 20.4) < 1e-9;
    const bool clay = name.find("clay") != std::string::npos;
    EXPECT_TRUE(steep || std::abs(sc.tan_beta - 7.2 / 20.4) < 1e-9) << name;
    const double want = steep ? (clay ? 0.425 : 0.386) : (clay ? 0.708 : 0.643);
    EXPECT_NEAR(fs_ss0, want, 5e-4) << name;
  }
}

// The suction reading (slope_clay_stable*.json): a horizontal water table, no ponding, the
// thawed soil saturated with the table's suction. FS falls with depth; the thaw fails the layer
// where it reaches z_c, if z_c lies inside the active layer (6 m, measured vertically).
TEST(ThawSlopeSceneFs, StableSceneCriticalDepth) {
  constexpr double kLayer = 6.0;
  const double x_probe[] = {18.0, 27.0, 33.0, 36.0};  // High, Middle, BNo, Low
  for (const std::string name : {"slope_clay_stable", "slope_clay_stable_quick"}) {
    const SlopeScene sc = read_scene(name);
    ASSERT_FALSE(sc.ponded) << name;
    ASSERT_DOUBLE_EQ(sc.table_y, 8.4) << name;
    const Row r = evaluate(sc);
    const double c = 1.0 / std::sqrt(1.0 + sc.tan_beta * sc.tan_beta);
    std::printf("%s: alpha %.5f m/s^0.5, R el / NC %.3f / %.3f (p' %.1f kPa)\n", name.c_str(),
                r.alpha, r.R_el, r.R_nc, r.p_mid / 1e3);
    std::printf(
        "| x (m) | h (m) | FS ss at z 1.2 / 3.0 / 4.2 m | z_c ss / tc (m) | thaw reaches "
        "z_c at (h) ss / tc |\n");
    for (double x : x_probe) {
      const double h = sc.surface_y(x) - sc.table_y;
      SuctionSlope ss{r.gs, kGw, r.ss, sc.tan_beta, h}, tc{r.gs, kGw, r.tc, sc.tan_beta, h};
      auto hours = [&](double z) { return std::pow(z * c / r.alpha, 2) / 3600.0; };
      const double zs = ss.critical_depth(), zt = tc.critical_depth();
      std::printf("| %.0f | %.2f | %.2f / %.2f / %.2f | %.2f / %.2f | %.1f / %.1f |\n", x, h,
                  ss.fs(1.2), ss.fs(3.0), ss.fs(4.2), zs, zt, hours(zs), hours(zt));
      EXPECT_LT(zt, zs);
      EXPECT_NEAR(ss.fs(zs), 1.0, 1e-12);
    }
    // Mid-slope: stable partly thawed, failing before the thaw reaches the layer's base.
    const double hm = sc.surface_y(27.0) - sc.table_y;
    EXPECT_NEAR(hm, 6.0, 1e-9);
    const SuctionSlope mid{r.gs, kGw, r.ss, sc.tan_beta, hm};
    EXPECT_GT(mid.fs(1.2), 2.0);
    EXPECT_GT(mid.fs(3.0), 1.2);
    EXPECT_NEAR(mid.critical_depth(), 4.79, 0.01);
    EXPECT_LT(mid.critical_depth(), kLayer);
    // The scenes' first reading (table at the domain's bottom, y = 0): never fails at mid-slope.
    const SuctionSlope low_table{r.gs, kGw, r.ss, sc.tan_beta, sc.surface_y(27.0)};
    EXPECT_GT(low_table.critical_depth(), kLayer);
    EXPECT_LT(mid.fs_deep(), fs_drained_seepage(r.gb, r.gs, r.ss, sc.tan_beta) + 1e-12);
  }
}

// The suction closed form against a direct evaluation of the stresses on the plane (an
// independent route: the stresses built from the plane's orientation, not the formula).
TEST(ThawSlopeSceneFs, SuctionClosedFormFromStresses) {
  const SuctionSlope p{19500.0, 9810.0, 0.5023, 12.0 / 20.4, 6.0};
  const double b = std::atan(p.tan_beta);
  for (double z : {0.5, 2.0, 4.76, 8.0}) {
    // vertical stress gamma z on a plane parallel to the slope: traction resolved
    const double sv = p.gamma_sat * z;
    const double sn = sv * std::cos(b) * std::cos(b), tau = sv * std::sin(b) * std::cos(b);
    const double u = -p.gamma_w * (p.h - z);
    EXPECT_NEAR(p.fs(z), p.tan_phi * (sn - u) / tau, 1e-12);
  }
  EXPECT_THROW((SuctionSlope{19500.0, 9810.0, 0.5, 0.5, -1.0}.fs(1.0)), std::invalid_argument);
  EXPECT_THROW(p.fs(0.0), std::invalid_argument);
  EXPECT_EQ((SuctionSlope{19500.0, 9810.0, 0.9, 0.1, 6.0}.critical_depth()),
            std::numeric_limits<double>::infinity());
}
