#include "generator/robot_taylor.hpp"

#include "autodiff/taylor2.hpp"
#include "kinematics/planar_kinematics.hpp"

namespace tandem::gen {
namespace {

/// Writes x into (row, col) of m. x carries the coordinates without the wheel angles: slots 0 .. 2
/// are x, y, theta, slot 3 + k joint k; the wheels' gradient entries are 0.
template <class T>
void store(const T& x, int row, int col, TaylorMatrix& m) {
  static_assert(kin::kPhi1 == 3 && kin::kPhi2 == 4 && kin::kFirstJoint == 5, "the wheel slots");
  m.v(row, col) = x.v;
  m.s1(row, col) = x.s1;
  m.s2(row, col) = x.s2;
  const int cols = m.cols();
  double* e = &m.E.coeffRef(row, col);  // e(j)(row, col) = E(row, j * cols + col)
  const Eigen::Index stride = m.E.rows() * cols;
  e[0] = x.e[0];
  e[stride] = x.e[1];
  e[2 * stride] = x.e[2];
  e[3 * stride] = 0.0;
  e[4 * stride] = 0.0;
  for (int j = kin::kFirstJoint; j < m.coordinates(); ++j) e[j * stride] = x.e[j - 2];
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
  out.f.resize(3, 1, n);
  store(frames.object.origin.x, 0, 0, out.f);
  store(frames.object.origin.y, 1, 0, out.f);
  store(frames.object.heading, 2, 0, out.f);

  // J as kin::end_effector_jacobian: x, y translate, theta and the joints rotate about vertical
  // axes, the wheel columns stay zero (resize zeroes them; nothing writes them).
  out.J.resize(3, n, n);
  const auto store_column = [&](const std::array<T, 3>& column, int c) {
    for (int r = 0; r < 3; ++r) store(column[r], r, c, out.J);
  };
  store_column({T(1.0), T(0.0), T(0.0)}, kin::kX);
  store_column({T(0.0), T(1.0), T(0.0)}, kin::kY);
  store_column(kin::revolute_column(frames.object.origin, frames.platform.origin), kin::kTheta);
  for (int k = 0; k < frames.joints; ++k)
    store_column(kin::revolute_column(frames.object.origin, frames.link[k].origin), kin::kFirstJoint + k);

  out.A.resize(3, n, n);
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
