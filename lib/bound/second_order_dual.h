#pragma once
/// @file Forward-mode second-order automatic differentiation over a fixed number of inputs:
/// a value, its gradient and its Hessian. The bound's NLP gets its exact Hessian from it
/// (Ipopt's exact-Hessian interior point converges in far fewer iterations than L-BFGS on
/// thousands of stages).

#include <array>
#include <cmath>

namespace ecodrive::bound {

template <int n>
struct Dual2 {
  double v = 0.0;
  std::array<double, n> g{};
  std::array<std::array<double, n>, n> h{};

  static Dual2 Constant(double value) {
    Dual2 d;
    d.v = value;
    return d;
  }
  /// Input number i (0 ≤ i < n) with value `value`.
  static Dual2 Variable(int i, double value) {
    Dual2 d;
    d.v = value;
    d.g[static_cast<std::size_t>(i)] = 1.0;
    return d;
  }
};

/// f(x) by the chain rule from f(x.v) = f0, f'(x.v) = f1, f''(x.v) = f2.
template <int n>
Dual2<n> Apply(const Dual2<n>& x, double f0, double f1, double f2) {
  Dual2<n> r;
  r.v = f0;
  for (int i = 0; i < n; ++i) {
    r.g[i] = f1 * x.g[i];
    for (int j = 0; j < n; ++j) r.h[i][j] = f1 * x.h[i][j] + f2 * x.g[i] * x.g[j];
  }
  return r;
}

template <int n>
Dual2<n> operator+(Dual2<n> a, const Dual2<n>& b) {
  a.v += b.v;
  for (int i = 0; i < n; ++i) {
    a.g[i] += b.g[i];
    for (int j = 0; j < n; ++j) a.h[i][j] += b.h[i][j];
  }
  return a;
}
template <int n>
Dual2<n> operator*(double c, Dual2<n> a) {
  a.v *= c;
  for (int i = 0; i < n; ++i) {
    a.g[i] *= c;
    for (int j = 0; j < n; ++j) a.h[i][j] *= c;
  }
  return a;
}
template <int n>
Dual2<n> operator+(Dual2<n> a, double c) {
  a.v += c;
  return a;
}
template <int n>
Dual2<n> operator-(const Dual2<n>& a, const Dual2<n>& b) {
  return a + (-1.0) * b;
}
template <int n>
Dual2<n> operator*(const Dual2<n>& a, const Dual2<n>& b) {
  Dual2<n> r;
  r.v = a.v * b.v;
  for (int i = 0; i < n; ++i) {
    r.g[i] = a.v * b.g[i] + b.v * a.g[i];
    for (int j = 0; j < n; ++j)
      r.h[i][j] = a.v * b.h[i][j] + b.v * a.h[i][j] + a.g[i] * b.g[j] + b.g[i] * a.g[j];
  }
  return r;
}
template <int n>
Dual2<n> Reciprocal(const Dual2<n>& x) {
  const double r = 1.0 / x.v;
  return Apply(x, r, -r * r, 2.0 * r * r * r);
}

/// ε log(1 + exp(z/ε)): a smooth max(0, z), above it by at most ε ln 2 (at z = 0).
template <int n>
Dual2<n> Softplus(const Dual2<n>& z, double eps) {
  const double t = z.v / eps;
  const double f0 = t > 0.0 ? z.v + eps * std::log1p(std::exp(-t)) : eps * std::log1p(std::exp(t));
  const double sig = t > 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t));
  return Apply(z, f0, sig, sig * (1.0 - sig) / eps);
}

/// |x|^p for p ≥ 2 (C² at 0).
template <int n>
Dual2<n> PowAbs(const Dual2<n>& x, double p) {
  const double a = std::abs(x.v);
  const double s = x.v < 0.0 ? -1.0 : 1.0;
  return Apply(x, std::pow(a, p), s * p * std::pow(a, p - 1.0), p * (p - 1.0) * std::pow(a, p - 2.0));
}

}  // namespace ecodrive::bound
