#include "casmf/sph/hydraulic.hpp"

#include <algorithm>

namespace casmf::sph {

HydraulicKernel::HydraulicKernel(Particles<2>& P, const NeighbourList& L, const PairGeometry<2>& G,
                                 const CubicSpline<2>& K, const std::vector<HeatMaterial>& mats,
                                 const HydraulicSpec& spec, std::vector<std::uint8_t> mirror_mode,
                                 std::vector<double> drained_pl, std::vector<std::uint8_t> ponding)
    : pl(P.pl),
      k(P.k),
      frozen(P.frozen),
      P_(P),
      L_(L),
      G_(G),
      K_(K),
      mats_(mats),
      s_(spec),
      mode_(std::move(mirror_mode)),
      ponding_(std::move(ponding)),
      drained_pl_(std::move(drained_pl)) {
  const std::size_t N = P.size();
  P.allocate_hydraulic();
  fixed.assign(N, 0);
  Sr_.assign(N, 1.0);
  phase_rate.assign(P.n_real, 0.0);
  q_darcy.assign(2 * P.n_real, 0.0);  // never resized: the heat kernel may hold its address
  for (std::size_t m = 0; m < s_.materials.size(); ++m)
    laws_.push_back(make_permeability(s_.materials[m], mats_[m].porosity));
  const double gw = s_.gamma_w();
  for (std::size_t i = 0; i < N; ++i) {
    const double y = P.x[1][i];
    pl[i] = s_.water_table ? gw * (s_.water_table_y - y) + s_.pl0 : s_.pl0;
  }
  apply_mirrors(pl);
  pl_prev = pl;
  pl_init = pl;
}

void HydraulicKernel::apply_mirrors(std::vector<double>& p) const {
  const double gh = s_.head_gamma();
  for (std::size_t i = P_.n_real; i < P_.size(); ++i) {
    const std::int32_t src = P_.source[i];
    if (mode_[i] == 2)
      p[i] = 2.0 * drained_pl_[i] - p[src];
    else
      p[i] = p[src] + gh * (P_.x[1][src] - P_.x[1][i]);
  }
}

void HydraulicKernel::update_state(const std::vector<double>& T, const std::vector<double>& Sr) {
  const std::size_t N = P_.size();
  for (std::size_t i = 0; i < N; ++i) {
    const HeatMaterial& M = mats_[P_.material[i]];
    const double Tf = M.has_curve ? M.curve.cc.Tf : -INFINITY;
    frozen[i] = T[i] < Tf - s_.dT_tol ? 1 : 0;  // the one frozen/thawed predicate
    Sr_[i] = Sr[i];
    const int mat = P_.material[i];
    k[i] = laws_[mat]->evaluate(Sr[i], s_.materials[mat].void_ratio, frozen[i] != 0).k;
    if (i < P_.n_real && ponding_[i]) {
      fixed[i] = frozen[i] ? 0 : 1;
      if (fixed[i]) pl[i] = s_.gamma_w() * s_.ponding_head;
    }
  }
  apply_mirrors(pl);
}

void HydraulicKernel::set_phase_change(const std::vector<double>& Sr_old,
                                       const std::vector<double>& Sr_new,
                                       const std::vector<std::uint8_t>& frozen_old, double dt) {
  for (std::size_t i = 0; i < P_.n_real; ++i) {
    const HeatMaterial& M = mats_[P_.material[i]];
    const double eta = M.mixture ? M.props.rho_i / M.props.rho_l : 1.0;
    phase_rate[i] = (frozen[i] || frozen_old[i])
                        ? M.porosity * (1.0 - eta) * (Sr_new[i] - Sr_old[i]) / dt
                        : 0.0;
  }
}

double HydraulicKernel::storage(std::size_t i) const {
  const double n = mats_[P_.material[i]].porosity;
  double C = s_.Kl > 0.0 ? n * Sr_[i] / s_.Kl : 0.0;
  if (s_.negative_pressure_stabilisation && pl[i] < 0.0) C += s_.Cs_u;
  return C;
}

double HydraulicKernel::source(std::size_t i) const {
  double s = -phase_rate[i];
  if (div_vs) {
    const HeatMaterial& M = mats_[P_.material[i]];
    const double eta = M.mixture ? M.props.rho_i / M.props.rho_l : 1.0;
    const double f = frozen[i] ? Sr_[i] + eta * (1.0 - Sr_[i]) : 1.0;
    s -= f * div_vs[i];
  }
  return s;
}

void HydraulicKernel::pairs(std::size_t i, const std::vector<double>& p, double& sumA, double& num,
                            double& E, double* bA, double* bphi) const {
  const double gw = s_.head_gamma();  // the elevation term of the head (0: excess pressure)
  const double ki = k[i], yi = P_.x[1][i], phi_i = p[i] + gw * yi;
  double g0 = 0.0, g1 = 0.0, ba = 0.0, bp = 0.0;
  sumA = num = 0.0;
  for (std::int64_t q = L_.offset[i]; q < L_.offset[i + 1]; ++q) {
    const std::int32_t j = L_.index[q];
    if (s_.thaw_front_impermeable && frozen[i] != frozen[j]) continue;  // T-e
    const double kj = k[j];
    const double A = ki + kj > 0.0 ? 4.0 * ki * kj / (ki + kj) * G_.lw[q] : 0.0;
    const double phi_j = p[j] + gw * P_.x[1][j];
    sumA += A;
    num += A * (phi_j - gw * yi);
    g0 += (phi_j - phi_i) * G_.gw[2 * q];
    g1 += (phi_j - phi_i) * G_.gw[2 * q + 1];
    if (bA && (std::size_t(j) >= P_.n_real ? mode_[j] == 2 : fixed[j] != 0)) {
      ba += A;
      bp += A * phi_j;
    }
  }
  E = 2.0 * ki * (g0 * G_.S[2 * i] + g1 * G_.S[2 * i + 1]);
  if (bA) {
    *bA = ba;
    *bphi = bp;
  }
}

double HydraulicKernel::explicit_limit(double h) const {
  double dt = INFINITY;
  const double gw = s_.gamma_w();
  for (std::size_t i = 0; i < P_.n_real; ++i)
    if (!fixed[i] && k[i] > 0.0) dt = std::min(dt, storage(i) * gw * h * h / k[i]);
  return s_.cfl * dt;
}

void HydraulicKernel::explicit_step(double dt) {
  const std::size_t n = P_.n_real;
  const double gw = s_.gamma_w();
  work_.assign(n, 0.0);
  double inflow = 0.0, stored = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : inflow, stored) if (std::int64_t(n) > \
                                                                       parallel_threshold)
  for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
    if (fixed[i]) {
      work_[i] = pl[i];
      continue;
    }
    double sumA, num, E, ba, bp;
    pairs(std::size_t(i), pl, sumA, num, E, &ba, &bp);
    const double rhs = num - sumA * pl[i] - E + gw * source(std::size_t(i));
    const double C = storage(std::size_t(i));
    work_[i] = pl[i] + dt * rhs / (gw * C);
    inflow += P_.V[i] * (bp - ba * (pl[i] + s_.head_gamma() * P_.x[1][i])) / gw * dt;
    stored += P_.V[i] * C * (work_[i] - pl[i]);
  }
  inflow_volume += inflow;
  stored_volume += stored;
  pl_prev = pl;
  for (std::size_t i = 0; i < n; ++i) pl[i] = work_[i];
  apply_mirrors(pl);
  ++sweeps_done;
}

void HydraulicKernel::tpi_step(double dt) {
  const std::size_t n = P_.n_real, N = P_.size();
  const double gw = s_.gamma_w(), a = s_.alpha;
  const std::vector<double> p_old(pl.begin(), pl.begin() + n);
  const int sweeps = std::max(1, s_.sweeps);
  work_.assign(n, 0.0);
  star_.assign(N, 0.0);
  double inflow = 0.0;
  for (int sw = 0; sw < sweeps; ++sw) {
    for (std::size_t i = 0; i < n; ++i)
      star_[i] = fixed[i] ? pl[i] : pl[i] + a * (pl[i] - pl_prev[i]);
    apply_mirrors(star_);
    const bool last = sw + 1 == sweeps;
    double fl = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : fl) if (std::int64_t(n) > \
                                                                   parallel_threshold)
    for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
      if (fixed[i]) {
        work_[i] = pl[i];
        continue;
      }
      double sumA, num, E, ba = 0.0, bp = 0.0;
      pairs(std::size_t(i), star_, sumA, num, E, last ? &ba : nullptr, &bp);
      const double c = gw * storage(std::size_t(i)) / dt;
      // storage about p^n (consistent); the printed eq. 76 uses p*_i, which scales the storage
      // by (1 - alpha) (identical when C = 0, the paper's incompressible use)
      const double base = s_.tpi_storage_pstar ? star_[i] : p_old[i];
      const double den = sumA + c;
      work_[i] = den > 0.0 ? (num - E + gw * source(std::size_t(i)) + c * base) / den : pl[i];
      // boundary flux with the pair difference of the update, phi*_j - phi_i^{n+1}
      if (last) fl += P_.V[i] * (bp - ba * (work_[i] + s_.head_gamma() * P_.x[1][i])) / gw * dt;
    }
    if (last) inflow = fl;
    pl_prev = pl;
    for (std::size_t i = 0; i < n; ++i) pl[i] = work_[i];
    apply_mirrors(pl);
    ++sweeps_done;
  }
  inflow_volume += inflow;
  double stored = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed[i]) stored += P_.V[i] * storage(i) * (pl[i] - p_old[i]);
  stored_volume += stored;
}

void HydraulicKernel::shepard() {
  const std::size_t n = P_.n_real;
  work_.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (fixed[i]) {
      work_[i] = pl[i];
      continue;
    }
    double num = P_.V[i] * K_.W(0.0) * pl[i], den = P_.V[i] * K_.W(0.0);
    for (std::int64_t q = L_.offset[i]; q < L_.offset[i + 1]; ++q) {
      const std::int32_t j = L_.index[q];
      const double d = std::hypot(P_.x[0][j] - P_.x[0][i], P_.x[1][j] - P_.x[1][i]);
      const double w = P_.V[j] * K_.W(d);
      num += w * pl[j];
      den += w;
    }
    work_[i] = num / den;
  }
  for (std::size_t i = 0; i < n; ++i) pl[i] = work_[i];
  apply_mirrors(pl);
  pl_prev = pl;  // docs/sph-model.md section 6.5: p^{n-1} = p^n after every filtering
}

void HydraulicKernel::darcy_flux() {
  const std::size_t N = P_.size(), n = P_.n_real;
  const double gh = s_.head_gamma(), gw = s_.gamma_w();
  work_.resize(N);
  for (std::size_t i = 0; i < N; ++i) work_[i] = pl[i] + gh * P_.x[1][i];
#pragma omp parallel for schedule(static) if (std::int64_t(n) > parallel_threshold)
  for (std::int64_t i = 0; i < std::int64_t(n); ++i) {
    const auto g = gradient<2>(L_, G_, work_, std::size_t(i));
    q_darcy[2 * i] = -k[i] / gw * g[0];
    q_darcy[2 * i + 1] = -k[i] / gw * g[1];
  }
}

double HydraulicKernel::water_mass(const std::vector<double>& Sr) const {
  double m = 0.0;
  for (std::size_t i = 0; i < P_.n_real; ++i) {
    const HeatMaterial& M = mats_[P_.material[i]];
    const double rl = M.props.rho_l, ri = M.props.rho_i, nn = M.porosity;
    m += P_.V[i] * nn * (rl * Sr[i] + ri * (1.0 - Sr[i]));
  }
  return m + s_.rho_l * stored_volume;
}

}  // namespace casmf::sph
