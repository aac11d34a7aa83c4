// The momentum equation of the solid in mass form (docs/sph-model.md section 7.1): the pair loop
// over the free particles with the artificial viscosity, the artificial stress and the damping.
#include <omp.h>

#include <cmath>

#include "casmf/sph/mechanics.hpp"
#include "casmf/sph/simulation.hpp"

namespace casmf::sph {

namespace {

// What the momentum pair loop reads of a particle, packed (one or two cache lines a neighbour
// instead of ten): position, velocity, density, mass, S = total sigma / rho^2 (xx, yy, xy) and
// the artificial stress R (Gray, Monaghan & Swift 2001), over rho^2 already.
struct MomentumNb {
  double x, y, vx, vy, rho, m;
  std::array<double, 3> S, R;
};

// The artificial stress -eps times the tensile principal stresses of S, rotated back.
std::array<double, 3> artificial_stress(const std::array<double, 3>& S, double eps) {
  const double sxx = S[0], syy = S[1], sxy = S[2];
  const double th = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const double c = std::cos(th), s = std::sin(th);
  const double a = c * c * sxx + 2 * c * s * sxy + s * s * syy;
  const double b = s * s * sxx - 2 * c * s * sxy + c * c * syy;
  const double ra = a > 0.0 ? -eps * a : 0.0;
  const double rb = b > 0.0 ? -eps * b : 0.0;
  return {c * c * ra + s * s * rb, s * s * ra + c * c * rb, c * s * (ra - rb)};
}

std::vector<MomentumNb> pack_momentum(const Particles<2>& P, const MechFields& F, double eps) {
  const std::size_t N = P.size();
  std::vector<MomentumNb> pk(N);
  for (std::size_t i = 0; i < N; ++i) {
    MomentumNb& p = pk[i];
    p = {P.x[0][i], P.x[1][i], F.v[0][i], F.v[1][i], F.rho[i], F.m[i], {}, {0.0, 0.0, 0.0}};
    const double ir2 = 1.0 / (F.rho[i] * F.rho[i]);
    const Vec6& sg = F.state[i].sig;
    // total stress sigma = sigma* - Sr pl I
    const double spl = F.Sr[i] * F.pl[i];
    p.S = {(sg[0] - spl) * ir2, (sg[1] - spl) * ir2, sg[3] * ir2};
    if (eps > 0.0) p.R = artificial_stress(p.S, eps);
  }
  return pk;
}

}  // namespace

// Momentum in mass form (docs/sph-model.md section 7.1) for the free particles.
void Mechanics::momentum() {
  const double t0 = omp_get_wtime();
  const Particles<2>& P = m_.P();
  const CubicSpline<2>& K = m_.kernel;
  const std::size_t N = P.size();
  const double h = m_.h, r2 = K.support() * K.support();
  const double n_exp = spec_.n_stress > 0.0 ? spec_.n_stress : K.W(0.0) / W_dx_;
  const std::vector<MomentumNb> pk = pack_momentum(P, F_, spec_.eps_stress);
  const double cd = eta_ * c_max_ / h;  // eta_d sqrt(E / (rho h^2))
  const double alpha = spec_.alpha_visc, beta = spec_.beta_visc, cbar = c_max_;
#pragma omp parallel for schedule(static) if (std::int64_t(N) > parallel_threshold)
  for (std::int64_t ii = 0; ii < std::int64_t(N); ++ii) {
    const std::size_t i = std::size_t(ii);
    if (F_.mode[i] != MechMode::free) {
      F_.a[0][i] = F_.a[1][i] = 0.0;
      continue;
    }
    const MomentumNb& pi = pk[i];
    const auto &Si = pi.S, &Ri = pi.R;
    double ax = 0.0, ay = 0.0;
    for (std::int64_t k = nbr_.offset[i]; k < nbr_.offset[i + 1]; ++k) {
      const MomentumNb& pj = pk[std::size_t(nbr_.index[k])];
      const auto &Sj = pj.S, &Rj = pj.R;
      const double rx = pi.x - pj.x, ry = pi.y - pj.y;  // x_ij
      const double d2 = rx * rx + ry * ry;
      if (d2 >= r2) continue;
      const double d = std::sqrt(d2);
      const double f = K.dWdr(d) / d;  // grad_i W_ij = f x_ij
      double txx = Si[0] + Sj[0], tyy = Si[1] + Sj[1], txy = Si[2] + Sj[2];
      const double vx = pi.vx - pj.vx, vy = pi.vy - pj.vy;
      const double vr = vx * rx + vy * ry;
      // the linear term on receding pairs too (docs/sph-model.md section 8.1): it is the only
      // damping of the hourglass mode the corrected velocity gradient does not see
      if (alpha > 0.0 || (vr < 0.0 && beta > 0.0)) {
        const double mu = h * vr / (d2 + 0.01 * h * h);
        const double Pi =
            (-alpha * cbar * mu + (vr < 0.0 ? beta * mu * mu : 0.0)) / (0.5 * (pi.rho + pj.rho));
        txx -= Pi;
        tyy -= Pi;
      }
      // the pow is the costliest term of the pair loop: only where either particle has an
      // artificial stress (a tensile principal stress); the sum is unchanged otherwise
      const bool has_R = Ri[0] != 0.0 || Ri[1] != 0.0 || Ri[2] != 0.0 || Rj[0] != 0.0 ||
                         Rj[1] != 0.0 || Rj[2] != 0.0;
      if (spec_.eps_stress > 0.0 && has_R) {
        const double fn = std::pow(K.W(d) / W_dx_, n_exp);
        txx += fn * (Ri[0] + Rj[0]);
        tyy += fn * (Ri[1] + Rj[1]);
        txy += fn * (Ri[2] + Rj[2]);
      }
      const double mj = pj.m;
      ax += mj * (txx * rx + txy * ry) * f;
      ay += mj * (txy * rx + tyy * ry) * f;
    }
    const double cdi = damp_all_ || damped_[i] ? cd : 0.0;
    const double f[2] = {ax + spec_.gravity[0], ay + spec_.gravity[1]};  // undamped, per mass
    for (int c = 0; c < 2; ++c) {
      F_.a[c][i] = f[c] - cdi * F_.v[c][i];
      if (local_damping_ > 0.0)  // Cundall's local damping: against the motion, by the force
        F_.a[c][i] -= local_damping_ * std::abs(f[c]) *
                      (F_.v[c][i] > 0.0 ? 1.0 : (F_.v[c][i] < 0.0 ? -1.0 : 0.0));
    }
  }
  T_.momentum += omp_get_wtime() - t0;
}

}  // namespace casmf::sph
