#include "dynamics/robot_dynamics.hpp"

#include <cmath>

#include "autodiff/taylor2.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::dyn {
namespace {

using T = ad::Taylor2<kin::kMaxCoordinates>;

/// Adds a point mass m at the planar point p (a Taylor2 pair seeded with qdot).
void add_point_mass(double m, const kin::Point2<T>& p, int n, RobotDynamics& out) {
  Eigen::Vector2d acc_bias(2.0 * p.x.s2, 2.0 * p.y.s2);  // Jdot qd = D^2 p[qd, qd]
  Eigen::Matrix<double, 2, Eigen::Dynamic> J(2, n);
  for (int j = 0; j < n; ++j) J.col(j) << p.x.e[j], p.y.e[j];
  out.M.noalias() += m * J.transpose() * J;
  out.F.noalias() += m * J.transpose() * acc_bias;
}

/// Adds a rotational inertia I about the vertical for a heading with constant row j (from e).
void add_rotor(double inertia, const T& heading, int n, RobotDynamics& out) {
  Eigen::RowVectorXd j(n);
  for (int c = 0; c < n; ++c) j[c] = heading.e[c];
  out.M.noalias() += inertia * j.transpose() * j;
}

}  // namespace

void robot_dynamics(const RobotModel& robot, const ObjectModel& object, double object_share,
                    const double* q, const double* qdot, RobotDynamics& out) {
  const int n = robot.coordinate_count();
  out.M.setZero(n, n);
  out.F.setZero(n);
  std::array<T, kin::kMaxCoordinates> x;
  for (int j = 0; j < n; ++j) x[j] = T::variable(q[j], qdot[j], j);
  const kin::ChainFrames<T> f = kin::chain_frames(robot, x.data());
  const PlatformModel& p = robot.platform;

  add_point_mass(p.mass_kg, f.platform.transform(p.com_x_m, 0.0), n, out);
  add_rotor(p.inertia_zz_kgm2 + 2.0 * p.wheel_yaw_inertia_kgm2, f.platform.heading, n, out);
  // Wheel 1 is the right wheel (y = -a in P): its rolling speed is v - a thetadot (Sec. 7.1).
  add_point_mass(p.wheel_mass_kg, f.platform.transform(0.0, -p.half_axle_m), n, out);
  add_point_mass(p.wheel_mass_kg, f.platform.transform(0.0, p.half_axle_m), n, out);
  add_rotor(p.wheel_spin_inertia_kgm2, x[kin::kPhi1], n, out);
  add_rotor(p.wheel_spin_inertia_kgm2, x[kin::kPhi2], n, out);
  for (int k = 0; k < robot.joint_count(); ++k) {
    const LinkModel& link = robot.arm.links[k];
    add_point_mass(link.mass_kg, f.link[k].transform(link.com_m, 0.0), n, out);
    add_rotor(link.inertia_zz_kgm2, f.link[k].heading, n, out);
  }
  if (object_share > 0.0) {
    add_point_mass(object_share * object.mass_kg, f.object.origin, n, out);
    add_rotor(object_share * object.inertia_zz_kgm2, f.object.heading, n, out);
  }
  out.F[kin::kPhi1] += p.wheel_viscous_friction_Nms * qdot[kin::kPhi1];
  out.F[kin::kPhi2] += p.wheel_viscous_friction_Nms * qdot[kin::kPhi2];
  for (int k = 0; k < robot.joint_count(); ++k)
    out.F[kin::kFirstJoint + k] += robot.arm.links[k].viscous_friction_Nms * qdot[kin::kFirstJoint + k];
}

Eigen::MatrixXd actuation_matrix(const RobotModel& robot) {
  const int n = robot.coordinate_count();
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(n, robot.control_count());
  B(kin::kPhi1, 0) = 1.0;
  B(kin::kPhi2, 1) = 1.0;
  for (int k = 0; k < robot.joint_count(); ++k) B(kin::kFirstJoint + k, 2 + k) = 1.0;
  return B;
}

Eigen::MatrixXd platform_null_space(const RobotModel& robot, const double* q) {
  const int n = robot.coordinate_count();
  const double r = robot.platform.wheel_radius_m, a = robot.platform.half_axle_m;
  const double c = std::cos(q[kin::kTheta]), s = std::sin(q[kin::kTheta]);
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n - kPlatformConstraints);
  // qdot = N eta, eta = (phi1dot, phi2dot, q_kdot): the velocity map of Sec. 7.1.
  N.block<3, 2>(0, 0) << 0.5 * r * c, 0.5 * r * c, 0.5 * r * s, 0.5 * r * s, -r / (2 * a), r / (2 * a);
  N.block(kin::kPhi1, 0, n - 3, n - 3).setIdentity();
  return N;
}

}  // namespace tandem::dyn
