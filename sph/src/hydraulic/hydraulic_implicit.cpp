// Backward-Euler pore-water update: the flow equation of hydraulic.hpp with every pair term at
// p^{n+1}, assembled as one sparse system over the real particles and solved once per step.
// Mirrors enter through their sources (a head copy is phi_src, a drained mirror 2 pl_d - p_src),
// so the matrix carries the boundary conditions exactly. The first-order correction E is linear
// in phi and goes into the matrix too, which makes it non-symmetric (solve_sparse). Coupled
// to the explicit solid, the pressure's response to a step's volume change is bounded by the
// storage, Kl/n per unit strain, which the solid's step already resolves
// (Mechanics::set_pore_modulus); incompressible water has no such bound and is refused there
// (hydraulic_scene.cpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "casmf/sph/hydraulic.hpp"

namespace casmf::sph {

void HydraulicKernel::begin_undrained(std::vector<double>& Mu) {
  Mu.assign(P_.n_real, 0.0);
  split_C_.assign(P_.n_real, 0.0);
  for (std::size_t i = 0; i < P_.n_real; ++i) {
    if (fixed[i]) continue;
    const double C = storage(i);
    split_C_[i] = C;
    if (!(C > 0.0)) continue;
    const HeatMaterial& M = mats_[P_.material[i]];
    const double eta = M.mixture ? M.props.rho_i / M.props.rho_l : 1.0;
    const double f = frozen[i] ? Sr_[i] + eta * (1.0 - Sr_[i]) : 1.0;
    Mu[i] = f / C;
  }
}

void HydraulicKernel::end_undrained(const std::vector<double>& p_star) {
  double stored = 0.0;
  for (std::size_t i = 0; i < P_.n_real; ++i) {
    if (fixed[i]) continue;
    stored += P_.V[i] * split_C_[i] * (p_star[i] - pl[i]);
    pl[i] = p_star[i];
  }
  stored_volume += stored;
  apply_mirrors(pl);
  split_ = true;
}

namespace {

// Held rows scaled like the free ones (by the mean free diagonal), so that their values do not
// set |b|.
void scale_held_rows(std::vector<Eigen::Triplet<double>>& trip,
                     const std::vector<std::size_t>& held, Eigen::VectorXd& b, double dscale) {
  for (std::size_t r = 0; r < held.size(); ++r) {
    trip[held[r]] = Eigen::Triplet<double>(trip[held[r]].row(), trip[held[r]].col(), dscale);
    b[trip[held[r]].row()] *= dscale;
  }
}

}  // namespace

void HydraulicKernel::implicit_step(double dt) {
  const std::size_t n = P_.n_real;
  const double gw = s_.gamma_w(), gh = s_.head_gamma();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(std::size_t(L_.offset[n]) + n);
  const auto nn = static_cast<Eigen::Index>(n);
  Eigen::VectorXd b(nn), guess(nn);
  std::vector<double> C(n, 0.0);
  std::vector<std::size_t> held;  // triplets of the held (fixed) rows
  double diag_sum = 0.0;
  long free_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    guess[Eigen::Index(i)] = pl[i];
    if (fixed[i]) {
      held.push_back(trip.size());
      trip.emplace_back(Eigen::Index(i), Eigen::Index(i), 1.0);
      b[Eigen::Index(i)] = pl[i];
      continue;
    }
    C[i] = split_ ? split_C_[i] : storage(i);
    const double c = gw * C[i] / dt;
    double diag = c, rhs = c * pl[i] + gw * source(i);
    const double ki = k[i], yi = P_.x[1][i], Sx = G_.S[2 * i], Sy = G_.S[2 * i + 1];
    for (std::int64_t q = L_.offset[i]; q < L_.offset[i + 1]; ++q) {
      const std::int32_t j = L_.index[q];
      if (s_.thaw_front_impermeable && frozen[i] != frozen[j]) continue;  // T-e
      const double kj = k[j];
      const double A = ki + kj > 0.0 ? 4.0 * ki * kj / (ki + kj) * G_.lw[q] : 0.0;
      const double a = A - 2.0 * ki * (G_.gw[2 * q] * Sx + G_.gw[2 * q + 1] * Sy);
      // phi_j = sig p_src + kap, with p_src an unknown unless it is held
      std::size_t src = std::size_t(j);
      double sig = 1.0, kap = 0.0;
      if (std::size_t(j) < n) {
        kap = gh * P_.x[1][j];
      } else {
        src = std::size_t(P_.source[j]);
        if (mode_[j] == 2) {
          sig = -1.0;
          kap = 2.0 * drained_pl_[j] + gh * P_.x[1][j];
        } else {
          kap = gh * P_.x[1][src];
        }
      }
      if (fixed[src]) {
        kap += sig * pl[src];
        sig = 0.0;
      }
      diag += a;
      rhs += a * (kap - gh * yi);
      if (sig != 0.0) trip.emplace_back(Eigen::Index(i), Eigen::Index(src), -a * sig);
    }
    if (diag == 0.0 && c == 0.0) {  // no storage and no open pair: pl stays (as in TPI)
      diag = 1.0;
      rhs = pl[i];
    }
    trip.emplace_back(Eigen::Index(i), Eigen::Index(i), diag);
    b[Eigen::Index(i)] = rhs;
    diag_sum += diag;
    ++free_rows;
  }
  scale_held_rows(trip, held, b, free_rows > 0 ? diag_sum / double(free_rows) : 1.0);
  SpMat Amat(nn, nn);
  Amat.setFromTriplets(trip.begin(), trip.end());
  Amat.makeCompressed();

  const Eigen::VectorXd x = solve_sparse(
      Amat, b, guess, s_.linear_tolerance, linear, "the implicit pore-water system",
      ": incompressible water in a domain without a drained boundary has no unique pressure; "
      "give a drained boundary or a water bulk modulus Kl_Pa");

  const std::vector<double> p_old(pl.begin(), pl.begin() + std::int64_t(n));
  pl_prev = pl;
  for (std::size_t i = 0; i < n; ++i) pl[i] = x[std::int64_t(i)];
  apply_mirrors(pl);
  book_implicit(dt, C, p_old);
  split_ = false;
  ++sweeps_done;
}

// The drained inflow with the new pressures (the same pair terms the solve balanced), and the
// storage C (p^{n+1} - p^n).
void HydraulicKernel::book_implicit(double dt, const std::vector<double>& C,
                                    const std::vector<double>& p_old) {
  const std::size_t n = P_.n_real;
  const double gw = s_.gamma_w(), gh = s_.head_gamma();
  double inflow = 0.0, stored = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i]) continue;
    double sumA, num, E, ba, bp;
    pairs(i, pl, sumA, num, E, &ba, &bp);
    inflow += P_.V[i] * (bp - ba * (pl[i] + gh * P_.x[1][i])) / gw * dt;
    stored += P_.V[i] * C[i] * (pl[i] - p_old[i]);
  }
  inflow_volume += inflow;
  stored_volume += stored;
}

}  // namespace casmf::sph
