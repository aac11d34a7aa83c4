// Test helpers: square lattices of particles, optionally perturbed.
#pragma once
#include <cmath>
#include <random>

#include "casmf/sph/particles.hpp"

namespace casmf::sph::test {

// n x n particles of spacing dx on [0, n dx]^2; each moved by up to `jitter` dx per axis.
// `smooth` adds the smooth displacement a sin(2 pi x/Lx) sin(2 pi y/Ly) (a in m).
inline Particles<2> lattice(int n, double dx, double jitter = 0.0, unsigned seed = 7,
                            double smooth = 0.0) {
  Particles<2> P;
  std::mt19937 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double L = n * dx;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
      const double sx = smooth * std::sin(2 * M_PI * x / L) * std::sin(2 * M_PI * y / L);
      x += jitter * dx * u(g) + sx;
      y += jitter * dx * u(g) + 0.5 * sx;
      P.add({x, y}, dx * dx, Kind::real, -1, 0);
    }
  P.n_real = P.size();
  return P;
}

}  // namespace casmf::sph::test
