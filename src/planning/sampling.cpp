#include "planning/sampling.hpp"

#include <cmath>

#include "generator/block.hpp"
#include "generator/index_terms.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::planning {
namespace {

/// Fills the sample's torques, manipulability and object pose from its t, q, qd and qdd.
void complete_sample(const SceneModel& scene, TrajectorySample& s) {
  const Eigen::VectorXd& q = s.q;
  s.u = dyn::reduced_torques(scene, q, s.qd, s.qdd);
  s.w.resize(scene.robot_count());
  for (int i = 0; i < scene.robot_count(); ++i)
    s.w[i] = gen::single_manipulability(scene.robots[i], q.data() + scene.coordinate_offset(i),
                                        scene.generator.manipulability);
  s.w_total = gen::cooperative_manipulability(scene, q);
  s.object_pose = kin::object_pose(scene.robots[0], q.data());
}

}  // namespace

TrajectorySample make_sample(const SceneModel& scene, gen::Generator& generator, double t, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& qd, gen::GeneratorDiagnostics& diag) {
  TrajectorySample s;
  s.t = t;
  s.q = q;
  s.qd = qd;
  generator.acceleration(t, q, qd, s.qdd, &diag);
  complete_sample(scene, s);
  return s;
}

TrajectorySample make_sample(const SceneModel& scene, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd) {
  TrajectorySample s;
  s.t = t;
  s.q = q;
  s.qd = qd;
  s.qdd = qdd;
  complete_sample(scene, s);
  return s;
}

void accumulate_metrics(const SceneModel& scene, const TrajectorySample& s, const gen::GeneratorDiagnostics& diag,
                        PlanMetrics& m) {
  accumulate_sample_metrics(scene, s, m);
  accumulate_diagnostics(diag, m);
}

void accumulate_sample_metrics(const SceneModel& scene, const TrajectorySample& s, PlanMetrics& m) {
  const int R = scene.robot_count();
  if (m.max_abs_torque.empty()) {
    for (const auto& r : scene.robots) {
      m.max_abs_torque.push_back(Eigen::VectorXd::Zero(r.control_count()));
      m.torque_ratio.push_back(Eigen::VectorXd::Constant(r.control_count(), r.torque_limits.size() ? 0.0 : NAN));
    }
  }
  const Eigen::Vector3d p0 = s.object_pose;
  for (int i = 0; i < R; ++i) {
    const RobotModel& robot = scene.robots[i];
    const int nu = robot.control_count(), offset = scene.coordinate_offset(i);
    const Eigen::VectorXd u = s.u.segment(scene.control_offset(i), nu).cwiseAbs();
    m.max_abs_torque[i] = m.max_abs_torque[i].cwiseMax(u);
    if (robot.torque_limits.size()) {
      m.torque_ratio[i] = m.torque_ratio[i].cwiseMax(u.cwiseQuotient(robot.torque_limits));
      m.max_torque_ratio = std::max(m.max_torque_ratio, m.torque_ratio[i].maxCoeff());
    }
    const double* qi = s.q.data() + offset;
    if (i > 0) {
      const Eigen::Vector3d pi = kin::object_pose(robot, qi);
      m.closed_chain_residual_max_m = std::max(m.closed_chain_residual_max_m, (pi.head<2>() - p0.head<2>()).norm());
      m.closed_chain_orientation_residual_max_rad =
          std::max(m.closed_chain_orientation_residual_max_rad, std::abs(std::remainder(pi[2] - p0[2], 2 * M_PI)));
    }
    std::array<std::array<double, kin::kMaxCoordinates>, 3> A;
    kin::pfaffian(robot, qi, A);
    for (int r = 0; r < 3; ++r) {
      double v = 0.0;
      for (int c = 0; c < robot.coordinate_count(); ++c) v += A[r][c] * s.qd[offset + c];
      m.nonholonomic_residual_max = std::max(m.nonholonomic_residual_max, std::abs(v));
    }
    for (int k = 0; k < robot.joint_count(); ++k) {
      const double q = qi[kin::kFirstJoint + k];
      const LinkModel& l = robot.arm.links[k];
      const double use = q >= 0 ? q / l.upper_limit_rad : q / l.lower_limit_rad;
      m.joint_limit_use_max = std::max(m.joint_limit_use_max, use);
    }
  }
}

void accumulate_diagnostics(const gen::GeneratorDiagnostics& diag, PlanMetrics& m) {
  m.cond_E_max = std::max(m.cond_E_max, diag.condition_E);
  m.cond_JR_max = std::max(m.cond_JR_max, diag.condition_JR);
  m.hessian_floor_lift_max = std::max(m.hessian_floor_lift_max, diag.floor_lift);
  m.min_distance_m = std::min(m.min_distance_m, diag.min_distance_m);
}

double goal_distance(const SceneModel& scene, const Eigen::VectorXd& q) {
  return (kin::object_pose(scene.robots[0], q.data()) - scene.task.goal).norm();
}

bool stop_criterion_met(const SceneModel& scene, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  if (!(goal_distance(scene, q) < scene.generator.e_p)) return false;
  for (int i = 0; i < scene.robot_count(); ++i)
    if (!(qd.segment(scene.coordinate_offset(i), scene.robots[i].coordinate_count()).norm() < scene.generator.e_v))
      return false;
  return true;
}

}  // namespace tandem::planning
