// Cell-linked neighbour lists in compressed rows. Cells of side 2h are filled serially in index
// order, and each particle gathers from its 3^D surrounding cells in a fixed order, so the list
// (and every sum over it) is the same for any thread count.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "casmf/sph/particles.hpp"

namespace casmf::sph {

struct NeighbourList {
  std::vector<std::int64_t> offset;  // neighbours of i: index[offset[i] .. offset[i+1])
  std::vector<std::int32_t> index;
  std::size_t rows() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::size_t pairs() const { return index.size(); }
  double mean() const { return rows() ? double(pairs()) / double(rows()) : 0.0; }
  std::size_t max() const {
    std::size_t m = 0;
    for (std::size_t i = 0; i + 1 < offset.size(); ++i)
      m = std::max<std::size_t>(m, std::size_t(offset[i + 1] - offset[i]));
    return m;
  }
};

// Cells of side `radius` over the particles' bounding box, with the particles sorted by cell
// (a counting sort, stable in particle index).
template <int D>
struct CellGrid {
  std::array<double, D> lo;
  std::array<long, D> nc;
  double radius = 0.0;
  std::vector<std::int64_t> start;  // particles of cell c: sorted[start[c] .. start[c+1])
  std::vector<std::int32_t> sorted;

  CellGrid(const Particles<D>& P, double r) : radius(r) {
    const std::size_t N = P.size();
    for (int m = 0; m < D; ++m) {
      const auto [a, b] = std::minmax_element(P.x[m].begin(), P.x[m].end());
      lo[m] = *a;
      nc[m] = std::max(1L, long(std::floor((*b - lo[m]) / radius)) + 1);
    }
    long ncell = 1;
    for (int m = 0; m < D; ++m) ncell *= nc[m];
    start.assign(ncell + 1, 0);
    std::vector<std::int32_t> cell(N);
    for (std::size_t i = 0; i < N; ++i) {
      cell[i] = std::int32_t(flat(cell_of(P, i)));
      ++start[cell[i] + 1];
    }
    for (long c = 0; c < ncell; ++c) start[c + 1] += start[c];
    sorted.resize(N);
    std::vector<std::int64_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < N; ++i) sorted[fill[cell[i]]++] = std::int32_t(i);
  }
  std::array<long, D> cell_of(const Particles<D>& P, std::size_t i) const {
    std::array<long, D> c;
    for (int m = 0; m < D; ++m)
      c[m] = std::min(nc[m] - 1, long(std::floor((P.x[m][i] - lo[m]) / radius)));
    return c;
  }
  long flat(const std::array<long, D>& c) const {
    long f = 0;
    for (int m = D - 1; m >= 0; --m) f = f * nc[m] + c[m];
    return f;
  }
  // Visits the neighbours j != i of i closer than radius in a fixed order; f(j) for each.
  template <class F>
  void visit(const Particles<D>& P, std::size_t i, F&& f) const {
    const double r2 = radius * radius;
    const std::array<long, D> c = cell_of(P, i);
    std::array<long, D> d;
    d.fill(-1);
    while (true) {
      std::array<long, D> cc;
      bool inside = true;
      for (int m = 0; m < D; ++m) {
        cc[m] = c[m] + d[m];
        inside = inside && cc[m] >= 0 && cc[m] < nc[m];
      }
      if (inside) {
        const long f0 = flat(cc);
        for (std::int64_t k = start[f0]; k < start[f0 + 1]; ++k) {
          const std::int32_t j = sorted[k];
          if (std::size_t(j) == i) continue;
          double s = 0.0;
          for (int m = 0; m < D; ++m) {
            const double dx = P.x[m][j] - P.x[m][i];
            s += dx * dx;
          }
          if (s < r2) f(j);
        }
      }
      int m = 0;
      for (; m < D; ++m) {
        if (++d[m] <= 1) break;
        d[m] = -1;
      }
      if (m == D) break;
    }
  }
};

// Neighbours (j != i, |x_i - x_j| < radius) of the first n_rows particles among all particles.
template <int D>
NeighbourList build_neighbours(const Particles<D>& P, std::size_t n_rows, double radius) {
  NeighbourList L;
  L.offset.assign(n_rows + 1, 0);
  if (P.size() == 0) return L;
  const CellGrid<D> grid(P, radius);
  std::vector<std::int64_t> count(n_rows, 0);
#pragma omp parallel for schedule(static) if (std::int64_t(n_rows) > parallel_threshold)
  for (std::int64_t i = 0; i < std::int64_t(n_rows); ++i) {
    std::int64_t n = 0;
    grid.visit(P, std::size_t(i), [&](std::int32_t) { ++n; });
    count[i] = n;
  }
  for (std::size_t i = 0; i < n_rows; ++i) L.offset[i + 1] = L.offset[i] + count[i];
  L.index.resize(L.offset[n_rows]);
#pragma omp parallel for schedule(static) if (std::int64_t(n_rows) > parallel_threshold)
  for (std::int64_t i = 0; i < std::int64_t(n_rows); ++i) {
    std::int64_t k = L.offset[i];
    grid.visit(P, std::size_t(i), [&](std::int32_t j) { L.index[k++] = j; });
  }
  return L;
}

}  // namespace casmf::sph
