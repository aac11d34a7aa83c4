// SPH operators on a fixed neighbour list (paper eqs. 51-53, docs/sph-model.md section 2).
// The pair geometry (kernel gradients, corrected or not) is computed once per neighbour build
// and reused by every physics kernel: rigid scenes build it once.
#pragma once
#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "casmf/sph/kernel.hpp"
#include "casmf/sph/neighbours.hpp"
#include "casmf/sph/particles.hpp"

namespace casmf::sph {

struct GeometryOptions {
  bool corrected = true;        // eq. 52 corrected gradient; false gives symmetric pairs
  double max_condition = 50.0;  // L falls back to the identity beyond this condition number
  // Laplacian weights renormalised so that the trace form of eq. 53 is exact for quadratic
  // fields on any particle arrangement: lw_ij = V_j F_ij r^T B_i r / |r|^2 with the symmetric
  // B_i solving sum_j lw_ij r r^T = I; B_i = I on a regular interior lattice.
  bool laplacian_correction = true;
};

template <int D>
struct PairGeometry {
  // per pair k of row i (neighbour j): V_j grad^W_ij (D values), V_j F_ij, and r_ji
  std::vector<double> gw;  // size D * pairs
  std::vector<double> vf;  // size pairs: V_j r_ji . grad^W_ij / |r_ji|^2 (>= 0 in the interior)
  std::vector<double> lw;  // size pairs: Laplacian weights (vf when not renormalised)
  // per row: S_i = sum_j lw_ij r_ji (vanishes on a regular interior lattice), Shepard sum
  std::vector<double> S;               // size D * rows
  std::vector<double> shepard;         // sum_j V_j W_ij including j = i
  std::vector<std::uint8_t> fallback;  // 1 when L was ill-conditioned (uncorrected gradient)
  std::size_t n_fallback = 0;
};

template <int D>
PairGeometry<D> build_geometry(const Particles<D>& P, const NeighbourList& L,
                               const CubicSpline<D>& K, const GeometryOptions& opt = {}) {
  using Mat = Eigen::Matrix<double, D, D>;
  using Vec = Eigen::Matrix<double, D, 1>;
  const std::size_t rows = L.rows();
  PairGeometry<D> G;
  G.gw.assign(D * L.pairs(), 0.0);
  G.vf.assign(L.pairs(), 0.0);
  G.lw.assign(L.pairs(), 0.0);
  G.S.assign(D * rows, 0.0);
  G.shepard.assign(rows, 0.0);
  G.fallback.assign(rows, 0);
#pragma omp parallel for schedule(static) if (std::int64_t(rows) > parallel_threshold)
  for (std::int64_t i = 0; i < std::int64_t(rows); ++i) {
    Mat M = Mat::Zero();
    double sh = P.V[i] * K.W(0.0);
    for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
      const std::int32_t j = L.index[k];
      Vec r;
      for (int m = 0; m < D; ++m) r[m] = P.sep(m, std::size_t(j), std::size_t(i));
      const double d = r.norm();
      const Vec g = -K.dWdr(d) / d * r;  // grad_i W_ij, points from i to j
      M += P.V[j] * r * g.transpose();
      sh += P.V[j] * K.W(d);
    }
    G.shepard[i] = sh;
    Mat Lc = Mat::Identity();
    if (opt.corrected) {
      Eigen::JacobiSVD<Mat> svd(M);
      const auto s = svd.singularValues();
      const double cond = s[D - 1] > 0.0 ? s[0] / s[D - 1] : INFINITY;
      if (cond <= opt.max_condition) {
        Lc = M.inverse();
      } else {
        G.fallback[i] = 1;
      }
    }
    // symmetric-tensor index pairs (a, b), a <= b
    constexpr int NS = D * (D + 1) / 2;
    std::array<std::pair<int, int>, NS> ab;
    for (int a = 0, c = 0; a < D; ++a)
      for (int b = a; b < D; ++b) ab[c++] = {a, b};
    Eigen::Matrix<double, NS, NS> A = Eigen::Matrix<double, NS, NS>::Zero();
    for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
      const std::int32_t j = L.index[k];
      Vec r;
      for (int m = 0; m < D; ++m) r[m] = P.sep(m, std::size_t(j), std::size_t(i));
      const double d = r.norm();
      const Vec g = Lc * (-K.dWdr(d) / d * r);
      for (int m = 0; m < D; ++m) G.gw[D * k + m] = P.V[j] * g[m];
      G.vf[k] = P.V[j] * r.dot(g) / (d * d);
      // row (a,b): sum_j vf r_a r_b (r^T B r)/|r|^2 = delta_ab, unknowns B_cd (c <= d)
      for (int p = 0; p < NS; ++p)
        for (int q = 0; q < NS; ++q) {
          const auto [a, b] = ab[p];
          const auto [c, e] = ab[q];
          A(p, q) += G.vf[k] * r[a] * r[b] * r[c] * r[e] * (c == e ? 1.0 : 2.0) / (d * d);
        }
    }
    Mat B = Mat::Identity();
    if (opt.corrected && opt.laplacian_correction && !G.fallback[i]) {
      Eigen::Matrix<double, NS, 1> rhs;
      for (int p = 0; p < NS; ++p) rhs[p] = ab[p].first == ab[p].second ? 1.0 : 0.0;
      const Eigen::FullPivLU<Eigen::Matrix<double, NS, NS>> lu(A);
      if (lu.isInvertible() && lu.rcond() * opt.max_condition * opt.max_condition >= 1.0) {
        const Eigen::Matrix<double, NS, 1> b = lu.solve(rhs);
        for (int p = 0; p < NS; ++p) {
          B(ab[p].first, ab[p].second) = b[p];
          B(ab[p].second, ab[p].first) = b[p];
        }
      }
    }
    Vec Si = Vec::Zero();
    for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
      const std::int32_t j = L.index[k];
      Vec r;
      for (int m = 0; m < D; ++m) r[m] = P.sep(m, std::size_t(j), std::size_t(i));
      G.lw[k] = G.vf[k] * r.dot(B * r) / r.squaredNorm();
      Si += G.lw[k] * r;
    }
    for (int m = 0; m < D; ++m) G.S[D * i + m] = Si[m];
  }
  for (auto f : G.fallback) G.n_fallback += f;
  return G;
}

// Gradient of f at row i (eq. 52).
template <int D>
std::array<double, D> gradient(const NeighbourList& L, const PairGeometry<D>& G,
                               const std::vector<double>& f, std::size_t i) {
  std::array<double, D> g{};
  for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
    const double df = f[L.index[k]] - f[i];
    for (int m = 0; m < D; ++m) g[m] += df * G.gw[D * k + m];
  }
  return g;
}

// Second derivatives (eq. 53) with D^mn = (d+2) r^m r^n / |r|^2 - delta^mn; returns the
// Hessian at row i. Its trace is the Laplacian used by the heat kernel.
template <int D>
Eigen::Matrix<double, D, D> hessian(const Particles<D>& P, const NeighbourList& L,
                                    const PairGeometry<D>& G, const std::vector<double>& f,
                                    std::size_t i) {
  Eigen::Matrix<double, D, D> H = Eigen::Matrix<double, D, D>::Zero();
  const auto g = gradient<D>(L, G, f, i);
  for (std::int64_t k = L.offset[i]; k < L.offset[i + 1]; ++k) {
    const std::int32_t j = L.index[k];
    Eigen::Matrix<double, D, 1> r;
    double gr = 0.0;
    for (int m = 0; m < D; ++m) {
      r[m] = P.sep(m, std::size_t(j), i);
      gr += g[m] * r[m];
    }
    const Eigen::Matrix<double, D, D> Dmn =
        (D + 2.0) * r * r.transpose() / r.squaredNorm() - Eigen::Matrix<double, D, D>::Identity();
    H += (f[j] - f[i] - gr) * G.vf[k] * Dmn;
  }
  return H;
}

// div(k grad f) at row i with harmonic-mean pair conductivities and the first-order correction
// of eq. 53 (which uses k_i so that the k-gradient term of the pair sum is kept).
template <int D>
double diffusion(const NeighbourList& L, const PairGeometry<D>& G, const std::vector<double>& f,
                 const std::vector<double>& k, std::size_t i, bool first_order_correction) {
  double s = 0.0;
  std::array<double, D> g{};
  const double fi = f[i], ki = k[i];
  for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
    const std::int32_t j = L.index[q];
    const double df = f[j] - fi;
    const double kj = k[j];
    s += 2.0 * (2.0 * ki * kj / (ki + kj)) * df * G.lw[q];
    if (first_order_correction)
      for (int m = 0; m < D; ++m) g[m] += df * G.gw[D * q + m];
  }
  if (first_order_correction)
    for (int m = 0; m < D; ++m) s -= 2.0 * ki * g[m] * G.S[D * i + m];
  return s;
}

}  // namespace casmf::sph
