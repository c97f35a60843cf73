#include "dynamics/robot_dynamics.hpp"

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

template <int N>
void generalized_force_fixed(const RobotModel& robot, const ObjectModel& object, double object_share, const double* q,
                             const double* qdot, const double* qdd, double* force) {
  using T = ad::Taylor2<N>;
  const int n = robot.coordinate_count();
  std::array<T, N> x;
  for (int j = 0; j < n; ++j) x[j] = T::variable(q[j], qdot[j], j);
  Eigen::Map<Eigen::VectorXd> y(force, n);
  y.setZero();
  // m J^T (J qdd + Jdot qd): the point's acceleration, no n x n product.
  const auto point = [&](double m, const kin::Point2<T>& p) {
    double ax = 2.0 * p.x.s2, ay = 2.0 * p.y.s2;
    for (int j = 0; j < n; ++j) {
      ax += p.x.e[j] * qdd[j];
      ay += p.y.e[j] * qdd[j];
    }
    for (int j = 0; j < n; ++j) y[j] += m * (p.x.e[j] * ax + p.y.e[j] * ay);
  };
  const auto rotor = [&](double inertia, const T& heading) {
    double a = 0.0;
    for (int j = 0; j < n; ++j) a += heading.e[j] * qdd[j];
    for (int j = 0; j < n; ++j) y[j] += inertia * heading.e[j] * a;
  };
  for_each_body(robot, object, object_share, x.data(), point, rotor);
  add_friction(robot, qdot, y);
}

}  // namespace

void robot_dynamics(const RobotModel& robot, const ObjectModel& object, double object_share,
                    const double* q, const double* qdot, RobotDynamics& out) {
  if (robot.coordinate_count() <= 8) return robot_dynamics_fixed<8>(robot, object, object_share, q, qdot, out);
  robot_dynamics_fixed<kin::kMaxCoordinates>(robot, object, object_share, q, qdot, out);
}

void generalized_force(const RobotModel& robot, const ObjectModel& object, double object_share, const double* q,
                       const double* qdot, const double* qdd, double* force) {
  if (robot.coordinate_count() <= 8)
    return generalized_force_fixed<8>(robot, object, object_share, q, qdot, qdd, force);
  generalized_force_fixed<kin::kMaxCoordinates>(robot, object, object_share, q, qdot, qdd, force);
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
