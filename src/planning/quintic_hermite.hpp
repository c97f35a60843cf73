#pragma once
// Dense output of a step of a second-order system from its ends: the quintic Hermite polynomial
// through q, qd and qdd at t0 and t1 (error O(h^6) in q, O(h^5) in qd for a step of length h),
// and its derivative for qd. Used by the integrators that have no dense output of their own.

#include <Eigen/Core>
#include <array>

#include "core/quintic_hermite_basis.hpp"

namespace tandem::planning {

/// One step's ends: time, position, velocity and acceleration.
struct HermiteEnd {
  double t = 0.0;
  Eigen::VectorXd q, qd, qdd;
};

/// q(t) and qd(t) for t in [a.t, b.t] (a.t < b.t) of the quintic with the ends' q, qd and qdd.
inline void quintic_hermite(const HermiteEnd& a, const HermiteEnd& b, double t, Eigen::VectorXd& q,
                            Eigen::VectorXd& qd) {
  const double h = b.t - a.t, r = (t - a.t) / h;
  const std::array<double, 6> w = quintic_hermite_basis(r), dw = quintic_hermite_basis_slope(r);
  q = w[0] * a.q + w[1] * h * a.qd + w[2] * h * h * a.qdd + w[3] * h * h * b.qdd + w[4] * h * b.qd + w[5] * b.q;
  qd = (dw[0] * a.q + dw[1] * h * a.qd + dw[2] * h * h * a.qdd + dw[3] * h * h * b.qdd + dw[4] * h * b.qd +
        dw[5] * b.q) * (1.0 / h);
}

}  // namespace tandem::planning
