// Which friction a thawed CASM-F point shows in the kinematics of an infinite slope
// (docs/thaw-mechanism.md, section 5): drained simple shear parallel to the slope, in plane
// strain, with the normal stress on the slope-parallel plane held (statics fixes it) and no
// strain along the slope or out of plane. At critical state the closed form predicts
// tau / sigma'_n = M / sqrt(3) (the steady simple-shear value), not tan(phi'_tc) and not the
// lower bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "casmf/integrate.hpp"
#include "casmf/io/material.hpp"
#include "casmf/sph/verification/thaw_closed_forms.hpp"

using namespace casmf::sph::verification;

namespace {

struct ShearResult {
  std::vector<double> obliquity;  // tau / sigma'_n after each tenth of the shear strain
  double sxx = 0, szz = 0;  // the normal stresses along the slope and out of plane, / sigma'_n
  int failed_steps = 0;
};

// Strain-controlled simple shear (eps_xy), eps_xx = eps_zz = 0, eps_yy found by Newton on the
// tangent so that sigma*_yy stays at -sigma_n. Thawed: T = 5 degC throughout (s_i = 0). The start
// is isotropic at sigma_n with p0* = OCR sigma_n.
ShearResult simple_shear(double OCR, double sigma_n, double gamma_end, int steps) {
  const casmf::Material m =
      casmf::load_material(std::string(CASMF_DATA_DIR) + "/params/table5_clay.json");
  const casmf::CasmfModel model(m.params);
  const double e0 = m.initial.e0.value_or(2.0 / 3.0);
  casmf::MaterialState s =
      model.initial_state(-sigma_n * casmf::identity6(), OCR * sigma_n, 0.0, e0, 0.0);
  casmf::StepInput in;
  in.T_n = in.T_np1 = 278.15;
  ShearResult out;
  const double dgamma = gamma_end / steps;
  for (int k = 0; k < steps; ++k) {
    in.deps = casmf::Vec6::Zero();
    in.deps(3) = 0.5 * dgamma;  // tensor component eps_xy
    casmf::StepResult r;
    for (int it = 0; it < 20; ++it) {
      r = model.integrate(s, in);
      const double res = r.state.sig(1) + sigma_n;
      if (std::abs(res) < 1e-8 * sigma_n) break;
      in.deps(1) -= res / r.tangent(1, 1);
    }
    if (r.status == casmf::Status::failed) ++out.failed_steps;
    s = r.state;
    if ((k + 1) % (steps / 10) == 0) out.obliquity.push_back(std::abs(s.sig(3)) / sigma_n);
  }
  out.sxx = -s.sig(0) / sigma_n;
  out.szz = -s.sig(2) / sigma_n;
  return out;
}

}  // namespace

TEST(ThawCasmfSimpleShear, NormallyConsolidatedTendsToMOverSqrt3) {
  const double M = 0.87, target = tan_phi_simple_shear(M);
  const ShearResult r = simple_shear(1.0, 30e3, 5.0, 5000);
  std::printf(
      "CASM-F Table 5 clay, thawed, NC, sigma'_n 30 kPa: tau/sigma'_n at gamma 0.5 / 1 / "
      "2 / 5 = %.4f / %.4f / %.4f / %.4f; M/sqrt3 %.4f, tan phi_tc %.4f, lower bound "
      "%.4f; normal stresses / sigma'_n %.4f, %.4f\n",
      r.obliquity[0], r.obliquity[1], r.obliquity[3], r.obliquity[9], target,
      tan_from_sin(sin_phi_triaxial_compression(M)), tan_phi_lower_bound(M), r.sxx, r.szz);
  EXPECT_EQ(r.failed_steps, 0);
  EXPECT_NEAR(r.obliquity[9], target, 2e-3 * target);
  EXPECT_NEAR(r.sxx, 1.0, 2e-3);  // the normal deviators have relaxed
  EXPECT_NEAR(r.szz, 1.0, 2e-3);
  // hardening all the way: the normally consolidated point needs large shear strains
  for (std::size_t i = 1; i < r.obliquity.size(); ++i)
    EXPECT_GT(r.obliquity[i], r.obliquity[i - 1]);
  EXPECT_LT(r.obliquity[0], 0.85 * target);  // gamma 0.5
}

TEST(ThawCasmfSimpleShear, AtOcrRcASmallPeakThenTheSameCriticalState) {
  const double target = tan_phi_simple_shear(0.87);
  const ShearResult r = simple_shear(2.0, 30e3, 4.0, 4000);  // rc = 2 for the Table 5 clay
  double peak = 0.0;
  for (double o : r.obliquity) peak = std::max(peak, o);
  std::printf("CASM-F Table 5 clay, thawed, OCR 2: peak tau/sigma'_n %.4f, at gamma 4 %.4f\n", peak,
              r.obliquity.back());
  EXPECT_EQ(r.failed_steps, 0);
  EXPECT_GT(peak, target);
  EXPECT_LT(peak, 1.1 * target);
  EXPECT_NEAR(r.obliquity.back(), target, 5e-3 * target);
}
