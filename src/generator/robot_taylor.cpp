#include "generator/robot_taylor.hpp"

#include <initializer_list>

#include "autodiff/taylor2.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::gen {
namespace {

/// Writes x into (row, col) of m: value, rates and the gradient entries of m.active (x carries the
/// coordinates without the wheel angles: slots 0 .. 2 are x, y, theta, slot 3 + k joint k).
template <class T>
[[gnu::always_inline]] inline void store(const T& x, int row, int col, TaylorMatrix& m) {
  static_assert(kin::kPhi1 == 3 && kin::kPhi2 == 4 && kin::kFirstJoint == 5, "the wheel slots");
  m.v(row, col) = x.v;
  m.s1(row, col) = x.s1;
  m.s2(row, col) = x.s2;
  const int cols = m.cols();
  double* e = &m.E.coeffRef(row, col);  // e(j)(row, col) = E(row, j * cols + col)
  const Eigen::Index stride = m.E.rows() * cols;
  for (int j : m.active) e[j * stride] = x.e[j < kin::kPhi1 ? j : j - 2];
}

/// m.active := `first`, then the joints (no allocation once m holds them).
void set_active(std::initializer_list<int> first, int joints, TaylorMatrix& m) {
  m.active.assign(first);
  for (int k = 0; k < joints; ++k) m.active.push_back(kin::kFirstJoint + k);
}

/// On Taylor2<N>, N >= the robot's coordinates without the two wheel angles (the numbers' cost
/// grows with N): f, J and A do not depend on the wheel angles (the chain starts at the platform's
/// pose, A at its heading), so their slots would hold zeros. Every other slot holds the number an
/// evaluation over all coordinates gives (each slot's arithmetic is its own).
template <int N>
void evaluate_robot_taylor_fixed(const RobotModel& robot, const double* q, const double* qdot, RobotTaylor& out) {
  using T = ad::Taylor2<N>;
  const int n = robot.coordinate_count();
  std::array<T, N + 2> x;  // the coordinates, the wheels among them
  for (int j = 0; j < n; ++j) {
    const bool wheel = j == kin::kPhi1 || j == kin::kPhi2;
    x[j] = wheel ? T(q[j]) : T::variable(q[j], qdot[j], j < kin::kPhi1 ? j : j - 2);
  }

  // One chain for f and J (kin::virtual_end_effector and kin::end_effector_jacobian each build it).
  const kin::ChainFrames<T> frames = kin::chain_frames(robot, x.data());
  // The gradient entries each matrix can have (the others stay zero from resize): f moves with x, y,
  // theta and the joints, J's columns are differences of chain points (not x, y) and constants, A
  // depends on theta alone; none on the wheel angles.
  const int joints = robot.joint_count();
  out.f.resize(3, 1, n);
  set_active({kin::kX, kin::kY, kin::kTheta}, joints, out.f);
  out.J.resize(3, n, n);
  set_active({kin::kTheta}, joints, out.J);
  out.A.resize(3, n, n);
  set_active({kin::kTheta}, 0, out.A);
  store(frames.object.origin.x, 0, 0, out.f);
  store(frames.object.origin.y, 1, 0, out.f);
  store(frames.object.heading, 2, 0, out.f);

  // J as kin::end_effector_jacobian: x, y translate, theta and the joints rotate about vertical
  // axes, the wheel columns stay zero (resize zeroes them; nothing writes them).
  const auto store_column = [&](const std::array<T, 3>& column, int c) {
    for (int r = 0; r < 3; ++r) store(column[r], r, c, out.J);
  };
  store_column({T(1.0), T(0.0), T(0.0)}, kin::kX);
  store_column({T(0.0), T(1.0), T(0.0)}, kin::kY);
  store_column(kin::revolute_column(frames.object.origin, frames.platform.origin), kin::kTheta);
  for (int k = 0; k < frames.joints; ++k)
    store_column(kin::revolute_column(frames.object.origin, frames.link[k].origin), kin::kFirstJoint + k);

  std::array<std::array<T, kin::kMaxCoordinates>, 3> A;
  kin::pfaffian(robot, x.data(), A);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < n; ++c) store(A[r][c], r, c, out.A);
}

}  // namespace

void evaluate_robot_taylor(const RobotModel& robot, const double* q, const double* qdot, RobotTaylor& out) {
  if (robot.coordinate_count() <= 8) return evaluate_robot_taylor_fixed<6>(robot, q, qdot, out);  // up to 3 joints
  evaluate_robot_taylor_fixed<kin::kMaxCoordinates>(robot, q, qdot, out);
}

}  // namespace tandem::gen
