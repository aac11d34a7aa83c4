// Conversions at the boundary with codes that use the Abaqus UMAT conventions: component order
// 11, 22, 33, 12, 13, 23 and engineering shear strains (gamma_12 = 2 eps_12). casmf itself uses
// xx, yy, zz, xy, yz, zx with tensor shear components (docs/casmf-model.md, section 1).
#pragma once
#include "casmf/tensor.hpp"

namespace casmf::umat {

// Index in casmf order of the Abaqus component a (11, 22, 33, 12, 13, 23).
inline constexpr int kFromAbaqus[6] = {0, 1, 2, 3, 5, 4};

inline Vec6 stress_from_abaqus(const Vec6& s) {
  Vec6 o;
  for (int a = 0; a < 6; ++a) o[kFromAbaqus[a]] = s[a];
  return o;
}
inline Vec6 stress_to_abaqus(const Vec6& s) {
  Vec6 o;
  for (int a = 0; a < 6; ++a) o[a] = s[kFromAbaqus[a]];
  return o;
}
inline Vec6 strain_from_abaqus(const Vec6& e) {
  Vec6 o;
  for (int a = 0; a < 6; ++a) o[kFromAbaqus[a]] = a < 3 ? e[a] : 0.5 * e[a];
  return o;
}
inline Vec6 strain_to_abaqus(const Vec6& e) {
  Vec6 o;
  for (int a = 0; a < 6; ++a) o[a] = a < 3 ? e[kFromAbaqus[a]] : 2.0 * e[kFromAbaqus[a]];
  return o;
}
// DDSDDE(a, b) = d sigma_a / d strain_b with engineering shear strains.
inline Mat6 tangent_to_abaqus(const Mat6& C) {
  Mat6 D;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b)
      D(a, b) = C(kFromAbaqus[a], kFromAbaqus[b]) * (b < 3 ? 1.0 : 0.5);
  return D;
}

}  // namespace casmf::umat
