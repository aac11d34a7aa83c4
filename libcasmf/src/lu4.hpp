// A 4x4 LU factorisation for the return mapping's Newton iterations and tangent (private).
#pragma once
#include <Eigen/Core>
#include <cmath>
#include <utility>

namespace casmf::detail {

using Mat4 = Eigen::Matrix<double, 4, 4>;
using Vec4 = Eigen::Matrix<double, 4, 1>;

// LU with partial pivoting of a 4x4 matrix in place (Eigen's generic path is slow at this
// size). Returns false if singular. With n = 3 the last row must be (0, 0, 0, 1), as it is when
// the SI mechanism is inactive (r3 = dlambda_s): it is then left out of the elimination, which
// gives the same factors as the full elimination, without its operations on zeros.
struct Lu4 {
  double a[4][4];  // row-major: rows are swapped whole
  int piv[4] = {0, 1, 2, 3};
  int n = 4;
  bool factor(const Mat4& m, int rows = 4) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) a[i][j] = m(i, j);
    n = rows;
    return n == 3 ? eliminate<3>() : eliminate<4>();
  }
  Vec4 solve(const Vec4& b) const { return n == 3 ? substitute<3>(b) : substitute<4>(b); }

 private:
  template <int N>
  bool eliminate() {
    for (int k = 0; k < N; ++k) {
      int p = k;
      for (int i = k + 1; i < N; ++i)
        if (std::abs(a[i][k]) > std::abs(a[p][k])) p = i;
      piv[k] = p;
      if (!(std::abs(a[p][k]) > 0.0)) return false;
      if (p != k)
        for (int j = 0; j < 4; ++j) std::swap(a[p][j], a[k][j]);
      const double inv = 1.0 / a[k][k];
      for (int i = k + 1; i < N; ++i) {
        a[i][k] *= inv;
        for (int j = k + 1; j < 4; ++j) a[i][j] -= a[i][k] * a[k][j];
      }
    }
    return true;
  }
  template <int N>
  Vec4 substitute(Vec4 b) const {
    // rows were swapped whole (L included), so P b first, then L y = P b
    for (int k = 0; k < N; ++k) std::swap(b[k], b[piv[k]]);
    for (int k = 0; k < N; ++k)
      for (int i = k + 1; i < N; ++i) b[i] -= a[i][k] * b[k];
    for (int k = 3; k >= 0; --k) {
      for (int j = k + 1; j < 4; ++j) b[k] -= a[k][j] * b[j];
      b[k] /= a[k][k];
    }
    return b;
  }
};

}  // namespace casmf::detail
