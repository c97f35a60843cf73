#pragma once
// Truncated Taylor numbers for the ODE right-hand side (docs/design.md, "Derivatives").
//
// A Taylor2<N> represents f(q + s*qdot + eps) truncated to the monomials
//   1, s, s^2, eps_1 .. eps_N      (s^3 = s*eps_j = eps_i*eps_j = 0),
// i.e. the value f, the directional derivatives Df[qdot] (coefficient s1) and
// D^2 f[qdot, qdot] / 2 (coefficient s2), and the gradient df/dq_j (coefficients e[j]).
// Seeded at the configuration, one evaluation of a function templated on its scalar type gives
// everything the error measure needs: E, E_q, and (d/dt E_q) qdot = D^2 E[qdot, qdot].

#include <array>
#include <cmath>

namespace tandem::ad {

/// sin and cos of one argument (sin_cos: each scalar type computes its value's trigonometry once).
template <class S>
struct SinCos {
  S sin, cos;
};

inline SinCos<double> sin_cos(double x) { return {std::sin(x), std::cos(x)}; }

template <int N>
struct Taylor2 {
  double v = 0.0;   // value
  double s1 = 0.0;  // coefficient of s   : Df[qdot]
  double s2 = 0.0;  // coefficient of s^2 : D^2 f[qdot, qdot] / 2
  std::array<double, N> e{};  // coefficients of eps_j: df/dq_j

  Taylor2() = default;
  Taylor2(double value) : v(value) {}  // NOLINT: constants convert implicitly

  /// The j-th seeded variable x_j + s*xdot_j + eps_j.
  static Taylor2 variable(double x, double xdot, int j) {
    Taylor2 t(x);
    t.s1 = xdot;
    t.e[j] = 1.0;
    return t;
  }
  double second_directional() const { return 2.0 * s2; }  // D^2 f[qdot, qdot]

  Taylor2& operator+=(const Taylor2& b) {
    v += b.v; s1 += b.s1; s2 += b.s2;
    for (int j = 0; j < N; ++j) e[j] += b.e[j];
    return *this;
  }
  Taylor2& operator-=(const Taylor2& b) {
    v -= b.v; s1 -= b.s1; s2 -= b.s2;
    for (int j = 0; j < N; ++j) e[j] -= b.e[j];
    return *this;
  }
  Taylor2& operator*=(const Taylor2& b) { return *this = *this * b; }
  Taylor2& operator/=(const Taylor2& b) { return *this = *this / b; }
  Taylor2& operator*=(double k) {
    v *= k; s1 *= k; s2 *= k;
    for (int j = 0; j < N; ++j) e[j] *= k;
    return *this;
  }

  friend Taylor2 operator+(Taylor2 a, const Taylor2& b) { return a += b; }
  friend Taylor2 operator-(Taylor2 a, const Taylor2& b) { return a -= b; }
  friend Taylor2 operator-(Taylor2 a) { return a *= -1.0; }
  friend Taylor2 operator*(Taylor2 a, double k) { return a *= k; }
  friend Taylor2 operator*(double k, Taylor2 a) { return a *= k; }
  friend Taylor2 operator*(const Taylor2& a, const Taylor2& b) {
    Taylor2 r;
    r.v = a.v * b.v;
    r.s1 = a.v * b.s1 + a.s1 * b.v;
    r.s2 = a.v * b.s2 + a.s1 * b.s1 + a.s2 * b.v;
    for (int j = 0; j < N; ++j) r.e[j] = a.v * b.e[j] + a.e[j] * b.v;
    return r;
  }
  friend Taylor2 operator/(const Taylor2& a, const Taylor2& b) { return a * inverse(b); }
  friend Taylor2 operator/(const Taylor2& a, double k) { return a * (1.0 / k); }
  friend Taylor2 operator/(double k, const Taylor2& b) { return k * inverse(b); }

  // Comparisons look at the value only (used for branches such as penalty activation).
  friend bool operator<(const Taylor2& a, const Taylor2& b) { return a.v < b.v; }
  friend bool operator>(const Taylor2& a, const Taylor2& b) { return a.v > b.v; }
  friend bool operator<=(const Taylor2& a, const Taylor2& b) { return a.v <= b.v; }
  friend bool operator>=(const Taylor2& a, const Taylor2& b) { return a.v >= b.v; }

  /// f(a) for a scalar function with f(a.v) = f0, f'(a.v) = f1, f''(a.v) = f2.
  friend Taylor2 chain(const Taylor2& a, double f0, double f1, double f2) {
    Taylor2 r;
    r.v = f0;
    r.s1 = f1 * a.s1;
    r.s2 = f1 * a.s2 + 0.5 * f2 * a.s1 * a.s1;
    for (int j = 0; j < N; ++j) r.e[j] = f1 * a.e[j];
    return r;
  }
  friend Taylor2 inverse(const Taylor2& a) {
    const double i = 1.0 / a.v;
    return chain(a, i, -i * i, 2.0 * i * i * i);
  }
  friend Taylor2 sin(const Taylor2& a) {
    const double s = std::sin(a.v), c = std::cos(a.v);
    return chain(a, s, c, -s);
  }
  friend Taylor2 cos(const Taylor2& a) {
    const double s = std::sin(a.v), c = std::cos(a.v);
    return chain(a, c, -s, -c);
  }
  /// sin(a) and cos(a) from one sine and one cosine of the value (the same numbers as sin and cos).
  friend SinCos<Taylor2> sin_cos(const Taylor2& a) {
    const double s = std::sin(a.v), c = std::cos(a.v);
    return {chain(a, s, c, -s), chain(a, c, -s, -c)};
  }
  friend Taylor2 sqrt(const Taylor2& a) {
    const double r = std::sqrt(a.v);
    return chain(a, r, 0.5 / r, -0.25 / (r * a.v));
  }
};

inline double value_of(double x) { return x; }
template <int N>
double value_of(const Taylor2<N>& x) { return x.v; }

}  // namespace tandem::ad
