#include "dynamics/robot_dynamics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "autodiff/taylor2.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::dyn {
namespace {

/// Calls point(m, p) and rotor(I, heading) for every body of the robot (a Taylor2 chain seeded
/// with qdot: p.x.e is the Jacobian row of the point, heading.e the constant heading row).
template <class T, class Point, class Rotor>
void for_each_body(const RobotModel& robot, const ObjectModel& object, double object_share, const T* x,
                   Point&& point, Rotor&& rotor) {
  const kin::ChainFrames<T> f = kin::chain_frames(robot, x);
  const PlatformModel& p = robot.platform;
  point(p.mass_kg, f.platform.transform(p.com_x_m, 0.0));
  rotor(p.inertia_zz_kgm2 + 2.0 * p.wheel_yaw_inertia_kgm2, f.platform.heading);
  // Wheel 1 is the right wheel (y = -a in P): its rolling speed is v - a thetadot (Sec. 7.1).
  point(p.wheel_mass_kg, f.platform.transform(0.0, -p.half_axle_m));
  point(p.wheel_mass_kg, f.platform.transform(0.0, p.half_axle_m));
  rotor(p.wheel_spin_inertia_kgm2, x[kin::kPhi1]);
  rotor(p.wheel_spin_inertia_kgm2, x[kin::kPhi2]);
  for (int k = 0; k < robot.joint_count(); ++k) {
    const LinkModel& link = robot.arm.links[k];
    point(link.mass_kg, f.link[k].transform(link.com_m, 0.0));
    rotor(link.inertia_zz_kgm2, f.link[k].heading);
  }
  if (object_share > 0.0) {
    point(object_share * object.mass_kg, f.object.origin);
    rotor(object_share * object.inertia_zz_kgm2, f.object.heading);
  }
}

/// Adds the viscous friction of the wheels and joints to F.
template <class Vector>
void add_friction(const RobotModel& robot, const double* qdot, Vector& F) {
  const PlatformModel& p = robot.platform;
  F[kin::kPhi1] += p.wheel_viscous_friction_Nms * qdot[kin::kPhi1];
  F[kin::kPhi2] += p.wheel_viscous_friction_Nms * qdot[kin::kPhi2];
  for (int k = 0; k < robot.joint_count(); ++k)
    F[kin::kFirstJoint + k] += robot.arm.links[k].viscous_friction_Nms * qdot[kin::kFirstJoint + k];
}

template <int N>
void robot_dynamics_fixed(const RobotModel& robot, const ObjectModel& object, double object_share, const double* q,
                          const double* qdot, RobotDynamics& out) {
  using T = ad::Taylor2<N>;
  const int n = robot.coordinate_count();
  out.M.setZero(n, n);
  out.F.setZero(n);
  std::array<T, N> x;
  for (int j = 0; j < n; ++j) x[j] = T::variable(q[j], qdot[j], j);
  // A point mass m at the planar point p: M += m J^T J, F += m J^T (Jdot qd), Jdot qd = D^2 p[qd, qd].
  const auto point = [&](double m, const kin::Point2<T>& p) {
    const Eigen::Vector2d acc_bias(2.0 * p.x.s2, 2.0 * p.y.s2);
    Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, N> J(2, n);
    for (int j = 0; j < n; ++j) J.col(j) << p.x.e[j], p.y.e[j];
    out.M.noalias() += m * J.transpose() * J;
    out.F.noalias() += m * J.transpose() * acc_bias;
  };
  // A rotational inertia I about the vertical for a heading with constant row j: M += I j^T j.
  const auto rotor = [&](double inertia, const T& heading) {
    const Eigen::Map<const Eigen::Matrix<double, 1, Eigen::Dynamic>> j(heading.e.data(), n);
    out.M.noalias() += inertia * j.transpose() * j;
  };
  for_each_body(robot, object, object_share, x.data(), point, rotor);
  add_friction(robot, qdot, out.F);
}

/// The generalised force of the bodies on one rigid body of the chain: a point p of it whose
/// velocity Jacobian has the columns x, y (translation), theta (rotation about the platform
/// origin P) and the joints up to `last_joint` (rotation about joint k's axis o_k); the wheels
/// do not move it. Its acceleration is J qdd + b, with b = -sum_s omega_s^2 d_s over the chain's
/// segments d_s from P to p (P to o_0 on the platform, o_k to o_{k+1} on link k, the last to p)
/// turning at the segments' rates omega_s (planar rigid bodies: no Coriolis term besides these).
struct ChainForce {
  const double* qdd;
  double* y;
  kin::Point2<double> P;
  std::array<kin::Point2<double>, kin::kMaxJoints> o;  // joint axes
  std::array<double, kin::kMaxJoints + 1> omega;        // omega[0] platform, omega[k + 1] link k
  std::array<double, kin::kMaxJoints + 1> alpha;        // the same with qdd: the headings' accelerations

  static double perp_dot(double vx, double vy, double ax, double ay) { return -vy * ax + vx * ay; }

  /// m J^T (J qdd + b) for the point p of the body that ends after `joints` joints (0: platform).
  void point(double m, const kin::Point2<double>& p, int joints) const {
    // J qdd + b, accumulated along the chain from P.
    double ax = qdd[kin::kX], ay = qdd[kin::kY];
    kin::Point2<double> from = P;
    for (int s = 0; s <= joints; ++s) {
      const kin::Point2<double>& to = s < joints ? o[s] : p;
      const double dx = to.x - from.x, dy = to.y - from.y;
      // d_s turns at omega_s (rate) and alpha_s (the qdd part): alpha perp(d) - omega^2 d, summed
      // over the segments from P up to p.
      ax += -alpha[s] * dy - omega[s] * omega[s] * dx;
      ay += alpha[s] * dx - omega[s] * omega[s] * dy;
      from = to;
    }
    y[kin::kX] += m * ax;
    y[kin::kY] += m * ay;
    y[kin::kTheta] += m * perp_dot(p.x - P.x, p.y - P.y, ax, ay);
    for (int k = 0; k < joints; ++k) y[kin::kFirstJoint + k] += m * perp_dot(p.x - o[k].x, p.y - o[k].y, ax, ay);
  }

  /// I j^T (j qdd) for the heading of the body that ends after `joints` joints.
  void rotor(double inertia, int joints) const {
    const double a = inertia * alpha[joints];
    y[kin::kTheta] += a;
    for (int k = 0; k < joints; ++k) y[kin::kFirstJoint + k] += a;
  }
};

}  // namespace

void robot_dynamics(const RobotModel& robot, const ObjectModel& object, double object_share,
                    const double* q, const double* qdot, RobotDynamics& out) {
  if (robot.coordinate_count() <= 8) return robot_dynamics_fixed<8>(robot, object, object_share, q, qdot, out);
  robot_dynamics_fixed<kin::kMaxCoordinates>(robot, object, object_share, q, qdot, out);
}

void generalized_force(const RobotModel& robot, const ObjectModel& object, double object_share, const double* q,
                       const double* qdot, const double* qdd, double* force) {
  // for_each_body's bodies in double: the Jacobians' columns and the velocity-product terms of a
  // planar chain in closed form (docs/design.md, "Output samples"), no Taylor chain.
  const int n = robot.coordinate_count(), K = robot.joint_count();
  const kin::ChainFrames<double> f = kin::chain_frames(robot, q);
  ChainForce c{qdd, force, f.platform.origin, {}, {}, {}};
  std::fill(force, force + n, 0.0);
  c.omega[0] = qdot[kin::kTheta];
  c.alpha[0] = qdd[kin::kTheta];
  for (int k = 0; k < K; ++k) {
    c.o[k] = f.link[k].origin;
    c.omega[k + 1] = c.omega[k] + qdot[kin::kFirstJoint + k];
    c.alpha[k + 1] = c.alpha[k] + qdd[kin::kFirstJoint + k];
  }
  const PlatformModel& p = robot.platform;
  c.point(p.mass_kg, f.platform.transform(p.com_x_m, 0.0), 0);
  c.rotor(p.inertia_zz_kgm2 + 2.0 * p.wheel_yaw_inertia_kgm2, 0);
  c.point(p.wheel_mass_kg, f.platform.transform(0.0, -p.half_axle_m), 0);
  c.point(p.wheel_mass_kg, f.platform.transform(0.0, p.half_axle_m), 0);
  force[kin::kPhi1] += p.wheel_spin_inertia_kgm2 * qdd[kin::kPhi1];
  force[kin::kPhi2] += p.wheel_spin_inertia_kgm2 * qdd[kin::kPhi2];
  for (int k = 0; k < K; ++k) {
    const LinkModel& link = robot.arm.links[k];
    c.point(link.mass_kg, f.link[k].transform(link.com_m, 0.0), k + 1);
    c.rotor(link.inertia_zz_kgm2, k + 1);
  }
  if (object_share > 0.0) {
    c.point(object_share * object.mass_kg, f.object.origin, K);
    c.rotor(object_share * object.inertia_zz_kgm2, K);
  }
  add_friction(robot, qdot, force);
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
