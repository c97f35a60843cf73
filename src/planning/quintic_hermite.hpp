#pragma once
// Dense output of a step of a second-order system from its ends: the quintic Hermite polynomial
// through q, qd and qdd at t0 and t1 (error O(h^6) in q, O(h^5) in qd for a step of length h),
// and its derivative for qd. Used by the integrators that have no dense output of their own.

#include <Eigen/Core>

namespace tandem::planning {

/// One step's ends: time, position, velocity and acceleration.
struct HermiteEnd {
  double t = 0.0;
  Eigen::VectorXd q, qd, qdd;
};

/// q(t) and qd(t) for t in [a.t, b.t] (a.t < b.t) of the quintic with the ends' q, qd and qdd.
inline void quintic_hermite(const HermiteEnd& a, const HermiteEnd& b, double t, Eigen::VectorXd& q,
                            Eigen::VectorXd& qd) {
  const double h = b.t - a.t, s = (t - a.t) / h, s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Basis in s = (t - t0) / h: values at 0 and 1 (weights of q), first (h qd) and second (h^2 qdd) derivatives.
  const double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5, h3 = 1.0 - h0;
  const double h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5, h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
  const double h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, h5 = 0.5 * s3 - s4 + 0.5 * s5;
  const double d0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;  // dh0/ds = -dh3/ds
  const double d1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4, d4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  const double d2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4, d5 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
  q = h0 * a.q + h3 * b.q + (h * h1) * a.qd + (h * h4) * b.qd + (h * h * h2) * a.qdd + (h * h * h5) * b.qdd;
  qd = (d0 / h) * (a.q - b.q) + d1 * a.qd + d4 * b.qd + (h * d2) * a.qdd + (h * d5) * b.qdd;
}

}  // namespace tandem::planning
