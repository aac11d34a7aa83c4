// The figures of docs/thaw-mechanism.md sections 6, 7 and 9, recomputed from the scenes'
// parameters with the closed forms: a changed closed form or a changed page fails here.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "casmf/sph/verification/thaw_closed_forms.hpp"

using namespace casmf::sph::verification;

namespace {

constexpr double kLf = 3.34e5, kRhoI = 917.0, kRhoL = 1000.0, kGw = 9810.0;

// Table 5's van Genuchten curve (docs/casmf-model.md), degC.
double saturation(double T_C) {
  if (T_C >= 0.0) return 1.0;
  const double si = -kLf * kRhoI * std::log((T_C + 273.15) / 273.15);
  return (1.0 - 0.985) + 0.985 * std::pow(1.0 + std::pow(1.2e-5 * si, 2.15), -0.5348);
}

// The latent-heat potential of docs/sph-model.md section 3.1.
double phi(double n, double S) {
  return n * kRhoL * kRhoI / (kRhoL - kRhoI) * std::log(kRhoL * S + kRhoI * (1.0 - S));
}

// The slope scenes' column: Table 5 thermal constants, geometric mixing, conductivities x 2000.
ThawColumn slope_column(double n) {
  const double Sf = saturation(-5.0), Si = 1.0 - Sf, F = 2000.0;
  ThawColumn c;
  c.Ts = 5.0;
  c.Ti = -5.0;
  c.Tf = 0.0;
  c.lambda_thawed = F * std::pow(4.8, 1 - n) * std::pow(0.6, n);
  c.lambda_frozen = F * std::pow(4.8, 1 - n) * std::pow(0.6, n * Sf) * std::pow(2.22, n * Si);
  c.C_thawed = 837.0 * (1 - n) * 2650.0 + 4190.0 * n * kRhoL;
  c.C_frozen = 837.0 * (1 - n) * 2650.0 + 4190.0 * n * Sf * kRhoL + 2095.0 * n * Si * kRhoI;
  c.L_v = kLf * (phi(n, 1.0) - phi(n, Sf));
  return c;
}

double tan_tc(double M) {
  return tan_from_sin(sin_phi_triaxial_compression(M));
}

}  // namespace

TEST(ThawSceneFigures, SlopeScenesThawFront) {
  EXPECT_NEAR(saturation(-5.0), 0.0227, 5e-5);
  const ThawColumn clay = slope_column(0.4), sand = slope_column(0.5);
  EXPECT_NEAR(clay.lambda_thawed, 4179.0, 1.0);
  EXPECT_NEAR(clay.lambda_frozen, 6969.0, 1.0);
  EXPECT_NEAR(clay.L_v, 1.249e8, 1e5);
  EXPECT_NEAR(sand.L_v, 1.561e8, 1e5);
  EXPECT_NEAR(neumann_thaw_alpha(clay), 0.01515, 5e-6);
  EXPECT_NEAR(neumann_thaw_alpha(sand), 0.01239, 5e-6);
  EXPECT_NEAR(stefan_thaw_alpha(clay), 0.01829, 5e-6);
  // 5.2 m normal to the slope: 32.7 h (clay), 48.9 h (sand)
  EXPECT_NEAR(std::pow(5.2 / neumann_thaw_alpha(clay), 2) / 3600.0, 32.7, 0.05);
  EXPECT_NEAR(std::pow(5.2 / neumann_thaw_alpha(sand), 2) / 3600.0, 48.9, 0.05);
}

TEST(ThawSceneFigures, SlopeScenesFactorOfSafety) {
  const double M = 0.87, tb = 12.0 / 20.4, tg = 7.2 / 20.4;
  const double gs_clay = 1990.0 * 9.81, gs_sand = 1825.0 * 9.81;
  const double tc = tan_tc(M), ss = tan_phi_simple_shear(M);
  EXPECT_NEAR(tc, 0.4107, 5e-5);
  EXPECT_NEAR(ss, 0.5023, 5e-5);
  EXPECT_NEAR(tan_phi_lower_bound(M), 0.6166, 5e-5);
  EXPECT_NEAR(fs_dry(tc, tb), 0.698, 5e-4);
  EXPECT_NEAR(fs_dry(ss, tb), 0.854, 5e-4);
  EXPECT_NEAR(fs_drained_seepage(gs_clay - kGw, gs_clay, tc, tb), 0.347, 5e-4);
  EXPECT_NEAR(fs_drained_seepage(gs_clay - kGw, gs_clay, ss, tb), 0.425, 5e-4);
  EXPECT_NEAR(fs_drained_seepage(gs_sand - kGw, gs_sand, tc, tb), 0.316, 5e-4);
  EXPECT_NEAR(fs_drained_seepage(gs_sand - kGw, gs_sand, ss, tb), 0.386, 5e-4);
  EXPECT_NEAR(fs_thawing_slope(gs_clay - kGw, gs_clay, tc, tb, 0.25), 0.309, 5e-4);
  EXPECT_NEAR(fs_drained_seepage(gs_clay - kGw, gs_clay, tc, tg), 0.579, 5e-4);
  EXPECT_NEAR(fs_dry(tc, tg), 1.164, 5e-4);
  // the clay slope at FS 1.15
  EXPECT_NEAR(transition_tan_beta(gs_clay - kGw, gs_clay, tc, 0.0, 1.15), 0.1777, 5e-5);
  EXPECT_NEAR(transition_tan_beta(gs_clay - kGw, gs_clay, ss, 0.0, 1.15), 0.2173, 5e-5);
  EXPECT_NEAR(transition_tan_beta(gs_clay - kGw, gs_clay, tc, 0.07, 1.15), 0.1759, 5e-5);
  EXPECT_NEAR(transition_tan_beta(gs_clay - kGw, gs_clay, ss, 0.25, 1.15), 0.1931, 5e-5);
  EXPECT_NEAR(fs_dry(tc, 1.0) / 1.15, 0.3571, 5e-5);
}

TEST(ThawSceneFigures, SlopeScenesConsolidationRatio) {
  // clay at 2.6 m: sigma'_v = gamma' z; elastic and normally consolidated mv, n/Kl included
  const double alpha = neumann_thaw_alpha(slope_column(0.4));
  const double gb = 1990.0 * 9.81 - kGw, sv = gb * 2.6, v = 1.0 / 0.6;
  const double mv_el = 1.3 * 0.01 / (3.0 * 0.7 * v * sv), mv_nc = 0.25 / (v * sv);
  const double R_el =
      thaw_consolidation_ratio(alpha, consolidation_coefficient(5e-5, mv_el, kGw, 2.57e-7));
  const double R_nc =
      thaw_consolidation_ratio(alpha, consolidation_coefficient(5e-5, mv_nc, kGw, 2.57e-7));
  EXPECT_NEAR(R_el, 0.067, 1e-3);
  EXPECT_NEAR(R_nc, 0.26, 5e-3);
}

TEST(ThawSceneFigures, ConsolidationSceneDesign) {
  ThawColumn c;
  c.Ts = 2.0;
  c.Ti = 0.0;
  c.Tf = 0.0;
  const double F = 4e6;
  c.lambda_thawed = F * std::pow(4.8, 0.6) * std::pow(0.6, 0.4);
  c.lambda_frozen = F * std::pow(4.8, 0.6) * std::pow(2.22, 0.4);
  c.C_thawed = 837.0 * 0.6 * 2650.0 + 4190.0 * 0.4 * 1000.0;
  c.C_frozen = 837.0 * 0.6 * 2650.0 + 2095.0 * 0.4 * 1000.0;
  c.L_v = 0.4 * 1000.0 * kLf;
  const double alpha = neumann_thaw_alpha(c);
  EXPECT_NEAR(alpha, 0.4965, 5e-5);
  const double expected_u3[] = {4.49e3, 19.62e3, 27.88e3},
               expected_s3[] = {37.4e-3, 14.7e-3, 2.3e-3};
  const double expected_k[] = {6.72e-3, 6.05e-4, 6.72e-5};
  int i = 0;
  for (double R : {0.3, 1.0, 3.0}) {
    ThawConsolidation s;
    s.alpha = alpha;
    s.cv = alpha * alpha / (4 * R * R);
    s.mv = 1e-6;
    s.gamma_buoyant = 9810.0;
    const double t3 = 9.0 / (alpha * alpha);  // X = 3 m
    EXPECT_NEAR(s.cv * s.mv * kGw, expected_k[i], 5e-3 * expected_k[i]);
    EXPECT_NEAR(s.front_pore_pressure(t3), expected_u3[i], 5.0);
    EXPECT_NEAR(s.settlement(t3), expected_s3[i], 0.05e-3);
    ++i;
  }
  // the infinite-slope design, rho_sat 2000: tan beta at FS 1.15 / 0.85, R 0 and 1
  const double ss = tan_phi_simple_shear(0.87);
  EXPECT_NEAR(transition_tan_beta(9810.0, 19620.0, ss, 0.0, 1.15), 0.2184, 5e-5);
  EXPECT_NEAR(transition_tan_beta(9810.0, 19620.0, ss, 0.0, 0.85), 0.2955, 5e-5);
  EXPECT_NEAR(transition_tan_beta(9810.0, 19620.0, ss, 1.0, 1.15), 0.0728, 5e-5);
  EXPECT_NEAR(transition_tan_beta(9810.0, 19620.0, ss, 1.0, 0.85), 0.0985, 5e-5);
  EXPECT_NEAR(transition_tan_beta(9810.0, 19620.0, ss, 1.0), 0.0837, 5e-5);
}
