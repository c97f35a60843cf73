#pragma once
// Lagrange dynamics of one mobile manipulator (eq. 9): M_i(q) qdd + F_i(q, qd) + A_i^T lambda = B_i u.
// Bodies: the platform, two driving wheels, the links and the robot's share of the object. For
// rigid bodies moving in the plane, the Lagrange equations reduce to
//   M = sum_b m_b J_b^T J_b + I_b j_b^T j_b,   F = sum_b m_b J_b^T (Jdot_b qd) + friction,
// with J_b the Jacobian of the body's centre of mass and j_b the (constant) row of its heading.

#include <Eigen/Core>

#include <tandem/model/system_model.hpp>

namespace tandem::dyn {

struct RobotDynamics {
  Eigen::MatrixXd M;  // n_i x n_i
  Eigen::VectorXd F;  // n_i
};

/// M_i and F_i at (q, qdot); the robot carries `object_share` (0..1) of the object.
void robot_dynamics(const RobotModel& robot, const ObjectModel& object, double object_share,
                    const double* q, const double* qdot, RobotDynamics& out);

/// M_i qdd + F_i at (q, qdot, qdd) into `force` (n_i values), without forming M_i: the same
/// bodies, each adding m J^T (J qdd + Jdot qd) and I j^T (j qdd).
void generalized_force(const RobotModel& robot, const ObjectModel& object, double object_share, const double* q,
                       const double* qdot, const double* qdd, double* force);

/// B_i (n_i x (2 + K)): the driven coordinates are the wheel angles and the joints.
Eigen::MatrixXd actuation_matrix(const RobotModel& robot);

/// N_p,i (n_i x (n_i - 3)), a basis of null(A_i): columns for phi1dot, phi2dot, q_kdot.
Eigen::MatrixXd platform_null_space(const RobotModel& robot, const double* q);

}  // namespace tandem::dyn
