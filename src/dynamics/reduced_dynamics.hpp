#pragma once
// The reduced inverse dynamics of the closed chain (eq. 9-14): u = MM qdd + FF with
//   MM = BB^+ N_c^T N_p^T M,  FF = BB^+ N_c^T N_p^T F,  BB = N_c^T N_p^T B,
// N_p spanning null(A) and N_c spanning null(J N_p). BB^+ (Moore-Penrose) picks the minimum-norm
// torques of the over-actuated chain; the result does not depend on the bases chosen.

#include <Eigen/Core>

#include <tandem/model/system_model.hpp>

namespace tandem::dyn {

struct ReducedDynamics {
  Eigen::MatrixXd MM;  // sum(2 + K_i) x n
  Eigen::VectorXd FF;  // sum(2 + K_i)
  Eigen::MatrixXd M;   // n x n, blockdiag(M_i)
  Eigen::VectorXd F;   // n
  Eigen::MatrixXd B;   // n x sum(2 + K_i)
  Eigen::MatrixXd constraints;  // [A; J_cc]: the rows whose multipliers the chain may use
};

/// Evaluates the reduced dynamics of all robots at the stacked (q, qdot).
void reduced_dynamics(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                      ReducedDynamics& out);

/// Torques u = MM qdd + FF.
inline Eigen::VectorXd torques(const ReducedDynamics& d, const Eigen::VectorXd& qdd) { return d.MM * qdd + d.FF; }

}  // namespace tandem::dyn
