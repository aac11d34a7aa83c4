// Symmetric second-order tensors stored as 6-vectors of tensor components, order
// xx, yy, zz, xy, yz, zx (shear entries are eps_xy, not the engineering gamma_xy).
// Tensors are tension-positive; the scalar invariants p, q and eps_v are compression-positive.
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace casmf {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

inline Vec6 identity6() {
  Vec6 i;
  i << 1, 1, 1, 0, 0, 0;
  return i;
}
inline double trace(const Vec6& a) {
  return a[0] + a[1] + a[2];
}
// Full double contraction a:b of the symmetric tensors (shear entries count twice).
inline double ddot(const Vec6& a, const Vec6& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + 2.0 * (a[3] * b[3] + a[4] * b[4] + a[5] * b[5]);
}
inline Vec6 deviator(const Vec6& a) {
  Vec6 s = a;
  const double m = trace(a) / 3.0;
  s[0] -= m;
  s[1] -= m;
  s[2] -= m;
  return s;
}
// Mean pressure, compression-positive: p = -tr(sigma)/3.
inline double mean_pressure(const Vec6& sigma) {
  return -trace(sigma) / 3.0;
}
// Von Mises deviatoric stress q = sqrt(3/2 s:s).
inline double deviatoric_q(const Vec6& sigma) {
  const Vec6 s = deviator(sigma);
  return std::sqrt(1.5 * ddot(s, s));
}
// Compression-positive volumetric strain eps_v = -tr(eps).
inline double volumetric_strain(const Vec6& eps) {
  return -trace(eps);
}
// Deviatoric strain eps_q = sqrt(2/3 e:e).
inline double deviatoric_strain(const Vec6& eps) {
  const Vec6 e = deviator(eps);
  return std::sqrt(2.0 / 3.0 * ddot(e, e));
}
// Weight of component J in a:b (1 for normal, 2 for shear): d(a:b)/db_J = w_J a_J.
inline double ddot_weight(int j) {
  return j < 3 ? 1.0 : 2.0;
}

// Full 3x3 <-> Voigt conversions (used by rotation and objectivity checks).
inline Eigen::Matrix3d to_matrix(const Vec6& a) {
  Eigen::Matrix3d m;
  m << a[0], a[3], a[5], a[3], a[1], a[4], a[5], a[4], a[2];
  return m;
}
inline Vec6 from_matrix(const Eigen::Matrix3d& m) {
  Vec6 a;
  a << m(0, 0), m(1, 1), m(2, 2), 0.5 * (m(0, 1) + m(1, 0)), 0.5 * (m(1, 2) + m(2, 1)),
      0.5 * (m(2, 0) + m(0, 2));
  return a;
}

}  // namespace casmf
