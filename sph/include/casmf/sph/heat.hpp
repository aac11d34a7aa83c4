// The heat kernel: one gather over particle pairs giving the energy rate (W/m^3) of each real
// particle,
//   rate_i = div(lambda grad T)_i - (rho c)_adv q_w . grad T_i + D_T,i + sources_i,
// (docs/sph-model.md sections 3.1 and 13: the paper's printed diffusion sign is wrong). Temperature
// then follows from C_app dT/dt = rate (apparent heat capacity) or de/dt = rate (enthalpy form).
#pragma once
#include <array>
#include <cmath>
#include <vector>

#include "casmf/sph/heat_material.hpp"
#include "casmf/sph/operators.hpp"

namespace casmf::sph {

template <int D>
struct HeatOptions {
  bool first_order_correction = true;  // eq. 53's gradient term (off for the symmetric form)
  bool advection = false;
  std::array<double, D> q{};      // Darcy flux (m/s), or seepage velocity if seepage_velocity
  bool seepage_velocity = false;  // multiply q by n Sr per particle (docs/sph-model.md section 3.5)
  // per real particle the computed Darcy flux (D values each, m/s; the water kernel's q_darcy,
  // docs/sph-model.md section 3.6) in place of q; null: the prescribed q
  const double* q_field = nullptr;
  bool stabilise = false;  // D_T of eqs. 71-74
  double delta0 = 0.1;
  double h = 0.0, dx = 0.0;
};

// Boundary heat inputs on the first particle layer of a face: q (W/m^2, into the body), or
// Robin q = h_c (T_env - T); area_over_volume = face area carried by the particle / its volume.
// depth > 0: the face lies that far from the particle, conducted at the particle's lambda in
// series with 1/h_c (the detected free surface; docs/sph-scenes.md).
struct HeatSource {
  std::int32_t i = 0;
  double area_over_volume = 0.0;
  bool robin = false;
  double q = 0.0, h_c = 0.0, T_env = 0.0;
  double depth = 0.0;
  double h_eff(double lambda) const { return h_c / (1.0 + h_c * depth / lambda); }
};

template <int D>
class HeatKernel {
 public:
  HeatKernel(Particles<D>& P, const NeighbourList& L, const PairGeometry<D>& G,
             const std::vector<HeatMaterial>& mats, HeatOptions<D> opt,
             std::vector<HeatSource> sources)
      : C_eff(P.C_eff),
        C_app(P.C_app),
        Sr(P.Sr),
        P_(P),
        L_(L),
        G_(G),
        mats_(mats),
        o_(opt),
        src_(std::move(sources)) {
    P.allocate_heat_properties();
    grad.assign(D * L.rows(), 0.0);
  }
  const HeatOptions<D>& options() const { return o_; }
  // advect with the per-particle Darcy flux q_field (D values per real particle, m/s)
  void set_flux_field(const double* q_field) { o_.q_field = q_field; }
  const std::vector<HeatSource>& sources() const { return src_; }
  const std::vector<HeatMaterial>& materials() const { return mats_; }

  // Copies real values onto mirrors, then evaluates lambda, C_eff, C_app on every particle.
  void properties() {
    const std::size_t N = P_.size();
    auto& T = P_.T;
#pragma omp parallel for schedule(static) if (std::int64_t(N) > parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(N); ++i) {
      if (P_.kind[i] == Kind::mirror)
        T[i] = P_.mirror_sign[i] * T[P_.source[i]] + P_.mirror_offset[i];
      const HeatState s = mats_[P_.material[i]].eval(T[i]);
      P_.lambda[i] = s.lambda;
      C_eff[i] = s.C_eff;
      C_app[i] = s.C_app;
      Sr[i] = s.Sr;
    }
  }

  // Advective coefficient vector (rho c)_adv q_w at particle i (W/m^2/K).
  std::array<double, D> w(std::size_t i) const {
    std::array<double, D> a{};
    if (!o_.advection) return a;
    const HeatMaterial& M = mats_[P_.material[i]];
    if (o_.q_field) {
      for (int m = 0; m < D; ++m) a[m] = M.rho_c_adv * o_.q_field[D * i + m];
      return a;
    }
    const double f = M.rho_c_adv * (o_.seepage_velocity ? M.porosity * Sr[i] : 1.0);
    for (int m = 0; m < D; ++m) a[m] = f * o_.q[m];
    return a;
  }

  // Energy rate (W/m^3) on rows [0, L.rows()); properties() must have been called.
  void rate(std::vector<double>& r) {
    const std::size_t rows = L_.rows();
    r.resize(rows);
    const double* T = P_.T.data();
    const double* k = P_.lambda.data();
    const bool need_grad_j = o_.stabilise;
    if (need_grad_j) {
#pragma omp parallel for schedule(static) if (std::int64_t(rows) > parallel_threshold)
      for (std::int64_t i = 0; i < std::int64_t(rows); ++i) {
        const auto g = gradient<D>(L_, G_, P_.T, std::size_t(i));
        for (int m = 0; m < D; ++m) grad[D * i + m] = g[m];
      }
    }
#pragma omp parallel for schedule(static) if (std::int64_t(rows) > parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(rows); ++i) {
      if (P_.fixed_T[i]) {
        r[i] = 0.0;
        continue;
      }
      const double Ti = T[i], ki = k[i];
      double s = 0.0;
      std::array<double, D> g{};
      for (std::int64_t q = L_.offset[i]; q < L_.offset[i + 1]; ++q) {
        const std::int32_t j = L_.index[q];
        const double dT = T[j] - Ti;
        const double kj = k[j];
        s += (4.0 * ki * kj / (ki + kj)) * dT * G_.lw[q];
        for (int m = 0; m < D; ++m) g[m] += dT * G_.gw[D * q + m];
      }
      if (o_.first_order_correction)
        for (int m = 0; m < D; ++m) s -= 2.0 * ki * g[m] * G_.S[D * i + m];
      if (o_.advection) {
        const auto a = w(std::size_t(i));
        double adv = 0.0, wn = 0.0;
        for (int m = 0; m < D; ++m) {
          adv += a[m] * g[m];
          wn += a[m] * a[m];
        }
        s -= adv;
        if (o_.stabilise && wn > 0.0) s += std::sqrt(wn) * stabilising(std::size_t(i), wn, ki);
      }
      r[i] = s;
    }
    for (const HeatSource& b : src_) {
      if (P_.fixed_T[b.i]) continue;
      const double q = b.robin ? b.h_eff(P_.lambda[b.i]) * (b.T_env - T[b.i]) : b.q;
      r[b.i] += q * b.area_over_volume;
    }
  }

  // the store's heat-property block (Particles::C_eff, C_app, Sr), borrowed
  std::vector<double>&C_eff, &C_app, &Sr;
  std::vector<double> grad;  // corrected temperature gradient of each row (with stabilise)

 private:
  // delta h sum_j V_j Psi_ij . grad^W_ij (eqs. 71-74), to be multiplied by |w|. Decision: the
  // printed D_T lacks a speed; like the sound speed of delta-SPH, the advective coefficient |w|
  // makes it an energy rate. Boundary neighbours take grad T_j = grad T_i.
  double stabilising(std::size_t i, double wn2, double ki) const {
    const double Pe = std::sqrt(wn2) * o_.dx / ki;
    const double f = Pe < 1e-3 ? Pe / 3.0 : 1.0 / std::tanh(Pe) - 1.0 / Pe;
    const double delta = o_.delta0 * f;
    const double* T = P_.T.data();
    const std::size_t rows = L_.rows();
    double s = 0.0;
    for (std::int64_t q = L_.offset[i]; q < L_.offset[i + 1]; ++q) {
      const std::int32_t j = L_.index[q];
      double psi_g = 2.0 * (T[j] - T[i]) * G_.vf[q];  // 2 dT r_ji . gradW / |r|^2 (times V_j)
      for (int m = 0; m < D; ++m) {
        const double gj = std::size_t(j) < rows ? grad[D * j + m] : grad[D * i + m];
        psi_g -= (grad[D * i + m] + gj) * G_.gw[D * q + m];
      }
      s += psi_g;
    }
    return delta * o_.h * s;
  }

  Particles<D>& P_;
  const NeighbourList& L_;
  const PairGeometry<D>& G_;
  const std::vector<HeatMaterial>& mats_;
  HeatOptions<D> o_;
  std::vector<HeatSource> src_;
};

}  // namespace casmf::sph
