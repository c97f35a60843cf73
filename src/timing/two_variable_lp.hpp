#pragma once
// The LPs of the minimum-norm TOPP-RA stage, in closed form: every constraint is a half-plane
// alpha u + beta x <= gamma in the two variables (u = s_ddot, x = s_dot^2). The controllable
// set needs the range of x over the polygon; Fourier-Motzkin elimination of u gives it exactly
// (each pair of rows with opposite signs of alpha bounds x), in O(rows^2) operations without
// pivoting. The forward pass needs the range of u at a fixed x: one bound per row.

#include <limits>
#include <vector>

namespace tandem::timing::detail {

struct HalfPlane {
  double alpha = 0.0, beta = 0.0, gamma = 0.0;  // alpha u + beta x <= gamma
};

struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool empty() const { return !(lo <= hi); }
};

/// {x : there is a u with every row satisfied}; empty (lo > hi) when the polygon is empty.
Range project_onto_x(const std::vector<HalfPlane>& rows);

/// {u : every row holds at this x}; empty when none. Rows with alpha = 0 are not checked (the
/// caller chose x inside the projection).
Range u_range_at(const std::vector<HalfPlane>& rows, double x);

}  // namespace tandem::timing::detail
