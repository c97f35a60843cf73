#pragma once
// Kinematics of one mobile manipulator (Sec. 7.1), templated on the scalar type so that the
// same code runs on double, Taylor2 and Jet3 numbers and its derivatives are exact.
//
// q = (x, y, theta, phi1, phi2, q_1 .. q_K). All joints are revolute about the vertical, so
// every chain point moves in the plane; heights enter only the geometry.

#include <array>
#include <cmath>

#include "autodiff/taylor2.hpp"
#include <tandem/model/system_model.hpp>

namespace tandem::kin {

inline constexpr int kMaxJoints = 8;
inline constexpr int kMaxCoordinates = kPlatformCoordinates + kMaxJoints;

enum Coordinate { kX = 0, kY = 1, kTheta = 2, kPhi1 = 3, kPhi2 = 4, kFirstJoint = 5 };

template <class S>
struct Point2 {
  S x{}, y{};
};

/// A planar frame: origin and heading in the world.
template <class S>
struct Frame2 {
  Point2<S> origin;
  S heading{};

  /// The point with coordinates (px, py) in this frame, in the world.
  template <class P>
  Point2<S> transform(const P& px, const P& py) const {
    using ad::sin_cos;
    return transform(sin_cos(heading), px, py);
  }
  /// The same with the heading's sine and cosine given (`t` = sin_cos(heading)).
  template <class P>
  Point2<S> transform(const ad::SinCos<S>& t, const P& px, const P& py) const {
    const S &c = t.cos, &s = t.sin;
    return {origin.x + c * px - s * py, origin.y + s * px + c * py};
  }
};

/// Every frame of the chain: platform P, links L_1..L_K (at their joints), gripper G, object O.
template <class S>
struct ChainFrames {
  ChainFrames() {}  // NOLINT: leaves the links unconstructed (below)
  int joints = 0;
  Frame2<S> platform;
  // link[0 .. joints-1], written by chain_frames; the others are never constructed, so that a
  // chain of Jet3 numbers (hundreds of bytes each) does not zero kMaxJoints frames per call.
  union {
    std::array<Frame2<S>, kMaxJoints> link;
  };
  Frame2<S> gripper;
  Frame2<S> object;
};

/// The chain at q, given the platform heading's sine and cosine (`platform` = sin_cos(q[kTheta]), for a
/// caller that needs them too). Each frame's sine and cosine is taken once: the last link's also
/// places the object.
template <class S>
ChainFrames<S> chain_frames(const RobotModel& robot, const S* q, const ad::SinCos<S>& platform) {
  using ad::sin_cos;
  ChainFrames<S> f;
  f.joints = robot.joint_count();
  f.platform.origin = {q[kX], q[kY]};
  f.platform.heading = q[kTheta];
  Point2<S> joint = f.platform.transform(platform, robot.arm.base_offset_m, 0.0);
  S heading = q[kTheta];
  const ad::SinCos<S>* last = &platform;  // the sine and cosine of `heading`
  ad::SinCos<S> t;
  for (int k = 0; k < f.joints; ++k) {
    heading = heading + q[kFirstJoint + k];
    f.link[k] = Frame2<S>{joint, heading};
    const double l = robot.arm.links[k].length_m;
    t = sin_cos(heading);
    last = &t;
    joint = {joint.x + l * t.cos, joint.y + l * t.sin};
  }
  f.gripper.origin = joint;
  f.gripper.heading = heading;
  f.object.origin = f.gripper.transform(*last, robot.grasp.x_m, robot.grasp.y_m);
  f.object.heading = heading + robot.grasp.phi_rad;
  return f;
}

template <class S>
ChainFrames<S> chain_frames(const RobotModel& robot, const S* q) {
  using ad::sin_cos;
  return chain_frames(robot, q, sin_cos(q[kTheta]));
}

/// f_i(q_i): pose (x, y, phi) of the virtual end-effector (eq. 3).
template <class S>
std::array<S, 3> virtual_end_effector(const RobotModel& robot, const S* q) {
  const ChainFrames<S> f = chain_frames(robot, q);
  return {f.object.origin.x, f.object.origin.y, f.object.heading};
}

/// f_i(q_i) in double, as an Eigen vector.
inline Eigen::Vector3d object_pose(const RobotModel& robot, const double* q) {
  const auto f = virtual_end_effector(robot, q);
  return {f[0], f[1], f[2]};
}

/// Column of J for a revolute axis (vertical) through `pivot`: d(p_O, phi)/d(angle).
template <class S>
std::array<S, 3> revolute_column(const Point2<S>& object, const Point2<S>& pivot) {
  return {-(object.y - pivot.y), object.x - pivot.x, S(1.0)};
}

/// J_i = df_i/dq_i (3 x n_i), column-major: J[c][row]. Closed form: x, y translate; theta and
/// every joint rotate about a vertical axis; the wheel angles do not move the chain.
template <class S>
void end_effector_jacobian(const RobotModel& robot, const S* q,
                           std::array<std::array<S, 3>, kMaxCoordinates>& J) {
  const ChainFrames<S> f = chain_frames(robot, q);
  J[kX] = {S(1.0), S(0.0), S(0.0)};
  J[kY] = {S(0.0), S(1.0), S(0.0)};
  J[kTheta] = revolute_column(f.object.origin, f.platform.origin);
  J[kPhi1] = {S(0.0), S(0.0), S(0.0)};
  J[kPhi2] = {S(0.0), S(0.0), S(0.0)};
  for (int k = 0; k < f.joints; ++k) J[kFirstJoint + k] = revolute_column(f.object.origin, f.link[k].origin);
}

/// A_i(q_i) (3 x n_i): Pfaffian matrix of the (2,0) platform, derived from the velocity map
/// thetadot = r/(2a) (phi2dot - phi1dot) (docs/design.md, "Choices where the paper is silent or wrong": the paper's printed third row
/// has the opposite sign). Row-major: A[row][c]; arm columns are zero.
template <class S>
void pfaffian(const RobotModel& robot, const S* q, std::array<std::array<S, kMaxCoordinates>, 3>& A) {
  using std::cos;
  using std::sin;
  const double r = robot.platform.wheel_radius_m, a = robot.platform.half_axle_m;
  const int n = robot.coordinate_count();
  for (auto& row : A)
    for (int c = 0; c < n; ++c) row[c] = S(0.0);
  using ad::sin_cos;
  const auto t = sin_cos(q[kTheta]);
  const S &c = t.cos, &s = t.sin;
  A[0][kX] = S(1.0);
  A[0][kPhi1] = -0.5 * r * c;
  A[0][kPhi2] = -0.5 * r * c;
  A[1][kY] = S(1.0);
  A[1][kPhi1] = -0.5 * r * s;
  A[1][kPhi2] = -0.5 * r * s;
  A[2][kTheta] = S(1.0);
  A[2][kPhi1] = S(r / (2.0 * a));
  A[2][kPhi2] = S(-r / (2.0 * a));
}

/// Symmetric 3x3 matrix P = J J^T of the manipulability ellipsoid (eq. 21): the full Jacobian
/// (x, y, theta and joint columns) or the arm columns only.
template <class S>
std::array<S, 6> manipulability_matrix(const RobotModel& robot, const S* q, ManipulabilityMeasure measure) {
  const ChainFrames<S> f = chain_frames(robot, q);
  std::array<S, 6> P{};  // xx, xy, xt, yy, yt, tt
  for (auto& p : P) p = S(0.0);
  // A revolute column's third entry is exactly 1: its products with it are the entries themselves
  // (the same numbers as multiplying, without the jet products).
  auto add_column = [&P](const std::array<S, 3>& c) {
    P[0] += c[0] * c[0]; P[1] += c[0] * c[1]; P[2] += c[0];
    P[3] += c[1] * c[1]; P[4] += c[1]; P[5] += 1.0;
  };
  if (measure == ManipulabilityMeasure::kFull) {
    P[0] += S(1.0);
    P[3] += S(1.0);
    add_column(revolute_column(f.object.origin, f.platform.origin));
  }
  for (int k = 0; k < f.joints; ++k) add_column(revolute_column(f.object.origin, f.link[k].origin));
  return P;
}

template <class S>
S determinant3(const std::array<S, 6>& P) {
  return P[0] * (P[3] * P[5] - P[4] * P[4]) - P[1] * (P[1] * P[5] - P[4] * P[2]) +
         P[2] * (P[1] * P[4] - P[3] * P[2]);
}

/// Adjugate of a symmetric 3x3 matrix (P^-1 = adj(P) / det(P)).
template <class S>
std::array<S, 6> adjugate3(const std::array<S, 6>& P) {
  return {P[3] * P[5] - P[4] * P[4], P[2] * P[4] - P[1] * P[5], P[1] * P[4] - P[2] * P[3],
          P[0] * P[5] - P[2] * P[2], P[1] * P[2] - P[0] * P[4], P[0] * P[3] - P[1] * P[1]};
}

/// w(q_i) = sqrt(det(J_i J_i^T)), eq. (22), without the platform, the object or the last joint:
/// det(J J^T) does not change when J refers to another point of the object (J becomes U J with
/// U = [[1, 0, -dy], [0, 1, dx], [0, 0, 1]], det U = 1) nor when the plane turns (the x, y rows by
/// an orthogonal 2 x 2), so it is a function of the pivots' relative positions alone: the platform's
/// (l_0 behind the arm base, full measure only) and joints 1 .. K, which q_1 .. q_(K-1) place
/// (docs/design.md, "Derivatives"). Three joints take the Cauchy-Binet sum in closed form, others
/// the determinant of P in the arm frame about the arm base. manipulability_matrix gives the
/// world-frame P the cooperative measure needs; its determinant is the same number up to rounding.
template <class S>
S manipulability(const RobotModel& robot, const S* q, ManipulabilityMeasure measure) {
  using ad::sin_cos;
  using std::sqrt;
  const bool full = measure == ManipulabilityMeasure::kFull;
  const double l0 = robot.arm.base_offset_m;
  const int joints = robot.joint_count();
  if (joints == 3) {
    // Cauchy-Binet: det(J J^T) = sum of det^2 over the 3-column subsets. With pivots p_0 (platform),
    // p_1 .. p_3 (joints), u = p_2 - p_1 = l_1 (c_1, s_1), v = p_3 - p_2 = l_2 (c_12, s_12):
    // {e_x, e_y, pivot} give 1 each, {e_x or e_y, p_i, p_j} |p_i - p_j|^2 together, and three pivots
    // the cross product of two sides: l_0 l_1 s_1, l_1 l_2 s_2, l_0 (l_1 s_1 + l_2 s_12) and
    // l_0 l_2 s_12 + l_1 l_2 s_2. The arm measure keeps the subset {p_1, p_2, p_3} alone.
    const double l1 = robot.arm.links[0].length_m, l2 = robot.arm.links[1].length_m;
    const auto t2 = sin_cos(q[kFirstJoint + 1]);
    const S arm = (l1 * l2) * t2.sin;
    if (!full) return sqrt(arm * arm);
    const auto t1 = sin_cos(q[kFirstJoint]);
    const auto t12 = sin_cos(q[kFirstJoint] + q[kFirstJoint + 1]);
    const double constant = 4.0 + 3.0 * l0 * l0 + 4.0 * l1 * l1 + 3.0 * l2 * l2;
    const S cosines = (4.0 * l0 * l1) * t1.cos + (4.0 * l1 * l2) * t2.cos + (2.0 * l0 * l2) * t12.cos;
    const S platform_joint_12 = (l0 * l1) * t1.sin;
    const S platform_joint_13 = l0 * (l1 * t1.sin + l2 * t12.sin);
    const S platform_joint_23 = (l0 * l2) * t12.sin + (l1 * l2) * t2.sin;
    return sqrt(cosines + constant + platform_joint_12 * platform_joint_12 + arm * arm +
                platform_joint_13 * platform_joint_13 + platform_joint_23 * platform_joint_23);
  }
  // About the arm base in the arm frame (platform heading 0) the revolute column of a pivot at (x, y)
  // is (y, -x, 1); the platform's pivot (-l_0, 0) and joint 1's (0, 0) are constants. P = [[a, b, c],
  // [b, d, e], [c, e, f]]: a = sum y^2, b = -sum x y, c = sum y, d = sum x^2, e = -sum x, f = the
  // number of pivots; the full Jacobian adds e_x, e_y (1 to a and d) and the platform's pivot (l_0^2
  // to d, l_0 to e).
  S a(full ? 1.0 : 0.0), b(0.0), c(0.0), d(full ? 1.0 + l0 * l0 : 0.0), e(full ? l0 : 0.0);
  const double f = joints + (full ? 1.0 : 0.0);
  S heading(0.0), x(0.0), y(0.0);
  for (int k = 0; k + 1 < joints; ++k) {
    heading = k == 0 ? q[kFirstJoint] : heading + q[kFirstJoint + k];
    const double l = robot.arm.links[k].length_m;
    const auto t = sin_cos(heading);
    x = k == 0 ? l * t.cos : x + l * t.cos;
    y = k == 0 ? l * t.sin : y + l * t.sin;
    a += y * y;
    b -= x * y;
    c += y;
    d += x * x;
    e -= x;
  }
  // det P with f a constant: a (d f - e^2) - b (b f - e c) + c (b e - d c).
  return sqrt(a * (d * f - e * e) - b * (b * f - e * c) + c * (b * e - d * c));
}

}  // namespace tandem::kin
