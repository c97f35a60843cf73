#pragma once
// Forward-mode dual numbers over any scalar type T (double, Taylor2<M>, or another Dual):
// x = v + sum_i d[i] delta_i with delta_i delta_j = 0. Nesting Dual<Taylor2<N>, N> evaluates a
// scalar function h(z) once and returns its gradient as Taylor2 numbers, i.e. grad h, the
// Hessian, Hessian * zdot and D^3 h[zdot, zdot, .] (docs/design.md, "Derivatives").

#include <array>
#include <cmath>

#include "autodiff/taylor2.hpp"

namespace tandem::ad {

using std::cos;
using std::sin;
using std::sqrt;
inline double inverse(double x) { return 1.0 / x; }

template <class T, int N>
struct Dual {
  T v{};
  std::array<T, N> d{};

  Dual() = default;
  Dual(double value) : v(value) {}  // NOLINT: constants convert implicitly
  Dual(const T& value) : v(value) {}  // NOLINT

  Dual& operator+=(const Dual& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) d[i] += b.d[i];
    return *this;
  }
  Dual& operator-=(const Dual& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) d[i] -= b.d[i];
    return *this;
  }
  Dual& operator*=(double k) {
    v *= k;
    for (int i = 0; i < N; ++i) d[i] *= k;
    return *this;
  }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend Dual operator+(Dual a, const Dual& b) { return a += b; }
  friend Dual operator-(Dual a, const Dual& b) { return a -= b; }
  friend Dual operator-(Dual a) { return a *= -1.0; }
  friend Dual operator*(Dual a, double k) { return a *= k; }
  friend Dual operator*(double k, Dual a) { return a *= k; }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r;
    r.v = a.v * b.v;
    for (int i = 0; i < N; ++i) r.d[i] = a.v * b.d[i] + a.d[i] * b.v;
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) { return a * inverse(b); }
  friend Dual operator/(const Dual& a, double k) { return a * (1.0 / k); }
  friend Dual operator/(double k, const Dual& b) { return k * inverse(b); }

  friend bool operator<(const Dual& a, const Dual& b) { return value_of(a) < value_of(b); }
  friend bool operator>(const Dual& a, const Dual& b) { return value_of(a) > value_of(b); }
  friend bool operator<=(const Dual& a, const Dual& b) { return value_of(a) <= value_of(b); }
  friend bool operator>=(const Dual& a, const Dual& b) { return value_of(a) >= value_of(b); }

  /// f(a) given f(a.v) = f0 and f'(a.v) = f1, both evaluated in T arithmetic.
  friend Dual chain(const Dual& a, const T& f0, const T& f1) {
    Dual r;
    r.v = f0;
    for (int i = 0; i < N; ++i) r.d[i] = f1 * a.d[i];
    return r;
  }
  friend Dual inverse(const Dual& a) {
    const T i = inverse(a.v);
    return chain(a, i, -(i * i));
  }
  // (sin_cos of the value: the numbers of sin(a.v) and cos(a.v), with its sine and cosine taken once.)
  friend Dual sin(const Dual& a) {
    const SinCos<T> t = sin_cos(a.v);
    return chain(a, t.sin, t.cos);
  }
  friend Dual cos(const Dual& a) {
    const SinCos<T> t = sin_cos(a.v);
    return chain(a, t.cos, -t.sin);
  }
  /// sin(a) and cos(a) with the value's sine and cosine taken once (the same numbers as sin and cos).
  friend SinCos<Dual> sin_cos(const Dual& a) {
    const SinCos<T> t = sin_cos(a.v);
    return {chain(a, t.sin, t.cos), chain(a, t.cos, -t.sin)};
  }
  friend Dual sqrt(const Dual& a) {
    const T r = sqrt(a.v);
    return chain(a, r, 0.5 * inverse(r));
  }
  friend double value_of(const Dual& a) { return value_of(a.v); }
};

/// The scalar type that yields a function's gradient, Hessian and directional third derivative
/// in one evaluation: value layer Taylor2<N>, gradient layer Dual<., N>.
template <int N>
using Jet3 = Dual<Taylor2<N>, N>;

/// Seeds variable j of a Jet3 at z_j with rate zdot_j.
template <int N>
Jet3<N> jet3_variable(double z, double zdot, int j) {
  Jet3<N> x(Taylor2<N>::variable(z, zdot, j));
  x.d[j] = Taylor2<N>(1.0);
  return x;
}

}  // namespace tandem::ad
