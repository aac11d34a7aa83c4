// The consistent tangent of the return mapping by implicit differentiation of its residual
// (private; docs/casmf-model.md, the integration call, step 4).
#pragma once
#include "casmf/tensor.hpp"
#include "lu4.hpp"
#include "residual.hpp"

namespace casmf::detail {

// Consistent tangent and suction sensitivity at the converged point X; E is the residual there,
// with dr/dX and dr/dz if full (otherwise it is linearised again).
inline void tangent(const Ctx& c, const double* X, const Linearised& E, bool full, const Vec6& sn,
                    const Vec6& de, Mat6& C, Vec6& dsig_dsi) {
  Linearised Lz;
  if (!full) linearise<8>(c, X, Lz);
  const Linearised& L = full ? E : Lz;
  Mat4 J, Rz;
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) {
      J(i, k) = L.gr[i][k];
      Rz(i, k) = L.gr[i][4 + k];
    }
  Lu4 lu;
  Mat4 dXdz;
  if (lu.factor(J, c.si ? 4 : 3)) {
    for (int k = 0; k < 4; ++k) dXdz.col(k) = -lu.solve(Rz.col(k));
  } else {
    dXdz.setConstant(NAN);  // flagged by the finite check of the caller
  }
  // total derivative d(.)/dz of an intermediate: its partial in z plus its partials in X times
  // dX/dz
  auto total = [&](const Grad& g) {
    Vec4 t;
    for (int k = 0; k < 4; ++k) {
      t[k] = g[4 + k];
      for (int j = 0; j < 4; ++j) t[k] += g[j] * dXdz(j, k);
    }
    return t;
  };
  const Vec4 gp = total(L.gp);
  const Vec4 gq = total(L.gq);
  const Vec4 gG = total(L.gG);
  const Vec4 gqt = total(L.gqt);
  const double G = L.G, q = L.q, qtr = L.qtr;
  double ratio = 1.0;
  Vec4 gratio = Vec4::Zero();
  if (qtr > 0.0) {
    ratio = q / qtr;
    gratio = (gq - ratio * gqt) / qtr;
  }
  // dz/deps_J: (-1 for normal J, w_J s_n,J, 2 w_J de_J, 0); the rows of d(p, q/q_tr, G)/deps
  double dp[6], dr[6], dG[6];
  for (int j = 0; j < 6; ++j) {
    const double w = ddot_weight(j);
    const double z0 = j < 3 ? -1.0 : 0.0, z1 = w * sn[j], z2 = 2.0 * w * de[j];
    dp[j] = gp[0] * z0 + gp[1] * z1 + gp[2] * z2;
    dr[j] = gratio[0] * z0 + gratio[1] * z1 + gratio[2] * z2;
    dG[j] = gG[0] * z0 + gG[1] * z1 + gG[2] * z2;
  }
  // C = -I (x) dp + s_tr (x) dr + ratio (2 de (x) dG + 2 G P_dev)
  const double g2 = 2.0 * G * ratio;
  const Vec6 str = sn + 2.0 * G * de;
  const Vec6 de2 = 2.0 * ratio * de;
  const Eigen::Matrix<double, 1, 6> dpr = Eigen::Map<const Eigen::Matrix<double, 1, 6>>(dp);
  C.noalias() = str * Eigen::Map<const Eigen::Matrix<double, 1, 6>>(dr) +
                de2 * Eigen::Map<const Eigen::Matrix<double, 1, 6>>(dG);
  C.topRows<3>().rowwise() -= dpr;
  C.diagonal().array() += g2;
  C.topLeftCorner<3, 3>().array() -= g2 / 3.0;
  dsig_dsi = str * gratio[3] + de2 * gG[3];
  dsig_dsi.head<3>().array() -= gp[3];
}

}  // namespace casmf::detail
