#include "generator/index_terms.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>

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

/// The arm base's position in the object frame and the platform's heading there, on any scalar type.
template <class S>
std::array<S, 3> base_in_object_frame(const kin::ChainFrames<S>& f, const S& theta) {
  using std::cos;
  using std::sin;
  const S dx = f.link[0].origin.x - f.object.origin.x, dy = f.link[0].origin.y - f.object.origin.y;
  const S c = cos(f.object.heading), s = sin(f.object.heading);
  return {c * dx + s * dy, -s * dx + c * dy, theta - f.object.heading};
}

/// D, y and s of add_steering on any scalar type (x: the robot's coordinates).
template <class S>
SteeringTerms<S> steering_terms(const RobotModel& robot, const S* x, const SteeringSettings& steering,
                                const Eigen::Vector3d& object_velocity) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const kin::ChainFrames<S> f = kin::chain_frames(robot, x);
  // The object-fixed point under the arm base moves at w = v + phi' k x (p_b - p_O).
  const S rx = f.link[0].origin.x - f.object.origin.x, ry = f.link[0].origin.y - f.object.origin.y;
  const S wx = object_velocity[0] - object_velocity[2] * ry, wy = object_velocity[1] + object_velocity[2] * rx;
  const S scale = sqrt(wx * wx + wy * wy + steering.speed_scale_m_s * steering.speed_scale_m_s);
  const S across = cos(x[kin::kTheta]) * wy - sin(x[kin::kTheta]) * wx;  // h x w = |w| sin(angle of w - heading)
  const S along = cos(x[kin::kTheta]) * wx + sin(x[kin::kTheta]) * wy;   // h . w
  // y: the base's offset in the object frame from the start posture's, along the start heading's left normal.
  const kin::ChainFrames<double> f0 = kin::chain_frames(robot, robot.initial_q.data());
  const auto b0 = base_in_object_frame(f0, robot.initial_q[kin::kTheta]);
  const auto b = base_in_object_frame(f, x[kin::kTheta]);
  const S y = -std::sin(b0[2]) * (b[0] - b0[0]) + std::cos(b0[2]) * (b[1] - b0[1]);
  return {across / scale, y, along / scale};
}

[[noreturn]] void throw_joint_limit(const RobotModel& robot, int joint, double value) {
  std::ostringstream s;
  s << "joint " << joint + 1 << " of robot '" << robot.name << "' reached its limit (" << value << " rad)";
  throw PlanStop(PlanStatus::kJointLimitReached, s.str());
}

}  // namespace

void add_single_manipulability(const RobotModel& robot, int offset, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qdot, const GeneratorSettings& settings, IndexJet& out) {
  // w_i is invariant to the platform pose and the wheel angles (docs/design.md, "The Jacobian split"), so the
  // term's variables are the arm joints.
  const double sigma = settings.sigma;
  const ManipulabilityMeasure measure = settings.manipulability;
  accumulate_jet(joint_variables(robot, offset).span(), q, qdot,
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
      if constexpr (decltype(M)::value <= decltype(N)::value)
        add_cooperative_fixed<decltype(N)::value, decltype(M)::value>(scene, layout, vars.span(), q, qdot, out);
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
                  const SteeringSettings& steering, const Eigen::Vector3d& object_velocity, IndexJet& out) {
  // D, y and s depend on the heading and, through the arm base's place on the object, on the joints.
  TermVariables vars;
  vars.push_back(offset + kin::kTheta);
  for (int k = 0; k < robot.joint_count(); ++k) vars.push_back(offset + kin::kFirstJoint + k);
  const double K = steering.heading, C = steering_coupling(robot, steering);
  accumulate_jet(vars.span(), q, qdot,
                 [&](const auto* x) {
                   const auto t = steering_terms(robot, x + offset, steering, object_velocity);
                   return 0.5 * K * t.deviation * t.deviation - C * t.direction * t.direction * t.lateral * t.deviation;
                 },
                 out);
}

SteeringTerms<double> steering_terms_at(const RobotModel& robot, const double* q, const SteeringSettings& steering,
                                        const Eigen::Vector3d& object_velocity) {
  return steering_terms(robot, q, steering, object_velocity);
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
