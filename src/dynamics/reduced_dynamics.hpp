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

/// The same torques without forming MM and FF: N_p^T B = I (B drives exactly the coordinates
/// N_p's identity block spans: the wheels and the joints), so BB = N_c^T and BB^+ = N_c, and
///   u = N_c N_c^T N_p^T (M qdd + F),
/// the orthogonal projection of the generalised forces on the platforms' free motions onto
/// null(J_cc N_p), taken as w - Q_r Q_r^T w with Q_r an orthonormal basis of the row space of
/// J_cc N_p from a column-pivoted QR (rank threshold 1e-10 as reduced_dynamics' SVD). Equal to torques(reduced_dynamics(...), qdd) up to
/// rounding (tests/generator/linearity_test.cpp, ReducedTorquesEqualTheFullReduction).
Eigen::VectorXd reduced_torques(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                const Eigen::VectorXd& qdd);

}  // namespace tandem::dyn
