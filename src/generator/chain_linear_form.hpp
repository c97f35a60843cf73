#pragma once
// A penalty pair's signed distance as a function of one robot's coordinates, in closed form
// (docs/design.md, "Collision penalties"). In the witness-point model the witness is fixed in its
// body and nhat is fixed, so nhat . p_W(q) is linear in the chain's translations and in the cos
// and sin of its headings phi_0 = theta, phi_m = theta + q_1 + ... + q_m (all joints revolute
// about the vertical; the base offset turns with theta, link j with phi_j, the object with phi_K):
//   f(q) = n_x x + n_y y + sum_m alpha_m cos phi_m + beta_m sin phi_m.
// Its gradient, Hessian and D^3 f[qd, qd, .] follow from d phi_m / dq = e_m, the indicator of
// (theta, q_1 .. q_m).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>

#include "generator/index_jet.hpp"
#include "kinematics/planar_kinematics.hpp"
#include <tandem/collision/collision_world.hpp>

namespace tandem::gen {

struct ChainLinearForm {
  double n_x = 0.0, n_y = 0.0;
  int headings = 0;  ///< phi_0 .. phi_{headings - 1} enter
  std::array<double, kin::kMaxJoints + 1> alpha{}, beta{};

  /// Adds (nx, ny) . (R(phi_m) p) for a point p given in a frame turned by phi_m.
  void add_turned(int m, double nx, double ny, double p_x, double p_y) {
    alpha[m] += nx * p_x + ny * p_y;
    beta[m] += ny * p_x - nx * p_y;
    headings = std::max(headings, m + 1);
  }
};

/// The form of nhat . p_W(q) for the point p_B (in the frame of `body`, a platform, link or the
/// object of `robot`): the chain's origin, base offset and link lengths, then p_B turned with
/// its frame. (n_x, n_y): the horizontal part of the pair's normal, signed for the side (heights
/// do not move).
inline ChainLinearForm chain_linear_form(const RobotModel& robot, const BodyId& body, const Eigen::Vector3d& p_B,
                                         double n_x, double n_y) {
  ChainLinearForm f;
  f.n_x = n_x;
  f.n_y = n_y;
  if (body.kind == BodyId::Kind::kPlatform) {
    f.add_turned(0, n_x, n_y, p_B.x(), p_B.y());
    return f;
  }
  const int frame = body.kind == BodyId::Kind::kLink ? body.index + 1 : robot.joint_count();  // phi of the body
  f.add_turned(0, n_x, n_y, robot.arm.base_offset_m, 0.0);
  for (int j = 1; j <= frame; ++j)  // joint j sits at the end of link j - 1; link j turns with phi_j
    if (j < frame || body.kind == BodyId::Kind::kObject) f.add_turned(j, n_x, n_y, robot.arm.links[j - 1].length_m, 0.0);
  if (body.kind == BodyId::Kind::kLink) {
    f.add_turned(frame, n_x, n_y, p_B.x(), p_B.y());
    return f;
  }
  // The object frame: the grasp point in the gripper frame (heading phi_K), turned by phi_grasp.
  const double c = std::cos(robot.grasp.phi_rad), s = std::sin(robot.grasp.phi_rad);
  f.add_turned(frame, n_x, n_y, robot.grasp.x_m + c * p_B.x() - s * p_B.y(), robot.grasp.y_m + s * p_B.x() + c * p_B.y());
  return f;
}

/// Adds the jet of f over the robot's block coordinates (q, qd: the robot's, from `offset` in
/// the block) to `out`: value, gradient, Hessian and D^3 f[qd, qd, .].
inline void add_chain_form_jet(const ChainLinearForm& f, int offset, const double* q, const double* qd, IndexJet& out) {
  const int M = f.headings;
  // Per heading: g_m = d/dphi, h_m = d2/dphi2, and -g_m (e_m . qd)^2 for the third derivative.
  std::array<double, kin::kMaxJoints + 1> g{}, h{}, t{};
  double phi = q[kin::kTheta], rate = qd[kin::kTheta];
  out.value += f.n_x * q[kin::kX] + f.n_y * q[kin::kY];
  for (int m = 0; m < M; ++m) {
    if (m > 0) {
      phi += q[kin::kFirstJoint + m - 1];
      rate += qd[kin::kFirstJoint + m - 1];
    }
    const double c = std::cos(phi), s = std::sin(phi);
    out.value += f.alpha[m] * c + f.beta[m] * s;
    g[m] = -f.alpha[m] * s + f.beta[m] * c;
    h[m] = -(f.alpha[m] * c + f.beta[m] * s);
    t[m] = -g[m] * rate * rate;
  }
  // phi_m moves with variable v (0: theta, j: q_j) for every m >= v: suffix sums over m.
  for (int m = M - 2; m >= 0; --m) {
    g[m] += g[m + 1];
    h[m] += h[m + 1];
    t[m] += t[m + 1];
  }
  auto index = [&](int v) { return offset + (v == 0 ? kin::kTheta : kin::kFirstJoint + v - 1); };
  out.grad[offset + kin::kX] += f.n_x;
  out.grad[offset + kin::kY] += f.n_y;
  for (int a = 0; a < M; ++a) {
    out.grad[index(a)] += g[a];
    out.third[index(a)] += t[a];
    for (int b = 0; b < M; ++b) out.hess(index(a), index(b)) += h[std::max(a, b)];
  }
}

}  // namespace tandem::gen
