// The Thomas algorithm for the finite-volume references: a sub-, b main, c super-diagonal
// (a[0] and c[n-1] unused); d holds the right-hand side and is overwritten with the solution.
// No pivoting: the reference matrices are diagonally dominant.
#pragma once
#include <cstddef>
#include <vector>

namespace casmf::sph {

inline void solve_tridiagonal(const std::vector<double>& a, std::vector<double> b,
                              const std::vector<double>& c, std::vector<double>& d) {
  const std::size_t n = b.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double m = a[i] / b[i - 1];
    b[i] -= m * c[i - 1];
    d[i] -= m * d[i - 1];
  }
  d[n - 1] /= b[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) d[i] = (d[i] - c[i] * d[i + 1]) / b[i];
}

}  // namespace casmf::sph
