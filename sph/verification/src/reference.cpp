#include "casmf/sph/verification/reference.hpp"
#include "casmf/sph/verification/tridiagonal.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace casmf::sph {

double conduction_series(const std::vector<Piece>& init, double L, double alpha, double x,
                         double t) {
  const double pi = std::numbers::pi;
  double a0 = 0.0;
  for (const Piece& p : init) a0 += p.v * (p.b - p.a) / L;
  double T = a0;
  // terms decay as exp(-alpha (n pi/L)^2 t); stop when the remaining tail is below 1e-15
  for (int n = 1; n < 200000; ++n) {
    const double k = n * pi / L;
    const double decay = std::exp(-alpha * k * k * t);
    if (decay < 1e-17 && n > 10) break;
    double an = 0.0;
    for (const Piece& p : init)
      an += 2.0 * p.v / (n * pi) * (std::sin(k * p.b) - std::sin(k * p.a));
    T += an * std::cos(k * x) * decay;
  }
  return T;
}

namespace {}  // namespace

std::vector<double> fv_conduction(const std::vector<Piece>& init, double L, double rho_c,
                                  const ConductivityLaw& law, int cells, double t, double dt) {
  const double h = L / cells;
  std::vector<double> T(cells);
  for (int i = 0; i < cells; ++i) {
    // cell average of the piecewise initial profile
    const double a = i * h, b = a + h;
    double s = 0.0;
    for (const Piece& p : init) s += p.v * std::max(0.0, std::min(b, p.b) - std::max(a, p.a));
    T[i] = s / h;
  }
  const int steps = std::max(2, int(std::ceil(t / dt)));
  const double k = t / steps;
  std::vector<double> Tm1 = T, Tn = T;
  for (int n = 0; n < steps; ++n) {
    // BDF2 (backward Euler for the first step): c0 T^{n+1} - rhs_old = k div(lambda grad T^{n+1})
    const bool be = n == 0;
    const double c0 = be ? 1.0 : 1.5;
    std::vector<double> old(cells);
    for (int i = 0; i < cells; ++i) old[i] = be ? Tn[i] : 2.0 * Tn[i] - 0.5 * Tm1[i];
    std::vector<double> Tk = Tn;
    for (int it = 0; it < 50; ++it) {
      std::vector<double> a(cells, 0.0), b(cells, 0.0), c(cells, 0.0), d(cells, 0.0);
      for (int i = 0; i < cells; ++i) {
        b[i] = c0 * rho_c;
        d[i] = rho_c * old[i];
        const double li = law(Tk[i]);
        if (i > 0) {
          const double lj = law(Tk[i - 1]), f = k * 2.0 * li * lj / (li + lj) / (h * h);
          a[i] = -f;
          b[i] += f;
        }
        if (i + 1 < cells) {
          const double lj = law(Tk[i + 1]), f = k * 2.0 * li * lj / (li + lj) / (h * h);
          c[i] = -f;
          b[i] += f;
        }
      }
      solve_tridiagonal(a, b, c, d);
      double change = 0.0;
      for (int i = 0; i < cells; ++i) change = std::max(change, std::abs(d[i] - Tk[i]));
      Tk = d;
      if (change < 1e-12) break;
    }
    Tm1 = Tn;
    Tn = Tk;
  }
  return Tn;
}

double fv_sample(const std::vector<double>& T, double L, double x) {
  const int n = int(T.size());
  const double h = L / n;
  const double s = x / h - 0.5;
  if (s <= 0) return T[0];
  if (s >= n - 1) return T[n - 1];
  const int i = int(s);
  const double f = s - i;
  return (1 - f) * T[i] + f * T[i + 1];
}

namespace {
// log(erfc(b)), accurate where erfc underflows.
double log_erfc(double b) {
  if (b < 25.0) return std::log(std::erfc(b));
  const double b2 = b * b;
  return -b2 - std::log(b * std::sqrt(std::numbers::pi)) +
         std::log(1.0 - 0.5 / b2 + 0.75 / (b2 * b2) - 1.875 / (b2 * b2 * b2));
}
double exp_erfc(double a, double b) {
  return std::exp(a + log_erfc(b));
}
}  // namespace

double advection_vga(double x, double t, double R, double w, double D, double L, double Te) {
  if (t <= 0.0) return x <= 0.0 ? Te : 0.0;
  const double s = 2.0 * std::sqrt(D * R * t);
  double c = 0.5 * std::erfc((R * x - w * t) / s);
  c += 0.5 * exp_erfc(w * x / D, (R * x + w * t) / s);
  c += 0.5 * (2.0 + w * (2 * L - x) / D + w * w * t / (D * R)) *
       exp_erfc(w * L / D, (R * (2 * L - x) + w * t) / s);
  const double e = w * L / D - R / (4 * D * t) * std::pow(2 * L - x + w * t / R, 2);
  c -= std::sqrt(w * w * t / (std::numbers::pi * D * R)) * std::exp(e);
  return Te * c;
}

void Neumann::solve() {
  const double af = lambda_f / C_f, au = lambda_u / C_u, nu = std::sqrt(af / au);
  const double pi = std::numbers::pi;
  // residual of the Stefan condition, increasing in mu
  auto g = [&](double m) {
    const double frozen =
        lambda_f * (Tf - Ts) * std::exp(-m * m) / (std::erf(m) * std::sqrt(pi * af));
    const double unfrozen = lambda_u * (T0 - Tf) * std::exp(-m * m * nu * nu) /
                            (std::erfc(m * nu) * std::sqrt(pi * au));
    return L_v * m * std::sqrt(af) - frozen + unfrozen;
  };
  double lo = 1e-8, hi = 5.0;
  if (g(lo) > 0 || g(hi) < 0) throw std::runtime_error("Neumann: no root for mu");
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (lo + hi);
    (g(m) > 0 ? hi : lo) = m;
  }
  mu = 0.5 * (lo + hi);
}

double Neumann::front(double t) const {
  return 2.0 * mu * std::sqrt(lambda_f / C_f * t);
}

double Neumann::T(double x, double t) const {
  const double af = lambda_f / C_f, au = lambda_u / C_u;
  if (x < front(t)) return Ts + (Tf - Ts) * std::erf(x / (2 * std::sqrt(af * t))) / std::erf(mu);
  return T0 -
         (T0 - Tf) * std::erfc(x / (2 * std::sqrt(au * t))) / std::erfc(mu * std::sqrt(af / au));
}

}  // namespace casmf::sph
