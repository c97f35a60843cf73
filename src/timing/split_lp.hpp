#pragma once
// The LPs of the optimized-split TOPP-RA stage (Clp): besides u = s_ddot and x = s_dot^2, each
// interval has the null-space torques z_0 at its start and z_1 at its end as variables, so the
// controllable set holds every x for which some split keeps the limits.

#include <Eigen/Core>
#include <memory>

#include "timing/two_variable_lp.hpp"

class ClpSimplex;

namespace tandem::timing::detail {

/// Torques at one end of an interval: cu u + cx x + N z, each within [-limit, limit] (limited
/// actuators only: rows with an infinite limit are left out).
struct SplitRows {
  Eigen::VectorXd cu, cx, limit;
  Eigen::MatrixXd N;
};

class SplitLp {
 public:
  SplitLp();
  ~SplitLp();
  SplitLp(const SplitLp&) = delete;
  SplitLp& operator=(const SplitLp&) = delete;

  /// The LP of one interval: the rows at both ends, x within `x_bounds` and x + two_delta u
  /// within `next`.
  void set_interval(const SplitRows& start, const SplitRows& end, double two_delta, const Range& x_bounds,
                    const Range& next);
  /// The range of x (empty when infeasible).
  Range x_range();
  /// The largest u at x = x_fixed (NaN when infeasible).
  double max_u_at(double x_fixed);

 private:
  double solve(int column, double direction);
  std::unique_ptr<ClpSimplex> lp_;
  Range x_bounds_;
};

/// min t with |u_min + N z| <= t limit (limited actuators): the peak load of the best split.
double best_split_load(const Eigen::VectorXd& u_min, const Eigen::MatrixXd& N, const Eigen::VectorXd& limit,
                       Eigen::VectorXd* u_best);

}  // namespace tandem::timing::detail
