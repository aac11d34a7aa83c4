#include "casmf/sph/implicit_heat.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/eigen_one_thread.hpp"

namespace casmf::sph {

namespace {

// The linear part of the residual, F_i = (e_i(T_i) - e_i^n)/dt + d0_i T_i + (Off T)_i - r0_i,
// built once per step (the conductivities are lagged) into the workspace's system, whose values
// then hold Off (pair terms, plus mirrors whose source is the row itself on the diagonal). Held
// rows (prescribed T) have F_i = 0.
struct LinearPart {
  Eigen::VectorXd d0, r0;
  std::vector<std::uint8_t> held;
  double dscale = 1.0;  // held rows' diagonal, the mean free diagonal (keeps the system scaled)
};

// T_j = sig T_src + kap for pair q's particle j, with T_src an unknown unless it is held.
struct PairLink {
  std::size_t src;
  double sig, kap;
};

PairLink link(const Particles<2>& P, std::int32_t j) {
  const std::size_t n = P.n_real;
  PairLink l{std::size_t(j), 1.0, 0.0};
  if (std::size_t(j) >= n) {
    if (P.kind[j] == Kind::mirror) {
      l.src = std::size_t(P.source[j]);
      l.sig = P.mirror_sign[j];
      l.kap = P.mirror_offset[j];
    } else {
      l.sig = 0.0;
      l.kap = P.T[j];
    }
  }
  if (l.sig != 0.0 && P.fixed_T[l.src]) {
    l.kap += l.sig * P.T[l.src];
    l.sig = 0.0;
  }
  return l;
}

// The pattern: every pair's unknown (or none), and the system prepared on it.
void prepare(const Particles<2>& P, const NeighbourList& L, ImplicitHeatWorkspace& w) {
  const std::size_t n = P.n_real;
  w.cols.assign(std::size_t(L.offset[n]), -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (P.fixed_T[i]) continue;
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const PairLink l = link(P, L.index[q]);
      if (l.sig != 0.0) w.cols[std::size_t(q)] = std::int32_t(l.src);
    }
  }
  w.system.prepare(n, L.offset, w.cols);
}

LinearPart assemble(const Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                    const HeatKernel<2>& H, double dt, ImplicitHeatWorkspace& w) {
  const std::size_t n = P.n_real;
  const auto nn = Eigen::Index(n);
  prepare(P, L, w);
  PairSystem& A = w.system;
  LinearPart lp;
  lp.d0.setZero(nn);
  lp.r0.setZero(nn);
  lp.held.assign(n, 0);
  const bool corr = H.options().first_order_correction;
  const double* k = P.lambda.data();
  for (const HeatSource& b : H.sources()) {  // the faces with a flux or Robin input
    if (P.fixed_T[b.i]) continue;
    if (b.robin) {
      const double h = b.h_eff(k[b.i]);
      lp.d0[b.i] += h * b.area_over_volume;
      lp.r0[b.i] += h * b.T_env * b.area_over_volume;
    } else {
      lp.r0[b.i] += b.q * b.area_over_volume;
    }
  }
  double diag_sum = 0.0;
  long free_rows = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto ii = Eigen::Index(i);
    if (P.fixed_T[i]) {
      lp.held[i] = 1;
      continue;
    }
    const double ki = k[i];
    const auto wa = H.w(i);
    const double cx = (corr ? 2.0 * ki * G.S[2 * i] : 0.0) + wa[0];
    const double cy = (corr ? 2.0 * ki * G.S[2 * i + 1] : 0.0) + wa[1];
    double d0 = 0.0, r0 = 0.0;
    for (std::int64_t q = L.offset[i]; q < L.offset[i + 1]; ++q) {
      const std::int32_t j = L.index[q];
      const double kj = k[j];
      const double a =
          4.0 * ki * kj / (ki + kj) * G.lw[q] - (G.gw[2 * q] * cx + G.gw[2 * q + 1] * cy);
      const PairLink l = link(P, j);
      d0 += a;
      r0 += a * l.kap;
      if (l.sig != 0.0) A.pair(q) -= a * l.sig;
    }
    lp.d0[ii] += d0;
    lp.r0[ii] += r0;
    diag_sum += lp.d0[ii] + H.C_app[i] / dt;
    ++free_rows;
  }
  lp.dscale = free_rows > 0 ? diag_sum / double(free_rows) : 1.0;
  A.save_values();
  return lp;
}

// The residual and capacities at T^n: the enthalpy change is 0 there and the capacities are the
// kernel's (properties() at T^n), so no material is evaluated.
void residual_at_start(const SpMatRow& off, const LinearPart& lp, const Eigen::VectorXd& Tn,
                       const std::vector<double>& C_app, Eigen::VectorXd& F, Eigen::VectorXd& C) {
  F = off * Tn;
  for (Eigen::Index i = 0; i < Tn.size(); ++i) {
    const bool held = lp.held[std::size_t(i)];
    F[i] = held ? 0.0 : F[i] + lp.d0[i] * Tn[i] - lp.r0[i];
    C[i] = held ? 0.0 : C_app[std::size_t(i)];
  }
}

}  // namespace

bool implicit_heat_step(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                        HeatKernel<2>& H, double dt, const ImplicitHeatOptions& o,
                        ImplicitHeatCounters& c, ImplicitHeatWorkspace& w) {
  const std::size_t n = P.n_real;
  const auto nn = Eigen::Index(n);
  const auto& mats = H.materials();
  const EigenOneThread serial;  // the residuals' products
  const LinearPart lp = assemble(P, L, G, H, dt, w);
  PairSystem& A = w.system;
  const SpMatRow& off = A.matrix();  // Off until a Newton iteration adds the diagonal
  const std::vector<double> Tn(P.T.begin(), P.T.begin() + std::int64_t(n));
  Eigen::VectorXd Tk(nn), Ft(nn), Cd(nn), Ct(nn);
  for (std::size_t i = 0; i < n; ++i) Tk[Eigen::Index(i)] = Tn[i];

  // residual at T (W/m^3) and the apparent capacities there; A must hold Off
  auto residual = [&](const Eigen::VectorXd& Tv, Eigen::VectorXd& F, Eigen::VectorXd& C) {
    F = off * Tv;
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      const auto ii = Eigen::Index(i);
      if (lp.held[i]) {
        F[ii] = 0.0;
        C[ii] = 0.0;
        continue;
      }
      const HeatMaterial& M = mats[P.material[i]];
      F[ii] += M.enthalpy_change(Tn[i], Tv[ii]) / dt + lp.d0[ii] * Tv[ii] - lp.r0[ii];
      C[ii] = M.eval(Tv[ii]).C_app;
    }
  };

  Eigen::VectorXd F;
  residual_at_start(off, lp, Tk, H.C_app, F, Cd);
  double fnorm = F.norm();
  bool converged = false;
  for (int it = 0; it < o.max_iterations; ++it) {
    for (std::size_t i = 0; i < n; ++i)
      A.diagonal(i) += lp.held[i] ? lp.dscale : Cd[Eigen::Index(i)] / dt + lp.d0[Eigen::Index(i)];
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nn);
    Eigen::VectorXd d;
    try {
      d = A.solve(o.linear_solver, -F, zero, o.linear_tolerance, it == 0, c.linear,
                  "the implicit heat system", "");
    } catch (const std::runtime_error& e) {
      c.last_failure = e.what();
      break;  // the caller splits the step
    }
    A.restore_values();
    ++c.newton_iterations;
    const double dmax = d.cwiseAbs().maxCoeff();
    if (dmax < o.newton_tol_K) {  // the full correction, without a line search
      Tk += d;
      converged = Tk.allFinite();
      if (converged) c.newton_max = std::max(c.newton_max, long(it + 1));
      break;
    }
    // backtracking on |F|: the capacity jumps across the freezing band
    double alpha = 1.0;
    Eigen::VectorXd Tt = Tk + d;
    residual(Tt, Ft, Ct);
    for (int cut = 0; cut < 12 && Ft.norm() > (1.0 - 1e-4 * alpha) * fnorm; ++cut) {
      alpha *= 0.5;
      Tt = Tk + alpha * d;
      residual(Tt, Ft, Ct);
      ++c.line_search_cuts;
    }
    Tk = Tt;
    if (!Tk.allFinite()) break;
    std::swap(F, Ft);
    std::swap(Cd, Ct);
    fnorm = F.norm();
  }
  if (!converged) {
    if (c.last_failure.empty())
      c.last_failure = "no convergence in " + std::to_string(o.max_iterations) + " iterations";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!P.fixed_T[i]) P.T[i] = Tk[Eigen::Index(i)];
  ++c.steps;
  return true;
}

void implicit_heat_advance(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                           HeatKernel<2>& H, double dt, const ImplicitHeatOptions& o,
                           ImplicitHeatCounters& c, ImplicitHeatWorkspace& w) {
  // the pieces left to do, last first; a failed piece is replaced by its two halves
  std::vector<double> todo{dt};
  while (!todo.empty()) {
    const double d = todo.back();
    todo.pop_back();
    if (implicit_heat_step(P, L, G, H, d, o, c, w)) {
      H.properties();
      continue;
    }
    if (d < dt / 256.0 * (1.0 + 1e-12))
      throw std::runtime_error(
          "the implicit heat step did not converge at dt = " + std::to_string(d) +
          " s (1/256 of the step " + std::to_string(dt) + " s): " + c.last_failure);
    ++c.splits;
    todo.push_back(0.5 * d);
    todo.push_back(0.5 * d);
  }
}

}  // namespace casmf::sph
