#include "casmf/sph/verification/consolidation_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace casmf::sph {

namespace {

constexpr double kPi = std::numbers::pi;

// exp(-Mm^2 T) below exp(-kCut) is dropped: with the 2/Mm weights and the Gaussian decay of
// the tail, what is left is far below 1e-12 of the initial value for any T.
constexpr double kCut = 60.0;
// The largest mode count the series may take before the images (or nothing) must be used.
constexpr int kMaxModes = 10000000;

double mode(int m) {
  return kPi * (2 * m + 1) / 2.0;
}

// Modes m < modes_for(T) carry every exp(-Mm^2 T) above exp(-kCut).
int modes_for(double T) {
  const double n = std::ceil((std::sqrt(kCut / T) / kPi) - 0.5) + 1.0;
  if (!(n < kMaxModes)) throw std::domain_error("consolidation series: time too small");
  return std::max(2, int(n));
}

// The integral of erfc from x to infinity.
double ierfc(double x) {
  return std::exp(-x * x) / std::sqrt(kPi) - x * std::erfc(x);
}

void check_elastic(double E, double nu) {
  if (!(E > 0.0) || !(nu > -1.0 && nu < 0.5))
    throw std::invalid_argument("consolidation reference: need E > 0 and -1 < nu < 0.5");
}

void check_column(double L, double k, double gamma_w) {
  if (!(L > 0.0) || !(k > 0.0) || !(gamma_w > 0.0))
    throw std::invalid_argument("consolidation reference: need L, k and gamma_w > 0");
}

}  // namespace

UnitColumn unit_column_series(double zeta, double T) {
  UnitColumn u;
  const int modes = modes_for(T);
  for (int m = 0; m < modes; ++m) {
    const double Mm = mode(m), e = std::exp(-Mm * Mm * T);
    u.f += 2.0 / Mm * std::sin(Mm * zeta) * e;
    u.F += 2.0 / (Mm * Mm) * std::cos(Mm * zeta) * e;
  }
  return u;
}

UnitColumn unit_column_images(double zeta, double T) {
  // 1 - f is the response to a unit step at zeta = 0 with a mirror at zeta = 1: images at
  // 2n + zeta and 2n + 2 - zeta with alternating signs; F follows by integrating each erfc.
  const double s = 2.0 * std::sqrt(T);
  double g = 0.0, G = 0.0, sign = 1.0;
  for (int n = 0; 2.0 * n / s < 7.0; ++n, sign = -sign) {
    const double a = (2.0 * n + zeta) / s, b = (2.0 * n + 2.0 - zeta) / s;
    g += sign * (std::erfc(a) + std::erfc(b));
    G += sign * (ierfc(a) - ierfc(b));
  }
  return {1.0 - g, (1.0 - zeta) - s * G};
}

UnitColumn unit_column(double zeta, double T) {
  if (T <= 0.0) return {zeta > 0.0 ? 1.0 : 0.0, 1.0 - zeta};
  return T < 0.01 ? unit_column_images(zeta, T) : unit_column_series(zeta, T);
}

double terzaghi_degree(double Tv) {
  return 1.0 - unit_column(0.0, Tv).F;
}

double constrained_modulus(double E, double nu) {
  return E * (1.0 - nu) / ((1.0 + nu) * (1.0 - 2.0 * nu));
}

double bulk_modulus(double E, double nu) {
  return E / (3.0 * (1.0 - 2.0 * nu));
}

// ---- Terzaghi with storage ----

Terzaghi::Terzaghi(const TerzaghiSpec& s) : s_(s) {
  check_elastic(s.E, s.nu);
  check_column(s.L, s.k, s.gamma_w);
  M_ = constrained_modulus(s.E, s.nu);
  const bool rigid_water = s.Kl == 0.0 || std::isinf(s.Kl);
  S_ = 1.0 / M_ + (rigid_water ? 0.0 : s.n / s.Kl);
}

double Terzaghi::pl(double y, double t) const {
  return B() * s_.q * unit_column(1.0 - y / s_.L, Tv(t)).f;
}

double Terzaghi::uy(double y, double t) const {
  // eps_yy = -(q - pl) / M integrated up from the fixed bottom; int_0^y pl = p0 L F(zeta).
  const double F = unit_column(1.0 - y / s_.L, Tv(t)).F;
  return (-s_.q * y + B() * s_.q * s_.L * F) / M_;
}

// ---- Thermo-elastic column ----

Thermoelastic::Thermoelastic(const ThermoelasticSpec& s) : s_(s) {
  check_elastic(s.E, s.nu);
  check_column(s.L, s.k, s.gamma_w);
  if (!(s.lambda > 0.0) || !(s.C > 0.0))
    throw std::invalid_argument("thermo-elastic reference: need lambda and C > 0");
  M_ = constrained_modulus(s.E, s.nu);
  K_ = bulk_modulus(s.E, s.nu);
  const bool rigid_water = s.Kl == 0.0 || std::isinf(s.Kl);
  S_ = 1.0 / M_ + (rigid_water ? 0.0 : s.n / s.Kl);
}

UnitColumn Thermoelastic::coupling(double zeta, double t) const {
  // Mode m of pl obeys a' = -w' a - K beta theta_m' with theta_m = dT0 (2/Mm) (1 - e^{-x}),
  // x = Mm^2 kappa t / L^2, w = Mm^2 c_v t / L^2; the forced part is K beta dT0 (2/Mm) G with
  // G = x (e^{-x} - e^{-w}) / (w - x), written on the slower exponent so it neither cancels
  // nor overflows and is x e^{-x} when c_v == kappa.
  const double L2 = s_.L * s_.L, Tk = kappa() * t / L2, Tc = c_v() * t / L2;
  UnitColumn c;
  const int modes = modes_for(std::min(Tk, Tc));
  for (int m = 0; m < modes; ++m) {
    const double Mm = mode(m), x = Mm * Mm * Tk, w = Mm * Mm * Tc;
    const double lo = std::min(x, w), d = std::abs(w - x);
    const double G = x * std::exp(-lo) * (d > 0.0 ? -std::expm1(-d) / d : 1.0);
    c.f += 2.0 / Mm * std::sin(Mm * zeta) * G;
    c.F += 2.0 / (Mm * Mm) * std::cos(Mm * zeta) * G;
  }
  return c;
}

double Thermoelastic::theta(double y, double t) const {
  const double zeta = 1.0 - y / s_.L;
  if (t <= 0.0) return zeta > 0.0 ? 0.0 : s_.dT0;
  return s_.dT0 * (1.0 - unit_column(zeta, kappa() * t / (s_.L * s_.L)).f);
}

double Thermoelastic::pl(double y, double t) const {
  const double zeta = 1.0 - y / s_.L;
  if (t <= 0.0) return zeta > 0.0 ? B() * s_.q : 0.0;
  return B() * (s_.q * unit_column(zeta, Tv(t)).f - K_ * s_.beta * s_.dT0 * coupling(zeta, t).f);
}

double Thermoelastic::uy(double y, double t) const {
  // eps_yy = (pl - q + K beta theta) / M integrated up from the fixed bottom, each term in
  // closed form: int_0^y pl = L (q F_c - K beta dT0 C_F), int_0^y theta = dT0 L (1 - zeta - F_k).
  if (t <= 0.0) return -(1.0 - B()) * s_.q * y / M_;  // the undrained step at t = 0+
  const double zeta = 1.0 - y / s_.L, L2 = s_.L * s_.L;
  const double Fc = unit_column(zeta, Tv(t)).F;
  const double Fk = unit_column(zeta, kappa() * t / L2).F;
  const double Kb = K_ * s_.beta * s_.dT0;
  const double pl_int = B() * s_.L * (s_.q * Fc - Kb * coupling(zeta, t).F);
  const double theta_int = s_.L * (1.0 - zeta - Fk);
  return (pl_int - s_.q * y + Kb * theta_int) / M_;
}

nlohmann::json consolidation_column(nlohmann::json j, double dx, const std::vector<double>& Tv,
                                    double c_v) {
  const double L = 7.0, w = 6 * dx;
  j["dx_m"] = dx;
  j["bodies"][0]["rectangle_m"] = {0.0, 0.0, w, L};
  j["outputs"]["profiles"] = {{{"name", "centre"},
                               {"from_m", {0.5 * w + 0.5 * dx, 0.5 * dx}},
                               {"to_m", {0.5 * w + 0.5 * dx, L - 0.5 * dx}},
                               {"points", int(std::lround(L / dx))}}};
  j["outputs"].erase("probes");
  std::vector<double> times;
  for (double tv : Tv) times.push_back(tv * L * L / c_v);
  j["time"] = {{"end_s", times.back()}, {"output_times_s", times}, {"vtu_interval_s", 0.0}};
  return j;
}

}  // namespace casmf::sph
