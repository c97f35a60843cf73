#pragma once
// One block's error measure E = [E^I; E^II] (eq. 31, 40, 64) with the derivatives the
// acceleration-level generator needs, and the solve of eq. (35), (42), (66):
//   qdd = -EE^-1 [ D^2 E^I[qd,qd] + Lambda_V Edot^I + Lambda_L E^I ;  Adot qd + Lambda_II E^II ]
// together with its gain-linear form qdd = Acal Lambda + b (eq. 43, 67).

#include <Eigen/Dense>

#include "generator/small_lu.hpp"

namespace tandem::gen {

struct ErrorMeasure {
  Eigen::VectorXd E1;        // E^I
  Eigen::MatrixXd E1_q;      // dE^I/dq
  Eigen::VectorXd E1_dot;    // dE^I/dt
  Eigen::VectorXd E1_bias;   // d^2E^I/dt^2 - E1_q qdd: D^2 E^I[qd,qd] (- dd for a follower)
  Eigen::VectorXd E2;        // E^II = A qd
  Eigen::MatrixXd A;         // dE^II/dqd
  Eigen::VectorXd E2_bias;   // Adot qd
};

/// Diagonal gains of one block: Lambda_V^I, Lambda_L^I (size of E^I), Lambda_L^II (size of E^II).
struct Gains {
  Eigen::VectorXd V, L, II;
  /// Lambda = [diag(Lambda_V); diag(Lambda_L)] (eq. 43).
  Eigen::VectorXd stacked() const {
    Eigen::VectorXd out(V.size() + L.size());
    out << V, L;
    return out;
  }
};

class BlockSolver {
 public:
  /// Factorises EE = [E1_q; A]; false when cond(EE) is not below `singular_condition` (the
  /// caller names the cause: generator/singularity.hpp).
  [[nodiscard]] bool factorize(const ErrorMeasure& e, double singular_condition);
  /// The estimate of cond(EE) (1-norm, Eigen's estimator); taken when asked if factorize could
  /// decide without it.
  double condition() const;
  /// qdd = -EE^-1 [E1_bias + V*E1_dot + L*E1; E2_bias + II*E2].
  Eigen::VectorXd acceleration(const ErrorMeasure& e, const Gains& g) const;
  /// The same into `qdd` (the block's size), without a heap allocation after the first call.
  void acceleration(const ErrorMeasure& e, const Gains& g, Eigen::Ref<Eigen::VectorXd> qdd) const;
  /// Acal = -EE^-1 [[diag(E1_dot), diag(E1)]; 0], b = -EE^-1 [E1_bias; E2_bias + II*E2].
  void linear_form(const ErrorMeasure& e, const Gains& g, Eigen::MatrixXd& Acal, Eigen::VectorXd& b) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const { return lu_.solve(rhs); }

 private:
  mutable Eigen::VectorXd rhs_;  // workspace of acceleration
  SmallLU lu_;
  mutable double condition_ = 0.0;
  mutable bool condition_known_ = false;
};

}  // namespace tandem::gen
