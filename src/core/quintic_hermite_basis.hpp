#pragma once
// The quintic Hermite basis on [0, 1]: the polynomials that carry a piece's end values, first and
// second derivatives. Shared by the timing stage's path (timing/hermite_path.cpp) and the dense
// output of integrators without one of their own (planning/quintic_hermite.hpp).

#include <array>

namespace tandem {

/// The weights, at r in [0, 1], of p0, h p0', h^2 p0'', h^2 p1'', h p1' and p1 (in that order)
/// for a piece of length h: p(r) = sum_i basis[i] * (those six).
inline std::array<double, 6> quintic_hermite_basis(double r) {
  const double r2 = r * r, r3 = r2 * r, r4 = r3 * r, r5 = r4 * r;
  return {1 - 10 * r3 + 15 * r4 - 6 * r5, r - 6 * r3 + 8 * r4 - 3 * r5, 0.5 * r2 - 1.5 * r3 + 1.5 * r4 - 0.5 * r5,
          0.5 * r3 - r4 + 0.5 * r5,       -4 * r3 + 7 * r4 - 3 * r5,    10 * r3 - 15 * r4 + 6 * r5};
}

/// d/dr of quintic_hermite_basis (divide by h for d/ds).
inline std::array<double, 6> quintic_hermite_basis_slope(double r) {
  const double r2 = r * r, r3 = r2 * r, r4 = r3 * r;
  return {-30 * r2 + 60 * r3 - 30 * r4,       1 - 18 * r2 + 32 * r3 - 15 * r4, r - 4.5 * r2 + 6 * r3 - 2.5 * r4,
          1.5 * r2 - 4 * r3 + 2.5 * r4,      -12 * r2 + 28 * r3 - 15 * r4,    30 * r2 - 60 * r3 + 30 * r4};
}

/// d^2/dr^2 of quintic_hermite_basis (divide by h^2 for d^2/ds^2).
inline std::array<double, 6> quintic_hermite_basis_curvature(double r) {
  const double r2 = r * r, r3 = r2 * r;
  return {-60 * r + 180 * r2 - 120 * r3, -36 * r + 96 * r2 - 60 * r3, 1 - 9 * r + 18 * r2 - 10 * r3,
          3 * r - 12 * r2 + 10 * r3,     -24 * r + 84 * r2 - 60 * r3, 60 * r - 180 * r2 + 120 * r3};
}

}  // namespace tandem
