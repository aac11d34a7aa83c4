// Cubic spline kernel (paper eq. 54 with the corrected first branch 2/3 - q^2 + q^3/2, see
// docs/sph-model.md section 2.1); support radius 2h, h = 1.2 dx by default.
#pragma once
#include <numbers>

namespace casmf::sph {

inline constexpr double kSmoothingRatio = 1.2;  // h / dx

template <int D>
struct CubicSpline {
  static_assert(D >= 1 && D <= 3);
  double h = 1.0;
  double alpha = 1.0;  // normalisation 1/h, 15/(7 pi h^2), 3/(2 pi h^3)

  explicit CubicSpline(double h_) : h(h_) {
    if constexpr (D == 1) alpha = 1.0 / h;
    if constexpr (D == 2) alpha = 15.0 / (7.0 * std::numbers::pi * h * h);
    if constexpr (D == 3) alpha = 3.0 / (2.0 * std::numbers::pi * h * h * h);
  }
  double support() const { return 2.0 * h; }
  double W(double r) const {
    const double q = r / h;
    if (q < 1.0) return alpha * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
    if (q < 2.0) {
      const double a = 2.0 - q;
      return alpha * a * a * a / 6.0;
    }
    return 0.0;
  }
  // dW/dr (<= 0).
  double dWdr(double r) const {
    const double q = r / h;
    if (q < 1.0) return alpha * (-2.0 * q + 1.5 * q * q) / h;
    if (q < 2.0) {
      const double a = 2.0 - q;
      return -0.5 * alpha * a * a / h;
    }
    return 0.0;
  }
};

}  // namespace casmf::sph
