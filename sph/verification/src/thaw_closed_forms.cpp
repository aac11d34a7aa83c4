// Closed forms of the thaw mechanism; the equations and their derivations are in
// docs/thaw-mechanism.md (sections 2-5).
#include "casmf/sph/verification/thaw_closed_forms.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace casmf::sph::verification {

namespace {

constexpr double kPi = std::numbers::pi;
const double kSqrtPi = std::sqrt(kPi);

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("thaw closed forms: " + what);
}

void check_column(const ThawColumn& c) {
  require(std::isfinite(c.Ts) && std::isfinite(c.Ti) && std::isfinite(c.Tf),
          "temperatures Ts, Ti, Tf must be finite (degC or K)");
  require(c.Ts > c.Tf, "Ts must be above Tf (the surface thaws the column)");
  require(c.Ti <= c.Tf, "Ti must be at or below Tf (the column starts frozen)");
  require(c.lambda_thawed > 0 && c.lambda_frozen > 0,
          "lambda_thawed and lambda_frozen must be > 0 (W/m/K)");
  require(c.C_thawed > 0 && c.C_frozen > 0, "C_thawed and C_frozen must be > 0 (J/m^3/K)");
  require(c.L_v > 0, "L_v must be > 0 (J/m^3, latent heat per unit volume of soil)");
}

// exp(-a^2) / erfc(a), accurate where erfc underflows (asymptotic series beyond a = 25).
double exp_over_erfc(double a) {
  if (a < 25.0) return std::exp(-a * a) / std::erfc(a);
  const double a2 = a * a;
  return kSqrtPi * a / (1.0 - 0.5 / a2 + 0.75 / (a2 * a2) - 1.875 / (a2 * a2 * a2));
}

// Heat flux terms of the Stefan condition, times sqrt(t) (W s^0.5 / m^2), and their slopes.
struct FrontFluxes {
  double in_thawed, out_frozen;      // into the front from above, away from it below
  double d_in_thawed, d_out_frozen;  // d / d alpha
};

FrontFluxes front_fluxes(const ThawColumn& c, double alpha) {
  const double kt = c.lambda_thawed / c.C_thawed, kf = c.lambda_frozen / c.C_frozen;
  const double at = alpha / (2.0 * std::sqrt(kt)), af = alpha / (2.0 * std::sqrt(kf));
  const double et = std::sqrt(c.lambda_thawed * c.C_thawed) * (c.Ts - c.Tf) / kSqrtPi;
  const double ef = std::sqrt(c.lambda_frozen * c.C_frozen) * (c.Tf - c.Ti) / kSqrtPi;
  FrontFluxes f{};
  // thawed side: e(a) = exp(-a^2)/erf(a); de/da = -2a e - (2/sqrt(pi)) exp(-2a^2)/erf^2
  const double ea = std::exp(-at * at), er = std::erf(at);
  f.in_thawed = et * ea / er;
  f.d_in_thawed =
      et * (-2.0 * at * ea / er - 2.0 / kSqrtPi * ea * ea / (er * er)) / (2.0 * std::sqrt(kt));
  // frozen side: r(a) = exp(-a^2)/erfc(a); dr/da = -2a r + (2/sqrt(pi)) r^2
  const double r = exp_over_erfc(af);
  f.out_frozen = ef * r;
  f.d_out_frozen = ef * (-2.0 * af * r + 2.0 / kSqrtPi * r * r) / (2.0 * std::sqrt(kf));
  return f;
}

void check_consolidation(const ThawConsolidation& s) {
  require(s.alpha > 0, "alpha must be > 0 (m/s^0.5)");
  require(s.cv > 0, "cv must be > 0 (m^2/s)");
  require(s.mv > 0, "mv must be > 0 (1/Pa)");
  require(s.gamma_buoyant >= 0, "gamma_buoyant must be >= 0 (N/m^3)");
  require(s.sigma0 >= 0, "sigma0 must be >= 0 (Pa)");
}

double mn_denominator(double R) {
  return std::erf(R) + std::exp(-R * R) / (kSqrtPi * R);
}

}  // namespace

// ---- 1. Neumann --------------------------------------------------------------------------

double neumann_thaw_residual(const ThawColumn& c, double alpha) {
  check_column(c);
  require(alpha > 0, "alpha must be > 0 (m/s^0.5)");
  const FrontFluxes f = front_fluxes(c, alpha);
  return 0.5 * c.L_v * alpha - f.in_thawed + f.out_frozen;
}

double neumann_thaw_residual_slope(const ThawColumn& c, double alpha) {
  check_column(c);
  require(alpha > 0, "alpha must be > 0 (m/s^0.5)");
  const FrontFluxes f = front_fluxes(c, alpha);
  return 0.5 * c.L_v - f.d_in_thawed + f.d_out_frozen;
}

double stefan_thaw_alpha(const ThawColumn& c) {
  check_column(c);
  return std::sqrt(2.0 * c.lambda_thawed * (c.Ts - c.Tf) / c.L_v);
}

double neumann_thaw_alpha(const ThawColumn& c) {
  // g < 0 as alpha -> 0 (the thawed flux grows as 1/alpha), g increasing: grow the bracket.
  double hi = stefan_thaw_alpha(c);
  while (neumann_thaw_residual(c, hi) < 0.0) hi *= 2.0;
  double lo = hi;
  while (neumann_thaw_residual(c, lo) > 0.0) lo *= 0.5;
  for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
    const double m = 0.5 * (lo + hi);
    (neumann_thaw_residual(c, m) > 0.0 ? hi : lo) = m;
  }
  return 0.5 * (lo + hi);
}

double neumann_thaw_alpha_newton(const ThawColumn& c) {
  double a = stefan_thaw_alpha(c);
  for (int it = 0; it < 100; ++it) {
    const double step = neumann_thaw_residual(c, a) / neumann_thaw_residual_slope(c, a);
    double next = a - step;
    if (next <= 0.0) next = 0.5 * a;  // keep alpha positive
    if (std::abs(next - a) <= 1e-15 * a) return next;
    a = next;
  }
  throw std::runtime_error("neumann_thaw_alpha_newton: no convergence in 100 iterations");
}

double neumann_thaw_temperature(const ThawColumn& c, double alpha, double x, double t) {
  check_column(c);
  require(alpha > 0 && x >= 0 && t > 0, "need alpha > 0, x >= 0 (m), t > 0 (s)");
  const double kt = c.lambda_thawed / c.C_thawed, kf = c.lambda_frozen / c.C_frozen;
  if (x < alpha * std::sqrt(t)) {
    const double at = alpha / (2.0 * std::sqrt(kt));
    return c.Ts - (c.Ts - c.Tf) * std::erf(x / (2.0 * std::sqrt(kt * t))) / std::erf(at);
  }
  const double af = alpha / (2.0 * std::sqrt(kf));
  return c.Ti + (c.Tf - c.Ti) * std::erfc(x / (2.0 * std::sqrt(kf * t))) / std::erfc(af);
}

// ---- 2. Morgenstern-Nixon ------------------------------------------------------------------

double consolidation_coefficient(double k, double mv, double gamma_w, double storage) {
  require(k > 0, "k must be > 0 (m/s)");
  require(mv > 0, "mv must be > 0 (1/Pa)");
  require(gamma_w > 0, "gamma_w must be > 0 (N/m^3)");
  require(storage >= 0, "storage must be >= 0 (1/Pa)");
  return k / ((mv + storage) * gamma_w);
}

double thaw_consolidation_ratio(double alpha, double cv) {
  require(alpha > 0, "alpha must be > 0 (m/s^0.5)");
  require(cv > 0, "cv must be > 0 (m^2/s)");
  return alpha / (2.0 * std::sqrt(cv));
}

double ThawConsolidation::R() const {
  check_consolidation(*this);
  return thaw_consolidation_ratio(alpha, cv);
}

double ThawConsolidation::front(double t) const {
  check_consolidation(*this);
  require(t >= 0, "t must be >= 0 (s)");
  return alpha * std::sqrt(t);
}

double ThawConsolidation::normalised_front_pressure() const {
  const double r = R();
  return 1.0 / (1.0 + 1.0 / (2.0 * r * r));
}

double ThawConsolidation::excess_pore_pressure(double x, double t) const {
  const double r = R();
  require(t > 0 && x >= 0, "need t > 0 (s) and x >= 0 (m)");
  if (x > front(t)) return 0.0;
  double u = gamma_buoyant * x * normalised_front_pressure();
  if (sigma0 > 0) u -= sigma0 * std::erf(x / (2.0 * std::sqrt(cv * t))) / mn_denominator(r);
  return u;
}

double ThawConsolidation::front_pore_pressure(double t) const {
  return excess_pore_pressure(front(t), t);
}

double ThawConsolidation::effective_stress(double x, double t) const {
  return gamma_buoyant * x - excess_pore_pressure(x, t);
}

double ThawConsolidation::settlement(double t) const {
  const double r = R(), X = front(t);
  double s = gamma_buoyant * X * X / (2.0 * (1.0 + 2.0 * r * r));
  if (sigma0 > 0) s -= sigma0 * X / (kSqrtPi * r * mn_denominator(r));
  return mv * s;
}

double ThawConsolidation::settlement_rate(double t) const {
  const double r = R();
  require(t > 0, "t must be > 0 (s)");
  double v = gamma_buoyant * alpha * alpha / (2.0 * (1.0 + 2.0 * r * r));
  if (sigma0 > 0) v -= sigma0 * alpha / (2.0 * std::sqrt(t) * kSqrtPi * r * mn_denominator(r));
  return mv * v;
}

double ThawConsolidation::drained_settlement(double t) const {
  const double X = front(t);
  return mv * (0.5 * gamma_buoyant * X * X - sigma0 * X);
}

double ThawConsolidation::degree_of_consolidation(double t) const {
  const double d = drained_settlement(t);
  if (!(d > 0))
    throw std::domain_error(
        "degree_of_consolidation: the drained settlement is not positive (the thawed layer is "
        "thinner than 2 sigma0 / gamma')");
  return settlement(t) / d;
}

// ---- 3. Infinite slope ---------------------------------------------------------------------

double fs_dry(double tan_phi, double tan_beta) {
  require(tan_phi > 0, "tan_phi must be > 0");
  require(tan_beta > 0 && std::isfinite(tan_beta), "tan_beta must be > 0 and finite");
  return tan_phi / tan_beta;
}

double fs_drained_seepage(double gamma_buoyant, double gamma_sat, double tan_phi, double tan_beta) {
  require(gamma_sat > 0, "gamma_sat must be > 0 (N/m^3)");
  require(gamma_buoyant > 0 && gamma_buoyant < gamma_sat,
          "gamma_buoyant must be in (0, gamma_sat) (N/m^3)");
  return gamma_buoyant / gamma_sat * fs_dry(tan_phi, tan_beta);
}

double fs_thawing_slope(double gamma_buoyant, double gamma_sat, double tan_phi, double tan_beta,
                        double R) {
  require(R >= 0 && std::isfinite(R), "R must be >= 0 and finite");
  return fs_drained_seepage(gamma_buoyant, gamma_sat, tan_phi, tan_beta) / (1.0 + 2.0 * R * R);
}

double transition_tan_beta(double gamma_buoyant, double gamma_sat, double tan_phi, double R,
                           double target_fs) {
  require(target_fs > 0, "target_fs must be > 0");
  // FS is proportional to 1 / tan beta: FS(tan beta = 1) / target is the answer.
  return fs_thawing_slope(gamma_buoyant, gamma_sat, tan_phi, 1.0, R) / target_fs;
}

// ---- 4. phi' from M ------------------------------------------------------------------------

double sin_phi_triaxial_compression(double M) {
  require(M > 0, "M must be > 0");
  return 3.0 * M / (6.0 + M);
}

double sin_phi_triaxial_extension(double M) {
  require(M > 0 && M < 1.5, "M must be in (0, 1.5) for a frictional extension state");
  return 3.0 * M / (6.0 - M);
}

double sin_phi_plane_strain(double M) {
  require(M > 0 && M < std::sqrt(3.0), "M must be in (0, sqrt 3) for plane strain");
  return M / std::sqrt(3.0);
}

double tan_phi_simple_shear(double M) {
  require(M > 0, "M must be > 0");
  return M / std::sqrt(3.0);
}

double tan_phi_lower_bound(double M) {
  require(M > 0 && M < 1.5, "M must be in (0, 1.5) for a bounded obliquity");
  return M / std::sqrt(3.0 - 4.0 * M * M / 3.0);
}

double tan_from_sin(double s) {
  require(s > -1 && s < 1, "sin must be in (-1, 1)");
  return s / std::sqrt(1.0 - s * s);
}

double stress_ratio_q_over_p(double s1, double s2, double s3) {
  const double p = (s1 + s2 + s3) / 3.0;
  require(p > 0, "the mean stress must be > 0 (compression-positive)");
  const double q =
      std::sqrt(0.5 * ((s1 - s2) * (s1 - s2) + (s2 - s3) * (s2 - s3) + (s3 - s1) * (s3 - s1)));
  return q / p;
}

}  // namespace casmf::sph::verification
