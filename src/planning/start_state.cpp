// The start configuration: validated against the joint limits and the task, with the followers
// projected onto the closed chain (docs/design.md, "Choices where the paper is silent or wrong": the paper's own start is 2.9 mm apart).

#include <Eigen/Dense>
#include <cmath>
#include <sstream>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/core/error.hpp>
#include <tandem/planning/plan.hpp>

namespace tandem {
namespace {

// The loader refuses such a start at its key already; this covers scenes built in code.
void check_joint_limits(const SceneModel& scene) {
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    for (int k = 0; k < robot.joint_count(); ++k) {
      const double q = robot.initial_q[kin::kFirstJoint + k];
      const LinkModel& l = robot.arm.links[k];
      if (!(q > l.lower_limit_rad && q < l.upper_limit_rad)) {
        std::ostringstream s;
        s << scene.source_file << ": robots[" << i << "].initial.joints_rad[" << k << "] (robot '" << robot.name
          << "'): start " << q
          << " rad is not strictly inside the joint limits [" << l.lower_limit_rad << ", " << l.upper_limit_rad << "]";
        throw Error(s.str());
      }
    }
  }
}

/// Moves robot i's joints (Newton, square arm Jacobian) until f_i = target.
void project_onto(const RobotModel& robot, const Eigen::Vector3d& target, double* q, const std::string& where) {
  const int K = robot.joint_count();
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::Vector3d r = target - kin::object_pose(robot, q);
    if (r.norm() < 1e-14) return;
    std::array<std::array<double, 3>, kin::kMaxCoordinates> J;
    kin::end_effector_jacobian(robot, q, J);
    Eigen::MatrixXd Ja(3, K);
    for (int k = 0; k < K; ++k) Ja.col(k) << J[kin::kFirstJoint + k][0], J[kin::kFirstJoint + k][1], J[kin::kFirstJoint + k][2];
    const Eigen::VectorXd dq = Ja.completeOrthogonalDecomposition().solve(r);
    for (int k = 0; k < K; ++k) q[kin::kFirstJoint + k] += dq[k];
  }
  const Eigen::Vector3d r = target - kin::object_pose(robot, q);
  throw_unless(r.norm() < 1e-9, where + ": the start grasps disagree and robot '" + robot.name +
                                    "' cannot be projected onto the closed chain (residual " +
                                    std::to_string(r.norm()) + ")");
}

}  // namespace

Eigen::VectorXd consistent_start(const SceneModel& scene, double* residual_before) {
  check_joint_limits(scene);
  Eigen::VectorXd q(scene.coordinate_count());
  for (int i = 0; i < scene.robot_count(); ++i)
    q.segment(scene.coordinate_offset(i), scene.robots[i].coordinate_count()) = scene.robots[i].initial_q;
  const Eigen::Vector3d p0 = kin::object_pose(scene.robots[0], q.data());
  if (scene.task.expected_start) {
    const double gap = (p0.head<2>() - scene.task.expected_start->head<2>()).norm();
    std::ostringstream s;
    s << scene.source_file << ": task.start: the leader's start puts the object at (" << p0.transpose()
      << "), " << gap << " m from the stated start (tolerance " << scene.task.expected_start_tolerance_m << " m)";
    throw_unless(gap <= scene.task.expected_start_tolerance_m, s.str());
  }
  double worst = 0.0;
  for (int i = 1; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const int offset = scene.coordinate_offset(i);
    const Eigen::Vector3d pi = kin::object_pose(robot, q.data() + offset);
    worst = std::max(worst, (pi.head<2>() - p0.head<2>()).norm());
    const double orientation_gap = std::remainder(pi[2] - p0[2], 2 * M_PI);
    std::ostringstream s;
    s << scene.source_file << ": robots[" << robot.name << "]: the start grasps disagree: robot '" << robot.name
      << "' holds the object at (" << pi.transpose() << "), the leader at (" << p0.transpose() << ")";
    throw_unless((pi.head<2>() - p0.head<2>()).norm() < 0.05 && std::abs(orientation_gap) < 0.05, s.str());
    if (scene.generator.project_follower_start) {
      Eigen::Vector3d target = p0;
      target[2] = pi[2] - orientation_gap;  // keep the follower's branch of the angle
      project_onto(robot, target, q.data() + offset, scene.source_file);
    }
  }
  if (residual_before) *residual_before = worst;
  return q;
}

}  // namespace tandem
