// Forward-mode dual numbers with a fixed number of derivative directions.
// The return mapping differentiates its residual with these: the Newton Jacobian and the
// consistent tangent come from the same code as the residual, so they cannot disagree with it.
#pragma once
#include <array>
#include <cmath>

namespace casmf {

template <int N>
struct Dual {
  double v = 0.0;
  std::array<double, N> d{};

  constexpr Dual() = default;
  constexpr Dual(double value) : v(value) {}  // NOLINT: implicit constants are the point
  static Dual variable(double value, int k) {
    Dual x(value);
    x.d[k] = 1.0;
    return x;
  }
  // f(x) given f and f'(x): the chain rule for functions evaluated outside the dual world.
  static Dual chain(double f, double dfdx, const Dual& x) {
    Dual r(f);
    for (int k = 0; k < N; ++k) r.d[k] = dfdx * x.d[k];
    return r;
  }
  Dual& operator+=(const Dual& b) {
    v += b.v;
    for (int k = 0; k < N; ++k) d[k] += b.d[k];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v -= b.v;
    for (int k = 0; k < N; ++k) d[k] -= b.d[k];
    return *this;
  }
  Dual& operator*=(const Dual& b) {
    for (int k = 0; k < N; ++k) d[k] = d[k] * b.v + v * b.d[k];
    v *= b.v;
    return *this;
  }
  Dual& operator/=(const Dual& b) {
    const double inv = 1.0 / b.v;
    const double r = v * inv;
    for (int k = 0; k < N; ++k) d[k] = (d[k] - r * b.d[k]) * inv;
    v = r;
    return *this;
  }
};

template <int N>
inline Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  return a += b;
}
template <int N>
inline Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  return a -= b;
}
template <int N>
inline Dual<N> operator*(Dual<N> a, const Dual<N>& b) {
  return a *= b;
}
template <int N>
inline Dual<N> operator/(Dual<N> a, const Dual<N>& b) {
  return a /= b;
}
template <int N>
inline Dual<N> operator+(Dual<N> a, double b) {
  a.v += b;
  return a;
}
template <int N>
inline Dual<N> operator+(double b, Dual<N> a) {
  a.v += b;
  return a;
}
template <int N>
inline Dual<N> operator-(Dual<N> a, double b) {
  a.v -= b;
  return a;
}
template <int N>
inline Dual<N> operator-(double b, const Dual<N>& a) {
  Dual<N> r(b - a.v);
  for (int k = 0; k < N; ++k) r.d[k] = -a.d[k];
  return r;
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a) {
  return 0.0 - a;
}
template <int N>
inline Dual<N> operator*(Dual<N> a, double b) {
  a.v *= b;
  for (int k = 0; k < N; ++k) a.d[k] *= b;
  return a;
}
template <int N>
inline Dual<N> operator*(double b, Dual<N> a) {
  return a * b;
}
template <int N>
inline Dual<N> operator/(Dual<N> a, double b) {
  return a * (1.0 / b);
}
template <int N>
inline Dual<N> operator/(double a, const Dual<N>& b) {
  return Dual<N>::chain(a / b.v, -a / (b.v * b.v), b);
}

template <int N>
inline Dual<N> exp(const Dual<N>& x) {
  const double e = std::exp(x.v);
  return Dual<N>::chain(e, e, x);
}
template <int N>
inline Dual<N> log(const Dual<N>& x) {
  return Dual<N>::chain(std::log(x.v), 1.0 / x.v, x);
}
template <int N>
inline Dual<N> sqrt(const Dual<N>& x) {
  const double s = std::sqrt(x.v);
  return Dual<N>::chain(s, s > 0.0 ? 0.5 / s : 0.0, x);
}
// x^a for x > 0, a constant.
template <int N>
inline Dual<N> pow(const Dual<N>& x, double a) {
  const double p = std::pow(x.v, a);
  if (x.v == 0.0) return Dual<N>::chain(p, a == 1.0 ? 1.0 : 0.0, x);  // a >= 1 in this code
  return Dual<N>::chain(p, a * p / x.v, x);
}
// x^y for x > 0.
template <int N>
inline Dual<N> pow(const Dual<N>& x, const Dual<N>& y) {
  return exp(y * log(x));
}
// expm1 with its derivative exp = 1 + expm1 from the same call.
template <int N>
inline Dual<N> expm1(const Dual<N>& x) {
  const double e = std::expm1(x.v);
  return Dual<N>::chain(e, 1.0 + e, x);
}
template <int N>
inline Dual<N> abs(const Dual<N>& x) {
  return x.v < 0.0 ? -x : x;
}

// Uniform access so templated model code works for double and Dual alike.
inline double value(double x) {
  return x;
}
// f(x) from a value and derivative computed elsewhere (a property function with its derivative).
inline double chain(double f, double /*dfdx*/, double /*x*/) {
  return f;
}
template <int N>
inline Dual<N> chain(double f, double dfdx, const Dual<N>& x) {
  return Dual<N>::chain(f, dfdx, x);
}
template <int N>
inline double value(const Dual<N>& x) {
  return x.v;
}

}  // namespace casmf
