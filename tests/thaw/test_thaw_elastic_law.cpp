// The law thaw-elastic alone and the transfer of the overburden at thaw
// (docs/thaw-mechanism.md section 13.1): frozen Hooke, the thawed oedometric compressibility
// exactly mv, chi 0/1, the cone return at constant p', and the total normal stress conserved
// by the transfer.
#include <gtest/gtest.h>

#include <cmath>

#include "mechanics/materials/solid_material.hpp"
#include "time/thaw_transfer.hpp"

namespace {

using namespace casmf;
using namespace casmf::sph;

MechMaterialSpec thaw_spec() {
  MechMaterialSpec s;
  s.type = MechMaterialSpec::Type::thaw_elastic;
  s.E_frozen = 50e6;
  s.nu_frozen = 0.25;
  s.mv_thawed = 1e-6;
  s.nu_thawed = 0.3;
  s.rho = 1000.0;
  return s;
}

TEST(ThawElasticLaw, FrozenIsHookeWithEfAndChiZero) {
  const auto law = make_solid_material(thaw_spec());
  MaterialState st;
  st.sig = Vec6::Zero();
  SolidStepIn in;
  in.deps << 1e-4, -2e-4, 0.0, 3e-5, 0.0, 0.0;
  const SolidStepOut r = law->integrate(st, in);
  const double E = 50e6, nu = 0.25;
  const double G = E / (2 * (1 + nu)), lam = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double tv = -1e-4;
  EXPECT_NEAR(st.sig[0], lam * tv + 2 * G * 1e-4, 1e-6);
  EXPECT_NEAR(st.sig[1], lam * tv - 2 * G * 2e-4, 1e-6);
  EXPECT_NEAR(st.sig[2], lam * tv, 1e-6);
  EXPECT_NEAR(st.sig[3], 2 * G * 3e-5, 1e-6);
  EXPECT_TRUE(r.fields);
  EXPECT_EQ(r.Sr, 0.0);  // chi: the frozen skeleton carries the total stress
  EXPECT_EQ(thaw_state(st), ThawState::frozen);
}

TEST(ThawElasticLaw, ThawedOedometricCompressibilityIsExactlyMv) {
  for (double nu : {0.0, 0.2, 0.3, 0.45}) {
    MechMaterialSpec s = thaw_spec();
    s.nu_thawed = nu;
    const auto law = make_solid_material(s);
    MaterialState st;
    st.sig = Vec6::Constant(0.0);
    for (int k = 0; k < 3; ++k) st.sig[k] = -1e4;
    set_thaw_state(st, ThawState::thawed);
    SolidStepIn in;
    in.deps[1] = -1e-3;  // one-dimensional compression
    const SolidStepOut r = law->integrate(st, in);
    // d sigma'_yy / d eps_yy = 1 / mv
    EXPECT_NEAR((-st.sig[1] - 1e4) / 1e-3, 1.0 / s.mv_thawed, 1e-6 / s.mv_thawed) << nu;
    EXPECT_NEAR(-st.sig[0] - 1e4, nu / (1 - nu) * 1e3, 1e-6) << nu;  // K0 of the side walls
    EXPECT_EQ(r.Sr, 1.0);
    EXPECT_EQ(r.status, Status::elastic);
  }
}

TEST(ThawElasticLaw, ConeReturnAtConstantMeanStress) {
  MechMaterialSpec s = thaw_spec();
  s.M_thawed = 0.87;
  const auto law = make_solid_material(s);
  MaterialState st;
  for (int k = 0; k < 3; ++k) st.sig[k] = -2e4;  // p' = 20 kPa
  set_thaw_state(st, ThawState::thawed);
  SolidStepIn in;
  in.deps[3] = 0.05;  // a large simple shear: far outside the cone
  const SolidStepOut r = law->integrate(st, in);
  const double p = -(st.sig[0] + st.sig[1] + st.sig[2]) / 3;
  Vec6 d = st.sig;
  for (int k = 0; k < 3; ++k) d[k] += p;
  double ss = 0;
  for (int k = 0; k < 3; ++k) ss += d[k] * d[k];
  for (int k = 3; k < 6; ++k) ss += 2 * d[k] * d[k];
  EXPECT_NEAR(p, 2e4, 1e-8);                                  // shear does not change p'
  EXPECT_NEAR(std::sqrt(1.5 * ss), 0.87 * 2e4, 1e-7);         // on the cone
  EXPECT_NEAR(st.sig[3], 0.87 * 2e4 / std::sqrt(3.0), 1e-7);  // tau = M p' / sqrt(3)
  EXPECT_EQ(r.status, Status::plastic);
  // no tension: a thawed trial with p' <= 0 goes to sigma' = 0
  MaterialState t;
  set_thaw_state(t, ThawState::thawed);
  in.deps = Vec6::Zero();
  in.deps[0] = in.deps[1] = 1e-3;
  law->integrate(t, in);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(t.sig[k], 0.0);
  // inside the cone nothing changes
  MaterialState u;
  for (int k = 0; k < 3; ++k) u.sig[k] = -2e4;
  set_thaw_state(u, ThawState::thawed);
  in.deps = Vec6::Zero();
  in.deps[3] = 1e-4;
  EXPECT_EQ(law->integrate(u, in).status, Status::elastic);
}

TEST(ThawElasticLaw, ModulusAndRefusals) {
  const auto law = make_solid_material(thaw_spec());
  EXPECT_NEAR(law->constant_modulus(), pwave_modulus(50e6, 0.25), 1e-6);
  MechMaterialSpec s = thaw_spec();
  s.mv_thawed = 0.0;
  EXPECT_THROW(make_solid_material(s), std::invalid_argument);
  s = thaw_spec();
  s.E_frozen = -1.0;
  EXPECT_THROW(make_solid_material(s), std::invalid_argument);
}

// The total normal stress on the plane normal to e_y, sigma'_yy + chi pl (compression +).
double total_yy(const MechFields& F, const std::vector<double>& pl, std::size_t i) {
  return -F.state[i].sig[1] + F.Sr[i] * pl[i];
}

TEST(ThawTransfer, ConservesTheTotalNormalStress) {
  const std::size_t n = 4;
  MechFields F;
  F.state.resize(n);
  F.Sr.assign(n, 0.0);
  std::vector<double> pl = {123.0, -50.0, 7.0, 9.0};
  const std::vector<std::uint8_t> frozen = {1, 0, 0, 0};
  const std::vector<double> V = {0.01, 0.01, 0.02, 0.01};
  const std::vector<std::int32_t> mat = {0, 0, 1, 2};
  const std::vector<double> sigma0 = {0.0, 1500.0, NAN};  // material 2 is not thaw-elastic
  for (std::size_t i = 0; i < n; ++i) {
    F.state[i].sig << -1e4 * double(i + 1), -3e4 * double(i + 1), -1e4, 500.0, 0.0, 0.0;
  }
  std::vector<double> before(n);
  for (std::size_t i = 0; i < n; ++i) before[i] = total_yy(F, pl, i);
  const MaterialState untouched = F.state[3];
  const ThawTransferStats s = transfer_at_thaw(F, pl, frozen, V, sigma0, mat, n);
  EXPECT_EQ(s.count, 2);
  for (std::size_t i = 0; i < n - 1; ++i) EXPECT_NEAR(total_yy(F, pl, i), before[i], 1e-9) << i;
  EXPECT_EQ(thaw_state(F.state[0]), ThawState::frozen);  // still frozen: nothing moved
  EXPECT_EQ(pl[0], 123.0);
  EXPECT_EQ(pl[1], 6e4);  // sigma0 0: the water takes the whole overburden
  EXPECT_EQ(F.state[1].sig[0], 0.0);
  EXPECT_EQ(F.state[1].sig[3], 0.0);
  EXPECT_EQ(pl[2], 9e4 - 1500.0);
  EXPECT_EQ(F.state[2].sig[2], -1500.0);
  EXPECT_NEAR(s.overburden_N_m, 6e4 * 0.01 + (9e4 - 1500.0) * 0.02, 1e-9);
  EXPECT_EQ(F.state[3].sig, untouched.sig);  // another law
  EXPECT_EQ(pl[3], 9.0);
  // once per particle: a second pass moves nothing; refreezing keeps the stress
  const double p1 = pl[1];
  EXPECT_EQ(transfer_at_thaw(F, pl, frozen, V, sigma0, mat, n).count, 0);
  EXPECT_EQ(pl[1], p1);
  const std::vector<std::uint8_t> all_frozen = {1, 1, 1, 1};
  EXPECT_EQ(transfer_at_thaw(F, pl, all_frozen, V, sigma0, mat, n).count, 0);
  EXPECT_EQ(thaw_state(F.state[1]), ThawState::refrozen);
  EXPECT_EQ(transfer_at_thaw(F, pl, frozen, V, sigma0, mat, n).count, 0);
}

}  // namespace
