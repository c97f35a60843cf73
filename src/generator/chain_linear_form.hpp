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
#include <bit>
#include <cmath>
#include <cstdint>
#include <span>

#include "generator/index_jet.hpp"
#include "generator/soft_min_jet.hpp"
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

/// The block coordinates that a pair's jet can touch, ascending: of each side with a form (its
/// robot's coordinates from `offsets[side]` in the block; < 0: none), x, y and the variables of
/// its first `headings[side]` headings (theta, q_1 .. q_{headings - 1}). Every other entry of the
/// jet (value aside) is zero, so the penalties compose over these rows and columns only.
struct ActiveColumns {
  int count = 0;
  std::array<int, 2 * (kin::kMaxJoints + 3)> index{};
  ActiveColumns() = default;
  ActiveColumns(const std::array<int, 2>& offsets, const std::array<int, 2>& headings) {
    static_assert(kMaxBlockCoordinates <= 64, "one bit per block coordinate");
    std::uint64_t mask = 0;
    for (int side = 0; side < 2; ++side) {
      const int o = offsets[side];
      if (o < 0) continue;
      mask |= std::uint64_t{1} << (o + kin::kX) | std::uint64_t{1} << (o + kin::kY);
      for (int m = 0; m < headings[side]; ++m)
        mask |= std::uint64_t{1} << (o + (m == 0 ? kin::kTheta : kin::kFirstJoint + m - 1));
    }
    for (; mask != 0; mask &= mask - 1) index[count++] = std::countr_zero(mask);
  }
};

/// cos and sin of a grasp's turn phi_grasp (chain_linear_form of the object), once per robot.
struct GraspTurn {
  double c = 1.0, s = 0.0;
  GraspTurn() = default;
  explicit GraspTurn(double phi_rad) : c(std::cos(phi_rad)), s(std::sin(phi_rad)) {}
};

/// The form of nhat . p_W(q) for the point p_B (in the frame of `body`, a platform, link or the
/// object of `robot`): the chain's origin, base offset and link lengths, then p_B turned with
/// its frame. (n_x, n_y): the horizontal part of the pair's normal, signed for the side (heights
/// do not move).
/// `grasp`: GraspTurn(robot.grasp.phi_rad), when the caller keeps it.
inline ChainLinearForm chain_linear_form(const RobotModel& robot, const BodyId& body, const Eigen::Vector3d& p_B,
                                         double n_x, double n_y, const GraspTurn& grasp) {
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
  const double c = grasp.c, s = grasp.s;
  f.add_turned(frame, n_x, n_y, robot.grasp.x_m + c * p_B.x() - s * p_B.y(), robot.grasp.y_m + s * p_B.x() + c * p_B.y());
  return f;
}

/// The same, the grasp's turn computed here.
inline ChainLinearForm chain_linear_form(const RobotModel& robot, const BodyId& body, const Eigen::Vector3d& p_B,
                                         double n_x, double n_y) {
  return chain_linear_form(robot, body, p_B, n_x, n_y,
                           body.kind == BodyId::Kind::kObject ? GraspTurn(robot.grasp.phi_rad) : GraspTurn());
}

/// The cos, sin and rate of a chain's headings phi_0 .. phi_{M-1} at (q, qd) (a robot's coordinates).
struct ChainHeadings {
  int M = 0;
  std::array<double, kin::kMaxJoints + 1> c{}, s{}, rate{};
  ChainHeadings() = default;
  ChainHeadings(const double* q, const double* qd, int headings) : M(headings) {
    double phi = q[kin::kTheta], r = qd[kin::kTheta];
    for (int m = 0; m < M; ++m) {
      if (m > 0) {
        phi += q[kin::kFirstJoint + m - 1];
        r += qd[kin::kFirstJoint + m - 1];
      }
      c[m] = std::cos(phi);
      s[m] = std::sin(phi);
      rate[m] = r;
    }
  }
};

/// Adds the jet of f over the robot's block coordinates (q, qd: the robot's, from `offset` in
/// the block) to `out`: value, gradient, Hessian and D^3 f[qd, qd, .]. `hd`: the chain's headings
/// at (q, qd), at least f.headings of them.
inline void add_chain_form_jet(const ChainLinearForm& f, int offset, const double* q, const ChainHeadings& hd,
                               IndexJet& out) {
  const int M = f.headings;
  // Per heading: g_m = d/dphi, h_m = d2/dphi2, and -g_m (e_m . qd)^2 for the third derivative.
  std::array<double, kin::kMaxJoints + 1> g{}, h{}, t{};
  out.value += f.n_x * q[kin::kX] + f.n_y * q[kin::kY];
  for (int m = 0; m < M; ++m) {
    const double c = hd.c[m], s = hd.s[m], rate = hd.rate[m];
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

/// The same, the headings computed here.
inline void add_chain_form_jet(const ChainLinearForm& f, int offset, const double* q, const double* qd, IndexJet& out) {
  add_chain_form_jet(f, offset, q, ChainHeadings(q, qd, f.headings), out);
}

/// A soft minimum's term (generator/soft_min_jet.hpp) in closed form: d_i(q) = constant + the
/// forms of its two sides (a side whose robot is not in the block has no form: offsets < 0).
struct SoftMinTerm {
  double constant = 0.0;
  std::array<ChainLinearForm, 2> forms;
};

/// The jet of D = -k log sum_i exp(-d_i / k) over `terms` into `out` (reset to qd's size), the
/// same function as soft_min_jet over the terms' add_chain_form_jet jets, at a fraction of its
/// cost: every term's form shares its side's headings, so sum w_i (grad, Hess, D^3) d_i is the jet
/// of the weighted form sum w_i f_i (the forms are linear in their coefficients), and of each term
/// only grad d_i, Hess d_i qd and qd^T Hess d_i qd enter the mixing terms (suffix sums over the
/// headings, no Hessian per term). ws.mixing: as soft_min_jet's. `given`: a side's chain headings
/// at (q, qd), when the caller has them (at least the terms' headings), else computed here.
/// Returns the block coordinates the jet touches (every part of it, ws.mixing included, is zero
/// elsewhere): the loops run over those only, with each entry's arithmetic unchanged.
inline ActiveColumns add_soft_min_chain_jet(std::span<const SoftMinTerm> terms, const std::array<int, 2>& offsets, double k,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& qd, IndexJet& out,
                                   SoftMinWorkspace& ws, const std::array<const ChainHeadings*, 2>& given = {}) {
  const int n = static_cast<int>(qd.size()), T = static_cast<int>(terms.size());
  out.reset(n);
  ws.mixing.setZero(n, n);
  std::array<int, 2> M{0, 0};
  for (const SoftMinTerm& t : terms)
    for (int side = 0; side < 2; ++side) M[side] = std::max(M[side], t.forms[side].headings);
  const auto headings_of = [&](int side) {  // (none for a side without a form or with its headings given)
    const int o = std::max(offsets[side], 0);
    return ChainHeadings(q.data() + o, qd.data() + o, offsets[side] >= 0 && !given[side] ? M[side] : 0);
  };
  const ActiveColumns active(offsets, M);
  const int m_active = active.count;
  const int* S = active.index.data();
  const ChainHeadings h0 = headings_of(0), h1 = headings_of(1);
  const ChainHeadings* headings[2] = {given[0] ? given[0] : &h0, given[1] ? given[1] : &h1};
  // Per term: its value, gradient (column i of G) and Hess d_i qd (column i of U), qd^T Hess d_i qd.
  ws.weights.resize(T);
  // (grown, never shrunk: columns 0 .. T - 1 are this call's, zeroed here)
  if (ws.G.rows() != n || ws.G.cols() < T) {
    ws.G.resize(n, std::max<Eigen::Index>(T, ws.G.rows() == n ? ws.G.cols() : 0));
    ws.U.resize(n, ws.G.cols());
  }
  ws.G.leftCols(T).setZero();
  ws.U.leftCols(T).setZero();
  ws.Q.resize(T);
  const auto index = [](int offset, int v) { return offset + (v == 0 ? kin::kTheta : kin::kFirstJoint + v - 1); };
  double lowest = 0.0;
  for (int i = 0; i < T; ++i) {
    double value = terms[i].constant, Q = 0.0;
    for (int side = 0; side < 2; ++side) {
      if (offsets[side] < 0) continue;
      const ChainLinearForm& f = terms[i].forms[side];
      const ChainHeadings& hd = *headings[side];
      const double* qs = q.data() + offsets[side];
      value += f.n_x * qs[kin::kX] + f.n_y * qs[kin::kY];
      ws.G(offsets[side] + kin::kX, i) += f.n_x;
      ws.G(offsets[side] + kin::kY, i) += f.n_y;
      double g_suffix = 0.0, u_suffix = 0.0;
      for (int m = f.headings - 1; m >= 0; --m) {
        value += f.alpha[m] * hd.c[m] + f.beta[m] * hd.s[m];
        const double g = -f.alpha[m] * hd.s[m] + f.beta[m] * hd.c[m];
        const double hh = -(f.alpha[m] * hd.c[m] + f.beta[m] * hd.s[m]);
        g_suffix += g;
        u_suffix += hh * hd.rate[m];
        Q += hh * hd.rate[m] * hd.rate[m];
        ws.G(index(offsets[side], m), i) += g_suffix;
        ws.U(index(offsets[side], m), i) += u_suffix;
      }
    }
    ws.weights[i] = value;
    ws.Q[i] = Q;
    lowest = i == 0 ? value : std::min(lowest, value);
  }
  double sum = 0.0;
  for (double& w : ws.weights) sum += w = std::exp(-(w - lowest) / k);
  for (double& w : ws.weights) w /= sum;
  // sum w_i (grad, Hess, D^3) d_i: the jet of the weighted forms.
  for (int side = 0; side < 2; ++side) {
    if (offsets[side] < 0) continue;
    ChainLinearForm weighted;
    for (int i = 0; i < T; ++i) {
      const ChainLinearForm& f = terms[i].forms[side];
      const double w = ws.weights[i];
      weighted.n_x += w * f.n_x;
      weighted.n_y += w * f.n_y;
      for (int m = 0; m < f.headings; ++m) {
        weighted.alpha[m] += w * f.alpha[m];
        weighted.beta[m] += w * f.beta[m];
      }
      weighted.headings = std::max(weighted.headings, f.headings);
    }
    add_chain_form_jet(weighted, offsets[side], q.data() + offsets[side], *headings[side], out);
  }
  out.value = lowest - k * std::log(sum);
  // The mixing terms (soft_min_jet's formulas with delta_i = g_i - g, s_i = delta_i . qd), over
  // the active rows and columns (delta_i is zero elsewhere). The dot products stay Eigen's over
  // all of the block: their rounding follows their length.
  const double g_qd = out.grad.dot(qd);
  std::array<double, 2 * (kin::kMaxJoints + 3)> delta;  // delta_i at the active coordinates
  double* Mx = ws.mixing.data();
  const double* grad = out.grad.data();
  double* third = out.third.data();
  for (int i = 0; i < T; ++i) {
    const double w = ws.weights[i], wk = w / k;
    const double* Gi = ws.G.col(i).data();
    const double* Ui = ws.U.col(i).data();
    for (int a = 0; a < m_active; ++a) delta[a] = Gi[S[a]] - grad[S[a]];
    const double s = ws.G.col(i).dot(qd) - g_qd;
    for (int b = 0; b < m_active; ++b) {
      if (delta[b] == 0.0) continue;
      const double c = wk * delta[b];
      double* column = Mx + S[b] * n;
      for (int a = 0; a < m_active; ++a) column[S[a]] -= c * delta[a];
    }
    const double c_u = -2.0 * wk * s, c_delta = wk * (s * s / k - ws.Q[i]);
    for (int a = 0; a < m_active; ++a) third[S[a]] += c_u * Ui[S[a]] + c_delta * delta[a];
  }
  double* H = out.hess.data();
  for (int b = 0; b < m_active; ++b)
    for (int a = 0; a < m_active; ++a) H[S[a] + S[b] * n] += Mx[S[a] + S[b] * n];
  return active;
}

}  // namespace tandem::gen
