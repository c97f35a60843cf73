#include "generator/index_terms.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <type_traits>

#include "kinematics/planar_kinematics.hpp"
#include <tandem/planning/plan_status.hpp>

namespace tandem::gen {
namespace {

/// Indices of a term's variables in the block, without a heap allocation.
struct TermVariables {
  std::array<int, kMaxJetVariables> index{};
  int count = 0;
  void push_back(int v) {
    TANDEM_CHECK(count < kMaxJetVariables, "an index term over more than " + std::to_string(kMaxJetVariables) +
                                               " variables (check_generator_limits lets none through)");
    index[count++] = v;
  }
  std::span<const int> span() const { return {index.data(), static_cast<std::size_t>(count)}; }
};

TermVariables joint_variables(const RobotModel& robot, int offset) {
  TermVariables vars;
  for (int k = 0; k < robot.joint_count(); ++k) vars.push_back(offset + kin::kFirstJoint + k);
  return vars;
}

/// w = 1/sqrt(det(sum_i adj(P_i)/det(P_i))), evaluated on any scalar type.
template <class S>
S cooperative_w(const SceneModel& scene, const BlockLayout& layout, const S* x) {
  using std::sqrt;
  std::array<S, 6> sum{};
  for (auto& s : sum) s = S(0.0);
  const ManipulabilityMeasure measure = scene.generator.manipulability;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const auto P = kin::manipulability_matrix(scene.robots[i], x + layout[i], measure);
    const auto adj = kin::adjugate3(P);
    const S inv_det = 1.0 / kin::determinant3(P);
    for (int k = 0; k < 6; ++k) sum[k] += adj[k] * inv_det;
  }
  return 1.0 / sqrt(kin::determinant3(sum));
}

/// Robot i's share adj(P_i)/det(P_i) of eq. (55) over its heading and joints (jet slots 0 ..
/// joints), the other coordinates constant.
template <int M>
std::array<ad::Jet3<M>, 6> cooperative_share(const RobotModel& robot, const double* q, const double* qdot,
                                             ManipulabilityMeasure measure) {
  using K = ad::Jet3<M>;
  std::array<K, kin::kMaxCoordinates> x;
  for (int c = 0; c < robot.coordinate_count(); ++c) x[c] = K(q[c]);
  x[kin::kTheta] = ad::jet3_variable<M>(q[kin::kTheta], qdot[kin::kTheta], 0);
  for (int k = 0; k < robot.joint_count(); ++k)
    x[kin::kFirstJoint + k] = ad::jet3_variable<M>(q[kin::kFirstJoint + k], qdot[kin::kFirstJoint + k], 1 + k);
  const auto P = kin::manipulability_matrix(robot, x.data(), measure);
  const auto adj = kin::adjugate3(P);
  const K inv_det = 1.0 / kin::determinant3(P);
  std::array<K, 6> share;
  for (int k = 0; k < 6; ++k) share[k] = adj[k] * inv_det;
  return share;
}

/// The Jet3<N> of a Jet3<M> over `m` variables that are slots first .. first+m-1 of N.
template <int N, int M>
ad::Jet3<N> embed_jet(const ad::Jet3<M>& a, int first, int m) {
  auto embed_taylor = [&](const ad::Taylor2<M>& t) {
    ad::Taylor2<N> r(t.v);
    r.s1 = t.s1;
    r.s2 = t.s2;
    for (int j = 0; j < m; ++j) r.e[first + j] = t.e[j];
    return r;
  };
  ad::Jet3<N> r(embed_taylor(a.v));
  for (int j = 0; j < m; ++j) r.d[first + j] = embed_taylor(a.d[j]);
  return r;
}

/// 1/(sigma + w) of eq. (55) on Jet3<N> over `vars` (each robot's heading and joints in order),
/// its shares on Jet3<M>. Every share depends on its robot's variables alone, so the other
/// slots of its Jet3<N> would hold zeros: this gives the numbers of cooperative_w on Jet3<N>
/// (docs/design.md, "Derivatives") at a third of the work for two 3-link robots.
template <int N, int M>
void add_cooperative_fixed(const SceneModel& scene, const BlockLayout& layout, std::span<const int> vars,
                           const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, IndexJet& out) {
  using J = ad::Jet3<N>;
  std::array<J, 6> sum;
  for (auto& s : sum) s = J(0.0);
  int first = 0;
  for (int i = 0; i < scene.robot_count(); ++i) {
    const RobotModel& robot = scene.robots[i];
    const auto share = cooperative_share<M>(robot, q.data() + layout[i], qdot.data() + layout[i],
                                            scene.generator.manipulability);
    const int m = 1 + robot.joint_count();
    for (int k = 0; k < 6; ++k) sum[k] += embed_jet<N, M>(share[k], first, m);
    first += m;
  }
  using std::sqrt;
  const J w = 1.0 / sqrt(kin::determinant3(sum));
  const J r = 1.0 / (scene.generator.sigma + w);
  scatter_jet(vars, r, out);
}

/// r += a b on Jet3<N>, where a depends on slots 0 .. ma-1 alone and b on ma .. ma+mb-1 alone (each
/// given on its own jet, over its slots from 0): the numbers of the Jet3<N> product of the embedded
/// jets without its products of zeros (the Hessian of a b has a's Hessian times b, b's times a and
/// the outer product of the gradients). Inlined, so that constant ma and mb (the rotations' 1 and M - 1,
/// two robots of the widest arm) unroll its loops.
template <int N, int Ma, int Mb>
[[gnu::always_inline]] inline void add_separable_product(const ad::Jet3<Ma>& a, int ma, const ad::Jet3<Mb>& b, int mb,
                                                         ad::Jet3<N>& r) {
  const ad::Taylor2<Ma>& A = a.v;
  const ad::Taylor2<Mb>& B = b.v;
  r.v.v += A.v * B.v;
  r.v.s1 += A.v * B.s1 + A.s1 * B.v;
  r.v.s2 += A.v * B.s2 + A.s1 * B.s1 + A.s2 * B.v;
  for (int j = 0; j < ma; ++j) r.v.e[j] += A.e[j] * B.v;
  for (int j = 0; j < mb; ++j) r.v.e[ma + j] += A.v * B.e[j];
  for (int j = 0; j < ma; ++j) {  // d_j (a b) = (d_j a) b
    const ad::Taylor2<Ma>& Aj = a.d[j];
    ad::Taylor2<N>& R = r.d[j];
    R.v += Aj.v * B.v;
    R.s1 += Aj.v * B.s1 + Aj.s1 * B.v;
    R.s2 += Aj.v * B.s2 + Aj.s1 * B.s1 + Aj.s2 * B.v;
    for (int m = 0; m < ma; ++m) R.e[m] += Aj.e[m] * B.v;
    for (int m = 0; m < mb; ++m) R.e[ma + m] += Aj.v * B.e[m];
  }
  for (int j = 0; j < mb; ++j) {  // d_(ma+j) (a b) = a (d_j b)
    const ad::Taylor2<Mb>& Bj = b.d[j];
    ad::Taylor2<N>& R = r.d[ma + j];
    R.v += A.v * Bj.v;
    R.s1 += A.v * Bj.s1 + A.s1 * Bj.v;
    R.s2 += A.v * Bj.s2 + A.s1 * Bj.s1 + A.s2 * Bj.v;
    for (int m = 0; m < ma; ++m) R.e[m] += A.e[m] * Bj.v;
    for (int m = 0; m < mb; ++m) R.e[ma + m] += A.v * Bj.e[m];
  }
}

/// Robot i's P_i rotated by an angle (jet slot 0) over its joints (slots 1 .. joints), its adjugate and
/// its determinant.
template <int M>
struct PairShare {
  std::array<ad::Jet3<M>, 6> P, adj;
  ad::Jet3<M> det;
};

/// Robot i's arm-frame L (the platform at the origin, heading 0) over its joints alone (slots 0 ..
/// joints - 1), adj L and det L.
template <int K>
struct ArmShare {
  std::array<ad::Jet3<K>, 6> P, adj;
  ad::Jet3<K> det;
};

/// R X R^T for a symmetric X (xx, xy, xt, yy, yt, tt) over the joints (Jet3<M-1>), R = diag(R2(theta), 1)
/// with theta on slot 0 of Jet3<M> and the joints after it: with p = (xx + yy)/2, m = (xx - yy)/2,
/// xx' = p + m cos 2theta - xy sin 2theta, yy' = p - m cos 2theta + xy sin 2theta,
/// xy' = m sin 2theta + xy cos 2theta, (xt', yt') = R2 (xt, yt), tt' = tt; each product is of a
/// function of theta alone and one of the joints alone.
template <int M>
std::array<ad::Jet3<M>, 6> rotate_symmetric(const std::array<ad::Jet3<M - 1>, 6>& X, const ad::SinCos<ad::Jet3<1>>& t,
                                            const ad::SinCos<ad::Jet3<1>>& t2) {
  using K = ad::Jet3<M>;
  const ad::Jet3<M - 1> p = 0.5 * (X[0] + X[3]), m = 0.5 * (X[0] - X[3]);
  const ad::Jet3<1> minus_sin2 = -t2.sin, minus_sin = -t.sin;
  std::array<K, 6> r;
  r[0] = embed_jet<M, M - 1>(p, 1, M - 1);
  add_separable_product<M, 1, M - 1>(t2.cos, 1, m, M - 1, r[0]);
  add_separable_product<M, 1, M - 1>(minus_sin2, 1, X[1], M - 1, r[0]);
  r[3] = embed_jet<M, M - 1>(p, 1, M - 1);
  const ad::Jet3<M - 1> minus_m = -m;
  add_separable_product<M, 1, M - 1>(t2.cos, 1, minus_m, M - 1, r[3]);
  add_separable_product<M, 1, M - 1>(t2.sin, 1, X[1], M - 1, r[3]);
  r[1] = K(0.0);
  add_separable_product<M, 1, M - 1>(t2.sin, 1, m, M - 1, r[1]);
  add_separable_product<M, 1, M - 1>(t2.cos, 1, X[1], M - 1, r[1]);
  r[2] = K(0.0);
  add_separable_product<M, 1, M - 1>(t.cos, 1, X[2], M - 1, r[2]);
  add_separable_product<M, 1, M - 1>(minus_sin, 1, X[4], M - 1, r[2]);
  r[4] = K(0.0);
  add_separable_product<M, 1, M - 1>(t.sin, 1, X[2], M - 1, r[4]);
  add_separable_product<M, 1, M - 1>(t.cos, 1, X[4], M - 1, r[4]);
  r[5] = embed_jet<M, M - 1>(X[5], 1, M - 1);
  return r;
}

/// L, adj L and det L of the arm frame over the joints (Jet3<K>, K >= the robot's joints).
template <int K>
ArmShare<K> arm_share(const RobotModel& robot, const double* q, const double* qdot, ManipulabilityMeasure measure) {
  using L = ad::Jet3<K>;
  const int joints = robot.joint_count();
  std::array<L, kin::kMaxCoordinates> x;
  for (int c = 0; c < robot.coordinate_count(); ++c) x[c] = L(0.0);
  for (int k = 0; k < joints; ++k)
    x[kin::kFirstJoint + k] = ad::jet3_variable<K>(q[kin::kFirstJoint + k], qdot[kin::kFirstJoint + k], k);
  ArmShare<K> s;
  s.P = kin::manipulability_matrix(robot, x.data(), measure);
  s.adj = kin::adjugate3(s.P);
  s.det = s.P[0] * s.adj[0] + s.P[1] * s.adj[1] + s.P[2] * s.adj[2];  // along the first row
  return s;
}

/// R(phi) L R(phi)^T and R(phi) adj(L) R(phi)^T (adj(R L R^T) = R adj(L) R^T), det L, for phi on
/// slot 0 and the joints after it.
template <int M>
PairShare<M> rotated_share(const ArmShare<M - 1>& a, const ad::Jet3<1>& phi) {
  using ad::sin_cos;
  const auto t = sin_cos(phi);
  const auto t2 = sin_cos(2.0 * phi);
  PairShare<M> s;
  s.P = rotate_symmetric<M>(a.P, t, t2);
  s.adj = rotate_symmetric<M>(a.adj, t, t2);
  s.det = embed_jet<M, M - 1>(a.det, 1, M - 1);
  return s;
}

/// sum += <adj L_1, P_2> + <L_1, adj P_2> and dets += det L_1 det P_2 (robot 1's joints on slots 0 ..
/// ma-1, robot 2's relative heading and joints after).
template <int N, int M>
[[gnu::always_inline]] inline void add_pair_products(const ArmShare<M - 1>& s1, int ma, const PairShare<M>& s2,
                                                     int mb, ad::Jet3<N>& sum, ad::Jet3<N>& dets) {
  constexpr std::array<bool, 6> off_diagonal{false, true, true, false, true, false};  // xx, xy, xt, yy, yt, tt
  for (int k = 0; k < 6; ++k) {
    ad::Jet3<M - 1> adj1 = s1.adj[k], P1 = s1.P[k];
    if (off_diagonal[k]) {  // counted twice in <X, Y>; doubling is exact
      adj1 *= 2.0;
      P1 *= 2.0;
    }
    add_separable_product<N, M - 1, M>(adj1, ma, s2.P[k], mb, sum);
    add_separable_product<N, M - 1, M>(P1, ma, s2.adj[k], mb, sum);
  }
  add_separable_product<N, M - 1, M>(s1.det, ma, s2.det, mb, dets);
}

/// Adds r, a jet over (robot 1's joints, phi = theta_2 - theta_1, robot 2's joints) with phi on
/// slot `phi_slot` and `count` slots in all, as a term over `vars` (theta_1, robot 1's joints,
/// theta_2, robot 2's joints): slot a is coordinate vars[a + 1], and d/dtheta_1 = -d/dphi (the
/// linear change of variables applied to the gradient, the third derivative and the Hessian).
template <int N>
void scatter_relative_jet(std::span<const int> vars, const ad::Jet3<N>& r, int phi_slot, int count, IndexJet& out) {
  out.value += r.v.v;
  const int theta1 = vars[0];
  for (int a = 0; a < count; ++a) {
    const int ia = vars[a + 1];
    out.grad[ia] += r.d[a].v;
    out.third[ia] += 2.0 * r.d[a].s2;
    for (int b = 0; b < count; ++b) out.hess(ia, vars[b + 1]) += r.d[a].e[b];
    out.hess(ia, theta1) -= r.d[a].e[phi_slot];
    out.hess(theta1, ia) -= r.d[phi_slot].e[a];
  }
  out.grad[theta1] -= r.d[phi_slot].v;
  out.third[theta1] -= 2.0 * r.d[phi_slot].s2;
  out.hess(theta1, theta1) += r.d[phi_slot].e[phi_slot];
}

/// 1/(sigma + w) of eq. (55) for two robots: P_1^-1 + P_2^-1 = P_1^-1 (P_1 + P_2) P_2^-1, so
/// w^2 = det(P_1) det(P_2) / det(P_1 + P_2), and det(P_1 + P_2) = det P_1 + det P_2 + <adj P_1, P_2> +
/// <P_1, adj P_2> (<X, Y> = sum of X_kl Y_kl). Every product of the cross terms and det P_1 det P_2 is
/// of a function of robot 1's variables and one of robot 2's (add_separable_product): no inverse,
/// no 3 x 3 determinant on Jet3<N> (docs/design.md, "Derivatives"). w is invariant to a common
/// rotation of both robots (P_i = R_i L_i R_i^T, R_1^T P_i R_1 = R(theta_i - theta_1) L_i ...): robot
/// 1's share is its arm frame's L_1, robot 2's is L_2 rotated by phi = theta_2 - theta_1, and the jet
/// over (joints_1, phi, joints_2) maps back linearly (scatter_relative_jet).
template <int N, int M>
void add_cooperative_pair(const SceneModel& scene, const BlockLayout& layout, std::span<const int> vars,
                          const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, IndexJet& out) {
  using J = ad::Jet3<N>;
  const ManipulabilityMeasure measure = scene.generator.manipulability;
  const double *q1 = q.data() + layout[0], *q2 = q.data() + layout[1];
  const double *qd1 = qdot.data() + layout[0], *qd2 = qdot.data() + layout[1];
  const ArmShare<M - 1> s1 = arm_share<M - 1>(scene.robots[0], q1, qd1, measure);
  const ad::Jet3<1> phi = ad::jet3_variable<1>(q2[kin::kTheta] - q1[kin::kTheta], qd2[kin::kTheta] - qd1[kin::kTheta], 0);
  const PairShare<M> s2 = rotated_share<M>(arm_share<M - 1>(scene.robots[1], q2, qd2, measure), phi);
  const int j1 = scene.robots[0].joint_count(), m2 = 1 + scene.robots[1].joint_count();
  J sum = embed_jet<N, M - 1>(s1.det, 0, j1);
  sum += embed_jet<N, M>(s2.det, j1, m2);
  J dets(0.0);
  bool constant_counts = false;
  if constexpr (2 * M - 1 <= N) {  // both of the widest arm: constant counts
    constant_counts = j1 == M - 1 && m2 == M;
    if (constant_counts) add_pair_products<N, M>(s1, M - 1, s2, M, sum, dets);
  }
  if (!constant_counts) add_pair_products<N, M>(s1, j1, s2, m2, sum, dets);
  using std::sqrt;
  const J w = sqrt(dets / sum);
  const J r = 1.0 / (scene.generator.sigma + w);
  scatter_relative_jet(vars, r, j1, j1 + m2, out);
}

/// The arm base's position in the object frame and the platform's heading there, on any scalar type.
template <class S>
std::array<S, 3> base_in_object_frame(const kin::ChainFrames<S>& f, const S& theta) {
  using ad::sin_cos;
  const S dx = f.link[0].origin.x - f.object.origin.x, dy = f.link[0].origin.y - f.object.origin.y;
  const auto t = sin_cos(f.object.heading);
  const S &c = t.cos, &s = t.sin;
  return {c * dx + s * dy, -s * dx + c * dy, theta - f.object.heading};
}

/// The start posture's arm base in its object frame and its heading there (y's and h0's reference).
std::array<double, 3> start_base_in_object_frame(const RobotModel& robot) {
  const kin::ChainFrames<double> f0 = kin::chain_frames(robot, robot.initial_q.data());
  return base_in_object_frame(f0, robot.initial_q[kin::kTheta]);
}

/// D, y, s and the start-heading parts of add_steering on any scalar type (x: the robot's coordinates;
/// b0: start_base_in_object_frame). D (deviation) only when `with_deviation` (the reach-limited form
/// does not read it).
template <class S>
SteeringTerms<S> steering_terms(const RobotModel& robot, const S* x, const SteeringSettings& steering,
                                const Eigen::Vector3d& object_velocity, const std::array<double, 3>& b0,
                                bool with_deviation = true) {
  using std::sqrt;
  using ad::sin_cos;
  const auto h = sin_cos(x[kin::kTheta]);  // the heading h
  const kin::ChainFrames<S> f = kin::chain_frames(robot, x, h);
  // The object-fixed point under the arm base moves at w = v + phi' k x (p_b - p_O).
  const S rx = f.link[0].origin.x - f.object.origin.x, ry = f.link[0].origin.y - f.object.origin.y;
  const S wx = object_velocity[0] - object_velocity[2] * ry, wy = object_velocity[1] + object_velocity[2] * rx;
  const S scale = sqrt(wx * wx + wy * wy + steering.speed_scale_m_s * steering.speed_scale_m_s);
  // a / scale is a * (1 / scale) on the jets: one inverse for the four quotients.
  const S inverse_scale = 1.0 / scale;
  S deviation(0.0);
  if (with_deviation) deviation = (h.cos * wy - h.sin * wx) * inverse_scale;  // h x w = |w| sin(angle of w - heading)
  const S along = h.cos * wx + h.sin * wy;                                     // h . w
  // y: the base's offset in the object frame from the start posture's, along the start heading's left normal.
  const auto b = base_in_object_frame(f, x[kin::kTheta]);
  const S y = -std::sin(b0[2]) * (b[0] - b0[0]) + std::cos(b0[2]) * (b[1] - b0[1]);
  // h0: the start posture's heading on the object, carried with the object (its world angle phi + psi0).
  const auto h0 = sin_cos(f.object.heading + b0[2]);
  const S start_along = (h0.cos * wx + h0.sin * wy) * inverse_scale;
  const S start_across = (h0.cos * wy - h0.sin * wx) * inverse_scale;
  return {deviation, y, along * inverse_scale, start_along, start_across, b[2] - b0[2]};
}

/// Whether the reach-limited term's weight (c0^4, or with backing_only c0^4 for c0 < 0) is cut to 0 at c0.
bool reach_limited_weight_vanishes(const SteeringSettings& steering, double c0) {
  if (std::abs(c0) < kSteeringCrossingCosine) return true;
  return steering.backing_only && c0 > 0.0;  // c0^4 for c0 < 0: C3 at 0
}

/// The steering term without its ramp in time (docs/design.md, "Steering the pushed platform").
/// reach 0: K/2 D^2 - C s^2 y D. reach R > 0: the target line is the base path's line turned towards
/// h0, at tau = R g / sqrt(R^2 + g^2) from h0 (g = tan of the angle from h0 to the path's nearer
/// direction, so |tau| < R), and the term is c0^4 [K/2 sin^2(Delta) + C s y sin(Delta)], Delta =
/// the heading's turn on the object since the start minus tau, c0 = cos of the angle from h0 to the
/// path (times |w| / sqrt(|w|^2 + eps^2)); c0^4 fades the pull out where the path crosses h0 (there
/// g changes sign through infinity) and keeps the term C2 across it.
template <class S>
S steering_index(const RobotModel& robot, const S* x, const SteeringSettings& steering,
                 const Eigen::Vector3d& object_velocity, const std::array<double, 3>& b0, double K, double C) {
  using std::sin;
  using std::sqrt;
  const bool reach_limited = steering.reach_rad > 0.0;
  const SteeringTerms<S> t = steering_terms(robot, x, steering, object_velocity, b0, !reach_limited);
  if (!reach_limited)
    return 0.5 * K * t.deviation * t.deviation - C * t.direction * t.direction * t.lateral * t.deviation;
  // Where the path runs across h0 the weight c0^4 and its first three derivatives vanish: the term is 0 there.
  using ad::value_of;
  if (reach_limited_weight_vanishes(steering, value_of(t.start_along))) return S(0.0);
  const double R = steering.reach_rad;
  const S g = t.start_across / t.start_along;
  const S tau = R * g / sqrt(R * R + g * g);
  const S sin_delta = sin(t.turn - tau);
  const S c2 = t.start_along * t.start_along;
  const double y0 = steering.lateral_scale_m;
  const S y = y0 > 0.0 ? t.lateral / sqrt(1.0 + t.lateral * t.lateral / (y0 * y0)) : t.lateral;
  return c2 * c2 * (0.5 * K * sin_delta * sin_delta + C * t.direction * y * sin_delta);
}

/// Whether steering_index is 0 at the robot's coordinates q (reach-limited form, the weight c0^4 cut
/// at the crossing or, backing only, c0 > 0), decided without its jets: on Taylor2<0> numbers, whose
/// values come from the same operations as the jets' values (every jet operation computes its value
/// from its operands' values alone), so c0 and the decision are the jets' bit for bit, at the cost of
/// one evaluation in double. add_steering then skips the jets of a platform driven forward.
bool steering_index_vanishes(const RobotModel& robot, const double* q, const SteeringSettings& steering,
                             const Eigen::Vector3d& object_velocity, const std::array<double, 3>& b0) {
  if (!(steering.reach_rad > 0.0)) return false;
  using V = ad::Taylor2<0>;
  std::array<V, kin::kMaxCoordinates> x;
  for (int c = 0; c < robot.coordinate_count(); ++c) x[c] = V(q[c]);
  const SteeringTerms<V> t = steering_terms(robot, x.data(), steering, object_velocity, b0, false);
  return reach_limited_weight_vanishes(steering, t.start_along.v);
}

/// A zeroed IndexJet over n coordinates for the ramped steering term, one per thread.
IndexJet& steering_workspace(int n) {
  thread_local IndexJet jet;
  jet.reset(n);
  return jet;
}

[[noreturn]] void throw_joint_limit(const RobotModel& robot, int joint, double value) {
  std::ostringstream s;
  s << "joint " << joint + 1 << " of robot '" << robot.name << "' reached its limit (" << value << " rad)";
  throw PlanStop(PlanStatus::kJointLimitReached, s.str());
}

}  // namespace

void add_single_manipulability(const RobotModel& robot, int offset, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qdot, const GeneratorSettings& settings, IndexJet& out) {
  // w_i is invariant to the platform pose and the wheel angles (docs/design.md, "The Jacobian split") and does
  // not depend on the last joint (it only turns the object about the last pivot; docs/design.md,
  // "Derivatives"), so the term's variables are the arm joints but the last.
  const double sigma = settings.sigma;
  const ManipulabilityMeasure measure = settings.manipulability;
  TermVariables vars;
  for (int k = 0; k + 1 < robot.joint_count(); ++k) vars.push_back(offset + kin::kFirstJoint + k);
  if (vars.count == 0) {  // one joint: a constant
    out.value += 1.0 / (sigma + kin::manipulability(robot, q.data() + offset, measure));
    return;
  }
  accumulate_jet(vars.span(), q, qdot,
                 [&](const auto* x) { return 1.0 / (sigma + kin::manipulability(robot, x + offset, measure)); }, out);
}

void add_cooperative_manipulability(const SceneModel& scene, const BlockLayout& layout,
                                    const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                                    IndexJet& out) {
  // w depends on the headings and the joints (not on x, y or the wheels); each robot's share
  // adj(P_i)/det(P_i) on its own (1 + joints) variables, the sum and the rest on all of them.
  TermVariables vars;
  int widest = 0;
  for (int i = 0; i < scene.robot_count(); ++i) {
    vars.push_back(layout[i] + kin::kTheta);
    const TermVariables joints = joint_variables(scene.robots[i], layout[i]);  // named: span() points into it
    for (int v : joints.span()) vars.push_back(v);
    widest = std::max(widest, 1 + scene.robots[i].joint_count());
  }
  const int n = vars.count;
  with_jet_size(n, [&](auto N) {
    with_jet_size(widest, [&](auto M) {
      if constexpr (decltype(M)::value <= decltype(N)::value) {
        bool pair = false;
        if constexpr (decltype(N)::value >= 2) {  // two robots have two variables at least
          pair = scene.robot_count() == 2;
          if (pair) add_cooperative_pair<decltype(N)::value, decltype(M)::value>(scene, layout, vars.span(), q, qdot, out);
        }
        if (!pair)
          add_cooperative_fixed<decltype(N)::value, decltype(M)::value>(scene, layout, vars.span(), q, qdot, out);
      }
    });
  });
}

void add_joint_limit_penalties(const RobotModel& robot, int offset,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, double rho_m,
                               IndexJet& out) {
  for (int k = 0; k < robot.joint_count(); ++k) {
    const int i = offset + kin::kFirstJoint + k;
    const LinkModel& link = robot.arm.links[k];
    // psi = +(q - q_min) and psi = -(q - q_max); kappa = rho/psi and its derivatives in q.
    for (const auto& [psi, sign] : {std::pair{q[i] - link.lower_limit_rad, 1.0},
                                    std::pair{link.upper_limit_rad - q[i], -1.0}}) {
      if (!(psi > 0.0)) throw_joint_limit(robot, k, q[i]);
      const double k1 = -rho_m / (psi * psi), k2 = 2.0 * rho_m / (psi * psi * psi),
                   k3 = -6.0 * rho_m / (psi * psi * psi * psi);
      out.value += rho_m / psi;
      out.grad[i] += sign * k1;
      out.hess(i, i) += k2;
      out.third[i] += sign * k3 * qdot[i] * qdot[i];
    }
  }
}

double steering_coupling(const RobotModel& robot, const SteeringSettings& steering) {
  return steering.heading / (2.0 * robot.arm.base_offset_m + steering.backing_length_m);
}

void add_steering(const RobotModel& robot, int offset, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                  const SteeringSettings& steering, const Eigen::Vector3d& object_velocity, double time_s,
                  IndexJet& out) {
  // D, y and s depend on the heading and, through the arm base's place on the object, on the joints.
  TermVariables vars;
  vars.push_back(offset + kin::kTheta);
  for (int k = 0; k < robot.joint_count(); ++k) vars.push_back(offset + kin::kFirstJoint + k);
  const TimeRamp ramp = quintic_ramp(steering.fade_in_s, time_s);
  if (ramp.value == 0.0) return;
  const double K = steering.heading, C = steering_coupling(robot, steering);
  const std::array<double, 3> b0 = start_base_in_object_frame(robot);
  // A vanishing term still goes through the jet's accumulation below (its zeros added as before).
  const bool vanishes = steering_index_vanishes(robot, q.data() + offset, steering, object_velocity, b0);
  auto term = [&](const auto* x) {
    using S = std::remove_cvref_t<decltype(*x)>;
    if (vanishes) return S(0.0);
    return steering_index(robot, x + offset, steering, object_velocity, b0, K, C);
  };
  if (ramp.value == 1.0) {  // no ramp, or past it: the term's jet as it is
    accumulate_jet(vars.span(), q, qdot, term, out);
    return;
  }
  IndexJet& own = steering_workspace(static_cast<int>(q.size()));
  accumulate_jet(vars.span(), q, qdot, term, own);
  add_ramped_jet(own, vars.span(), ramp, qdot, out);
}

void add_ramped_jet(const IndexJet& own, std::span<const int> vars, const TimeRamp& ramp,
                    const Eigen::VectorXd& qdot, IndexJet& out) {
  out.begin_rate();
  out.value += ramp.value * own.value;
  for (int v : vars) {
    double hessian_qdot = 0.0;
    for (int u : vars) {
      out.hess(v, u) += ramp.value * own.hess(v, u);
      hessian_qdot += own.hess(v, u) * qdot[u];
    }
    out.grad[v] += ramp.value * own.grad[v];
    out.grad_rate[v] += ramp.rate * own.grad[v];
    out.third[v] += ramp.value * own.third[v] + 2.0 * ramp.rate * hessian_qdot + ramp.second * own.grad[v];
  }
  if (own.has_untracked) {
    out.begin_untracked();
    for (int v : vars) {
      out.grad_untracked[v] += ramp.value * own.grad_untracked[v];
      for (int u : vars) out.hess_untracked(v, u) += ramp.value * own.hess_untracked(v, u);
    }
  }
  if (own.has_penalty_curvature) {
    out.begin_penalty_curvature();
    for (int v : vars)
      for (int u : vars) out.hess_penalty_curvature(v, u) += ramp.value * own.hess_penalty_curvature(v, u);
  }
}

SteeringTerms<double> steering_terms_at(const RobotModel& robot, const double* q, const SteeringSettings& steering,
                                        const Eigen::Vector3d& object_velocity) {
  return steering_terms(robot, q, steering, object_velocity, start_base_in_object_frame(robot));
}

double single_manipulability(const RobotModel& robot, const double* q, ManipulabilityMeasure measure) {
  return kin::manipulability(robot, q, measure);
}

double cooperative_manipulability(const SceneModel& scene, const Eigen::VectorXd& q) {
  BlockLayout layout;
  for (int i = 0; i < scene.robot_count(); ++i) layout.push_back(scene.coordinate_offset(i));
  return cooperative_w(scene, layout, q.data());
}

}  // namespace tandem::gen
