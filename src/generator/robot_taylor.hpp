#pragma once
// Taylor expansions along qdot of one robot's f_i, J_i and A_i (value, first and second
// directional derivative, gradient), the building blocks of every error measure.

#include <Eigen/Core>

#include "generator/taylor_matrix.hpp"
#include <tandem/model/system_model.hpp>

namespace tandem::gen {

struct RobotTaylor {
  TaylorMatrix f;  // 3 x 1: virtual end-effector pose f_i
  TaylorMatrix J;  // 3 x n_i: J_i
  TaylorMatrix A;  // 3 x n_i: Pfaffian A_i

  Eigen::Vector3d pose() const { return f.v.col(0); }
  Eigen::Vector3d second_directional() const { return 2.0 * f.s2.col(0); }  // D^2 f[qdot, qdot]
};

/// Evaluates f_i, J_i and A_i of `robot` at (q, qdot) (pointers to n_i values each).
void evaluate_robot_taylor(const RobotModel& robot, const double* q, const double* qdot, RobotTaylor& out);

}  // namespace tandem::gen
